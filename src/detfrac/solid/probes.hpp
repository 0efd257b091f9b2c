// probes.hpp — point probes (DESIGN.md [[probe]]): values at (z, θ, r) interpolated with the MLS shape
// functions of the point, u^h = Σ N_J u_J and F^h = Σ x_J ⊗ ∇N_J, so a probe between particles reads
// the same field the weak form integrates. Strains are engineering stretches of the local material
// lines: hoop |F e_θ| − 1, axial |F e_z| − 1. Temperature, plastic strain and effective stress are the
// particles' values interpolated with the same shape functions.
#pragma once
#include <string>
#include <vector>

#include "detfrac/core/case.hpp"
#include "detfrac/load/wall_pressure.hpp"
#include "detfrac/meshfree/mls.hpp"
#include "detfrac/solid/solid.hpp"

namespace detfrac::solid {

class ProbeSet {
 public:
  // Throws InputError when a probe has no usable support (e.g. inside the notch slot).
  ProbeSet(const Case& c, const std::vector<Eigen::Vector3d>& X, const meshfree::Cylindrical& cyl,
           const std::vector<double>& volume, const meshfree::Support& sup);
  std::vector<std::string> names() const;
  std::vector<double> values(const Solid& s, const load::WallPressure& load) const;
  // Same, into a caller's buffer (no allocation per step).
  void values(const Solid& s, const load::WallPressure& load, std::vector<double>& out) const;
  std::size_t size() const { return probes_.size(); }

 private:
  struct Point {
    Probe spec;
    Eigen::Vector3d X, er, et, ez;
    std::vector<std::int32_t> nbrs;
    meshfree::PointShape shape;
  };
  std::vector<Point> probes_;
};

}  // namespace detfrac::solid

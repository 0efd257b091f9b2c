// probes.cpp — see probes.hpp.
#include "detfrac/solid/probes.hpp"

#include <fmt/format.h>

#include <cmath>

#include "detfrac/core/errors.hpp"
#include "detfrac/geometry/tube.hpp"

namespace detfrac::solid {

ProbeSet::ProbeSet(const Case& c, const std::vector<Eigen::Vector3d>& X, const meshfree::Cylindrical& cyl,
                   const std::vector<double>& volume, const meshfree::Support& sup) {
  for (const auto& p : c.probes) {
    Point pt;
    pt.spec = p;
    const double ct = std::cos(p.theta_rad), st = std::sin(p.theta_rad);
    pt.X = Eigen::Vector3d(p.r_m * ct, p.r_m * st, p.z_m);
    pt.er = Eigen::Vector3d(ct, st, 0);
    pt.et = Eigen::Vector3d(-st, ct, 0);
    pt.ez = Eigen::Vector3d(0, 0, 1);
    if (geometry::inside_slot(c, p.r_m, p.theta_rad, p.z_m))
      throw InputError(fmt::format(
          "probe \"{}\": the point lies inside the notch slot; move it (probe z, theta or r)", p.name));
    for (std::size_t j = 0; j < X.size(); ++j) {
      if (meshfree::support_s2(sup, p.r_m, p.theta_rad, p.z_m, cyl.r_m[j], cyl.theta_rad[j], cyl.z_m[j]) >=
          1.0)
        continue;
      if (geometry::segment_crosses_slot(c, p.r_m, p.theta_rad, p.z_m, cyl.r_m[j], cyl.theta_rad[j],
                                         cyl.z_m[j]))
        continue;
      pt.nbrs.push_back(static_cast<std::int32_t>(j));
    }
    if (!meshfree::shape_at(pt.X, p.r_m, p.theta_rad, p.z_m, pt.nbrs, X, cyl, volume, sup, c.meshfree.basis,
                            pt.shape))
      throw InputError(
          fmt::format("probe \"{}\": no usable MLS support at (z, theta, r) = ({:.4g} m, {:.4g} rad, {:.4g} "
                      "m) ({} particles near)",
                      p.name, p.z_m, p.theta_rad, p.r_m, pt.nbrs.size()));
    probes_.push_back(std::move(pt));
  }
}

std::vector<std::string> ProbeSet::names() const {
  std::vector<std::string> out;
  for (const auto& p : probes_) out.push_back(p.spec.name);
  return out;
}

std::vector<double> ProbeSet::values(const Solid& s, const load::WallPressure& load) const {
  std::vector<double> out;
  values(s, load, out);
  return out;
}

void ProbeSet::values(const Solid& s, const load::WallPressure& load, std::vector<double>& out) const {
  out.clear();
  const auto& x = s.position();
  const auto& X = s.reference();
  for (const auto& p : probes_) {
    Eigen::Matrix3d F = Eigen::Matrix3d::Zero();
    Eigen::Vector3d u = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < p.nbrs.size(); ++k) {
      const auto j = static_cast<std::size_t>(p.nbrs[k]);
      F.noalias() += x[j] * p.shape.dN[k].transpose();
      u.noalias() += p.shape.N[k] * (x[j] - X[j]);
    }
    double v = 0;
    switch (p.spec.quantity) {
      case ProbeQuantity::hoop_strain:
        v = (F * p.et).norm() - 1.0;
        break;
      case ProbeQuantity::axial_strain:
        v = (F * p.ez).norm() - 1.0;
        break;
      case ProbeQuantity::radial_displacement:
        v = u.dot(p.er);
        break;
      case ProbeQuantity::pressure:
        v = load.pressure_Pa(p.X.z() + u.z(), s.time_s());
        break;
      case ProbeQuantity::effective_stress:
      case ProbeQuantity::temperature:
      case ProbeQuantity::plastic_strain: {
        // Particle values interpolated with the shape functions of the point.
        for (std::size_t k = 0; k < p.nbrs.size(); ++k) {
          const auto j = static_cast<std::size_t>(p.nbrs[k]);
          const double q = p.spec.quantity == ProbeQuantity::temperature      ? s.temperature_K(j)
                           : p.spec.quantity == ProbeQuantity::plastic_strain ? s.plastic_strain(j)
                                                                              : s.effective_stress_Pa(j);
          v += p.shape.N[k] * q;
        }
        break;
      }
    }
    out.push_back(v);
  }
}

}  // namespace detfrac::solid

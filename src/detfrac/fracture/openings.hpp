// openings.hpp — the open area of the cracked wall, per unit length along the tube, which the gas vents
// through (load.venting = "coupled", gas/coupled.hpp; docs/theory.md "Venting through the cracks").
//
// Measured on the inner surface layer from the separated links between lattice nearest neighbours there:
// a link of reference length L0 now |x_b − x_a| long opens a gap g = max(0, |x_b − x_a| − L0), and stands for
// a length of crack equal to the lattice spacing across it (the axial spacing h_z for a link round the tube,
// the arc spacing R dθ for a link along it). For a straight crack at any angle φ to the axis opened by w,
// the links along z see g = w sin φ, one per R dθ of the crack's circumferential projection L sin φ, and the
// links round the tube see g = w cos φ, one per h_z of its axial projection L cos φ; the sum is
// L w (sin²φ + cos²φ) = L w, the crack's open area, whatever its direction.
// Each link's area is spread uniformly over h_z about the current z of its midpoint, and a bin never opens
// more than the whole circumference (2π R_i per unit length): a wall torn wide open vents like a cut tube.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "detfrac/fracture/links.hpp"
#include "detfrac/geometry/tube.hpp"

namespace detfrac::fracture {

class WallOpenings {
 public:
  WallOpenings(const geometry::TubeParticles& tube, double inner_radius_m);
  // area[k] = open area per unit length (m²/m) over z ∈ [k, k+1)·bin_m, k < area.size(), at positions x and
  // time t (links count once separated by t).
  void measure(const LinkBreaker& breaker, const std::vector<Eigen::Vector3d>& x, double t_s, double bin_m,
               std::vector<double>& area_m2_per_m);

 private:
  struct Candidate {
    std::size_t link;  // index into LinkBreaker::broken()
    double across_m;   // the crack length it stands for
    double length0_m;  // reference length
  };
  const geometry::TubeParticles& tube_;
  double inner_radius_m_;
  std::size_t scanned_ = 0;  // broken() entries classified so far
  std::vector<Candidate> candidates_;
};

}  // namespace detfrac::fracture

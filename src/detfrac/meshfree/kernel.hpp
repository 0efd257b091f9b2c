// kernel.hpp — quartic spline weight (seed eq. (2); methods.md §2.1) and the anisotropic support of
// the thin wall. w(s) = 1 − 6s² + 8s³ − 3s⁴ for s ≤ 1, else 0: C², w'(1) = 0.
//
// The support is an ellipsoid in the tube's cylindrical coordinates: for a node J and a point X,
//   s² = ((r − r_J)/a_r)² + (R̄ Δθ/a_θ)² + ((z − z_J)/a_z)²,   Δθ = θ − θ_J reduced to (−π, π],
// with R̄ the fixed mean wall radius. It follows the wall's curvature, has the same through-wall and
// in-plane reach at every particle, and is symmetric: s(X_I; J) = s(X_J; I), so the neighbour lists
// are their own transposes (gather-based assembly needs no second list). The MLS shape functions do
// not depend on the frame in which the basis is written, only on the weights, so this choice affects
// neither their reproduction property nor the gradient formula.
#pragma once
#include <cmath>

namespace detfrac::meshfree {

struct QuarticSpline {
  static double w(double s) {
    if (s >= 1.0) return 0.0;
    const double s2 = s * s;
    return 1.0 - 6.0 * s2 + 8.0 * s2 * s - 3.0 * s2 * s2;
  }
  // dw/ds divided by s (finite at s = 0: -12), so gradients need no division by s.
  static double dw_over_s(double s) {
    if (s >= 1.0) return 0.0;
    return -12.0 + 24.0 * s - 12.0 * s * s;
  }
};

// Semi-axes of the support in metres, and the radius R̄ that turns angle into arc length.
struct Support {
  double a_r_m = 0, a_theta_m = 0, a_z_m = 0, mean_radius_m = 0;
  double max_axis_m() const { return std::fmax(a_r_m, std::fmax(a_theta_m, a_z_m)); }
};

}  // namespace detfrac::meshfree

// openings.cpp — see openings.hpp.
#include "detfrac/fracture/openings.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace detfrac::fracture {

WallOpenings::WallOpenings(const geometry::TubeParticles& tube, double inner_radius_m)
    : tube_(tube), inner_radius_m_(inner_radius_m) {}

void WallOpenings::measure(const LinkBreaker& breaker, const std::vector<Eigen::Vector3d>& x, double t_s,
                           double bin_m, std::vector<double>& area) {
  const auto& broken = breaker.broken();
  if (broken.size() < scanned_) {  // the breaker was restored: classify from the start
    scanned_ = 0;
    candidates_.clear();
  }
  const auto& L = tube_.lattice;
  for (; scanned_ < broken.size(); ++scanned_) {
    const auto a = static_cast<std::size_t>(broken[scanned_].a),
               b = static_cast<std::size_t>(broken[scanned_].b);
    if (tube_.layer[a] != 0 || tube_.layer[b] != 0) continue;
    const int dth = std::abs(tube_.i_theta[a] - tube_.i_theta[b]);
    const int dz = std::abs(tube_.i_z[a] - tube_.i_z[b]);
    const bool round = dz == 0 && (dth == 1 || dth == L.n_theta - 1);
    const bool along = dth == 0 && dz == 1;
    if (!round && !along) continue;
    const Eigen::Vector3d& Xa = tube_.position_m[a];
    const double across = round ? L.dz_m : std::hypot(Xa.x(), Xa.y()) * L.dtheta_rad;
    candidates_.push_back({scanned_, across, (tube_.position_m[b] - Xa).norm()});
  }
  std::fill(area.begin(), area.end(), 0.0);
  const auto nb = static_cast<long>(area.size());
  for (const auto& cnd : candidates_) {
    const auto& l = broken[cnd.link];
    if (!(l.separated_s <= t_s)) continue;
    const auto a = static_cast<std::size_t>(l.a), b = static_cast<std::size_t>(l.b);
    const double gap = (x[b] - x[a]).norm() - cnd.length0_m;
    if (!(gap > 0)) continue;
    const double zc = 0.5 * (x[a].z() + x[b].z());
    const double lo = zc - 0.5 * L.dz_m, hi = zc + 0.5 * L.dz_m;
    const double per_m = gap * cnd.across_m / L.dz_m;  // the area spread over h_z
    for (long k = std::max(0L, static_cast<long>(std::floor(lo / bin_m)));
         k <= std::min(nb - 1, static_cast<long>(std::floor(hi / bin_m))); ++k) {
      const double overlap = std::min(hi, (k + 1) * bin_m) - std::max(lo, k * bin_m);
      if (overlap > 0) area[static_cast<std::size_t>(k)] += per_m * overlap / bin_m;
    }
  }
  const double cap = 2 * std::numbers::pi * inner_radius_m_;
  for (double& v : area) v = std::min(v, cap);
}

}  // namespace detfrac::fracture

// cohesive.cpp — the extrinsic linear cohesive ties (see cohesive.hpp; Camacho & Ortiz 1996).
#include "detfrac/fracture/cohesive.hpp"

#include <algorithm>
#include <cmath>

namespace detfrac::fracture {

void CohesiveZones::insert(CohesiveTie tie) {
  double s = 0;
  for (const auto& r : tie.force_N) s += r.squaredNorm();
  tie.norm_N = std::sqrt(s);
  if (!(tie.norm_N > 0) || !(tie.area_m2 > 0) || energy_J_m2_ <= 0) {
    tie.open = true;  // nothing to hold: the faces are free at once
    ties_.push_back(std::move(tie));
    ++opened_;
    return;
  }
  tie.q_critical_m = 2 * energy_J_m2_ * tie.area_m2 / tie.norm_N;
  tie.q_max_m = 0;
  active_.push_back(ties_.size());
  ties_.push_back(std::move(tie));
}

void CohesiveZones::add_forces(const std::vector<Eigen::Vector3d>& x, std::vector<Eigen::Vector3d>& f,
                               std::vector<std::pair<std::int64_t, std::int64_t>>& opened) {
  std::size_t keep = 0;
  for (std::size_t a = 0; a < active_.size(); ++a) {
    CohesiveTie& t = ties_[active_[a]];
    double q = 0;
    for (std::size_t k = 0; k < t.particle.size(); ++k)
      q += t.force_N[k].dot(x[static_cast<std::size_t>(t.particle[k])] - t.x0_m[k]);
    q /= t.norm_N;
    t.q_max_m = std::max(t.q_max_m, q);
    const double D = t.q_max_m / t.q_critical_m;
    if (D >= 1) {
      t.open = true;
      ++opened_;
      opened.emplace_back(t.link_begin, t.link_end);
      continue;
    }
    const double qu = kUnloadFraction * t.q_critical_m;
    const double phi = std::clamp((q - t.q_max_m + qu) / qu, 0.0, 1.0);
    const double scale = (1 - D) * phi;
    if (scale > 0)
      for (std::size_t k = 0; k < t.particle.size(); ++k)
        f[static_cast<std::size_t>(t.particle[k])] += scale * t.force_N[k];
    active_[keep++] = active_[a];
  }
  active_.resize(keep);
}

double CohesiveZones::dissipated_J() const {
  double e = 0;
  for (const auto& t : ties_) {
    if (t.q_critical_m <= 0) continue;
    const double D = std::min(1.0, t.q_max_m / t.q_critical_m);
    e += t.norm_N * t.q_critical_m * (D - 0.5 * D * D);
  }
  return e;
}

}  // namespace detfrac::fracture

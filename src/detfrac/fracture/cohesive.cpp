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
  tie.q_unload_m = std::max(kUnloadFraction * tie.q_critical_m, tie.q_stable_m);
  tie.q_max_m = 0;
  tie.line_end_m = tie.q_critical_m;
  active_.push_back(ties_.size());
  ties_.push_back(std::move(tie));
}

double CohesiveZones::branch_scale(const CohesiveTie& t, double q) {
  const double qu = t.q_unload_m;
  // The branch's own foot keeps its original expression, so that the branch law's runs are unchanged to
  // the last bit.
  const double phi = on_hold_spring(t) ? std::clamp((q - t.q_hold_m) / qu, 0.0, 1.0)
                                       : std::clamp((q - t.q_max_m + qu) / qu, 0.0, 1.0);
  return (1 - damage(t)) * phi;
}

double CohesiveZones::line_scale_at(const CohesiveTie& t, double q) {
  if (!t.line_redrawn) return 1 - q / t.q_critical_m;
  if (!(t.line_end_m > t.line_q_m) || q >= t.line_end_m) return 0.0;
  return t.line_scale * (t.line_end_m - q) / (t.line_end_m - t.line_q_m);
}

void CohesiveZones::redraw_line(CohesiveTie& t, double q, double s, double w_J) const {
  // The line's remaining area ½ s |R| (q_end − q) is what the tie has still to take: G_c A − w.
  const double rest_J = energy_J_m2_ * t.area_m2 - w_J;
  t.line_redrawn = true;
  t.line_q_m = q;
  t.line_scale = s;
  t.line_end_m = s > 0 && rest_J > 0 ? q + 2 * rest_J / (s * t.norm_N) : q;  // nothing left: opens here
}

void CohesiveZones::add_forces(const std::vector<Eigen::Vector3d>& x, std::vector<Eigen::Vector3d>& f,
                               std::vector<std::pair<std::int64_t, std::int64_t>>& opened) {
  std::size_t keep = 0;
  for (std::size_t a = 0; a < active_.size(); ++a) {
    CohesiveTie& t = ties_[active_[a]];
    const double q = opening_m(t, x);
    const double qu = t.q_unload_m;
    if (on_hold_spring(t)) {
      // On the spring from a hold (bounded): damage grows only on the softening line, so D stays until the
      // spring (1 − D)(q − q_hold)/q_u meets the line (1 − q/q_c, or a line redrawn before), beyond the old
      // q_max; there both give the same force, and the tie goes on along the line (bounded: as if it had
      // never been held; exact: along the line redrawn from there).
      if ((1 - damage(t)) * (q - t.q_hold_m) / qu >= line_scale_at(t, q)) {
        // Exact: the spring, below the line, took less than the line would have, and the tie gave back
        // down to its floor before the hold; the line from here is redrawn to take what is missing. Its
        // start is where this call's trapezoid ends, at the line's force.
        if (exact_) {
          const double s = std::max(line_scale_at(t, q), 0.0);
          const double w =
              t.work_J + (t.prev_known ? 0.5 * (t.scale_prev + s) * t.norm_N * (q - t.q_prev_m) : 0.0);
          redraw_line(t, q, s, w);
        }
        t.q_hold_m = -std::numeric_limits<double>::infinity();
        t.q_max_m = std::max(t.q_max_m, q);
      }
    } else {
      t.q_max_m = std::max(t.q_max_m, q);
    }
    const double D = damage(t);
    const bool opens = D >= 1;
    // Shut past its unloading branch by a whole critical opening: the faces have moved across the pattern
    // (interpenetrated, or torn out of its plane), where the tie carries nothing, by the law's own length
    // scale. It is dropped as open (no force to release: φ = 0 here), and will not reload.
    const bool drops = !opens && q < t.q_max_m - qu - t.q_critical_m;
    double scale = opens || drops ? 0.0 : branch_scale(t, q);
    // Bounded: the branch from the starting force stores nothing physical, so the tie may give back only
    // what a physical interface at this q_max could still store, the ½ (1 − D) |R| q_max an unloading to the
    // origin returns from its last point on the softening line: its net work may not fall below floor_J,
    // its work there less that (½ |R| q_max for a tie that only softened): the second law's floor. The
    // trapezoid is what the leapfrog books for this call (book_work); holding the force at zero leaves only
    // the half step of the force already applied. Only a call that gives back (dw < 0) is held: one with dw
    // >= 0 cannot lower the net work, and holding it would keep a tie whose net work is a little below the
    // floor (the half step, or the insertion's pre-booked half-kick of closing faces) at no force while its
    // faces part, softening it to open with nothing carried. A held tie's branch starts at its hold, where
    // the force is zero, so it reloads as a spring from zero and gives back only what it took since: it is
    // not checked again until the spring has met the softening line. Each call on the line moves the floor
    // with it.
    if (holds(t) && scale > 0 && t.prev_known && !on_hold_spring(t)) {
      const double dw = 0.5 * (t.scale_prev + scale) * t.norm_N * (q - t.q_prev_m);
      if (dw < 0 && t.work_J + dw < t.floor_J) {
        t.q_hold_m = q;
        scale = 0;
      }
    }
    t.held = on_hold_spring(t);
    book_work(t, q, scale);
    if (holds(t) && !t.held && q >= t.q_max_m) t.floor_J = t.work_J - 0.5 * (1 - D) * t.norm_N * t.q_max_m;
    if (opens || drops) {
      t.open = true;
      t.dropped = drops;
      ++opened_;
      dropped_ += drops;
      opened.emplace_back(t.link_begin, t.link_end);
      continue;
    }
    if (scale > 0)
      for (std::size_t k = 0; k < t.particle.size(); ++k)
        f[static_cast<std::size_t>(t.particle[k])] += scale * t.force_N[k];
    active_[keep++] = active_[a];
  }
  active_.resize(keep);
}

double CohesiveZones::opening_m(const CohesiveTie& t, const std::vector<Eigen::Vector3d>& x) {
  double q = 0;
  for (std::size_t k = 0; k < t.particle.size(); ++k)
    q += t.force_N[k].dot(x[static_cast<std::size_t>(t.particle[k])] - t.x0_m[k]);
  return q / t.norm_N;
}

void CohesiveZones::resume_at(const std::vector<Eigen::Vector3d>& x) {
  for (auto k : active_) {
    auto& t = ties_[k];
    const double q = opening_m(t, x);
    if (std::isnan(t.q_hold_m)) t.q_hold_m = q;  // held at an older checkpoint: its hold is here
    t.q_prev_m = q;
    t.scale_prev = branch_scale(t, q);
    t.prev_known = true;
  }
}

void CohesiveZones::book_work(CohesiveTie& t, double q, double scale) {
  if (t.prev_known) {
    const double dw = 0.5 * (t.scale_prev + scale) * t.norm_N * (q - t.q_prev_m);
    t.work_J += dw;
    if (dw < 0) returned_J_ -= dw;
    if (!t.source_reported && t.work_J < -energy_J_m2_ * t.area_m2) {
      t.source_reported = true;
      sources_.push_back(static_cast<std::size_t>(&t - ties_.data()));
    }
  }
  t.q_prev_m = q;
  t.scale_prev = scale;
  t.prev_known = true;
}

double CohesiveZones::branch_potential_J() const {
  double e = 0;
  for (auto k : active_) {
    const auto& t = ties_[k];
    const double branch = 0.5 * (1 - damage(t)) * t.norm_N * t.q_unload_m;
    e += holds(t) ? std::min(branch, std::max(t.work_J - t.floor_J, 0.0)) : branch;
  }
  return e;
}

std::vector<std::size_t> CohesiveZones::take_sources() {
  std::vector<std::size_t> s;
  s.swap(sources_);
  return s;
}

double CohesiveZones::dissipated_J() const {
  double e = 0;
  for (const auto& t : ties_) {
    if (t.q_critical_m <= 0) continue;
    if (t.line_redrawn) {
      // G_c A less what the redrawn line has still to take: s is 0 for a tie opened by softening, not for a
      // dropped one.
      const double s = line_scale_at(t, t.q_max_m);
      e += energy_J_m2_ * t.area_m2 - 0.5 * s * t.norm_N * std::max(t.line_end_m - t.q_max_m, 0.0);
      continue;
    }
    const double D = std::min(1.0, t.q_max_m / t.q_critical_m);
    e += t.norm_N * t.q_critical_m * (D - 0.5 * D * D);
  }
  return e;
}

void CohesiveZones::save_state(StateArchive& a) const {
  std::vector<std::int64_t> offset{0}, particle, links;
  std::vector<Eigen::Vector3d> force, x0;
  std::vector<double> scalars;
  for (const auto& t : ties_) {
    particle.insert(particle.end(), t.particle.begin(), t.particle.end());
    force.insert(force.end(), t.force_N.begin(), t.force_N.end());
    x0.insert(x0.end(), t.x0_m.begin(), t.x0_m.end());
    offset.push_back(static_cast<std::int64_t>(particle.size()));
    scalars.insert(scalars.end(), {t.norm_N, t.q_critical_m, t.q_max_m, t.area_m2, t.q_unload_m});
    links.insert(links.end(), {t.link_begin, t.link_end, t.dropped ? 2 : t.open ? 1 : 0});  // 2: dropped
  }
  a.put("cohesive.tie_offset", std::move(offset));
  a.put("cohesive.particle", std::move(particle));
  a.put_eigen("cohesive.force", force);
  a.put_eigen("cohesive.x0", x0);
  a.put("cohesive.tie_norm_qc_qmax_area_qu", std::move(scalars), 5);
  a.put("cohesive.tie_links_open", std::move(links), 3);
  a.put_int("cohesive.opened", static_cast<std::int64_t>(opened_));
  std::vector<double> work, hold, floor, line;
  std::vector<std::int64_t> reported;
  for (const auto& t : ties_) {
    work.push_back(t.work_J);
    hold.push_back(t.q_hold_m);
    floor.push_back(t.floor_J);
    line.insert(line.end(), {t.line_q_m, t.line_scale, t.line_end_m});
    // bit 1: on the spring from a hold; bit 2: the line redrawn (exact)
    reported.push_back((t.source_reported ? 1 : 0) + (t.held ? 2 : 0) + (t.line_redrawn ? 4 : 0));
  }
  a.put("cohesive.tie_line_q_scale_end", std::move(line), 3);
  a.put("cohesive.tie_work_J", std::move(work));
  a.put("cohesive.tie_hold_m", std::move(hold));
  a.put("cohesive.tie_floor_J", std::move(floor));
  a.put("cohesive.tie_source_reported", std::move(reported));
  a.put_scalar("cohesive.returned_J", returned_J_);
}

double CohesiveZones::stable_unload_length(const CohesiveTie& tie, const std::vector<double>& mass_kg,
                                           double dt_s) {
  double s = 0, norm2 = 0;
  for (std::size_t a = 0; a < tie.particle.size(); ++a) {
    s += tie.force_N[a].squaredNorm() / mass_kg[static_cast<std::size_t>(tie.particle[a])];
    norm2 += tie.force_N[a].squaredNorm();
  }
  return norm2 > 0 ? s * dt_s * dt_s / (std::sqrt(norm2) * kTieOmegaDt * kTieOmegaDt) : 0.0;
}

void CohesiveZones::restore_state(const StateArchive& a, const std::vector<double>& mass_kg, double dt_s) {
  const auto& offset = a.get<std::int64_t>("cohesive.tie_offset");
  const std::size_t T = offset.size() - 1;
  const auto& particle = a.get<std::int64_t>("cohesive.particle");
  std::vector<Eigen::Vector3d> force, x0;
  a.get_eigen("cohesive.force", force, particle.size());
  a.get_eigen("cohesive.x0", x0, particle.size());
  // Checkpoints before the stable unloading length (session 6) hold four columns.
  const bool old = a.has("cohesive.tie_norm_qc_qmax_area");
  const std::size_t w = old ? 4 : 5;
  const auto& scalars =
      a.get<double>(old ? "cohesive.tie_norm_qc_qmax_area" : "cohesive.tie_norm_qc_qmax_area_qu", w, T);
  const auto& links = a.get<std::int64_t>("cohesive.tie_links_open", 3, T);
  ties_.clear();
  active_.clear();
  dropped_ = 0;
  for (std::size_t d = 0; d < T; ++d) {
    CohesiveTie t;
    for (auto k = offset[d]; k < offset[d + 1]; ++k) {
      const auto uk = static_cast<std::size_t>(k);
      t.particle.push_back(static_cast<std::int32_t>(particle[uk]));
      t.force_N.push_back(force[uk]);
      t.x0_m.push_back(x0[uk]);
    }
    t.norm_N = scalars[w * d];
    t.q_critical_m = scalars[w * d + 1];
    t.q_max_m = scalars[w * d + 2];
    t.area_m2 = scalars[w * d + 3];
    if (old) {
      t.q_stable_m = stable_unload_length(t, mass_kg, dt_s);
      t.q_unload_m = std::max(kUnloadFraction * t.q_critical_m, t.q_stable_m);
    } else {
      t.q_unload_m = scalars[w * d + 4];
    }
    t.link_begin = links[3 * d];
    t.link_end = links[3 * d + 1];
    t.open = links[3 * d + 2] != 0;
    t.dropped = links[3 * d + 2] == 2;
    dropped_ += t.dropped;
    if (!t.open) active_.push_back(d);
    ties_.push_back(std::move(t));
  }
  opened_ = static_cast<std::size_t>(a.get_int("cohesive.opened"));
  // The tie's q and s at its last call are those of the restored positions: resume_at sets them. Checkpoints
  // before session 34 lack the work per tie: it is taken as the softening's, |R| q_c (D − D²/2), as if the
  // tie had given nothing back yet, so that the bounded law's floor ½ |R| q_max does not hold a tie whose
  // booked work would otherwise restart at zero.
  const bool has_work = a.has("cohesive.tie_work_J");
  const auto* work = has_work ? &a.get<double>("cohesive.tie_work_J", 1, T) : nullptr;
  const auto* reported = has_work ? &a.get<std::int64_t>("cohesive.tie_source_reported", 1, T) : nullptr;
  for (std::size_t d = 0; d < T; ++d) {
    ties_[d].prev_known = false;
    if (!has_work && ties_[d].q_critical_m > 0) {
      const double D = std::min(1.0, ties_[d].q_max_m / ties_[d].q_critical_m);
      ties_[d].work_J = ties_[d].norm_N * ties_[d].q_critical_m * (D - 0.5 * D * D);
    }
    if (has_work) {
      ties_[d].work_J = (*work)[d];
      ties_[d].source_reported = ((*reported)[d] & 1) != 0;
      ties_[d].held = ((*reported)[d] & 2) != 0;
      ties_[d].line_redrawn = ((*reported)[d] & 4) != 0;
    }
    ties_[d].line_end_m = ties_[d].q_critical_m;
  }
  // Checkpoints before 511d9fa have the held flag and no hold: resume_at puts it at the restored q. Before
  // session 39's last change they have no floor either: it is ½ |R| q_max, a tie's floor had it only
  // softened.
  if (a.has("cohesive.tie_floor_J")) {
    const auto& floor = a.get<double>("cohesive.tie_floor_J", 1, T);
    for (std::size_t d = 0; d < T; ++d) ties_[d].floor_J = floor[d];
  } else {
    for (auto& t : ties_) t.floor_J = dissipated_floor_J(t);
  }
  if (a.has("cohesive.tie_hold_m")) {
    const auto& hold = a.get<double>("cohesive.tie_hold_m", 1, T);
    for (std::size_t d = 0; d < T; ++d) ties_[d].q_hold_m = hold[d];
  } else {
    for (auto& t : ties_)
      if (t.held) t.q_hold_m = std::numeric_limits<double>::quiet_NaN();
  }
  // Checkpoints before session 41 have no redrawn lines: every tie is on the line it was inserted with.
  if (a.has("cohesive.tie_line_q_scale_end")) {
    const auto& line = a.get<double>("cohesive.tie_line_q_scale_end", 3, T);
    for (std::size_t d = 0; d < T; ++d) {
      ties_[d].line_q_m = line[3 * d];
      ties_[d].line_scale = line[3 * d + 1];
      ties_[d].line_end_m = line[3 * d + 2];
    }
  }
  returned_J_ = a.has("cohesive.returned_J") ? a.get_scalar("cohesive.returned_J") : 0.0;
  sources_.clear();
}

}  // namespace detfrac::fracture

// test_wall_filter.cpp — meshfree.through_wall_filter (docs/theory.md §3, "The through-wall mean-stress
// mode"), against exact statements of the discretisation:
//  * the premise: a mean stress d on each 3-layer column with Σ V d = 0 and Σ V d r = 0 does no work against
//    any quadratic motion (the MLS functions reproduce it, so Σ_J f_J · u(X_J) = Σ_I V_I d_I div u(X_I), and
//    div u is linear), while a linear-through-the-wall mean stress of the same size does;
//  * the filter takes exactly that mode off τ_m = A + B r + C d and leaves A + B r, every deviator and each
//    column's Σ V τ_m (the through_thickness criterion's average) as they were, and counts the columns;
//  * a column that a broken link splits is left alone, and only such columns.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <tuple>
#include <utility>

#include "detfrac/core/state_archive.hpp"
#include "sim.hpp"

namespace detfrac::test {
namespace {

const std::vector<std::string> kTube = {"tube.length=\"40 mm\"",
                                        "tube.ends=\"clamped\"",
                                        "notch.enabled=false",
                                        "particles.spacing=\"1.5 mm\"",
                                        "time.end=\"1 s\"",
                                        "material.model=\"thermo_viscoplastic\"",
                                        "material.thermal_expansion=\"0 1/K\"",
                                        "load.source=\"static\"",
                                        "load.pressure=\"0 Pa\"",
                                        "probe=[]"};

double radius(const Eigen::Vector3d& X) {
  return std::hypot(X.x(), X.y());
}

// Per particle, the part of the column pattern (1, -2, 1) by layer that is V-orthogonal to 1 and r on its
// column, scaled to a largest |d| of 1 on the column: the through-wall mode in reference coordinates.
std::vector<double> mode_of(const run::Setup& s) {
  const auto& t = s.tube;
  std::map<std::pair<int, int>, std::vector<std::size_t>> cols;
  for (std::size_t i = 0; i < t.size(); ++i) cols[{t.i_theta[i], t.i_z[i]}].push_back(i);
  std::vector<double> d(t.size(), 0.0);
  for (const auto& [key, m] : cols) {
    if (m.size() != 3) continue;
    double w = 0, wr = 0, wc = 0;
    for (auto i : m) {
      const double c = t.layer[i] == 1 ? -2.0 : 1.0;
      w += t.volume_m3[i];
      wr += t.volume_m3[i] * radius(t.position_m[i]);
      wc += t.volume_m3[i] * c;
    }
    const double rb = wr / w, cb = wc / w;
    double srr = 0, src = 0;
    for (auto i : m) {
      const double c = t.layer[i] == 1 ? -2.0 : 1.0, r = radius(t.position_m[i]) - rb;
      srr += t.volume_m3[i] * r * r;
      src += t.volume_m3[i] * r * (c - cb);
    }
    double big = 0;
    for (auto i : m) {
      const double c = t.layer[i] == 1 ? -2.0 : 1.0, r = radius(t.position_m[i]) - rb;
      d[i] = c - cb - (src / srr) * r;
      big = std::max(big, std::abs(d[i]));
    }
    for (auto i : m) d[i] /= big;
  }
  return d;
}

// Replaces every particle's Kirchhoff stress through the checkpoint interface (the state a run restarts
// from), so the test sets a stress no motion has to produce.
void set_stress(Sim& sim, const std::vector<Eigen::Matrix3d>& tau) {
  StateArchive a;
  sim.solid->save_state(a);
  a.put_eigen("solid.vp_tau", tau);
  sim.solid->restore_state(a);
}

// Σ_J f_J · u(X_J) for a fixed quadratic field u with every second-order term present, and Σ_J |f_J · u(X_J)|
// (the size of the terms that cancel, against which the float tables' round-off is measured).
std::pair<double, double> work_against_quadratic(const Sim& sim) {
  const auto& X = sim.setup.tube.position_m;
  const auto& f = sim.solid->internal_force();
  double W = 0, S = 0;
  for (std::size_t j = 0; j < X.size(); ++j) {
    const double x = X[j].x() / 0.02, y = X[j].y() / 0.02, z = X[j].z() / 0.02;
    const Eigen::Vector3d u(0.3 * x * x + 0.2 * y * z - 0.1 * x, 0.25 * y * y - 0.15 * x * z + 0.05 * z,
                            0.4 * z * z + 0.35 * x * y + 0.1 * y);
    W += f[j].dot(u * 1e-6);
    S += std::abs(f[j].dot(u * 1e-6));
  }
  return {W, S};
}

}  // namespace

TEST(WallFilter, TheModeDoesNoWorkAgainstAnyQuadraticMotion) {
  Sim sim(kTube);
  const auto d = mode_of(sim.setup);
  const auto& t = sim.setup.tube;
  const double amp_Pa = 1e9;
  std::vector<Eigen::Matrix3d> mode(t.size()), linear(t.size());
  double r_lo = 1e9, r_hi = 0;
  for (const auto& X : t.position_m) r_lo = std::min(r_lo, radius(X)), r_hi = std::max(r_hi, radius(X));
  for (std::size_t i = 0; i < t.size(); ++i) {
    mode[i] = amp_Pa * d[i] * Eigen::Matrix3d::Identity();
    // A mean stress linear through the wall, -1 to +1 GPa: bending-like, it works against quadratic motions.
    linear[i] =
        amp_Pa * (2 * (radius(t.position_m[i]) - r_lo) / (r_hi - r_lo) - 1) * Eigen::Matrix3d::Identity();
  }
  double W[2], S[2];
  for (int k = 0; k < 2; ++k) {
    Sim s(kTube);
    set_stress(s, k == 0 ? mode : linear);
    s.solid->step(s.timers);  // at rest: the first step evaluates the forces of the stress set, at x = X
    std::tie(W[k], S[k]) = work_against_quadratic(s);
  }
  std::printf(
      "  work against a quadratic motion: mode %.3e J of terms %.3e J in size (%.1e of them); linear "
      "mean stress %.3e J (%.1e of its terms)\n",
      W[0], S[0], std::abs(W[0]) / S[0], W[1], std::abs(W[1]) / S[1]);
  // The float kinematics tables round each weight to ~6e-8 of itself, and the terms cancel to about that;
  // the linear stress, also column-internal, must stay far above it (premise: the test can tell them apart).
  EXPECT_GT(std::abs(W[1]), 1e-5 * S[1]) << "premise: the contrast stress works against the motion";
  EXPECT_LT(std::abs(W[0]), 1e-6 * S[0]);
}

TEST(WallFilter, TakesOffTheModeAndKeepsTheConstantAndLinearPartsAndTheDeviators) {
  for (const bool on : {false, true}) {
    std::vector<std::string> sets = kTube;
    if (on) sets.push_back("meshfree.through_wall_filter=true");
    Sim sim(sets);
    const auto& t = sim.setup.tube;
    const auto d = mode_of(sim.setup);
    const double A = 0.2e9, B = 0.1e9 / 0.445e-3, C = 0.6e9, r0 = 0.02;
    Eigen::Matrix3d dev;
    dev << 30e6, 10e6, -5e6, 10e6, -20e6, 7e6, -5e6, 7e6, -10e6;  // traceless, ~50 MPa: no flow
    std::vector<Eigen::Matrix3d> tau(t.size());
    for (std::size_t i = 0; i < t.size(); ++i)
      tau[i] = dev + (A + B * (radius(t.position_m[i]) - r0) + C * d[i]) * Eigen::Matrix3d::Identity();
    set_stress(sim, tau);
    sim.solid->step(sim.timers);
    double worst_m = 0, worst_dev = 0, worst_col = 0;
    std::map<std::pair<int, int>, std::pair<double, double>> col;  // Σ V τ_m before, after
    for (std::size_t i = 0; i < t.size(); ++i) {
      const Eigen::Matrix3d tau_now =
          sim.solid->cauchy_stress(i) * sim.solid->deformation_gradient()[i].determinant();
      const double tm = tau_now.trace() / 3, tm_lin = A + B * (radius(t.position_m[i]) - r0);
      const double expect = on ? tm_lin : tm_lin + C * d[i];
      worst_m = std::max(worst_m, std::abs(tm - expect) / C);
      const Eigen::Matrix3d dv = tau_now - tm * Eigen::Matrix3d::Identity();
      worst_dev = std::max(worst_dev, (dv - dev).norm() / dev.norm());
      auto& c = col[{t.i_theta[i], t.i_z[i]}];
      c.first += t.volume_m3[i] * tau[i].trace() / 3;
      c.second += t.volume_m3[i] * tm;
    }
    for (const auto& [k, c] : col)
      worst_col = std::max(worst_col, std::abs(c.second - c.first) / std::abs(c.first));
    std::printf(
        "  filter %s: tau_m off the expected by %.1e of C, deviators by %.1e, column sums by %.1e; %lld "
        "columns filtered of %zu, largest removed %.4g GPa\n",
        on ? "on " : "off", worst_m, worst_dev, worst_col,
        static_cast<long long>(sim.solid->through_wall_filtered()), col.size(),
        sim.solid->through_wall_removed_max_Pa() / 1e9);
    EXPECT_LT(worst_m, 1e-9);
    EXPECT_LT(worst_dev, 1e-9);
    EXPECT_LT(worst_col, 1e-12);
    EXPECT_EQ(sim.solid->through_wall_filtered(), on ? static_cast<std::int64_t>(col.size()) : 0);
    if (on) {
      EXPECT_NEAR(sim.solid->through_wall_removed_max_Pa(), C, 1e-9 * C);
    }
  }
}

TEST(WallFilter, LeavesAColumnThatABrokenLinkSplitsAlone) {
  std::vector<std::string> sets = kTube;
  for (const char* kv :
       {"meshfree.through_wall_filter=true", "fracture.enabled=true", "fracture.threshold_factor=100"})
    sets.emplace_back(kv);
  Sim sim(sets);
  const auto& t = sim.setup.tube;
  const auto d = mode_of(sim.setup);
  // A crack disc through a mid-wall particle with its normal along the radius: it cuts the links through the
  // wall around it, and so splits the columns there.
  std::size_t K = 0;
  double best = 1e9;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t.layer[i] != 1) continue;
    const double dist = std::hypot(t.position_m[i].z() - 0.02, t.position_m[i].y());
    if (t.position_m[i].x() > 0 && dist < best) best = dist, K = i;
  }
  const Eigen::Vector3d radial(t.position_m[K].x(), t.position_m[K].y(), 0);
  ASSERT_GT(sim.breaker->crack(K, radial.normalized(), 0.0), 0);
  std::set<std::pair<int, int>> split;
  for (const auto& l : sim.breaker->broken())
    if (t.i_theta[l.a] == t.i_theta[l.b] && t.i_z[l.a] == t.i_z[l.b])
      split.insert({t.i_theta[l.a], t.i_z[l.a]});
  ASSERT_FALSE(split.empty()) << "premise: the radial disc cuts links within columns";
  const double C = 0.6e9;
  std::vector<Eigen::Matrix3d> tau(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) tau[i] = C * d[i] * Eigen::Matrix3d::Identity();
  set_stress(sim, tau);
  sim.solid->step(sim.timers);
  std::set<std::pair<int, int>> cols;
  std::size_t kept_wrong = 0, removed_wrong = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    cols.insert({t.i_theta[i], t.i_z[i]});
    const Eigen::Matrix3d tau_now =
        sim.solid->cauchy_stress(i) * sim.solid->deformation_gradient()[i].determinant();
    const double tm = tau_now.trace() / 3;
    const bool is_split = split.count({t.i_theta[i], t.i_z[i]}) != 0;
    if (d[i] == 0) continue;
    if (is_split && std::abs(tm - C * d[i]) > 1e-6 * C) ++kept_wrong;  // must keep its mode
    if (!is_split && std::abs(tm) > 1e-6 * C) ++removed_wrong;         // must lose it
  }
  std::printf("  %zu columns split by the disc of %zu; filtered %lld\n", split.size(), cols.size(),
              static_cast<long long>(sim.solid->through_wall_filtered()));
  EXPECT_EQ(kept_wrong, 0u);
  EXPECT_EQ(removed_wrong, 0u);
  EXPECT_EQ(sim.solid->through_wall_filtered(), static_cast<std::int64_t>(cols.size() - split.size()));
}

}  // namespace detfrac::test

namespace detfrac::test {

// With material.mean_stress_limit set, the limit holds after the filter as well: τ_m = (L, L, −L) by layer
// (inner, middle, outer) fits to about (4L/3, L/3, −2L/3), past the limit at the inner face; with the limit
// the inner member stops at L. Without the limit the same state must pass it (premise).
TEST(WallFilter, TheMeanStressLimitHoldsAfterTheFilter) {
  const double L = 0.5e9;
  double worst[2];
  for (const bool limited : {false, true}) {
    std::vector<std::string> sets = kTube;
    sets.push_back("meshfree.through_wall_filter=true");
    if (limited) sets.push_back("material.mean_stress_limit=\"0.5 GPa\"");
    Sim sim(sets);
    const auto& t = sim.setup.tube;
    std::vector<Eigen::Matrix3d> tau(t.size());
    for (std::size_t i = 0; i < t.size(); ++i)
      tau[i] = (t.layer[i] == 2 ? -L : L) * Eigen::Matrix3d::Identity();
    set_stress(sim, tau);
    sim.solid->step(sim.timers);
    worst[limited] = 0;
    for (std::size_t i = 0; i < t.size(); ++i)
      worst[limited] = std::max(worst[limited], std::abs(sim.solid->cauchy_stress(i).trace() / 3));
  }
  std::printf(
      "  largest |sigma_m| after the filter: %.4g GPa without the limit, %.4g GPa with it (L = 0.5)\n",
      worst[0] / 1e9, worst[1] / 1e9);
  EXPECT_GT(worst[0], 1.2 * L) << "premise: the fit passes the limit";
  EXPECT_LE(worst[1], L * (1 + 1e-12));
}

// The work identity Σ_J f_J · du_J = Σ_I V_I P_I : dF_I with the filter on, on a notched viscoplastic tube
// that cracks (Fracture.ConjugateGather... without it): the filter changes P after the update, and the stress
// work books ½ ΔP : dF, so the two works must still agree in every step that rebuilds nothing (without that
// booking they differ by 9.7e-4 here, measured with the branch tie law of sessions before 40). Steps that
// break links are left out, as there.
TEST(WallFilter, TheForcesWorkStillEqualsTheStressWork) {
  Sim sim({"tube.length=\"60 mm\"", "tube.ends=\"clamped\"", "notch.z_center=\"30 mm\"",
           "notch.length=\"25.4 mm\"", "notch.depth=\"0.6 mm\"", "notch.width=\"0.3 mm\"",
           "particles.spacing=\"2 mm\"", "material.model=\"thermo_viscoplastic\"", "load.source=\"static\"",
           "load.pressure=\"5 MPa\"", "load.ramp=\"50 us\"", "fracture.enabled=true",
           "fracture.stress=\"through_thickness\"", "fracture.threshold_factor=1",
           "fracture.energy=\"12 kJ/m^2\"", "meshfree.through_wall_filter=true", "time.end=\"150 us\""});
  double iw = 0, sw = 0, clean_abs = 0, clean_scale = 0;
  std::int64_t links_prev = 0, clean_after = 0;
  sim.run([&](double, const std::vector<double>&) {
    const auto& e = sim.solid->energies();
    const std::int64_t links = sim.breaker->broken_links();
    if (links == links_prev) {
      clean_abs += std::abs((e.internal_work_J - iw) - (e.stress_work_J - sw));
      clean_scale += std::abs(e.internal_work_J - iw);
      if (links > 0) ++clean_after;
    }
    links_prev = links;
    iw = e.internal_work_J;
    sw = e.stress_work_J;
  });
  std::printf(
      "  filter on: work identity %.1e over the clean steps (%lld after the first break); W_int %.4f J, "
      "%lld links; largest mean stress removed %.3g MPa, %lld columns in the last step\n",
      clean_abs / clean_scale, static_cast<long long>(clean_after), iw, static_cast<long long>(links_prev),
      sim.solid->through_wall_removed_max_Pa() / 1e6,
      static_cast<long long>(sim.solid->through_wall_filtered()));
  EXPECT_GT(links_prev, 1000) << "premise: the tube cracks";
  EXPECT_GT(clean_after, 1000) << "premise: steps after cracking that rebuild nothing";
  EXPECT_GT(sim.solid->through_wall_removed_max_Pa(), 1e6) << "premise: the filter acts";
  EXPECT_LT(clean_abs, 1e-6 * clean_scale);
}

}  // namespace detfrac::test

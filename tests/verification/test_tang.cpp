// test_tang.cpp — the EFG tube under a moving pressure step against an independent solution of the
// Tang (1965) axisymmetric shell model with transverse shear and rotary inertia (reference_data.md §4):
//   ρh w_tt = κGh (w_xx + ψ_x) − (Eh/R²) w + p(x, t),   (ρh³/12) ψ_tt = D ψ_xx − κGh (ψ + w_x),
//   κ = π²/12, D = Eh³/(12(1 − ν²)), hoop strain w/R, clamped ends w = ψ = 0,
// integrated here by explicit central differences (dx = 0.1 mm; reference_data.md gives Φ = 2.01 at
// 2374 m/s with this scheme). Speeds on both sides of the flexural critical speed (≈ 820 m/s) are
// checked, since the amplification depends strongly on speed there.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim.hpp"

using namespace detfrac;

namespace {

constexpr double kE = 69e9, kNu = 0.33, kRho = 2719.0, kH = 0.89e-3, kR = 19.75e-3 + 0.445e-3;

// Peak hoop strain at x_gauge for a step p moving at U on a clamped tube of length L, up to t_end;
// rotary_scale multiplies the rotary inertia ρh³/12.
double tang_peak(double L, double U, double p, double x_gauge, double t_end, double rotary_scale = 1) {
  const double G = kE / (2 * (1 + kNu)), kappa = std::numbers::pi * std::numbers::pi / 12;
  const double D = kE * kH * kH * kH / (12 * (1 - kNu * kNu)), K = kE * kH / (kR * kR);
  const double dx = 1e-4;
  const int n = static_cast<int>(std::lround(L / dx));
  const double dt = 0.5 * dx / std::sqrt(kE / (kRho * (1 - kNu * kNu)));
  std::vector<double> w(n + 1, 0), wv(n + 1, 0), s(n + 1, 0), sv(n + 1, 0);
  const auto ig = static_cast<std::size_t>(std::lround(x_gauge / dx));
  double peak = 0;
  for (double t = 0; t < t_end; t += dt) {
    for (int i = 1; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const double wxx = (w[k + 1] - 2 * w[k] + w[k - 1]) / (dx * dx), wx = (w[k + 1] - w[k - 1]) / (2 * dx);
      const double sxx = (s[k + 1] - 2 * s[k] + s[k - 1]) / (dx * dx), sx = (s[k + 1] - s[k - 1]) / (2 * dx);
      const double load = i * dx <= U * t ? p : 0.0;
      wv[k] += dt * (kappa * G * kH * (wxx + sx) - K * w[k] + load) / (kRho * kH);
      sv[k] += dt * (D * sxx - kappa * G * kH * (s[k] + wx)) / (rotary_scale * kRho * kH * kH * kH / 12);
    }
    for (int i = 1; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      w[k] += dt * wv[k];
      s[k] += dt * sv[k];
    }
    peak = std::max(peak, w[ig] / kR);
  }
  return peak;
}

double efg_peak(double L, double U, double p, double x_gauge, double t_end, double wall_inertia = 1,
                double* dt_crit = nullptr) {
  test::Sim sim({"tube.length=" + std::to_string(L), "tube.ends=\"clamped\"", "notch.enabled=false",
                 "time.through_wall_inertia=" + std::to_string(wall_inertia), "particles.spacing=\"1.5 mm\"",
                 "load.source=\"step\"", "load.pressure=" + std::to_string(p),
                 "load.speed=" + std::to_string(U), "time.end=" + std::to_string(t_end),
                 "probe=[{name=\"a\", z=" + std::to_string(x_gauge) + ", theta=\"45 deg\"}, {name=\"b\", z=" +
                     std::to_string(x_gauge) + ", theta=\"225 deg\"}]"});
  double peak = 0;
  sim.run([&](double, const std::vector<double>& v) { peak = std::max(peak, 0.5 * (v[0] + v[1])); });
  if (dt_crit) *dt_crit = sim.dt_crit;
  return peak;
}

}  // namespace

TEST(Tang, ReferenceSchemeGivesPublishedAmplification) {
  // Long tube, gauge far from both ends: Φ = 2.01 (reference_data.md §4).
  const double p = 3.378e6, eps_s = p * kR / (kE * kH);
  EXPECT_NEAR(tang_peak(0.6, 2374, p, 0.3, 0.3 / 2374 + 40e-6) / eps_s, 2.01, 0.03);
}

// One test per speed, so that `ctest -j2` runs them side by side (together they are the longest
// verification test, about 540 s on one core). Plain tests rather than TEST_P: ctest names a value-
// parameterised case with its parameter's bytes, and tests/verification_costs.cmake needs the names.
static void expect_efg_follows_tang(double L, double U, double x_gauge, double t_end) {
  const double p = 3.378e6;
  const double tang = tang_peak(L, U, p, x_gauge, t_end);
  const double efg = efg_peak(L, U, p, x_gauge, t_end);
  EXPECT_NEAR(efg / tang, 1.0, 0.08) << "U = " << U << " m/s: EFG " << efg << " Tang " << tang;
  ::testing::Test::RecordProperty("efg_over_tang_U" + std::to_string(static_cast<int>(U)),
                                  std::to_string(efg / tang));
}

TEST(Tang, EfgFollowsTangAtTheCjSpeed2374) {
  expect_efg_follows_tang(0.25, 2374, 0.1, 100e-6);
}
// 1.5 and 0.73 times the flexural critical speed.
TEST(Tang, EfgFollowsTangAbove1200) {
  expect_efg_follows_tang(0.2, 1200, 0.1, 0.1 / 1200 + 40e-6);
}
TEST(Tang, EfgFollowsTangBelow600) {
  expect_efg_follows_tang(0.15, 600, 0.075, 0.075 / 600 + 40e-6);
}

// Through-wall mass scaling (time.through_wall_inertia = s): a column's relative motion, i.e. the wall's
// rotary and through-thickness inertia, carries s times its inertia, its translation keeps its mass. In
// Tang's model that is the rotary inertia times s (the model has no through-thickness inertia). At the CJ
// speed the response is membrane-dominated, so the scaled EFG must follow both Tang with ρh³/12 × s and the
// physical Tang, while its stable step grows.
TEST(Tang, ThroughWallInertiaFollowsTangWithScaledRotaryInertia) {
  const double p = 3.378e6, L = 0.25, U = 2374, xg = 0.1, t_end = 100e-6, s = 4;
  const double tang_scaled = tang_peak(L, U, p, xg, t_end, s), tang = tang_peak(L, U, p, xg, t_end);
  double dt1 = 0, dts = 0;
  const double efg = efg_peak(L, U, p, xg, t_end, s, &dts);
  test::Sim intact({"tube.length=0.25", "tube.ends=\"clamped\"", "notch.enabled=false",
                    "particles.spacing=\"1.5 mm\"", "probe=[]"});
  dt1 = intact.dt_crit;
  EXPECT_NEAR(efg / tang_scaled, 1.0, 0.08) << "EFG " << efg << " Tang (rotary x4) " << tang_scaled;
  EXPECT_NEAR(tang_scaled / tang, 1.0, 0.02) << "the rotary inertia matters at the CJ speed";
  // The step cannot grow by more than sqrt(s) (every mode's inertia grows by at most s) and must grow.
  EXPECT_GT(dts / dt1, 1.2) << "critical step " << dt1 << " -> " << dts;
  EXPECT_LE(dts / dt1, std::sqrt(s) * (1 + 1e-3));
  ::testing::Test::RecordProperty("efg_over_tang_scaled", std::to_string(efg / tang_scaled));
  ::testing::Test::RecordProperty("step_growth", std::to_string(dts / dt1));
}

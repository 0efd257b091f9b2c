// test_gas_detonation.cpp — the CV-burn detonation of C2H4 + 3 O2 in the Chao tube (1.52 m driver +
// 0.914 m specimen, closed ignition end) for both gas solvers at the deck's default resolution, against
// references computed here from closed forms:
//   front speed within 1 % of the model's U_CJ and peak pressure at the notch within 3 % of its p_CJ
//   (one-γ CJ from γ, q of the fit, recomputed in the test) at 80, 100 and 180 kPa; the reactant the
//   forming front leaves behind it (none behind a CJ wave) vanishing at least to first order in the cell;
//   Taylor–Zel'dovich (reference_data.md §3, formulas re-derived in the test): plateau p3/p_CJ = 0.368 ±
//   0.01, plateau extent x/t = 0.507 U_CJ ± 3 %, and the notch-station history (≥ 200 cells from ignition)
//   within 5 % (L1 of the overpressure) of the analytic curve; particles and finite volume agree within 5 %
//   at the notch over the first 0.5 ms after arrival.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>

#include "detfrac/core/deck.hpp"
#include "detfrac/gas/from_case.hpp"

using namespace detfrac;
using namespace detfrac::gas;

namespace {

struct GasRun {
  GasSetup g;
  TubeResult r;
  TubeFigures f;
};

const GasRun& run(const std::string& solver, double p0_kPa, const std::string& resolution = "1 mm") {
  static std::map<std::string, GasRun> cache;
  const std::string key = fmt::format("{}@{}@{}", solver, p0_kPa, resolution);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  const Case c = deck::load_text("", "t.toml",
                                 {"gas.only=true", fmt::format("gas.solver=\"{}\"", solver),
                                  fmt::format("gas.initial_pressure=\"{} kPa\"", p0_kPa),
                                  fmt::format("gas.resolution=\"{}\"", resolution)})
                     .value;
  GasRun x;
  x.g = gas_setup(c);
  x.r = run_tube(x.g.spec);
  x.f = analyse(x.g.spec, x.r);
  return cache.emplace(key, std::move(x)).first->second;
}

// One-γ CJ from (γ, q, p0, ρ0), written out independently of gas/cj.cpp.
void cj_reference(double g, double q, double p0, double rho0, double& U, double& pcj) {
  const double a0 = std::sqrt(g * p0 / rho0);
  const double H = (g * g - 1) * q / (2 * a0 * a0);
  const double M = std::sqrt(1 + H) + std::sqrt(H);
  U = M * a0;
  pcj = p0 * (1 + g * M * M) / (g + 1);
}

// Taylor–Zel'dovich station pressure (reference_data.md §3), independent of load::CjTaylor.
double tz_reference(double g, double U, double pcj, double p0, double x, double t) {
  if (t <= 0 || x > U * t) return p0;
  const double ucj = (pcj - p0) * U / ((g + 1) * pcj - p0);
  const double ccj = U - ucj;
  const double c3 = 0.5 * (g + 1) * ccj - 0.5 * (g - 1) * U;
  const double p3 = pcj * std::pow(c3 / ccj, 2 * g / (g - 1));
  const double xi = x / t;
  if (xi <= c3) return p3;
  const double c = c3 * (1 - (g - 1) / (g + 1) * (1 - xi / c3));
  return p3 * std::pow(c / c3, 2 * g / (g - 1));
}

}  // namespace

class GasCvBurn : public ::testing::TestWithParam<std::tuple<std::string, double>> {};

TEST_P(GasCvBurn, FrontSpeedAndPeakPressure) {
  const auto& [solver, p0] = GetParam();
  const GasRun& x = run(solver, p0);
  double U, pcj;
  cj_reference(x.g.mix.eos.gamma, x.g.mix.eos.q_J_kg, x.g.mix.p0_Pa, x.g.mix.rho0_kg_m3, U, pcj);
  std::printf(
      "%s %g kPa: %d cells, %ld steps, %.2f s; front %.1f m/s (U_CJ %.1f, %+.3f %%), peak %.4g Pa (p_CJ "
      "%.4g, %+.2f %%)\n",
      solver.c_str(), p0, x.r.cells, x.r.steps, x.r.wall_s, x.f.front_speed_m_s, U,
      100 * (x.f.front_speed_m_s / U - 1), x.f.peak_pressure_Pa, pcj, 100 * (x.f.peak_pressure_Pa / pcj - 1));
  RecordProperty("front_speed_rel_error", std::to_string(x.f.front_speed_m_s / U - 1));
  RecordProperty("peak_pressure_rel_error", std::to_string(x.f.peak_pressure_Pa / pcj - 1));
  EXPECT_NEAR(x.f.front_speed_m_s / U, 1.0, 0.01);
  EXPECT_NEAR(x.f.peak_pressure_Pa / pcj, 1.0, 0.03);
}

INSTANTIATE_TEST_SUITE_P(Gas, GasCvBurn,
                         ::testing::Combine(::testing::Values("finite_volume", "particles"),
                                            ::testing::Values(80.0, 100.0, 180.0)),
                         [](const auto& info) {
                           return fmt::format("{}_{}kPa", std::get<0>(info.param),
                                              static_cast<int>(std::get<1>(info.param)));
                         });

class GasTaylorZeldovich : public ::testing::TestWithParam<std::string> {};

TEST_P(GasTaylorZeldovich, PlateauAndStationHistory) {
  const GasRun& x = run(GetParam(), 100.0);
  const auto& m = x.g.mix;
  double U, pcj;
  cj_reference(m.eos.gamma, m.eos.q_J_kg, m.p0_Pa, m.rho0_kg_m3, U, pcj);
  const double ratio = x.f.plateau_pressure_Pa / pcj, extent = x.f.plateau_end_speed_m_s / U;
  // The station: the notch, (1.52 + 0.457 − 0.02) m / 1 mm ≈ 1960 cells beyond the ignition region.
  const double xs = x.g.notch_x_m;
  ASSERT_GT((xs - x.g.spec.ignition_length_m) / x.g.spec.dx_m, 200);
  const double t_arr = xs / U + x.f.front_origin_t_s;
  double num = 0, den = 0;
  const auto& th = x.r.history_t_s;
  const auto& ph = x.r.history_p_Pa;
  double c3 = 0;
  {
    const double ucj = (pcj - m.p0_Pa) * U / ((m.eos.gamma + 1) * pcj - m.p0_Pa);
    c3 = 0.5 * (m.eos.gamma + 1) * (U - ucj) - 0.5 * (m.eos.gamma - 1) * U;
  }
  const double t_end = std::min(th.back(), 1.1 * xs / c3 + x.f.front_origin_t_s);
  for (std::size_t k = 1; k < th.size(); ++k) {
    if (th[k] < t_arr || th[k] > t_end) continue;
    const double dt = th[k] - th[k - 1];
    const double pa = tz_reference(m.eos.gamma, U, pcj, m.p0_Pa, xs, th[k] - x.f.front_origin_t_s);
    num += std::abs(ph[k] - pa) * dt;
    den += (pa - m.p0_Pa) * dt;
  }
  std::printf("%s: p3/p_CJ = %.4f, plateau x/t = %.4f U_CJ, station L1 error %.3f %% over [%.3g, %.3g] s\n",
              GetParam().c_str(), ratio, extent, 100 * num / den, t_arr, t_end);
  RecordProperty("p3_over_pcj", std::to_string(ratio));
  RecordProperty("plateau_extent_over_U", std::to_string(extent));
  RecordProperty("station_l1_error", std::to_string(num / den));
  EXPECT_NEAR(ratio, 0.368, 0.01);
  EXPECT_NEAR(extent, 0.507, 0.03 * 0.507);
  EXPECT_LT(num / den, 0.05);
}

INSTANTIATE_TEST_SUITE_P(Gas, GasTaylorZeldovich, ::testing::Values("finite_volume", "particles"));

// The reaction ends at the CJ point (Fickett & Davis, "Detonation", §2A: the CJ state closes a complete
// reaction), so behind a CJ detonation no reactant is left. The scheme leaves some while its front forms
// (under the Mader burn a parcel compressed short of V_CJ burns only in part); that start-up error must
// vanish with the cell size. Asserted: at least first order, unburnt(1 mm) < ½ unburnt(2 mm) at 100 kPa
// (measured with the similarity start: 0.297 finite volume, 0.223 particles; 1 mm → 0.5 mm 0.23 and 0.13).
// The hot-region start at factor 1 (the default before session 26) fails it with finite volume: its blast
// decays below CJ and runs as a partly burnt wave over ~0.35 m whatever the cell (1.81 % → 1.15 %, ratio
// 0.64; docs/theory.md "Ignition").
class GasBurnConvergence : public ::testing::TestWithParam<std::string> {};

TEST_P(GasBurnConvergence, UnburntShareBehindTheFrontVanishesWithTheCell) {
  const GasRun& fine = run(GetParam(), 100.0);
  const GasRun& coarse = run(GetParam(), 100.0, "2 mm");
  const double f = fine.r.unburnt_behind_front, c = coarse.r.unburnt_behind_front;
  std::printf(
      "%s: unburnt behind the front %.4g %% (2 mm) -> %.4g %% (1 mm), ratio %.3f; largest Y %.3g at x = "
      "%.3g m (1 mm)\n",
      GetParam().c_str(), 100 * c, 100 * f, f / c, fine.r.unburnt_max_Y, fine.r.unburnt_max_Y_x_m);
  RecordProperty("unburnt_1mm", std::to_string(f));
  RecordProperty("unburnt_2mm", std::to_string(c));
  EXPECT_GT(c, 0.0);  // the start-up leaves some at 2 mm, or the ratio would say nothing
  EXPECT_LT(f, 0.5 * c);
}

INSTANTIATE_TEST_SUITE_P(Gas, GasBurnConvergence, ::testing::Values("finite_volume", "particles"));

TEST(GasChaoNotch, ParticlesAgreeWithFiniteVolume) {
  const GasRun& a = run("finite_volume", 100.0);
  const GasRun& b = run("particles", 100.0);
  const double p0 = a.g.mix.p0_Pa;
  const double t_arr = crossing_time(a.r.front_t_s, a.r.front_x_m, a.g.notch_x_m);
  ASSERT_GT(t_arr, 0);
  double num = 0, den = 0;
  for (std::size_t k = 1; k < a.r.history_t_s.size(); ++k) {
    const double t = a.r.history_t_s[k];
    if (t < t_arr || t > t_arr + 5e-4) continue;
    const double dt = t - a.r.history_t_s[k - 1];
    // the particle history at the same time, linearly interpolated
    const auto& tb = b.r.history_t_s;
    const auto j = static_cast<std::size_t>(std::upper_bound(tb.begin(), tb.end(), t) - tb.begin());
    if (j == 0 || j >= tb.size()) continue;
    const double f = (t - tb[j - 1]) / (tb[j] - tb[j - 1]);
    const double pb = (1 - f) * b.r.history_p_Pa[j - 1] + f * b.r.history_p_Pa[j];
    num += std::abs(pb - a.r.history_p_Pa[k]) * dt;
    den += (a.r.history_p_Pa[k] - p0) * dt;
  }
  std::printf("notch history, particles vs finite volume: L1 %.3f %% over 0.5 ms after arrival\n",
              100 * num / den);
  RecordProperty("l1_difference", std::to_string(num / den));
  EXPECT_LT(num / den, 0.05);
}

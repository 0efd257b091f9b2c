// test_gas_load.cpp — the `gas` load source keeps the cj_tz conventions (load/wall_pressure.hpp): the wall
// carries p − p0, z = x − driver, and the front reaches z = 0 at solid time 0. Checked on a coarse gas run
// (5 mm finite volume) against the analytic CJ–Taylor–Zel'dovich load of the same one-γ CJ state (cj_tz):
// no load ahead of the front, the front at z = U t, and the overpressure behind it within 5 %.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <stdexcept>

#include "detfrac/core/deck.hpp"
#include "detfrac/gas/stage.hpp"

using namespace detfrac;

TEST(GasLoad, TableFollowsTheCjTzConventions) {
  const Case c = deck::load_text("", "t.toml",
                                 {"load.source=\"gas\"", "gas.solver=\"finite_volume\"",
                                  "gas.resolution=\"5 mm\"", "time.end=\"0.2 ms\""})
                     .value;
  const gas::GasOutcome g = gas::run_gas(c);
  const auto gasp = load::make_wall_pressure(c, &g.table);
  const auto& cj = g.setup.mix.cj;
  const auto tz = load::make_wall_pressure(
      deck::load_text(
          "", "t.toml",
          {"load.source=\"cj_tz\"", fmt::format("load.cj_speed={}", cj.U_m_s),
           fmt::format("load.cj_pressure={}", cj.p_Pa), fmt::format("load.gamma={}", g.setup.mix.eos.gamma),
           fmt::format("load.initial_pressure={}", g.setup.mix.p0_Pa),
           fmt::format("load.ignition_distance={}", c.gas.driver_length_m)})
          .value);
  const double U = cj.U_m_s;
  for (double z : {0.1, 0.457, 0.8}) {
    EXPECT_NEAR(gasp->pressure_Pa(z, z / U - 10e-6), 0.0, 1e-3 * cj.p_Pa) << z;  // ahead of the front
    for (double after : {20e-6, 60e-6, 120e-6}) {
      const double t = z / U + after;
      if (t > c.time.end_s) continue;
      EXPECT_NEAR(gasp->pressure_Pa(z, t) / tz->pressure_Pa(z, t), 1.0, 0.05) << z << " " << after;
    }
  }
  EXPECT_THROW(load::make_wall_pressure(c), std::logic_error);  // the gas source needs its run
}

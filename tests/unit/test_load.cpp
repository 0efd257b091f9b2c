// test_load.cpp — wall-pressure sources against published and closed-form values:
// one-γ CJ particle speed and the Taylor–Zel'dovich plateau (reference_data.md §2 and §3, 100 kPa, 295 K:
// u_CJ = 1092.2 m/s; constant-γ p3 = 1.242 MPa, c3 = 1205.9 m/s), the fan's continuity at both ends,
// the fan as a simple wave (its C− invariant and its C+ characteristics, exact identities), the step and
// ramp loads, and bilinear table interpolation (exact for bilinear data).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "detfrac/core/deck.hpp"
#include "detfrac/load/wall_pressure.hpp"

using namespace detfrac;

TEST(CjTaylor, PublishedStateAt100kPa) {
  const load::CjTaylor cj{2373.8, 3.378e6, 1.1387, 100e3};
  EXPECT_NEAR(cj.u_cj_m_s(), 1092.2, 0.005 * 1092.2);
  EXPECT_NEAR(cj.c3_m_s(), 1205.9, 0.005 * 1205.9);
  EXPECT_NEAR(cj.p3_Pa(), 1.242e6, 0.005 * 1.242e6);
  EXPECT_NEAR(cj.p3_Pa() / cj.p_cj_Pa, 0.368, 0.003);
}

TEST(CjTaylor, ProfileIsContinuousAndSelfSimilar) {
  const load::CjTaylor cj{2373.8, 3.378e6, 1.1387, 100e3};
  const double t = 1e-3;
  EXPECT_NEAR(cj.pressure_Pa(cj.U_m_s * t * (1 - 1e-9), t), cj.p_cj_Pa,
              1e-3 * cj.p_cj_Pa);                                       // just behind the front
  EXPECT_DOUBLE_EQ(cj.pressure_Pa(cj.U_m_s * t * 1.001, t), cj.p1_Pa);  // ahead of it
  EXPECT_NEAR(cj.pressure_Pa(cj.c3_m_s() * t * 1.000001, t), cj.p3_Pa(),
              1e-4 * cj.p3_Pa());                                          // fan meets plateau
  EXPECT_DOUBLE_EQ(cj.pressure_Pa(0.3, 1e-3), cj.pressure_Pa(0.6, 2e-3));  // p depends on x/t only
}

TEST(CjTaylor, FanIsACentredSimpleWave) {
  // A centred rarefaction: u − 2c/(γ−1) is the plateau's −2c3/(γ−1) everywhere (the C− invariant carried
  // from the plateau), and x/t = u + c (the fan's C+ characteristics through the origin); at the front the
  // state is the CJ state (u_CJ, c_CJ = U − u_CJ) and on the plateau u = 0.
  const load::CjTaylor cj{2373.8, 3.378e6, 1.1387, 100e3};
  const double t = 1e-3, g = cj.gamma, c3 = cj.c3_m_s();
  for (double f : {0.1, 0.45, 0.6, 0.8, 0.95, 1.0}) {
    const double x = f * cj.U_m_s * t;
    const auto w = cj.state(x, t);
    EXPECT_NEAR(w.u_m_s - 2 * w.c_m_s / (g - 1), -2 * c3 / (g - 1), 1e-9 * c3) << f;
    if (x / t >= c3) {
      EXPECT_NEAR(w.u_m_s + w.c_m_s, x / t, 1e-9 * c3) << f;
    }
    EXPECT_DOUBLE_EQ(w.p_Pa, cj.pressure_Pa(x, t)) << f;
  }
  const auto front = cj.state(cj.U_m_s * t, t);
  EXPECT_NEAR(front.u_m_s, cj.u_cj_m_s(), 1e-9 * cj.U_m_s);
  EXPECT_NEAR(front.c_m_s, cj.c_cj_m_s(), 1e-9 * cj.U_m_s);
  EXPECT_NEAR(front.p_Pa, cj.p_cj_Pa, 1e-9 * cj.p_cj_Pa);
  EXPECT_EQ(cj.state(0.2 * c3 * t, t).u_m_s, 0.0);
}

TEST(WallPressure, StepStaticAndCjTz) {
  auto make = [](std::vector<std::string> sets) {
    return load::make_wall_pressure(deck::load_text("", "t.toml", sets).value);
  };
  auto step = make({"load.source=\"step\"", "load.pressure=\"2 MPa\"", "load.speed=\"1000 m/s\"",
                    "load.front_z0=\"0.1 m\""});
  EXPECT_EQ(step->pressure_Pa(0.15, 4.9e-5), 0.0);
  EXPECT_EQ(step->pressure_Pa(0.15, 5.1e-5), 2e6);
  auto ramp = make({"load.source=\"static\"", "load.pressure=\"1 MPa\"", "load.ramp=\"10 us\""});
  EXPECT_DOUBLE_EQ(ramp->pressure_Pa(0.3, 5e-6), 0.5e6);
  EXPECT_DOUBLE_EQ(ramp->pressure_Pa(0.3, 5e-5), 1e6);
  // cj_tz: the front is at z = 0 at t = 0 and carries the overpressure p_CJ − p1.
  auto tz = make({"load.source=\"cj_tz\""});
  EXPECT_EQ(tz->pressure_Pa(0.01, 0.0), 0.0);
  EXPECT_NEAR(tz->pressure_Pa(0.0, 1e-9), 3.378e6 - 1e5, 2e3);
}

TEST(WallPressure, TableIsBilinear) {
  const auto path = std::filesystem::temp_directory_path() / "detfrac_p_zt.csv";
  {
    std::ofstream f(path);
    f << "z_m,0,1e-4,2e-4\n";
    for (double z : {0.0, 0.5, 1.0}) {
      f << z;
      for (double t : {0.0, 1e-4, 2e-4}) f << "," << 1e6 * (1 + z) * (1 + 1e4 * t);
      f << "\n";
    }
  }
  auto p = load::make_wall_pressure(
      deck::load_text("", "t.toml", {"load.source=\"table\"", "load.file=\"" + path.string() + "\""}).value);
  // (1 + z)(1 + 1e4 t) is bilinear on each cell, so interpolation is exact.
  EXPECT_NEAR(p->pressure_Pa(0.3, 0.37e-4), 1e6 * 1.3 * 1.37, 1e-6);
  std::filesystem::remove(path);
}

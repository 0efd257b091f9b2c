// test_vent.cpp — venting through the wall (gas/vent.hpp, Solver::set_vent) against closed forms:
//   the orifice law's published constants for γ = 1.4 (Anderson, Modern Compressible Flow, eq. 5.21:
//   ṁ = 0.6847 p0 A*/sqrt(R T0), and p*/p0 = 0.5283) and its continuity at the critical ratio;
//   the choked blowdown of a closed vessel, p/p0 = (1 + (γ−1)/2 k0 t)^(−2γ/(γ−1)) with k0 = C_d Γ c0 A/V,
//   reproduced by both 1D schemes on a closed, uniform column vented everywhere, with the mass identity
//   (gas left + gas vented = gas at the start);
//   the subsonic tail against an RK4 integration of the same ODE, converging at first order in the step.
#include <gtest/gtest.h>

#include <cmath>

#include "detfrac/gas/solver.hpp"
#include "detfrac/gas/vent.hpp"

using namespace detfrac::gas;

TEST(Vent, OrificeLawHasThePublishedConstantsAndIsContinuousAtTheCriticalRatio) {
  const double g = 1.4, rho = 1.2, p = 3e5;
  EXPECT_NEAR(critical_pressure_ratio(g), 0.5283, 5e-5);
  // ṁ/A = 0.6847 p0/sqrt(R T0) = 0.6847 p0/sqrt(p0/ρ0)
  EXPECT_NEAR(orifice_mass_flux(g, rho, p, 1e5) / (p / std::sqrt(p / rho)), 0.6847, 5e-5);
  const double pa = critical_pressure_ratio(g) * p;
  const double choked = orifice_mass_flux(g, rho, p, pa * (1 - 1e-9));
  const double subsonic = orifice_mass_flux(g, rho, p, pa * (1 + 1e-9));
  EXPECT_NEAR(subsonic / choked, 1.0, 1e-7);
  EXPECT_EQ(orifice_mass_flux(g, rho, p, p), 0.0);
  EXPECT_EQ(orifice_mass_flux(g, rho, p, 2 * p), 0.0);  // no inflow
}

namespace {

// A closed column at rest, uniform, no reaction, vented over its whole length by `area_per_m`.
std::unique_ptr<Solver> closed_column(Scheme scheme, const Eos& eos, Prim w, double area_per_m, double bore,
                                      double cd, double pa) {
  Problem pb;
  pb.eos = eos;
  pb.x0_m = 0;
  pb.x1_m = 0.1;
  pb.cells = 20;
  pb.left.kind = pb.right.kind = Boundary::wall;
  pb.initial = [w](double) { return w; };
  pb.cfl = 0.8;
  auto s = make_solver(scheme, pb);
  Vent v;
  v.x0_m = 0;
  v.dx_m = 0.01;
  v.area_m2_per_m.assign(10, area_per_m);
  v.cross_section_m2 = bore;
  v.discharge = cd;
  v.ambient_Pa = pa;
  s->set_vent(v);
  return s;
}

}  // namespace

TEST(Vent, ClosedColumnFollowsTheChokedBlowdownInBothSchemes) {
  const double g = 1.1423, rho0 = 4.2, p0 = 2.3e6, pa = 1.8e5;  // the Chao plateau into the fill pressure
  const Eos eos{g, 0};
  const double bore = 1.2254e-3, area_per_m = 5e-3, cd = 0.8;  // a 5 mm gap along the tube
  const double Gamma = std::pow(2 / (g + 1), (g + 1) / (2 * (g - 1)));
  const double k0 = cd * Gamma * std::sqrt(g * p0 / rho0) * area_per_m / bore;
  for (Scheme scheme : {Scheme::finite_volume, Scheme::particles}) {
    auto s = closed_column(scheme, eos, {rho0, 0, p0, 0}, area_per_m, bore, cd, pa);
    const double m0 = s->mass_kg_m2();
    int steps = 0;
    // While choked: p/p_a above 1/r* (1.735 for this γ).
    while (s->w(0).p > 2.0 * pa) {
      s->step(0.5e-6);
      ++steps;
      const double t = s->time_s();
      const double exact = p0 * std::pow(1 + 0.5 * (g - 1) * k0 * t, -2 * g / (g - 1));
      for (std::size_t i = 0; i < s->size(); i += 7) ASSERT_NEAR(s->w(i).p / exact, 1.0, 1e-10) << t;
      ASSERT_NEAR(s->w(0).u, 0.0, 1e-9);
    }
    EXPECT_GT(steps, 100);  // the blowdown spans many steps, so the identity is tested along the way
    EXPECT_NEAR((s->mass_kg_m2() + s->vented_mass_kg_m2()) / m0, 1.0, 1e-13);
  }
}

TEST(Vent, SubsonicTailConvergesAtFirstOrderToTheOdeSolution) {
  const double g = 1.1423, rho0 = 1.0, p0 = 1.6e5, pa = 1e5, A = 2e-5, V = 1e-6, cd = 0.8, T = 3e-5;
  // Reference: RK4 of dρ/dt = −C_d A G(ρ, p0 (ρ/ρ0)^γ) / V with 20,000 steps.
  auto rate = [&](double rho) {
    return -cd * A * orifice_mass_flux(g, rho, p0 * std::pow(rho / rho0, g), pa) / V;
  };
  double rho_ref = rho0;
  const int nref = 20000;
  const double h = T / nref;
  for (int k = 0; k < nref; ++k) {
    const double k1 = rate(rho_ref), k2 = rate(rho_ref + 0.5 * h * k1), k3 = rate(rho_ref + 0.5 * h * k2),
                 k4 = rate(rho_ref + h * k3);
    rho_ref += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  ASSERT_LT(rho_ref, 0.9 * rho0);                       // the tail vents a sizeable fraction in T
  ASSERT_GT(rho_ref, 1.05 * std::pow(pa / p0, 1 / g));  // but stays clear of the ambient floor
  auto error = [&](int n) {
    double rho = rho0;
    for (int k = 0; k < n; ++k)
      rho *= vent_mass_ratio(g, rho, p0 * std::pow(rho / rho0, g), A, V, cd, pa, T / n);
    return std::abs(rho - rho_ref);
  };
  const double e1 = error(50), e2 = error(100), e3 = error(200);
  EXPECT_NEAR(std::log2(e1 / e2), 1.0, 0.1);
  EXPECT_NEAR(std::log2(e2 / e3), 1.0, 0.1);
  EXPECT_LT(e3 / rho_ref, 1e-3);
  // Never below the ambient pressure, however long the step.
  const double s = vent_mass_ratio(g, rho0, p0, A, V, cd, pa, 1.0);
  EXPECT_NEAR(std::pow(s, g) * p0, pa, 1e-6 * pa);
}

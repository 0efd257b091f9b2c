// test_gas_blowdown.cpp — how fast the 1D gas can feed a crack (load.venting = "coupled", gas/vent.hpp,
// Solver::set_vent): the blow-down of a closed tube of gas at rest through a short, wide opening.
//
// Gas far from the opening reaches it only along the bore. When the opening is wide enough to hold its
// cells near the ambient pressure, the tube sees a suddenly opened end: a centred rarefaction runs into the
// gas at c0, and for a low enough ambient pressure the flow at the opening is sonic, u = c, with (Riemann
// invariant u + 2c/(γ−1) = 2c0/(γ−1), isentropic ρ ∝ c^(2/(γ−1)))
//   c* = 2 c0/(γ+1),   ρ* = ρ0 (2/(γ+1))^(2/(γ−1)),   ṁ = ρ* c* A_bore = ρ0 c0 A_bore (2/(γ+1))^((γ+1)/(γ−1))
// per side (Courant & Friedrichs, "Supersonic Flow and Shock Waves", §§ 81–83; Toro, "Riemann Solvers", §4.4
// "sonic rarefaction"), constant until the rarefaction reflected from the closed end comes back. The bore
// caps the supply: a wider opening cannot draw more. For γ = 1.1423 the factor is 0.3553, against the
// 0.5961 · C_d of an orifice fed by a vessel at rest (gas/vent.hpp).
// Expected: both schemes give that mass rate within a few per cent over the window, for an opening at the
// closed end (one side) and in the middle (both sides, twice the rate), and the same rate for an opening
// ten times wider (the bore, not the opening, limits it). The small-opening limit, where the tube blows
// down as a vessel, is test_vent.cpp's. Second test: a supersonic stream through a vented stretch against
// Shapiro's generalised 1D flow (below).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "detfrac/gas/solver.hpp"

using namespace detfrac::gas;

namespace {

struct Blowdown {
  double rate_kg_s;   // mean vented mass rate over the window
  double exact_kg_s;  // the sonic-rarefaction rate, times the number of sides
  double identity;    // (gas left + gas vented) / gas at the start
};

// A closed tube [0, L] of gas at rest, vented over [x_open, x_open + w_open] by `area_per_m`; the mean
// vented mass rate over t in [t_a, t_b].
Blowdown blowdown(Scheme scheme, double x_open_m, double w_open_m, double area_per_m, int sides) {
  const double g = 1.1423, rho0 = 4.2, p0 = 2.3e6, pa = 1e5;  // the Chao plateau into the atmosphere
  const double L = 0.6, bore = 1.2254e-3;
  const int cells = 600;
  Problem pb;
  pb.eos = Eos{g, 0};
  pb.x0_m = 0;
  pb.x1_m = L;
  pb.cells = cells;
  pb.left.kind = pb.right.kind = Boundary::wall;
  pb.initial = [&](double) { return Prim{rho0, 0, p0, 0}; };
  pb.cfl = 0.8;
  auto s = make_solver(scheme, pb);
  Vent v;
  v.x0_m = x_open_m;
  v.dx_m = w_open_m;
  v.area_m2_per_m = {area_per_m};
  v.cross_section_m2 = bore;
  v.discharge = 1.0;
  v.ambient_Pa = pa;
  s->set_vent(v);
  const double c0 = std::sqrt(g * p0 / rho0);
  // The window: after the opening's cells have settled (a few transit times of the opening) and before the
  // rarefaction, reflected at the nearest closed end, returns (it leaves at c0 and comes back at ≥ c* − u*
  // in the lab frame; 2 d/c0 is a safe bound short of that, d the distance to the nearer end).
  const double d = std::min(x_open_m, L - x_open_m - w_open_m);
  const double far = (d > 0.5 * w_open_m) ? d : L - w_open_m;  // an opening at an end: the far end reflects
  const double t_a = 0.25 * far / c0, t_b = 0.9 * far / c0;
  auto run_to = [&](double t_end) {
    while (t_end - s->time_s() > 1e-9 * t_end) s->step(std::min(s->stable_dt(), t_end - s->time_s()));
  };
  run_to(t_a);
  const double m_a = s->vented_mass_kg_m2();
  const double t0 = s->time_s();
  run_to(t_b);
  const double rate = (s->vented_mass_kg_m2() - m_a) * bore / (s->time_s() - t0);
  const double identity = (s->mass_kg_m2() + s->vented_mass_kg_m2()) / (rho0 * L);
  const double exact = sides * rho0 * c0 * bore * std::pow(2 / (g + 1), (g + 1) / (g - 1));
  return {rate, exact, identity};
}

}  // namespace

// The finite-volume scheme only: the coupled venting refuses the particle scheme (deck check "squeezed"),
// whose vented particles are driven into the closed end and squeezed to a vanishing time step there.
TEST(Blowdown, OpenedTubeDeliversTheSonicRarefactionRateThroughTheBore) {
  const double bore = 1.2254e-3;
  // A 10 mm opening at the right end with ten bore areas of open wall; the same ten times wider; and a
  // 10 mm opening mid-tube, fed from both sides.
  const Blowdown end = blowdown(Scheme::finite_volume, 0.59, 0.01, 10 * bore / 0.01, 1);
  const Blowdown wide = blowdown(Scheme::finite_volume, 0.59, 0.01, 100 * bore / 0.01, 1);
  const Blowdown mid = blowdown(Scheme::finite_volume, 0.295, 0.01, 10 * bore / 0.01, 2);
  std::printf(
      "blow-down through the bore: end %.5g kg/s = %.4f of the sonic rarefaction's %.5g; ten times "
      "wider %.4f; mid-tube %.4f of %.5g\n",
      end.rate_kg_s, end.rate_kg_s / end.exact_kg_s, end.exact_kg_s, wide.rate_kg_s / wide.exact_kg_s,
      mid.rate_kg_s / mid.exact_kg_s, mid.exact_kg_s);
  EXPECT_NEAR(end.rate_kg_s / end.exact_kg_s, 1.0, 0.01);
  EXPECT_NEAR(wide.rate_kg_s / wide.exact_kg_s, 1.0, 0.01);
  EXPECT_NEAR(mid.rate_kg_s / mid.exact_kg_s, 1.0, 0.01);
  for (const Blowdown& b : {end, wide, mid}) EXPECT_NEAR(b.identity, 1.0, 1e-13);
}

// A supersonic stream through a vented stretch of tube (the Chao runs' gas between the cracks, which runs at
// Mach 1.4–2 through the vent zones: scripts/validation/gas_state.py). The vented gas leaves with the
// stream's axial velocity (gas/vent.hpp), so what stays keeps its total enthalpy and entropy: in Shapiro's
// generalised 1D flow ("Compressible Fluid Flow" vol. 1, ch. 8, table 8.1, mass removal with the removed
// fluid's velocity equal to the stream's, no friction or heat) the total temperature and total pressure are
// constant and dρ/ρ = M²/(M² − 1) dṁ/ṁ: mass removal acts as a widening duct, and a supersonic stream
// accelerates and thins. With p_t and T_t fixed, ṁ = A p_t/√(R T_t) · F(M), F(M) = √γ M (1 + (γ−1)/2
// M²)^(−(γ+1)/(2(γ−1))), so the stream leaves at the supersonic root of F(M_out) = (ṁ_out/ṁ_in) F(M_in).
// Expected: in the steady state, total enthalpy and total pressure the same after the vent as before
// (measured 1e-6 and 2e-5 of them; limits 1e-4 and 1e-3), the mass lost along the tube equal to the mass
// vented (steady finite volumes: to 1e-6), and the exit Mach number Shapiro's root (within 1e-3).
TEST(Blowdown, SupersonicStreamThroughAVentKeepsItsTotalStateAndAccelerates) {
  const double g = 1.1412, rho1 = 0.3, p1 = 3e5, bore = 1e-3;
  const double c1 = std::sqrt(g * p1 / rho1), u1 = 1.4 * c1;
  const double L = 0.2;
  Problem pb;
  pb.eos = Eos{g, 0};
  pb.x0_m = 0;
  pb.x1_m = L;
  pb.cells = 400;
  pb.left.kind = Boundary::inflow;
  pb.left.state = Prim{rho1, u1, p1, 0};
  pb.right.kind = Boundary::transmissive;  // supersonic outflow: every characteristic leaves
  pb.initial = [&](double) { return Prim{rho1, u1, p1, 0}; };
  pb.cfl = 0.8;
  auto s = make_solver(Scheme::finite_volume, pb);
  Vent v;
  v.x0_m = 0.08;
  v.dx_m = 0.04;
  v.area_m2_per_m = {17.7 * bore};  // 23 % of the stream vented
  v.cross_section_m2 = bore;
  v.discharge = 1.0;
  v.ambient_Pa = 1e5;
  s->set_vent(v);
  auto run_to = [&](double t_end) {
    while (t_end - s->time_s() > 1e-9 * t_end) s->step(std::min(s->stable_dt(), t_end - s->time_s()));
  };
  const double transit = L / u1;
  run_to(8 * transit);
  const double m_a = s->vented_mass_kg_m2(), t_a = s->time_s();
  run_to(10 * transit);
  const double vent_rate = (s->vented_mass_kg_m2() - m_a) * bore / (s->time_s() - t_a);
  auto at = [&](double x) {
    std::size_t k = 0;
    while (k + 1 < s->size() && s->x(k) < x) ++k;
    return s->w(k);
  };
  struct Total {
    double mdot, M, h_t, p_t;
  };
  auto total = [&](const Prim& w) {
    const double c = std::sqrt(g * w.p / w.rho), M = w.u / c;
    return Total{w.rho * w.u * bore, M, c * c / (g - 1) + 0.5 * w.u * w.u,
                 w.p * std::pow(1 + 0.5 * (g - 1) * M * M, g / (g - 1))};
  };
  const Total in = total(at(0.05)), out = total(at(0.15));
  auto F = [&](double M) {
    return std::sqrt(g) * M * std::pow(1 + 0.5 * (g - 1) * M * M, -(g + 1) / (2 * (g - 1)));
  };
  // The supersonic root of F(M) = target by bisection (F falls monotonically above M = 1).
  const double target = out.mdot / in.mdot * F(in.M);
  double lo = 1.0, hi = 10.0;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (F(mid) > target ? lo : hi) = mid;
  }
  const double M_shapiro = 0.5 * (lo + hi);
  std::printf(
      "supersonic stream through a vent: M %.4f -> %.5f (Shapiro %.5f), mass flux %.4g -> %.4g kg/s "
      "(vented %.4g kg/s), total enthalpy ratio %.6f, total pressure ratio %.5f\n",
      in.M, out.M, M_shapiro, in.mdot, out.mdot, vent_rate, out.h_t / in.h_t, out.p_t / in.p_t);
  ASSERT_GT(in.mdot - out.mdot, 0.2 * in.mdot);  // premise: a sizeable part of the stream vented
  EXPECT_NEAR((in.mdot - out.mdot) / vent_rate, 1.0, 1e-6);
  EXPECT_NEAR(out.h_t / in.h_t, 1.0, 1e-4);
  EXPECT_NEAR(out.p_t / in.p_t, 1.0, 1e-3);
  EXPECT_GT(out.M, in.M);  // the vented supersonic stream accelerates
  EXPECT_NEAR(out.M / M_shapiro, 1.0, 1e-3);
}

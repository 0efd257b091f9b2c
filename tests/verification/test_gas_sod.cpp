// test_gas_sod.cpp — Sod's shock tube (ρ, u, p = 1, 0, 1 | 0.125, 0, 0.1; γ = 1.4; t = 0.2) for both gas
// solvers against the exact Riemann solution, computed here by Toro's iterative solver ("Riemann Solvers
// and Numerical Methods for Fluid Dynamics", ch. 4), independent of the code's HLLC.
// Expected: the L1 density error falls at about first order under refinement (the contact and the shock
// are discontinuities: a second-order scheme converges at order ≤ 1 in L1 there; Lagrangian particles keep
// the contact sharp, so they do at least as well).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "detfrac/gas/solver.hpp"

using namespace detfrac::gas;

namespace {

struct Exact {
  double g, rl, ul, pl, rr, ur, pr;
  double cl() const { return std::sqrt(g * pl / rl); }
  double cr() const { return std::sqrt(g * pr / rr); }
  // Toro eq. 4.6–4.7: the pressure function of one side and its derivative.
  void fk(double p, double rk, double pk, double ck, double& f, double& df) const {
    if (p > pk) {
      const double A = 2 / ((g + 1) * rk), B = (g - 1) / (g + 1) * pk;
      f = (p - pk) * std::sqrt(A / (p + B));
      df = std::sqrt(A / (B + p)) * (1 - (p - pk) / (2 * (B + p)));
    } else {
      f = 2 * ck / (g - 1) * (std::pow(p / pk, (g - 1) / (2 * g)) - 1);
      df = 1 / (rk * ck) * std::pow(p / pk, -(g + 1) / (2 * g));
    }
  }
  double pstar() const {
    double p = 0.5 * (pl + pr);
    for (int it = 0; it < 100; ++it) {
      double f1, d1, f2, d2;
      fk(p, rl, pl, cl(), f1, d1);
      fk(p, rr, pr, cr(), f2, d2);
      const double dp = (f1 + f2 + ur - ul) / (d1 + d2);
      p = std::max(1e-12, p - dp);
      if (std::abs(dp) < 1e-14 * p) break;
    }
    return p;
  }
  // Density at x/t = s (Toro §4.5 sampling), for the Sod configuration (left rarefaction, right shock).
  double rho(double s) const {
    const double ps = pstar();
    double f1, d1, f2, d2;
    fk(ps, rl, pl, cl(), f1, d1);
    fk(ps, rr, pr, cr(), f2, d2);
    const double us = 0.5 * (ul + ur) + 0.5 * (f2 - f1);
    if (s < us) {
      const double shl = ul - cl(), cs = cl() * std::pow(ps / pl, (g - 1) / (2 * g)), stl = us - cs;
      if (s < shl) return rl;
      if (s > stl) return rl * std::pow(ps / pl, 1 / g);
      const double c = 2 / (g + 1) * (cl() + (g - 1) / 2 * (ul - s));
      return rl * std::pow(c / cl(), 2 / (g - 1));
    }
    const double sr = ur + cr() * std::sqrt((g + 1) / (2 * g) * ps / pr + (g - 1) / (2 * g));
    return s > sr ? rr : rr * (ps / pr + (g - 1) / (g + 1)) / ((g - 1) / (g + 1) * ps / pr + 1);
  }
};

double l1_error(Scheme scheme, int n, const Exact& ex) {
  Problem pb;
  pb.eos = {ex.g, 0.0};
  pb.x0_m = 0;
  pb.x1_m = 1;
  pb.cells = n;
  pb.cfl = 0.8;
  pb.initial = [&](double x) {
    return x < 0.5 ? Prim{ex.rl, ex.ul, ex.pl, 1} : Prim{ex.rr, ex.ur, ex.pr, 1};
  };
  auto s = make_solver(scheme, pb);
  const double t_end = 0.2;
  while (s->time_s() < t_end - 1e-14) s->step(std::min(s->stable_dt(), t_end - s->time_s()));
  // ∫|ρ_h − ρ| dx over [0.05, 0.95] (the tube ends are untouched), the exact solution averaged over each
  // cell.
  double err = 0;
  for (std::size_t i = 0; i < s->size(); ++i) {
    const double xc = s->x(i), w = s->width(i);
    if (xc < 0.05 || xc > 0.95) continue;
    double avg = 0;
    const int q = 16;
    for (int k = 0; k < q; ++k) avg += ex.rho((xc - 0.5 * w + (k + 0.5) * w / q - 0.5) / t_end) / q;
    err += std::abs(s->w(i).rho - avg) * w;
  }
  return err;
}

void check_rate(Scheme scheme, const char* name) {
  const Exact ex{1.4, 1.0, 0.0, 1.0, 0.125, 0.0, 0.1};
  const int ns[] = {100, 200, 400, 800};
  double e[4];
  for (int k = 0; k < 4; ++k) e[k] = l1_error(scheme, ns[k], ex);
  const double rate = std::log(e[0] / e[3]) / std::log(8.0);
  std::printf("%s Sod L1(rho): %.4g %.4g %.4g %.4g, observed order %.3f\n", name, e[0], e[1], e[2], e[3],
              rate);
  ::testing::Test::RecordProperty("l1_400", std::to_string(e[2]));
  ::testing::Test::RecordProperty("order", std::to_string(rate));
  for (int k = 1; k < 4; ++k) EXPECT_LT(e[k], e[k - 1]);
  EXPECT_LT(e[2], 0.01);  // about 1 % of the density jump integrated over the tube at 400 cells
  EXPECT_GT(rate, 0.6);   // first order for discontinuous solutions, contact smearing included
  EXPECT_LT(rate, 1.5);
}

}  // namespace

TEST(GasSod, ExactRiemannSolverItself) {
  // Toro Table 4.2, test 1: p* = 0.30313, u* = 0.92745; ρ*L = 0.42632, ρ*R = 0.26557.
  const Exact ex{1.4, 1.0, 0.0, 1.0, 0.125, 0.0, 0.1};
  EXPECT_NEAR(ex.pstar(), 0.30313, 1e-5);
  EXPECT_NEAR(ex.rho(0.5), 0.42632, 1e-4);
  EXPECT_NEAR(ex.rho(1.2), 0.26557, 1e-4);
}

TEST(GasSod, FiniteVolumeConvergesToExact) {
  check_rate(Scheme::finite_volume, "finite_volume");
}
TEST(GasSod, ParticlesConvergeToExact) {
  check_rate(Scheme::particles, "particles");
}

// test_gas_znd.cpp — one-step Arrhenius detonations of Henrick, Aslam & Powers (2006; methods.md §3.5):
// γ = 1.2, q = 50, ρ0 = p0 = 1, half-reaction length L½ = 1, D_CJ = 6.80947. The steady ZND profile that
// starts each run is integrated here (Rayleigh line + Hugoniot in closed form, dY/dξ = −kY e^{−Eρ/p}/w by
// RK4), independent of gas/cj.cpp; k is the published value (35.955584760859722 for E = 25, 49.447 for 27).
//   finite volume, frame moving at D_CJ (inflow at −D on the right, sonic outflow on the left), 20 cells per
//   L½: E = 25 keeps the shock still (speed D_CJ within 1 %) and its pressure steady; E = 27 pulsates
//   (the shock pressure oscillates by tens of percent — a period-1 limit cycle in Henrick et al.).
//   particles, lab frame, 20 particles per L½ ahead of the shock: E = 25 runs at D_CJ within 1 % over
//   ~30 L½ (the long pulsating run is left to the finite-volume scheme: particles cannot flow through a
//   shock-attached frame, and a lab-frame run long enough for the instability costs ~10x more).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "detfrac/gas/solver.hpp"

using namespace detfrac::gas;

namespace {

constexpr double kG = 1.2, kQ = 50, kD = 6.80947;

struct Znd {
  double E, k;
  std::vector<double> xi, Y;  // distance behind the shock, reactant fraction
  // State at reactant fraction y behind the CJ shock (shock frame): ρ, p and w (speed away from the shock).
  static void state(double y, double& rho, double& p, double& w) {
    const double m = kD, P = 1 + m * m, H0 = kG / (kG - 1) + 0.5 * kD * kD + (1 - y) * kQ;
    const double a = m * m * (kG + 1) / (2 * (kG - 1)), b = kG * P / (kG - 1);
    const double v = (b - std::sqrt(std::max(0.0, b * b - 4 * a * H0))) / (2 * a);
    rho = 1 / v;
    p = P - m * m * v;
    w = m * v;
  }
  Znd(double E_, double k_) : E(E_), k(k_) {
    double y = 1, x = 0;
    const double h = 1e-3;
    auto f = [&](double yy) {
      double rho, p, w;
      state(yy, rho, p, w);
      return -k * yy * std::exp(-E * rho / p) / w;
    };
    while (x < 60) {
      xi.push_back(x);
      Y.push_back(y);
      const double k1 = f(y), k2 = f(y + 0.5 * h * k1), k3 = f(y + 0.5 * h * k2), k4 = f(y + h * k3);
      y = std::max(0.0, y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4));
      x += h;
    }
  }
  // Primitive state at distance ξ ≥ 0 behind the shock, velocity in a frame moving at `frame` (lab: 0).
  Prim at(double dist, double frame) const {
    const auto i = std::min(Y.size() - 1, static_cast<std::size_t>(dist / 1e-3));
    double rho, p, w;
    state(Y[i], rho, p, w);
    return {rho, kD - w - frame, p, Y[i]};
  }
};

double half_length(const Znd& z) {
  for (std::size_t i = 0; i < z.Y.size(); ++i)
    if (z.Y[i] <= 0.5) return z.xi[i];
  return -1;
}

struct ShockRun {
  std::vector<double> t, xs, ps;
};

// The Henrick–Aslam–Powers gas (γ, q of this file) with one-step Arrhenius (E, k); geometry left to the
// caller.
Problem hap_gas(double E, double k) {
  Problem pb;
  pb.eos = {kG, kQ};
  pb.reaction.kind = ReactionKind::arrhenius;
  pb.reaction.k_1_s = k;
  pb.reaction.ea_J_kg = E;
  return pb;
}

// Finite volume in the frame of the CJ shock: x ∈ [−40, 10], shock at 0.
ShockRun run_fv(double E, double k, double t_end) {
  const Znd z(E, k);
  Problem pb = hap_gas(E, k);
  pb.x0_m = -40;
  pb.x1_m = 10;
  pb.cells = 1000;  // 20 per L½
  pb.cfl = 0.8;
  pb.left.kind = Boundary::transmissive;
  pb.right.kind = Boundary::inflow;
  pb.right.state = {1, -kD, 1, 1};
  pb.initial = [&](double x) { return x > 0 ? Prim{1, -kD, 1, 1} : z.at(-x, kD); };
  auto s = make_solver(Scheme::finite_volume, pb);
  ShockRun r;
  while (s->time_s() < t_end) {
    s->step(s->stable_dt());
    double pmax = 0;
    for (std::size_t i = 0; i < s->size(); ++i) pmax = std::max(pmax, s->w(i).p);
    r.t.push_back(s->time_s());
    r.xs.push_back(s->front_position(10.0));
    r.ps.push_back(pmax);
  }
  return r;
}

double slope(const ShockRun& r, double t0, double t1) {
  double n = 0, st = 0, sx = 0, stt = 0, stx = 0;
  for (std::size_t i = 0; i < r.t.size(); ++i)
    if (r.t[i] >= t0 && r.t[i] <= t1) {
      n += 1;
      st += r.t[i];
      sx += r.xs[i];
      stt += r.t[i] * r.t[i];
      stx += r.t[i] * r.xs[i];
    }
  return (n * stx - st * sx) / (n * stt - st * st);
}

void range(const ShockRun& r, double t0, double t1, double& lo, double& hi, double& mean) {
  lo = 1e300;
  hi = -1e300;
  double s = 0, n = 0;
  for (std::size_t i = 0; i < r.t.size(); ++i)
    if (r.t[i] >= t0 && r.t[i] <= t1) {
      lo = std::min(lo, r.ps[i]);
      hi = std::max(hi, r.ps[i]);
      s += r.ps[i];
      n += 1;
    }
  mean = s / n;
}

}  // namespace

TEST(GasZnd, ReferenceProfileHasUnitHalfLength) {
  EXPECT_NEAR(half_length(Znd(25, 35.955584760859722)), 1.0, 2e-3);
  EXPECT_NEAR(half_length(Znd(27, 49.447)), 1.0, 2e-3);
}

TEST(GasZnd, FiniteVolumeSteadyAtE25) {
  const ShockRun r = run_fv(25, 35.955584760859722, 40);
  const double D = kD + slope(r, 10, 40);
  double lo, hi, mean;
  range(r, 20, 40, lo, hi, mean);
  std::printf(
      "E = 25: shock speed %.5f (D_CJ %.5f, %+.3f %%); shock pressure %.3f..%.3f (mean %.3f, p_vN 42.063)\n",
      D, kD, 100 * (D / kD - 1), lo, hi, mean);
  RecordProperty("speed_rel_error", std::to_string(D / kD - 1));
  RecordProperty("pressure_swing", std::to_string((hi - lo) / mean));
  EXPECT_NEAR(D / kD, 1.0, 0.01);
  EXPECT_LT((hi - lo) / mean, 0.03);  // steady: no oscillation of the shock pressure beyond 3 %
}

TEST(GasZnd, FiniteVolumePulsatesAtE27) {
  const ShockRun r = run_fv(27, 49.447, 100);
  double lo, hi, mean;
  range(r, 60, 100, lo, hi, mean);
  const double D = kD + slope(r, 20, 100);
  std::printf("E = 27: shock pressure %.3f..%.3f (mean %.3f): swing %.1f %% of the mean; mean speed %.5f\n",
              lo, hi, mean, 100 * (hi - lo) / mean, D);
  RecordProperty("pressure_swing", std::to_string((hi - lo) / mean));
  EXPECT_GT((hi - lo) / mean, 0.2);
  EXPECT_NEAR(D / kD, 1.0, 0.02);  // the mean speed stays near D_CJ while the shock oscillates
}

TEST(GasZnd, ParticlesSteadyAtE25) {
  const double E = 25, k = 35.955584760859722;
  const Znd z(E, k);
  Problem pb = hap_gas(E, k);
  pb.x0_m = 0;
  pb.x1_m = 60;
  pb.cells = 1200;  // 20 per L½ ahead of the shock (more behind it, where the gas is compressed)
  pb.cfl = 0.8;
  pb.left.kind = Boundary::transmissive;  // the CJ state carries on behind (sonic in the shock frame)
  pb.right.kind = Boundary::transmissive;
  pb.initial = [&](double x) { return x > 20 ? Prim{1, 0, 1, 1} : z.at(20 - x, 0); };
  auto s = make_solver(Scheme::particles, pb);
  ShockRun r;
  while (s->time_s() < 5.0) {
    s->step(s->stable_dt());
    r.t.push_back(s->time_s());
    r.xs.push_back(s->front_position(10.0));
  }
  const double D = slope(r, 1.0, 5.0);
  std::printf("particles, E = 25: shock speed %.5f (D_CJ %.5f, %+.3f %%) over %.1f L1/2\n", D, kD,
              100 * (D / kD - 1), r.xs.back() - r.xs.front());
  RecordProperty("speed_rel_error", std::to_string(D / kD - 1));
  EXPECT_NEAR(D / kD, 1.0, 0.01);
}

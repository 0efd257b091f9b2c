// reaction.cpp — see reaction.hpp.
#include "detfrac/gas/reaction.hpp"

#include <cmath>

namespace detfrac::gas {

double ReactionModel::react(const Eos& eos, Cons& U, double dt) const {
  double Y = std::clamp(U.rhoY / U.rho, 0.0, 1.0);
  if (kind == ReactionKind::none || Y <= 0) return Y;
  if (kind == ReactionKind::cv_burn) {
    if (eos.pressure_with(U, Y) <= p_min_Pa) return Y;
    const double W = (v0_m3_kg - 1 / U.rho) / (v0_m3_kg - v_cj_m3_kg);
    double Yn = std::min(Y, std::max(0.0, 1 - W));
    if (Yn < y_cut) Yn = 0;
    U.rhoY = U.rho * Yn;
    return Yn;
  }
  // Arrhenius: f(Y) = −kY exp(−E_A ρ/p(Y)), p(Y) = (γ − 1)(ρe − ρYq) with ρe = ρE − ½ρu² fixed.
  const double rho = U.rho, rhoe = U.E - 0.5 * U.mom * U.mom / U.rho;
  const double gm1 = eos.gamma - 1, q = eos.q_J_kg;
  auto rate = [&](double y, double& dfdy) {
    const double p = gm1 * (rhoe - rho * y * q);
    if (p <= 0) {
      dfdy = 0;
      return 0.0;
    }
    const double e = k_1_s * std::exp(-ea_J_kg * rho / p);
    // d/dY of −kY e(Y): −k e [1 + Y E_A ρ/p² dp/dY], dp/dY = −(γ − 1)ρq.
    dfdy = -e * (1 - y * ea_J_kg * rho * rho * gm1 * q / (p * p));
    return -e * y;
  };
  double t = 0;
  for (int sub = 0; sub < 100000 && t < dt && Y > 0; ++sub) {
    double d0;
    const double f0 = rate(Y, d0);
    const double stiff = std::max(std::abs(d0), std::abs(f0) / std::max(Y, 1e-12));
    const double h = stiff > 0 ? std::min(dt - t, 0.2 / stiff) : dt - t;
    // Trapezoidal rule (implicit, A-stable, second order): g(y) = y − Y − ½h(f(Y) + f(y)) = 0, Newton
    // from the explicit guess.
    double y = std::max(0.0, Y + h * f0);
    for (int it = 0; it < 20; ++it) {
      double d;
      const double f = rate(y, d);
      const double g = y - Y - 0.5 * h * (f0 + f), dg = 1 - 0.5 * h * d;
      const double step = dg > 0.1 ? g / dg : g;
      y = std::clamp(y - step, 0.0, Y);
      if (std::abs(step) < 1e-14) break;
    }
    Y = y;
    t += h;
  }
  U.rhoY = U.rho * Y;
  return Y;
}

}  // namespace detfrac::gas

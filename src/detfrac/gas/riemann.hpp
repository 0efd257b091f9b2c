// riemann.hpp — approximate Riemann solvers of the reactive Euler equations (Toro, "Riemann Solvers and
// Numerical Methods for Fluid Dynamics", 3rd ed., §10.4–10.6).
//   hllc_flux     Eulerian HLLC flux of (ρ, ρu, ρE, ρY); Y and the chemical energy ride on the contact.
//   contact_state the star pressure p* and contact speed u* = S* of the same HLLC fan, which is what a
//                 Lagrangian interface needs (it moves with u*, and carries the momentum flux p* and
//                 the energy flux p*u*).
// Wave speeds: the pressure-based estimate (Toro eq. 10.59–10.60) bounded by Davis' estimate, so
// strong shocks (detonation fronts, p ratio ~35) are never under-estimated.
#pragma once
#include <algorithm>
#include <cmath>

#include "detfrac/gas/eos.hpp"

namespace detfrac::gas {

struct WaveFan {
  double SL, SR, Sstar, pstar;
};

inline WaveFan hllc_fan(const Eos& eos, const Prim& L, const Prim& R) {
  const double g = eos.gamma;
  const double cL = std::sqrt(g * L.p / L.rho), cR = std::sqrt(g * R.p / R.rho);
  const double ppv = std::max(0.0, 0.5 * (L.p + R.p) - 0.125 * (R.u - L.u) * (L.rho + R.rho) * (cL + cR));
  auto qk = [&](double pk) { return ppv <= pk ? 1.0 : std::sqrt(1 + (g + 1) / (2 * g) * (ppv / pk - 1)); };
  WaveFan f;
  f.SL = std::min(L.u - cL * qk(L.p), R.u - cR);
  f.SR = std::max(R.u + cR * qk(R.p), L.u + cL);
  const double mL = L.rho * (f.SL - L.u), mR = R.rho * (f.SR - R.u);
  f.Sstar = (R.p - L.p + mL * L.u - mR * R.u) / (mL - mR);
  f.pstar = L.p + mL * (f.Sstar - L.u);
  return f;
}

inline Cons euler_flux(const Eos& eos, const Prim& w) {
  const Cons U = eos.to_cons(w);
  return {U.mom, U.mom * w.u + w.p, w.u * (U.E + w.p), U.mom * w.Y};
}

inline Cons hllc_flux(const Eos& eos, const Prim& L, const Prim& R) {
  const WaveFan f = hllc_fan(eos, L, R);
  if (f.SL >= 0) return euler_flux(eos, L);
  if (f.SR <= 0) return euler_flux(eos, R);
  const Prim& w = f.Sstar >= 0 ? L : R;
  const double S = f.Sstar >= 0 ? f.SL : f.SR;
  const Cons U = eos.to_cons(w), F = euler_flux(eos, w);
  const double fac = w.rho * (S - w.u) / (S - f.Sstar);
  const Cons Us{fac, fac * f.Sstar,
                fac * (U.E / w.rho + (f.Sstar - w.u) * (f.Sstar + w.p / (w.rho * (S - w.u)))), fac * w.Y};
  return {F.rho + S * (Us.rho - U.rho), F.mom + S * (Us.mom - U.mom), F.E + S * (Us.E - U.E),
          F.rhoY + S * (Us.rhoY - U.rhoY)};
}

}  // namespace detfrac::gas

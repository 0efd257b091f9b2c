// eos.hpp — point-wise thermodynamics of the reactive gas (methods.md §3.1, docs/theory.md "Gas dynamics").
// Calorically perfect gas with one γ and heat release q carried by the reactant mass fraction Y:
//   ρE = p/(γ − 1) + ½ρu² + ρYq        (E: total specific energy, chemical part included)
//   p  = (γ − 1)(ρE − ½ρu² − ρYq),     c² = γp/ρ.
// Conserved state per unit volume: (ρ, ρu, ρE, ρY). SI units.
#pragma once
#include <algorithm>
#include <cmath>

namespace detfrac::gas {

struct Prim {
  double rho, u, p, Y;  // kg/m^3, m/s, Pa, reactant mass fraction (1 unburnt → 0 burnt)
};

struct Cons {
  double rho, mom, E, rhoY;  // ρ, ρu, ρE, ρY (E includes ρYq)
};

struct Eos {
  double gamma;   // ratio of specific heats (reactants and products alike)
  double q_J_kg;  // heat release per unit mass of reactant

  double sound_speed(const Prim& w) const { return std::sqrt(gamma * w.p / w.rho); }
  Cons to_cons(const Prim& w) const {
    return {w.rho, w.rho * w.u, w.p / (gamma - 1) + 0.5 * w.rho * w.u * w.u + w.rho * w.Y * q_J_kg,
            w.rho * w.Y};
  }
  Prim to_prim(const Cons& U) const {
    const double u = U.mom / U.rho;
    const double Y = std::clamp(U.rhoY / U.rho, 0.0, 1.0);
    return {U.rho, u, (gamma - 1) * (U.E - 0.5 * U.rho * u * u - U.rho * Y * q_J_kg), Y};
  }
  // Pressure at fixed (ρ, ρu, ρE) with the reactant fraction replaced by Y (the reaction sub-step).
  double pressure_with(const Cons& U, double Y) const {
    return (gamma - 1) * (U.E - 0.5 * U.mom * U.mom / U.rho - U.rho * Y * q_J_kg);
  }
};

}  // namespace detfrac::gas

// vent.hpp — gas escaping sideways through an opening in the tube wall (two-way venting, methods.md §5 (ii)
// made quantitative; docs/theory.md "Venting through the cracks"). Point-wise, no particles or cells.
//
// Orifice law of a perfect gas (e.g. Anderson, "Modern Compressible Flow", §5.4; Shapiro vol. 1 ch. 4),
// from the element's state (ρ, p) taken as stagnation state into the ambient p_a, mass flux per unit open
// area:
//   choked  (p_a/p ≤ r* = (2/(γ+1))^(γ/(γ−1))):  G = C_d ρ c Γ,   Γ = (2/(γ+1))^((γ+1)/(2(γ−1))),
//   subsonic:  G = C_d ρ sqrt(2γ/(γ−1) · p/ρ · (r^(2/γ) − r^((γ+1)/γ))),   r = p_a/p,
//   none for p ≤ p_a (no inflow through the cracks).
// The element (volume V, open area A) loses mass at rate G A; what remains expands isentropically at fixed
// velocity and composition: ρ' = s ρ, p' = s^γ p, u' = u, Y' = Y (the outflow carries its own stagnation
// enthalpy, which is what leaves the remaining gas's entropy unchanged). While choked, c ∝ s^((γ−1)/2) and
//   ds/dt = −k0 s^((γ+1)/2),   k0 = C_d Γ c0 A/V   ⇒   s(t) = (1 + (γ−1)/2 · k0 t)^(−2/(γ−1)),
// the blowdown of a vessel, integrated exactly over the step. Subsonic, s = exp(−k Δt) with k = G A/(ρ V) at
// the start of the step (first order), never below the ratio that would take p under p_a.
#pragma once
#include <algorithm>
#include <cmath>

#include "detfrac/gas/eos.hpp"

namespace detfrac::gas {

// Critical pressure ratio p_a/p at and below which the orifice is choked.
inline double critical_pressure_ratio(double gamma) {
  return std::pow(2 / (gamma + 1), gamma / (gamma - 1));
}

// Mass flux through unit open area, kg/(m² s), without the discharge coefficient.
inline double orifice_mass_flux(double gamma, double rho_kg_m3, double p_Pa, double ambient_Pa) {
  if (!(p_Pa > ambient_Pa)) return 0.0;
  const double r = ambient_Pa / p_Pa;
  if (r <= critical_pressure_ratio(gamma)) {
    const double Gamma = std::pow(2 / (gamma + 1), (gamma + 1) / (2 * (gamma - 1)));
    return rho_kg_m3 * std::sqrt(gamma * p_Pa / rho_kg_m3) * Gamma;
  }
  const double bracket = std::pow(r, 2 / gamma) - std::pow(r, (gamma + 1) / gamma);
  return rho_kg_m3 * std::sqrt(2 * gamma / (gamma - 1) * p_Pa / rho_kg_m3 * std::max(0.0, bracket));
}

// s = mass after / mass before of an element of volume V with open area A over dt (header).
inline double vent_mass_ratio(double gamma, double rho_kg_m3, double p_Pa, double area_m2, double volume_m3,
                              double discharge, double ambient_Pa, double dt_s) {
  if (!(area_m2 > 0) || !(p_Pa > ambient_Pa)) return 1.0;
  const double floor = std::pow(ambient_Pa / p_Pa, 1 / gamma);  // p' = p_a
  double s;
  if (ambient_Pa / p_Pa <= critical_pressure_ratio(gamma)) {
    const double Gamma = std::pow(2 / (gamma + 1), (gamma + 1) / (2 * (gamma - 1)));
    const double k0 = discharge * Gamma * std::sqrt(gamma * p_Pa / rho_kg_m3) * area_m2 / volume_m3;
    s = std::pow(1 + 0.5 * (gamma - 1) * k0 * dt_s, -2 / (gamma - 1));
  } else {
    const double k =
        discharge * orifice_mass_flux(gamma, rho_kg_m3, p_Pa, ambient_Pa) * area_m2 / (rho_kg_m3 * volume_m3);
    s = std::exp(-k * dt_s);
  }
  return std::max(s, floor);
}

// The element's state after venting with mass ratio s (isentropic, u and Y kept).
inline Prim vented(const Eos& eos, const Prim& w, double s) {
  return {s * w.rho, w.u, std::pow(s, eos.gamma) * w.p, w.Y};
}

}  // namespace detfrac::gas

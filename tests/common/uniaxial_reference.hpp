// uniaxial_reference.hpp — an independent reference for the thermo-elasto-viscoplastic law (methods.md §1.2,
// §1.4), written from the equations and not from the model's code: the material functions E(T), ν(T), α(T),
// σ0(T), g(ε̄, T), and an RK4 integration of the 1D uniaxial-stress rate equations
//   τ̇ = E(ε̇ − ε̄̇ − αṪ),  ε̄̇ = ε̇0(|τ|/g)^m,  ρ0 c_p Ṫ = χ|τ|ε̄̇,  (ln J)˙ = (1 − 2ν)τ̇/E + 3αṪ
// (log strain, Kirchhoff stress). Used by the material-point unit tests and the tube-level verification.
#pragma once
#include <algorithm>
#include <cmath>

#include "detfrac/material/viscoplastic.hpp"

namespace detfrac::test {

using detfrac::material::ViscoplasticParams;

// The material functions restated from methods.md §1.2 / §1.4 (not the model's code).
struct RefLaw {
  ViscoplasticParams p;
  double heat(double T) const { return std::max(T - p.reference_temperature_K, 0.0); }
  double E(double T) const {
    return p.seed_temperature_dependence ? p.E_Pa - 1.6e6 * heat(T) - 1e5 * heat(T) * heat(T) : p.E_Pa;
  }
  double nu(double T) const { return p.seed_temperature_dependence ? p.nu + 5e-5 * heat(T) : p.nu; }
  double alpha(double T) const {
    return p.seed_temperature_dependence ? (2.2 + 0.0016 * heat(T)) * 1e-5 : p.thermal_expansion_1_per_K;
  }
  double sigma0(double T) const {
    return p.seed_temperature_dependence ? p.yield_stress_Pa - 1.5e3 * heat(T) * heat(T) : p.yield_stress_Pa;
  }
  double g(double eqps, double T) const {
    const double dT = T - p.reference_temperature_K;
    return sigma0(T) * std::pow(1 + eqps / p.reference_plastic_strain, p.hardening_exponent) *
           (1 - p.softening_delta * (std::exp(dT / p.softening_kappa_K) - 1));
  }
  double rho_cp() const { return p.density_kg_m3 * p.heat_capacity_J_per_kgK; }
};

// ---------------------------------------------------------------------------------------------------------
// 1D reference: y = (τ, ε̄, T, ln J) under uniaxial stress at a constant log strain rate over the span (of
// either sign), classical RK4 with the
// step limited by the elastic increment and by the viscoplastic relaxation time σ/(E m ε̄̇).
struct Uniax1D {
  double tau = 0, eqps = 0, T = 0, lnJ = 0;
};

inline Uniax1D rhs_1d(const RefLaw& r, const Uniax1D& y, double rate) {
  const double sb = std::abs(y.tau);
  const double ep =
      sb > 0 ? r.p.reference_strain_rate * std::pow(sb / r.g(y.eqps, y.T), r.p.rate_sensitivity) : 0;
  const double Tdot = r.p.taylor_quinney * sb * ep / r.rho_cp();
  const double taudot = r.E(y.T) * (rate - std::copysign(ep, y.tau) - r.alpha(y.T) * Tdot);
  return {taudot, ep, Tdot, (1 - 2 * r.nu(y.T)) / r.E(y.T) * taudot + 3 * r.alpha(y.T) * Tdot};
}

inline Uniax1D axpy(const Uniax1D& y, double h, const Uniax1D& k) {
  return {y.tau + h * k.tau, y.eqps + h * k.eqps, y.T + h * k.T, y.lnJ + h * k.lnJ};
}

inline void advance_1d(const RefLaw& r, Uniax1D& y, double rate, double span_s, double resolution) {
  double t = 0;
  while (t < span_s * (1 - 1e-14)) {
    const Uniax1D k = rhs_1d(r, y, rate);
    const double stiffness = r.E(y.T) * r.p.rate_sensitivity * k.eqps / std::max(std::abs(y.tau), 1.0);
    double h = span_s - t;
    if (rate != 0) h = std::min(h, resolution * 2e-3 * (r.p.yield_stress_Pa / r.E(y.T)) / std::abs(rate));
    if (stiffness > 0) h = std::min(h, resolution * 0.2 / stiffness);
    const Uniax1D k2 = rhs_1d(r, axpy(y, 0.5 * h, k), rate);
    const Uniax1D k3 = rhs_1d(r, axpy(y, 0.5 * h, k2), rate);
    const Uniax1D k4 = rhs_1d(r, axpy(y, h, k3), rate);
    y.tau += h / 6 * (k.tau + 2 * k2.tau + 2 * k3.tau + k4.tau);
    y.eqps += h / 6 * (k.eqps + 2 * k2.eqps + 2 * k3.eqps + k4.eqps);
    y.T += h / 6 * (k.T + 2 * k2.T + 2 * k3.T + k4.T);
    y.lnJ += h / 6 * (k.lnJ + 2 * k2.lnJ + 2 * k3.lnJ + k4.lnJ);
    t += h;
  }
}

}  // namespace detfrac::test

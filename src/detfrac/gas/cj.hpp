// cj.hpp — Chapman–Jouguet relations of the one-γ gas with heat release, their inverse (calibration
// of γ and q to a target U_CJ and p_CJ), the C2H4 + 3 O2 mixture defaults, and the steady ZND structure
// used to set the Arrhenius pre-exponential factor from a half-reaction length.
//
// One-γ CJ (reference_data.md §2b, methods.md §3.6): a0² = γp0/ρ0, H = (γ² − 1)q/(2a0²),
//   M_CJ = √(1 + H) + √H, U = M a0, p_CJ = p0(1 + γM²)/(γ + 1), ρ_CJ = ρ0(γ + 1)M²/(1 + γM²),
//   u_CJ = U(1 − ρ0/ρ_CJ).
// Inverse: γ = (1 + ρ0U²/p0)/(p_CJ/p0) − 1, √H = (M² − 1)/(2M), q = 2a0²H/(γ² − 1).
// Mixture: U_CJ and p_CJ of reference_data.md §2 (equilibrium, 295 and 300 K, 80–180 kPa) interpolated
// linearly in p0 and T0, then calibrated; this reproduces the one-γ fit of §2b (γ = γ_eq of the products).
// ZND (shock frame, mass flux m = ρ0D): p + m²v = p0 + m²v0 and h + ½w² = h0 + ½D² + (1 − Y)q with
// h = γpv/(γ − 1), w = mv; the strong root of the quadratic in v gives the state at each Y.
#pragma once
#include "detfrac/gas/eos.hpp"
#include "detfrac/load/wall_pressure.hpp"

namespace detfrac::gas {

struct CjState {
  double U_m_s, p_Pa, rho_kg_m3, u_m_s;  // front speed, and the CJ state behind it (lab frame)
};

CjState cj_state(const Eos& eos, double p0_Pa, double rho0_kg_m3);
// γ and q of the one-γ gas whose CJ detonation runs at U with pressure p_cj; InputError when impossible.
Eos calibrate(double U_m_s, double p_cj_Pa, double p0_Pa, double rho0_kg_m3);

// Taylor–Zel'dovich behind the model's own CJ front (one implementation: load::CjTaylor).
load::CjTaylor taylor_zeldovich(const CjState& cj, const Eos& eos, double p0_Pa);

constexpr double kMolarMassC2H4_3O2_kg_mol = 31.012e-3;  // reference_data.md §2, W1
constexpr double kGasConstant_J_molK = 8.314462618;

struct Mixture {
  double p0_Pa, T0_K, rho0_kg_m3;
  Eos eos;
  CjState cj;
};
// Stoichiometric ethylene–oxygen at p0 ∈ [80, 180] kPa, T0 ∈ [295, 300] K (InputError outside).
// gamma_override > 0 keeps that γ and tunes q to U_CJ alone (p_CJ then follows, reference_data.md §2b);
// q_override > 0 sets q as well (both given: the target U_CJ is not used).
Mixture c2h4_3o2(double p0_Pa, double T0_K, double gamma_override = 0, double q_override = 0);

// Steady ZND state at reactant fraction Y behind a shock of speed D (lab frame, gas at rest ahead).
struct ZndPoint {
  double rho_kg_m3, p_Pa, u_m_s, w_m_s;  // w: speed relative to the shock
};
ZndPoint znd_state(const Eos& eos, double p0_Pa, double rho0_kg_m3, double D_m_s, double Y);
// k [1/s] of Ψ = −kρY exp(−E_A ρ/p) that puts Y = ½ at distance L_half behind the shock of the CJ wave.
double arrhenius_k_for_half_length(const Eos& eos, double p0_Pa, double rho0_kg_m3, double ea_J_kg,
                                   double L_half_m);

}  // namespace detfrac::gas

// reaction.hpp — the reaction sub-step S_R(Δt) of the Strang splitting S_R(Δt/2) H(Δt) S_R(Δt/2)
// (methods.md §3.3), acting on one cell or particle at fixed ρ, ρu, ρE (so p rises as Y falls).
//   cv_burn   Mader's constant-volume burn (methods.md §3.2): W* = (V0 − V)/(V0 − V_CJ),
//             Y ← min(Y, max(0, 1 − W*)), Y < ε → 0; only where p > p_min (weak pre-compression
//             waves must not start burning). Algebraic, independent of Δt.
//   arrhenius one-step Ψ = −kρY exp(−E_A ρ/p), i.e. dY/dt = −kY exp(−E_A ρ/p(Y)) along the particle,
//             integrated by the implicit trapezoidal rule with a scalar Newton iteration, sub-cycled so
//             that each sub-step resolves the local rate (h·|∂f/∂Y| ≤ 0.2).
#pragma once
#include "detfrac/gas/eos.hpp"

namespace detfrac::gas {

enum class ReactionKind { none, cv_burn, arrhenius };

struct ReactionModel {
  ReactionKind kind = ReactionKind::none;
  // cv_burn
  double v0_m3_kg = 0, v_cj_m3_kg = 0, p_min_Pa = 0, y_cut = 1e-3;
  // arrhenius
  double k_1_s = 0, ea_J_kg = 0;

  // Advances the reactant of one cell or particle by dt; returns the new Y (U.rhoY is updated).
  double react(const Eos& eos, Cons& U, double dt_s) const;
};

}  // namespace detfrac::gas

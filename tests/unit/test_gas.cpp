// test_gas.cpp — point-wise gas physics against published numbers: EOS round trips; one-γ CJ relations and
// the calibration inverse against reference_data.md §2 and §2b (γ, q of the one-γ fit; ρ_CJ, u_CJ of the
// equilibrium CJ state); the C2H4 + 3 O2 range check; Henrick–Aslam–Powers D_CJ and k(E) (methods.md §3.5);
// the Mader burn and the Arrhenius sub-step.
#include <gtest/gtest.h>

#include <cmath>

#include "detfrac/core/errors.hpp"
#include "detfrac/gas/cj.hpp"
#include "detfrac/gas/reaction.hpp"

using namespace detfrac;
using namespace detfrac::gas;

TEST(GasEos, ConservedPrimitiveRoundTrip) {
  const Eos eos{1.1387, 9.19e6};
  const Prim w{2.34, 1092.2, 3.378e6, 0.3};
  const Prim b = eos.to_prim(eos.to_cons(w));
  EXPECT_NEAR(b.rho, w.rho, 1e-12);
  EXPECT_NEAR(b.u, w.u, 1e-9);
  EXPECT_NEAR(b.p, w.p, 1e-6);
  EXPECT_NEAR(b.Y, w.Y, 1e-12);
  // p = (γ − 1)(ρE − ½ρu² − ρYq) written out
  const Cons U = eos.to_cons(w);
  EXPECT_NEAR((eos.gamma - 1) * (U.E - 0.5 * U.mom * U.mom / U.rho - U.rhoY * eos.q_J_kg), w.p, 1e-6);
}

TEST(GasCj, CalibrationReproducesReferenceFitAndState) {
  // reference_data.json effective_model_parameters (one-γ fit) and cj_states (295 K)
  struct Row {
    double p0, U, pcj, gamma, q, rho_cj, u_cj;
  };
  const Row rows[] = {{80e3, 2363.092, 2.680113e6, 1.1373703, 9205617, 1.874276, 1087.797},
                      {100e3, 2373.830, 3.378074e6, 1.1387347, 9194602, 2.341827, 1092.2},
                      {180e3, 2402.146, 6.214098e6, 1.1422932, 9170619, 4.2105, 1103.7}};
  for (const auto& r : rows) {
    const Mixture m = c2h4_3o2(r.p0, 295);
    EXPECT_NEAR(m.rho0_kg_m3, r.p0 * 31.012e-3 / (8.314462618 * 295), 1e-12);
    EXPECT_NEAR(m.eos.gamma, r.gamma, 2e-6);
    EXPECT_NEAR(m.eos.q_J_kg, r.q, 2e-5 * r.q);
    EXPECT_NEAR(m.cj.U_m_s, r.U, 1e-5 * r.U);
    EXPECT_NEAR(m.cj.p_Pa, r.pcj, 1e-5 * r.pcj);
    EXPECT_NEAR(m.cj.rho_kg_m3, r.rho_cj, 1e-3 * r.rho_cj);
    EXPECT_NEAR(m.cj.u_m_s, r.u_cj, 1e-3 * r.u_cj);
  }
  // 300 K, 80 and 180 kPa: one-γ q = 9.198 and 9.163 MJ/kg (reference_data.md §2b)
  EXPECT_NEAR(c2h4_3o2(80e3, 300).eos.q_J_kg, 9.198e6, 1e3);
  EXPECT_NEAR(c2h4_3o2(180e3, 300).eos.q_J_kg, 9.163e6, 1e3);
}

TEST(GasCj, InverseRoundTripAndFixedGamma) {
  const Eos e = calibrate(2400, 6.1e6, 1.8e5, 2.276);
  const CjState s = cj_state(e, 1.8e5, 2.276);
  EXPECT_NEAR(s.U_m_s, 2400, 1e-8);
  EXPECT_NEAR(s.p_Pa, 6.1e6, 1e-4);
  // fixed γ = 1.20 matched to U_CJ alone at 100 kPa: q = 6.19 MJ/kg, p_CJ 2.8 % low (reference_data.md §2b)
  const Mixture m = c2h4_3o2(100e3, 295, 1.20);
  EXPECT_NEAR(m.cj.U_m_s, 2373.83, 0.01);
  EXPECT_NEAR(m.eos.q_J_kg, 6.19e6, 0.01e6);
  EXPECT_NEAR(m.cj.p_Pa / 3.378074e6 - 1, -0.028, 0.002);
}

TEST(GasCj, OutsideCalibratedRangeIsAnInputError) {
  EXPECT_THROW(c2h4_3o2(79e3, 295), InputError);
  EXPECT_THROW(c2h4_3o2(100e3, 301), InputError);
  EXPECT_NO_THROW(c2h4_3o2(180e3, 300));
}

TEST(GasCj, HenrickAslamPowersZnd) {
  const Eos e{1.2, 50};
  const CjState s = cj_state(e, 1, 1);
  EXPECT_NEAR(s.U_m_s, 6.80947, 1e-5);
  EXPECT_NEAR(s.p_Pa, 21.531, 1e-3);
  const ZndPoint vn = znd_state(e, 1, 1, s.U_m_s, 1.0);
  EXPECT_NEAR(vn.p_Pa, 42.063, 1e-3);
  EXPECT_NEAR(vn.rho_kg_m3, 8.7385, 1e-4);
  EXPECT_NEAR(arrhenius_k_for_half_length(e, 1, 1, 25, 1), 35.955584760859722, 1e-4);
  EXPECT_NEAR(arrhenius_k_for_half_length(e, 1, 1, 27, 1), 49.447, 2e-3);
}

TEST(GasReaction, MaderBurnIsIrreversibleAndComplete) {
  const Eos eos{1.2, 50};
  ReactionModel r;
  r.kind = ReactionKind::cv_burn;
  r.v0_m3_kg = 1;
  r.v_cj_m3_kg = 0.6;
  r.p_min_Pa = 2;
  Cons U = eos.to_cons({1.0 / 0.8, 0, 10, 1});  // W* = (1 − 0.8)/(1 − 0.6) = 0.5
  const double E0 = U.E;
  EXPECT_NEAR(r.react(eos, U, 1), 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(U.E, E0);  // constant volume, energy kept: p rises
  U.rho = 1.0 / 0.9;          // re-expansion never unburns
  U.rhoY = 0.5 * U.rho;
  EXPECT_NEAR(r.react(eos, U, 1), 0.5, 1e-12);
  Cons V = eos.to_cons({1.0 / 0.5, 0, 10, 1});
  EXPECT_EQ(r.react(eos, V, 1), 0.0);
  Cons W = eos.to_cons({1.0 / 0.8, 0, 1.5, 1});  // below the pressure threshold: no burn
  EXPECT_EQ(r.react(eos, W, 1), 1.0);
}

TEST(GasReaction, ArrheniusSubstepMatchesFineExplicitIntegration) {
  const Eos eos{1.2, 50};
  ReactionModel r;
  r.kind = ReactionKind::arrhenius;
  r.k_1_s = 35.9556;
  r.ea_J_kg = 25;
  const Prim w{8.7385, 0, 42.063, 1};
  Cons U = eos.to_cons(w);
  const double Y = r.react(eos, U, 0.05);
  // Reference: RK4 with 20,000 steps of dY/dt = −kY exp(−E_A ρ/p(Y)) at fixed ρ, ρE.
  const double rhoe = U.E - 0.5 * U.mom * U.mom / U.rho;
  auto f = [&](double y) {
    return -r.k_1_s * y * std::exp(-r.ea_J_kg * w.rho / (0.2 * (rhoe - w.rho * y * 50)));
  };
  double y = 1, h = 0.05 / 20000;
  for (int i = 0; i < 20000; ++i) {
    const double k1 = f(y), k2 = f(y + 0.5 * h * k1), k3 = f(y + 0.5 * h * k2), k4 = f(y + h * k3);
    y += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  EXPECT_NEAR(Y, y, 0.01 * (1 - y));
}

// from_case.cpp — see from_case.hpp.
#include "detfrac/gas/from_case.hpp"

#include <algorithm>
#include <cmath>

namespace detfrac::gas {

GasSetup gas_setup(const Case& c) {
  GasSetup g;
  const auto& k = c.gas;
  g.mix = c2h4_3o2(k.initial_pressure_Pa, k.initial_temperature_K, k.gamma, k.heat_release_J_kg);
  const Mixture& m = g.mix;
  TubeSpec& s = g.spec;
  s.scheme = k.solver == GasSolver::finite_volume ? Scheme::finite_volume : Scheme::particles;
  s.eos = m.eos;
  s.p0_Pa = m.p0_Pa;
  s.rho0_kg_m3 = m.rho0_kg_m3;
  s.cj = m.cj;
  if (k.reaction == Reaction::cv_burn) {
    s.reaction.kind = ReactionKind::cv_burn;
    s.reaction.v0_m3_kg = 1 / m.rho0_kg_m3;
    s.reaction.v_cj_m3_kg = 1 / m.cj.rho_kg_m3;
    s.reaction.p_min_Pa = k.burn_threshold * m.p0_Pa;
  } else {
    s.reaction.kind = ReactionKind::arrhenius;
    s.reaction.ea_J_kg = k.activation_energy * m.p0_Pa / m.rho0_kg_m3;
    g.arrhenius_k_1_s = arrhenius_k_for_half_length(m.eos, m.p0_Pa, m.rho0_kg_m3, s.reaction.ea_J_kg,
                                                    k.half_reaction_length_m);
    s.reaction.k_1_s = g.arrhenius_k_1_s;
  }
  g.driver_m = k.driver_length_m;
  s.length_m = k.driver_length_m + c.tube.length_m;
  s.dx_m = k.resolution_m;
  s.cfl = k.cfl;
  s.ignition_length_m = k.ignition_length_m;
  s.ignition_pressure_factor = k.ignition_pressure_factor;
  s.ignition_similarity = k.ignition == Ignition::similarity;
  const double z_notch = c.notch.enabled ? c.notch.z_center_m : 0.5 * c.tube.length_m;
  g.notch_x_m = g.driver_m + z_notch;
  s.history_x_m = g.notch_x_m;
  const int ns = std::max(2, static_cast<int>(std::ceil(c.tube.length_m / k.station_spacing_m - 1e-9)) + 1);
  for (int i = 0; i < ns; ++i) s.station_x_m.push_back(g.driver_m + c.tube.length_m * i / (ns - 1));
  s.record_interval_s = k.record_interval_s;
  // The table covers the solid's window, time.end from the front's arrival at z = 0 (gas-only runs too,
  // so the CSV stays the size of one solid run's load).
  s.record_after_arrival_s = c.time.end_s + 2 * k.record_interval_s;
  s.arrival_x_m = g.driver_m;
  const double U = m.cj.U_m_s;
  const double c3 = taylor_zeldovich(m.cj, m.eos, m.p0_Pa).c3_m_s();
  if (k.only) {
    s.end_time_s = k.end_time_s > 0 ? k.end_time_s : 1.2 * g.notch_x_m / c3;
  } else {
    s.after_arrival_s = c.time.end_s + 2 * k.record_interval_s;
    // Generous cap: the front reaches z = 0 at about driver/U; the stop after arrival ends the run.
    s.end_time_s = k.end_time_s > 0 ? k.end_time_s : 2 * g.driver_m / U + c.time.end_s + 1e-4;
  }
  s.xt_interval_s = s.end_time_s / 300;
  s.xt_points = std::clamp(static_cast<int>(s.length_m / s.dx_m), 50, 500);
  return g;
}

}  // namespace detfrac::gas

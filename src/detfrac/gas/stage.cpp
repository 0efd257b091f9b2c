// stage.cpp — see stage.hpp.
#include "detfrac/gas/stage.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "detfrac/core/errors.hpp"
#include "detfrac/io/atomic_file.hpp"
#include "detfrac/io/csv.hpp"

namespace detfrac::gas {

namespace {
// Above this the run warns: ~1 % of the driver's charge is ~1 % of the energy behind the specimen's load.
constexpr double kUnburntWarnFraction = 0.01;
}  // namespace

GasOutcome run_gas(const Case& c) {
  GasOutcome g;
  g.setup = gas_setup(c);
  const auto& s = g.setup.spec;
  spdlog::info(
      "gas: {} with {}, {} cells of {:.3g} mm over {:.4g} m; gamma = {:.5f}, q = {:.5g} J/kg; model U_CJ = "
      "{:.1f} m/s, p_CJ = {:.5g} Pa",
      s.scheme == Scheme::finite_volume ? "finite volume" : "particles",
      s.reaction.kind == ReactionKind::cv_burn ? "cv_burn" : "arrhenius",
      static_cast<long>(std::lround(s.length_m / s.dx_m)), 1e3 * s.dx_m, s.length_m, s.eos.gamma,
      s.eos.q_J_kg, g.setup.mix.cj.U_m_s, g.setup.mix.cj.p_Pa);
  g.result = run_tube(s);
  g.figures = analyse(s, g.result);
  const auto& r = g.result;
  spdlog::info(
      "gas: {} steps in {:.2f} s; front {:.1f} m/s, peak {:.5g} Pa at the notch station, plateau {:.5g} Pa "
      "to x/t = {:.1f} m/s; front at z = 0 at t_gas = {:.5g} s",
      r.steps, r.wall_s, g.figures.front_speed_m_s, g.figures.peak_pressure_Pa, g.figures.plateau_pressure_Pa,
      g.figures.plateau_end_speed_m_s, r.arrival_t_s);
  if (!(g.figures.front_speed_m_s > 0.9 * g.setup.mix.cj.U_m_s))
    spdlog::warn(
        "gas: the front runs at {:.1f} m/s, below 0.9 U_CJ = {:.1f} m/s: the detonation did not establish "
        "(arrhenius needs a stronger ignition, e.g. gas.ignition = \"hot_region\" with "
        "gas.ignition_pressure_factor = 3 over ~10 half-reaction lengths)",
        g.figures.front_speed_m_s, 0.9 * g.setup.mix.cj.U_m_s);
  spdlog::info(
      "gas: {:.3g} % of the gas behind the front left unburnt at t_gas = {:.4g} s (largest Y {:.3g} at "
      "x = {:.3g} m)",
      100 * r.unburnt_behind_front, r.final_t_s, r.unburnt_max_Y, r.unburnt_max_Y_x_m);
  if (r.unburnt_behind_front > kUnburntWarnFraction)
    spdlog::warn(
        "gas: {:.3g} % of the gas behind the front is unburnt (a CJ detonation burns it all): the "
        "wave started as a partly burnt weak wave from the ignition region (docs/theory.md \"Ignition\"); "
        "gas.ignition = \"similarity\" starts it as the exact CJ wave",
        100 * r.unburnt_behind_front);
  if (!c.gas.only && c.load.source == LoadSource::gas) {
    if (r.arrival_t_s < 0 || r.table_t_s.size() < 2)
      throw NumericalError(
          fmt::format("gas: the front did not reach the specimen (z = 0 at x = {:.4g} m) by t = {:.4g} s; "
                      "the load table is "
                      "empty (raise gas.end_time or check the ignition keys)",
                      s.arrival_x_m, r.final_t_s));
  }
  auto& t = g.table;
  const double t0 = std::max(0.0, r.arrival_t_s);
  for (double x : r.station_x_m) t.z_m.push_back(x - g.setup.driver_m);
  for (double tt : r.table_t_s) t.t_s.push_back(tt - t0);
  t.p_Pa.reserve(r.table_p_Pa.size());
  for (double p : r.table_p_Pa) t.p_Pa.push_back(p - s.p0_Pa);
  t.description = fmt::format("gas run ({}, {}, overpressure)",
                              s.scheme == Scheme::finite_volume ? "finite_volume" : "particles",
                              s.reaction.kind == ReactionKind::cv_burn ? "cv_burn" : "arrhenius");
  return g;
}

void write_gas_outputs(const GasOutcome& g, const std::filesystem::path& dir) {
  const auto& r = g.result;
  const auto& s = g.setup.spec;
  {
    io::AtomicFile f(dir / "gas_pressure.csv");
    auto& o = f.stream();
    o << "z_m";
    for (double t : g.table.t_s) o << fmt::format(",{:.9g}", t);
    o << "\n";
    const std::size_t nt = g.table.t_s.size();
    for (std::size_t k = 0; k < g.table.z_m.size(); ++k) {
      o << fmt::format("{:.9g}", g.table.z_m[k]);
      for (std::size_t j = 0; j < nt; ++j) o << fmt::format(",{:.7g}", g.table.p_Pa[k * nt + j]);
      o << "\n";
    }
    f.commit();
  }
  {
    const load::CjTaylor tz = taylor_zeldovich(g.setup.mix.cj, s.eos, s.p0_Pa);
    io::CsvTable h({"time_s", "solid_time_s", "p_Pa", "p_cj_tz_Pa"});
    h.reserve(r.history_t_s.size());
    const double t0 = std::max(0.0, r.arrival_t_s);
    for (std::size_t k = 0; k < r.history_t_s.size(); ++k)
      h.add_row({r.history_t_s[k], r.history_t_s[k] - t0, r.history_p_Pa[k],
                 tz.pressure_Pa(s.history_x_m, r.history_t_s[k] - g.figures.front_origin_t_s)});
    h.write(dir / "gas_history.csv");
  }
  {
    io::CsvTable f({"time_s", "x_m"});
    f.reserve(r.front_t_s.size());
    for (std::size_t k = 0; k < r.front_t_s.size(); ++k) f.add_row({r.front_t_s[k], r.front_x_m[k]});
    f.write(dir / "gas_front.csv");
  }
  {
    io::AtomicFile f(dir / "gas_xt.csv");
    auto& o = f.stream();
    o << "time_s";
    for (double x : r.xt_x_m) o << fmt::format(",{:.6g}", x);
    o << "\n";
    const std::size_t nx = r.xt_x_m.size();
    for (std::size_t j = 0; j < r.xt_t_s.size(); ++j) {
      o << fmt::format("{:.9g}", r.xt_t_s[j]);
      for (std::size_t i = 0; i < nx; ++i) o << fmt::format(",{:.6g}", r.xt_p_Pa[j * nx + i]);
      o << "\n";
    }
    f.commit();
  }
  {
    io::CsvTable f({"x_m", "p_Pa"});
    for (std::size_t i = 0; i < r.final_x_m.size(); ++i) f.add_row({r.final_x_m[i], r.final_p_Pa[i]});
    f.write(dir / "gas_profile.csv");
  }
}

void add_gas_summary(const GasOutcome& g, nlohmann::ordered_json& j) {
  const auto& s = g.setup.spec;
  const auto& m = g.setup.mix;
  const auto& r = g.result;
  const load::CjTaylor tz = taylor_zeldovich(m.cj, m.eos, m.p0_Pa);
  auto& o = j["gas"];
  o["solver"] = s.scheme == Scheme::finite_volume ? "finite_volume" : "particles";
  o["reaction"] = s.reaction.kind == ReactionKind::cv_burn ? "cv_burn" : "arrhenius";
  o["ignition"] = s.ignition_similarity ? "similarity" : "hot_region";
  o["gamma"] = m.eos.gamma;
  o["heat_release_J_kg"] = m.eos.q_J_kg;
  o["initial_pressure_Pa"] = m.p0_Pa;
  o["initial_temperature_K"] = m.T0_K;
  o["initial_density_kg_m3"] = m.rho0_kg_m3;
  o["cj_speed_m_s"] = m.cj.U_m_s;
  o["cj_pressure_Pa"] = m.cj.p_Pa;
  o["cj_density_kg_m3"] = m.cj.rho_kg_m3;
  o["cj_particle_speed_m_s"] = m.cj.u_m_s;
  o["tz_plateau_pressure_Pa"] = tz.p3_Pa();
  o["tz_plateau_sound_speed_m_s"] = tz.c3_m_s();
  if (s.reaction.kind == ReactionKind::arrhenius) {
    o["arrhenius_k_1_s"] = s.reaction.k_1_s;
    o["arrhenius_activation_J_kg"] = s.reaction.ea_J_kg;
  }
  o["front_speed_m_s"] = g.figures.front_speed_m_s;
  o["front_fit_from_x_m"] = r.fit_start_x_m;
  o["peak_pressure_Pa"] = g.figures.peak_pressure_Pa;
  o["plateau_pressure_Pa"] = g.figures.plateau_pressure_Pa;
  o["plateau_end_speed_m_s"] = g.figures.plateau_end_speed_m_s;
  o["plateau_measured_at_s"] = r.final_t_s;
  o["unburnt_behind_front"] = r.unburnt_behind_front;
  o["unburnt_max_Y"] = r.unburnt_max_Y;
  o["unburnt_max_Y_x_m"] = r.unburnt_max_Y_x_m;
  o["notch_station_x_m"] = s.history_x_m;
  o["notch_arrival_s"] = crossing_time(r.front_t_s, r.front_x_m, s.history_x_m);
  o["arrival_at_z0_s"] = r.arrival_t_s;
  o["tube_length_m"] = s.length_m;
  o["cells"] = r.cells;
  o["resolution_m"] = s.dx_m;
  o["steps"] = r.steps;
  o["t_end_s"] = r.history_t_s.empty() ? 0.0 : r.history_t_s.back();
  o["wall_s"] = r.wall_s;
  o["table_stations"] = g.table.z_m.size();
  o["table_times"] = g.table.t_s.size();
}

void print_gas_derived(const Case& c, std::ostream& os) {
  const GasSetup g = gas_setup(c);
  const auto& s = g.spec;
  const auto& m = g.mix;
  const load::CjTaylor tz = taylor_zeldovich(m.cj, m.eos, m.p0_Pa);
  fmt::print(os, "# gas (rigid tube, {:.4g} + {:.4g} m)\n", g.driver_m, s.length_m - g.driver_m);
  fmt::print(
      os,
      "mixture                C2H4 + 3 O2 at {:.6g} Pa, {:.5g} K: rho0 = {:.5g} kg/m^3; gamma = {:.6f}, q = "
      "{:.6g} J/kg\n",
      m.p0_Pa, m.T0_K, m.rho0_kg_m3, m.eos.gamma, m.eos.q_J_kg);
  fmt::print(os,
             "model CJ state         U_CJ = {:.2f} m/s, p_CJ = {:.5g} Pa, rho_CJ = {:.5g} kg/m^3, u_CJ = "
             "{:.1f} m/s\n",
             m.cj.U_m_s, m.cj.p_Pa, m.cj.rho_kg_m3, m.cj.u_m_s);
  fmt::print(os,
             "Taylor-Zel'dovich      p3 = {:.5g} Pa (p3/p_CJ = {:.4f}), c3 = {:.1f} m/s (c3/U = {:.4f})\n",
             tz.p3_Pa(), tz.p3_Pa() / tz.p_cj_Pa, tz.c3_m_s(), tz.c3_m_s() / tz.U_m_s);
  fmt::print(os, "resolution             {} cells of {:.4g} mm, cfl {}; {}\n",
             static_cast<long>(std::lround(s.length_m / s.dx_m)), 1e3 * s.dx_m, s.cfl,
             s.ignition_similarity
                 ? fmt::format("ignition: the CJ front at {:.4g} mm with its Taylor-Zel'dovich wave",
                               1e3 * s.ignition_length_m)
                 : fmt::format("ignition region {:.4g} mm at {} p_CJ", 1e3 * s.ignition_length_m,
                               s.ignition_pressure_factor));
  if (s.reaction.kind == ReactionKind::arrhenius)
    fmt::print(os,
               "arrhenius              E_A = {:.5g} J/kg, k = {:.5g} 1/s (half-reaction length {:.4g} mm = "
               "{:.3g} cells)\n",
               s.reaction.ea_J_kg, s.reaction.k_1_s, 1e3 * c.gas.half_reaction_length_m,
               c.gas.half_reaction_length_m / s.dx_m);
  fmt::print(
      os,
      "timing                 front at z = 0 after ~{:.4g} s, at the notch (x = {:.4g} m) after ~{:.4g} s; "
      "run to {:.4g} s at most\n",
      g.driver_m / m.cj.U_m_s, g.notch_x_m, g.notch_x_m / m.cj.U_m_s,
      std::isfinite(s.after_arrival_s) ? std::min(s.end_time_s, g.driver_m / m.cj.U_m_s + s.after_arrival_s)
                                       : s.end_time_s);
  fmt::print(os, "load table             {} stations every {:.4g} mm, a row every {:.4g} us\n",
             s.station_x_m.size(), 1e3 * c.gas.station_spacing_m, 1e6 * s.record_interval_s);
}

}  // namespace detfrac::gas

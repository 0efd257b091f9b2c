// tube.hpp — a detonation run in a rigid tube closed at x = 0 (the ignition end) and open
// (transmissive) at x = length, and what is recorded from it (DESIGN.md gas/, docs/theory.md
// "Gas dynamics"). x is the distance from the closed end; t the time since ignition.
//   ignition  similarity: x < ignition_length holds the Taylor–Zel'dovich wave behind a CJ front at
//             x = ignition_length (reference_data.md §3: plateau, then the centred fan up to the CJ state;
//             ρ on the CJ isentrope), the exact solution at t0 = ignition_length / U_CJ; hot region:
//             burnt gas (Y = 0) at the fill density and ignition_pressure_factor · p_CJ, at rest;
//   front     the largest x with p ≥ p0 + ½(p_CJ − p0), every step;
//   stations  wall pressure p(x_k, t) at the requested stations, every record_interval once the front
//             is within a few stations of the first one (earlier rows would all be p0);
//   history   p(t) at one station (the notch) every step; x–t samples for the picture;
//   burn      the reactant left behind the front (it must be none: the CJ point ends the reaction).
// Figures (TubeFigures): front speed fitted after the front has run 20 cells (or particle spacings)
// beyond the ignition region; peak pressure of the history station (what the wall there sees); the plateau
// pressure (mean over 0.05–0.35 of the front distance at the end, inside the plateau x < c3 t ≈ 0.5 U t) and
// its extent (a hinge fit of plateau + linear fan) as a speed x/t, t counted from the front track's virtual
// origin.
#pragma once
#include <limits>
#include <vector>

#include "detfrac/gas/cj.hpp"
#include "detfrac/gas/solver.hpp"

namespace detfrac::gas {

struct TubeSpec {
  Scheme scheme = Scheme::finite_volume;
  Eos eos{1.4, 0};
  ReactionModel reaction;
  double p0_Pa = 1e5, rho0_kg_m3 = 1;
  CjState cj{};  // the model's CJ state (front threshold, ignition pressure)
  double length_m = 1, dx_m = 1e-3, cfl = 0.8;
  double ignition_length_m = 0.02, ignition_pressure_factor = 1.0;
  // true: start from the CJ–Taylor–Zel'dovich solution with the front at ignition_length_m (the time since
  // ignition then starts at ignition_length_m / U_CJ, not 0); false: the hot region.
  bool ignition_similarity = false;
  double end_time_s = 1e-3;  // stop here at the latest
  // Stop this long after the front passes arrival_x_m (the specimen's upstream end).
  double arrival_x_m = 0, after_arrival_s = std::numeric_limits<double>::infinity();
  std::vector<double> station_x_m;
  double record_interval_s = 1e-6;
  double record_after_arrival_s = std::numeric_limits<double>::infinity();  // table rows end this long after
  double history_x_m = 0;                                                   // the notch station
  int xt_points = 400;
  double xt_interval_s = 5e-6;
};

struct TubeResult {
  std::vector<double> front_t_s, front_x_m;
  std::vector<double> station_x_m, table_t_s, table_p_Pa;  // absolute p, table_p[k * nt + j]
  std::vector<double> history_t_s, history_p_Pa;
  std::vector<double> xt_x_m, xt_t_s, xt_p_Pa;  // xt_p[j * nx + i]
  // Profile p(x) at final_t_s: the end of the run, or when the front reached 0.9 of the tube if earlier.
  std::vector<double> final_x_m, final_p_Pa;
  double final_t_s = 0, final_front_x_m = 0;
  // Burn completeness on that profile: behind a CJ detonation all the reactant has burnt (the CJ point ends
  // the reaction), so any reactant more than kBurnCheckCells behind the front was left by the scheme or the
  // ignition. Mass fraction of the gas there (ΣρYΔx / ΣρΔx), the largest Y and where it is.
  double unburnt_behind_front = 0, unburnt_max_Y = 0, unburnt_max_Y_x_m = 0;
  double arrival_t_s = -1;  // arrival at arrival_x_m (−1: never)
  double peak_p_Pa = 0;     // over all cells beyond the fit start and all times (diagnostic)
  double fit_start_x_m = 0;
  long steps = 0;
  double wall_s = 0;
  int cells = 0;
};

// How far behind the front (cells or particle spacings) the burn-completeness figures start: the shock ramp
// and the burn of a few cells lie ahead of it.
inline constexpr double kBurnCheckCells = 20;

TubeResult run_tube(const TubeSpec& spec);
// The solver problem run_tube starts from (closed end, ignition region, open end), for runs that go on
// beside the solid (gas/coupled.hpp).
Problem tube_problem(const TubeSpec& spec);

struct TubeFigures {
  double front_speed_m_s = 0, front_origin_t_s = 0;  // x_f ≈ U (t − t_origin)
  double peak_pressure_Pa = 0, plateau_pressure_Pa = 0, plateau_end_x_m = 0, plateau_end_speed_m_s = 0;
};
TubeFigures analyse(const TubeSpec& spec, const TubeResult& r);

// Time at which the piecewise-linear track (t, x) first reaches x (−1 if never).
double crossing_time(const std::vector<double>& t, const std::vector<double>& x, double x_target);

}  // namespace detfrac::gas

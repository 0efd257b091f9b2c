// stage.hpp — the gas stage of the pipeline (DESIGN.md "Data flow"): run the rigid-tube detonation the
// deck asks for, turn its wall-pressure record into the solid's load table, write its CSV files and its
// summary.json object.
// Conventions (the same as the cj_tz load, load/wall_pressure.hpp): the table holds the overpressure
// p − p0 at z = x − gas.driver_length, in solid time t = t_gas − t_arrival, where t_arrival is the gas
// time at which the front reaches z = 0 (interpolated on the front track).
// Files: gas_pressure.csv (the load table, `load.source = "table"` format), gas_history.csv (the notch
// station with the analytic CJ–Taylor–Zel'dovich curve of the model's CJ state, its origin at the fitted
// front track's virtual origin, a few µs before t = 0 because the ignition region starts the front ahead),
// gas_front.csv, gas_xt.csv (p on an x–t grid, for the picture), gas_profile.csv (p(x) when the plateau was
// measured).
#pragma once
#include <filesystem>
#include <iosfwd>
#include <nlohmann/json_fwd.hpp>

#include "detfrac/core/case.hpp"
#include "detfrac/gas/from_case.hpp"
#include "detfrac/load/wall_pressure.hpp"

namespace detfrac::gas {

struct GasOutcome {
  GasSetup setup;
  TubeResult result;
  TubeFigures figures;
  load::PressureTable table;  // overpressure, solid time
};

GasOutcome run_gas(const Case& c);
void write_gas_outputs(const GasOutcome& g, const std::filesystem::path& dir);
void add_gas_summary(const GasOutcome& g, nlohmann::ordered_json& summary);
// `detfrac check`: the gas model's derived figures, without running it.
void print_gas_derived(const Case& c, std::ostream& os);

}  // namespace detfrac::gas

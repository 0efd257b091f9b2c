// from_case.hpp — the deck's [gas] (and the tube geometry) → a TubeSpec (DESIGN.md gas/).
// The gas tube is gas.driver_length + tube.length long; the specimen occupies x ∈ [driver, driver + L]
// and its z = x − driver. Stations every gas.station_spacing over the specimen; the history station is
// the notch centre (mid-specimen without a notch).
//   with the solid (load.source = "gas"): the run stops time.end (+2 record intervals) after the front
//   passes z = 0, so the table covers the whole solid run;
//   gas-only (gas.only): until gas.end_time, or 1.2 x the plateau's arrival x_notch/c3 at the notch.
// In both the table's rows run from the front's arrival at z = 0 for time.end (the solid's window).
#pragma once
#include "detfrac/core/case.hpp"
#include "detfrac/gas/cj.hpp"
#include "detfrac/gas/tube.hpp"

namespace detfrac::gas {

struct GasSetup {
  Mixture mix;
  TubeSpec spec;
  double driver_m = 0, notch_x_m = 0;
  double arrhenius_k_1_s = 0;  // arrhenius only
};

GasSetup gas_setup(const Case& c);

}  // namespace detfrac::gas

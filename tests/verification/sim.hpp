// sim.hpp — a small in-process driver for verification tests: builds a case from --set overrides,
// steps the solid, and samples probes, without files. Heap-allocated and pinned because the solver
// keeps references to the set-up.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "detfrac/core/deck.hpp"
#include "detfrac/fracture/links.hpp"
#include "detfrac/load/wall_pressure.hpp"
#include "detfrac/run/pipeline.hpp"
#include "detfrac/solid/probes.hpp"
#include "detfrac/solid/solid.hpp"

namespace detfrac::test {

struct Sim {
  deck::Loaded deck;
  run::Setup setup;
  std::unique_ptr<load::WallPressure> load;
  std::unique_ptr<solid::Solid> solid;
  std::unique_ptr<solid::ProbeSet> probes;
  run::FractureModel fracture;               // when fracture.enabled
  fracture::LinkBreaker* breaker = nullptr;  // fracture.breaker
  PhaseTimers timers;
  double dt_crit = 0;

  Sim(const Sim&) = delete;
  Sim& operator=(const Sim&) = delete;
  explicit Sim(const std::vector<std::string>& sets) : deck(deck::load_text("", "test.toml", sets)) {
    setup = run::build_setup(deck.value, timers);
    load = load::make_wall_pressure(deck.value);
    solid = std::make_unique<solid::Solid>(deck.value, setup.tube, setup.neighbours, setup.shapes, *load);
    probes = std::make_unique<solid::ProbeSet>(deck.value, setup.tube.position_m, setup.cyl,
                                               setup.tube.volume_m3, setup.support);
    fracture = run::attach_fracture(deck.value, setup, *solid);
    breaker = fracture.breaker.get();
    dt_crit = solid->critical_time_step();
    solid->set_time_step(deck.value.time.safety * dt_crit, dt_crit);
  }
  const Case& c() const { return deck.value; }
  // Steps to time.end, calling `sample(t, probe values)` after every step.
  template <class F>
  void run(F&& sample) {
    sample(solid->time_s(), probes->values(*solid, *load));
    while (solid->time_s() < c().time.end_s - 1e-12) {
      solid->step(timers);
      sample(solid->time_s(), probes->values(*solid, *load));
    }
  }
};

// Mean frequency from the upward zero crossings of (signal − mean) after t_from, by linear interpolation.
inline double crossing_frequency(const std::vector<double>& t, const std::vector<double>& y, double t_from,
                                 double mean) {
  std::vector<double> up;
  for (std::size_t k = 1; k < t.size(); ++k) {
    if (t[k - 1] < t_from) continue;
    const double a = y[k - 1] - mean, b = y[k] - mean;
    if (a < 0 && b >= 0) up.push_back(t[k - 1] + (t[k] - t[k - 1]) * (-a) / (b - a));
  }
  if (up.size() < 2) return 0.0;
  return static_cast<double>(up.size() - 1) / (up.back() - up.front());
}

}  // namespace detfrac::test

// test_tube_plastic.cpp — the thermo-elasto-viscoplastic EFG tube above yield against an independent
// solution (issue 4). A free 40 mm Al 6061-T6 tube, upstream end held, downstream end pulled axially
// (boundary.downstream_velocity): away from the ends the wall is in uniaxial axial stress, so the axial
// Cauchy stress, plastic strain and temperature at mid-length must follow the 1D rate equations of
// methods.md §1.2 (tests/common/uniaxial_reference.hpp, RK4, not the model's code) driven by the strain
// history measured at that point. σ̄ of the probe is the axial Cauchy stress |τ|/J there.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "../common/uniaxial_reference.hpp"
#include "detfrac/material/from_case.hpp"
#include "sim.hpp"

using namespace detfrac;
using detfrac::test::Sim;

TEST(Plastic, PulledTubeFollowsUniaxialReference) {
  // 4 m/s over 40 mm: ε̇ = 100 1/s, so the elastic jump ρ c v ≈ 55 MPa is ramped over 40 µs (five axial
  // transits) and the wall yields quasi-statically; mid-length is six bending lengths √(Rh)/1.28 from the
  // held end, where Poisson contraction is restrained.
  Sim sim(
      {"tube.length=\"40 mm\"", "tube.ends=\"free\"", "notch.enabled=false", "particles.spacing=\"1.5 mm\"",
       "material.model=\"thermo_viscoplastic\"", "boundary.downstream_velocity=\"4 m/s\"",
       "boundary.ramp=\"40 us\"", "time.end=\"220 us\"",
       R"(probe=[{name="ez", z="20 mm", theta="90 deg", quantity="axial_strain"}, {name="s", z="20 mm", theta="90 deg", quantity="effective_stress"}, {name="ep", z="20 mm", theta="90 deg", quantity="plastic_strain"}, {name="T", z="20 mm", theta="90 deg", quantity="temperature"}])"});
  std::vector<double> t, ez, s, ep, T;
  sim.run([&](double time, const std::vector<double>& v) {
    t.push_back(time);
    ez.push_back(std::log1p(v[0]));
    s.push_back(v[1]);
    ep.push_back(v[2]);
    T.push_back(v[3]);
  });

  const detfrac::test::RefLaw ref{material::viscoplastic_params(sim.c())};
  detfrac::test::Uniax1D y;
  y.T = ref.p.reference_temperature_K;
  double worst_stress = 0, worst_ep = 0, worst_T = 0, peak_ep = 0;
  int compared = 0;
  for (std::size_t k = 1; k < t.size(); ++k) {
    const double h = t[k] - t[k - 1];
    const double rate = (ez[k] - ez[k - 1]) / h;
    detfrac::test::advance_1d(ref, y, rate, h, 0.5);
    if (ez[k] < 2.0 * ref.p.yield_stress_Pa / ref.p.E_Pa) continue;  // past the elastic transient
    const double sigma_ref = std::abs(y.tau) / std::exp(y.lnJ);
    worst_stress = std::max(worst_stress, std::abs(s[k] / sigma_ref - 1));
    worst_ep = std::max(worst_ep, std::abs(ep[k] - y.eqps) / y.eqps);
    worst_T = std::max(worst_T, std::abs((T[k] - y.T) / (y.T - ref.p.reference_temperature_K + 1e-30)));
    peak_ep = ep[k];
    ++compared;
  }
  ASSERT_GT(compared, 100) << "the wall never went past twice the yield strain";
  EXPECT_GT(peak_ep, 5e-3) << "too little plastic flow for the comparison to mean anything";
  EXPECT_LT(worst_stress, 0.01) << "axial stress vs the 1D reference";
  EXPECT_LT(worst_ep, 0.03) << "plastic strain vs the 1D reference";
  EXPECT_LT(worst_T, 0.03) << "temperature rise vs the 1D reference";
  EXPECT_LT(sim.solid->energies().balance_error(), 0.01);
  RecordProperty("stress_rel_error_max", std::to_string(worst_stress));
  RecordProperty("plastic_strain_rel_error_max", std::to_string(worst_ep));
  RecordProperty("temperature_rise_rel_error_max", std::to_string(worst_T));
  RecordProperty("peak_plastic_strain", std::to_string(peak_ep));
  std::printf("pulled tube: %d samples past 2 eps_y, peak ep %.4g, max rel err stress %.3g ep %.3g dT %.3g\n",
              compared, peak_ep, worst_stress, worst_ep, worst_T);
}

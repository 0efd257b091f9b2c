// coupled.hpp — the two-way gas load (load.venting = "coupled"; DESIGN.md "later: two-way coupled gas with
// venting"; docs/theory.md "Venting through the cracks"). The rigid-tube detonation of the gas stage is
// replayed to the moment its front reaches the specimen (solid t = 0) and then advanced beside the solid.
// Before each gas step the solid reports the open area of its wall per unit length along the specimen
// (fracture/openings.hpp); the gas loses mass through it by the orifice law (gas/vent.hpp), and the
// pressure drop travels up and down the tube as the expansion waves of the 1D gas. The wall carries the
// overpressure p − p0 of the live gas, read at the gas stations (gas.station_spacing) and interpolated
// linearly in z and in time between the last two gas steps; so with no opening it is the rigid-tube run
// itself, only sampled at every gas step instead of every gas.record_interval.
// Quasi-1D: the gas is uniform over the bore at each z, and it leaves at the local axial velocity.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "detfrac/core/state_archive.hpp"
#include "detfrac/gas/from_case.hpp"
#include "detfrac/gas/solver.hpp"
#include "detfrac/load/wall_pressure.hpp"

namespace detfrac::gas {

class CoupledGas final : public load::WallPressure {
 public:
  // `arrival_t_s`: the gas time at which the rigid run's front reached z = 0 (TubeResult::arrival_t_s).
  // The bins of the openings are the specimen's gas stations' spacing; the bore is π R_i².
  CoupledGas(const GasSetup& setup, double arrival_t_s, double specimen_length_m, double bore_radius_m,
             double discharge);
  double pressure_Pa(double z_m, double t_s) const override;
  std::string describe() const override;

  std::size_t bins() const { return nbins_; }
  double bin_m() const { return bin_m_; }
  // Advances the gas until its last step ends at or after solid time t_s. Before each gas step
  // `openings(area)` fills area[k], the open area per unit length (m²/m) over z ∈ [k, k+1)·bin_m().
  void advance_to(double t_s, const std::function<void(std::vector<double>&)>& openings);

  double vented_mass_kg() const { return solver_->vented_mass_kg_m2() * bore_m2_; }
  double gas_mass_kg() const { return solver_->mass_kg_m2() * bore_m2_; }
  double open_area_m2() const { return open_area_m2_; }  // of the last report
  double max_open_area_m2() const { return max_open_area_m2_; }
  long gas_steps() const { return solver_->steps(); }

  void save_state(StateArchive& a) const;  // under "coupled.*"
  void restore_state(const StateArchive& a);

 private:
  void sample(std::vector<double>& p_Pa) const;
  std::unique_ptr<Solver> solver_;
  double arrival_t_s_, p0_Pa_, bore_m2_, bin_m_, driver_m_, station_dz_m_;
  std::size_t nbins_;
  std::vector<double> station_x_m_;
  // Absolute pressure at the stations at the start and end of the last gas step (solid time).
  std::vector<double> p_prev_, p_cur_;
  double t_prev_s_ = 0, t_cur_s_ = 0;
  Vent vent_;
  double open_area_m2_ = 0, max_open_area_m2_ = 0;
  std::string scheme_;
};

}  // namespace detfrac::gas

// coupled.cpp — see coupled.hpp.
#include "detfrac/gas/coupled.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "detfrac/core/errors.hpp"

namespace detfrac::gas {

CoupledGas::CoupledGas(const GasSetup& setup, double arrival_t_s, double specimen_length_m,
                       double bore_radius_m, double discharge)
    : arrival_t_s_(arrival_t_s),
      p0_Pa_(setup.spec.p0_Pa),
      bore_m2_(std::numbers::pi * bore_radius_m * bore_radius_m),
      driver_m_(setup.driver_m),
      station_x_m_(setup.spec.station_x_m) {
  const auto& s = setup.spec;
  if (station_x_m_.size() < 2 || !(arrival_t_s >= 0))
    throw NumericalError("coupled gas: the rigid-tube run gave no stations or no arrival at the specimen");
  station_dz_m_ = station_x_m_[1] - station_x_m_[0];
  bin_m_ = station_dz_m_;
  nbins_ = static_cast<std::size_t>(std::max(1L, std::lround(specimen_length_m / bin_m_)));
  solver_ = make_solver(s.scheme, tube_problem(s));
  // The same steps as run_tube up to the arrival, the last one cut to land on it.
  while (solver_->time_s() < arrival_t_s_ * (1 - 1e-12))
    solver_->step(std::min(solver_->stable_dt(), arrival_t_s_ - solver_->time_s()));
  vent_.x0_m = driver_m_;
  vent_.dx_m = bin_m_;
  vent_.cross_section_m2 = bore_m2_;
  vent_.discharge = discharge;
  vent_.ambient_Pa = p0_Pa_;
  vent_.area_m2_per_m.assign(nbins_, 0.0);
  scheme_ = s.scheme == Scheme::finite_volume ? "finite_volume" : "particles";
  sample(p_cur_);
  p_prev_ = p_cur_;
  t_prev_s_ = t_cur_s_ = solver_->time_s() - arrival_t_s_;
}

void CoupledGas::sample(std::vector<double>& p) const {
  p.resize(station_x_m_.size());
  for (std::size_t k = 0; k < p.size(); ++k) p[k] = solver_->pressure_at(station_x_m_[k]);
}

void CoupledGas::advance_to(double t_s, const std::function<void(std::vector<double>&)>& openings) {
  while (t_cur_s_ < t_s) {
    openings(vent_.area_m2_per_m);
    double a = 0;
    for (double v : vent_.area_m2_per_m) a += v * bin_m_;
    open_area_m2_ = a;
    max_open_area_m2_ = std::max(max_open_area_m2_, a);
    solver_->set_vent(vent_);
    solver_->step(solver_->stable_dt());
    std::swap(p_prev_, p_cur_);
    sample(p_cur_);
    t_prev_s_ = t_cur_s_;
    t_cur_s_ = solver_->time_s() - arrival_t_s_;
  }
}

double CoupledGas::pressure_Pa(double z_m, double t_s) const {
  const double fz = std::clamp((z_m + driver_m_ - station_x_m_.front()) / station_dz_m_, 0.0,
                               static_cast<double>(station_x_m_.size() - 1));
  const auto k = std::min(static_cast<std::size_t>(fz), station_x_m_.size() - 2);
  const double az = fz - static_cast<double>(k);
  const double ft =
      t_cur_s_ > t_prev_s_ ? std::clamp((t_s - t_prev_s_) / (t_cur_s_ - t_prev_s_), 0.0, 1.0) : 1.0;
  auto at = [&](const std::vector<double>& p) { return (1 - az) * p[k] + az * p[k + 1]; };
  return (1 - ft) * at(p_prev_) + ft * at(p_cur_) - p0_Pa_;
}

std::string CoupledGas::describe() const {
  return fmt::format(
      "gas run ({}, overpressure) coupled to the wall: venting through the opened cracks, C_d = {:.3g}, bore "
      "{:.4g} m^2, {} bins of {:.3g} mm",
      scheme_, vent_.discharge, bore_m2_, nbins_, 1e3 * bin_m_);
}

void CoupledGas::save_state(StateArchive& a) const {
  solver_->save_state(a, "coupled.gas");
  a.put("coupled.p_prev", p_prev_);
  a.put("coupled.p_cur", p_cur_);
  a.put("coupled.scalars", std::vector<double>{t_prev_s_, t_cur_s_, open_area_m2_, max_open_area_m2_});
}

void CoupledGas::restore_state(const StateArchive& a) {
  solver_->restore_state(a, "coupled.gas");
  p_prev_ = a.get<double>("coupled.p_prev", 1, station_x_m_.size());
  p_cur_ = a.get<double>("coupled.p_cur", 1, station_x_m_.size());
  const auto& v = a.get<double>("coupled.scalars", 1, 4);
  t_prev_s_ = v[0];
  t_cur_s_ = v[1];
  open_area_m2_ = v[2];
  max_open_area_m2_ = v[3];
}

}  // namespace detfrac::gas

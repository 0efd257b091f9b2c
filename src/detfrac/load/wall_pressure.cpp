// wall_pressure.cpp — see wall_pressure.hpp.
#include "detfrac/load/wall_pressure.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "detfrac/core/errors.hpp"

namespace detfrac::load {

double CjTaylor::u_cj_m_s() const {
  // Mass, momentum and the CJ condition (U − u = c) with one γ give ρ1 U² = (γ+1) p_CJ − p1 and
  // u_CJ = (p_CJ − p1)/(ρ1 U).
  return (p_cj_Pa - p1_Pa) * U_m_s / ((gamma + 1) * p_cj_Pa - p1_Pa);
}
double CjTaylor::c_cj_m_s() const {
  return U_m_s - u_cj_m_s();
}
double CjTaylor::c3_m_s() const {
  return 0.5 * (gamma + 1) * c_cj_m_s() - 0.5 * (gamma - 1) * U_m_s;
}
double CjTaylor::p3_Pa() const {
  return p_cj_Pa * std::pow(c3_m_s() / c_cj_m_s(), 2 * gamma / (gamma - 1));
}

CjTaylor::State CjTaylor::state(double x_m, double t_s) const {
  const double c3 = c3_m_s(), p3 = p3_Pa();
  const double xi = x_m / t_s;
  if (xi <= c3) return {c3, 0.0, p3};
  // Fan (a simple wave: u − 2c/(γ−1) constant from the plateau, x/t = u + c):
  // c = c3 [1 − (γ−1)/(γ+1)(1 − ξ/c3)], u = 2/(γ+1)(ξ − c3), p = p3 (c/c3)^(2γ/(γ−1)).
  const double c = c3 * (1 - (gamma - 1) / (gamma + 1) * (1 - xi / c3));
  return {c, 2 / (gamma + 1) * (xi - c3), p3 * std::pow(c / c3, 2 * gamma / (gamma - 1))};
}

double CjTaylor::pressure_Pa(double x_m, double t_s) const {
  if (t_s <= 0 || x_m > U_m_s * t_s) return p1_Pa;
  return state(x_m, t_s).p_Pa;
}

namespace {

class NoPressure final : public WallPressure {
 public:
  double pressure_Pa(double, double) const override { return 0.0; }
  std::string describe() const override { return "none"; }
};

class StaticPressure final : public WallPressure {
 public:
  StaticPressure(double p, double ramp) : p_(p), ramp_(ramp) {}
  double pressure_Pa(double, double t) const override {
    return ramp_ > 0 ? p_ * std::min(1.0, t / ramp_) : p_;
  }
  std::string describe() const override { return fmt::format("static {:.4g} Pa, ramp {:.3g} s", p_, ramp_); }

 private:
  double p_, ramp_;
};

class StepPressure final : public WallPressure {
 public:
  StepPressure(double p, double U, double z0) : p_(p), U_(U), z0_(z0) {}
  double pressure_Pa(double z, double t) const override { return z <= z0_ + U_ * t ? p_ : 0.0; }
  std::string describe() const override {
    return fmt::format("step {:.4g} Pa at {:.1f} m/s from z = {:.4g} m", p_, U_, z0_);
  }

 private:
  double p_, U_, z0_;
};

// The tube's inside sees p − p1: the initial fill pressure acts on both sides before the front arrives
// (the outside is at ambient), so the structural load is the overpressure.
class CjTzPressure final : public WallPressure {
 public:
  CjTzPressure(CjTaylor cj, double ignition_distance) : cj_(cj), L_(ignition_distance) {}
  double pressure_Pa(double z, double t) const override {
    return cj_.pressure_Pa(L_ + z, t + L_ / cj_.U_m_s) - cj_.p1_Pa;
  }
  std::string describe() const override {
    return fmt::format(
        "cj_tz U = {:.1f} m/s, p_CJ = {:.4g} Pa, p3 = {:.4g} Pa, c3 = {:.1f} m/s, gamma = {:.4f}", cj_.U_m_s,
        cj_.p_cj_Pa, cj_.p3_Pa(), cj_.c3_m_s(), cj_.gamma);
  }

 private:
  CjTaylor cj_;
  double L_;
};

// CSV: header "z_m,<t0>,<t1>,..." then one row per station: z, p(z, t0), p(z, t1), ... (Pa).
class TablePressure final : public WallPressure {
 public:
  explicit TablePressure(PressureTable t)
      : file_(std::move(t.description)), z_(std::move(t.z_m)), t_(std::move(t.t_s)), p_(std::move(t.p_Pa)) {
    if (z_.size() < 2 || t_.size() < 2 || p_.size() != z_.size() * t_.size() ||
        !std::is_sorted(z_.begin(), z_.end()) || !std::is_sorted(t_.begin(), t_.end()))
      throw NumericalError(
          fmt::format("{}: the p(z, t) table needs at least 2 increasing stations and times", file_));
  }
  explicit TablePressure(const std::string& file) : file_(file) {
    std::ifstream in(file);
    if (!in) throw InputError(fmt::format("load.file: cannot read '{}'", file));
    std::string line;
    std::getline(in, line);
    std::stringstream hs(line);
    std::string cell;
    std::getline(hs, cell, ',');
    while (std::getline(hs, cell, ',')) t_.push_back(std::stod(cell));
    int lineno = 1;
    while (std::getline(in, line)) {
      ++lineno;
      if (line.empty()) continue;
      std::stringstream ls(line);
      std::getline(ls, cell, ',');
      z_.push_back(std::stod(cell));
      std::size_t k = 0;
      while (std::getline(ls, cell, ',')) {
        p_.push_back(std::stod(cell));
        ++k;
      }
      if (k != t_.size())
        throw InputError(fmt::format("load.file: {}:{}: {} pressures for {} times in the header", file,
                                     lineno, k, t_.size()));
    }
    if (z_.size() < 2 || t_.size() < 2 || !std::is_sorted(z_.begin(), z_.end()) ||
        !std::is_sorted(t_.begin(), t_.end()))
      throw InputError(
          fmt::format("load.file: '{}' needs at least 2 stations and 2 times, both increasing", file));
  }
  double pressure_Pa(double z, double t) const override {
    auto locate = [](const std::vector<double>& a, double v, std::size_t& i, double& f) {
      // Uniform axes (the gas run's table) are indexed directly; others by bisection.
      const double h = (a.back() - a.front()) / static_cast<double>(a.size() - 1);
      if (v > a.front() && v < a.back()) {
        const auto k = std::min(a.size() - 2, static_cast<std::size_t>((v - a.front()) / h));
        if (a[k] <= v && v <= a[k + 1]) {
          i = k;
          f = (v - a[k]) / (a[k + 1] - a[k]);
          return;
        }
      }
      if (v <= a.front()) {
        i = 0;
        f = 0;
        return;
      }
      if (v >= a.back()) {
        i = a.size() - 2;
        f = 1;
        return;
      }
      i = static_cast<std::size_t>(std::upper_bound(a.begin(), a.end(), v) - a.begin()) - 1;
      f = (v - a[i]) / (a[i + 1] - a[i]);
    };
    std::size_t iz, it;
    double fz, ft;
    locate(z_, z, iz, fz);
    locate(t_, t, it, ft);
    const std::size_t nt = t_.size();
    auto at = [&](std::size_t a, std::size_t b) { return p_[a * nt + b]; };
    return (1 - fz) * ((1 - ft) * at(iz, it) + ft * at(iz, it + 1)) +
           fz * ((1 - ft) * at(iz + 1, it) + ft * at(iz + 1, it + 1));
  }
  std::string describe() const override {
    return fmt::format("table {} ({} stations x {} times)", file_, z_.size(), t_.size());
  }

 private:
  std::string file_;
  std::vector<double> z_, t_, p_;
};

}  // namespace

std::unique_ptr<WallPressure> make_table_pressure(PressureTable table) {
  return std::make_unique<TablePressure>(std::move(table));
}

std::unique_ptr<WallPressure> make_wall_pressure(const Case& c, const PressureTable* gas) {
  switch (c.load.source) {
    case LoadSource::none:
      return std::make_unique<NoPressure>();
    case LoadSource::static_pressure:
      return std::make_unique<StaticPressure>(c.load.pressure_Pa, c.load.ramp_s);
    case LoadSource::step:
      return std::make_unique<StepPressure>(c.load.pressure_Pa, c.load.speed_m_s, c.load.front_z0_m);
    case LoadSource::cj_tz:
      return std::make_unique<CjTzPressure>(
          CjTaylor{c.load.cj_speed_m_s, c.load.cj_pressure_Pa, c.load.gamma, c.load.initial_pressure_Pa},
          c.load.ignition_distance_m);
    case LoadSource::table:
      return std::make_unique<TablePressure>(c.load.file);
    case LoadSource::gas:
      if (gas) return make_table_pressure(*gas);
      break;
  }
  throw std::logic_error("load.source = \"gas\": the gas run's p(z, t) table was not passed to the load");
}

}  // namespace detfrac::load

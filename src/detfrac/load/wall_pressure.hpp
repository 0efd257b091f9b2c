// wall_pressure.hpp — the WallPressure interface p(z, t) that loads the tube's inner surface, and
// its analytic and tabulated sources (DESIGN.md load/). z is measured from the tube's upstream end,
// t from the start of the solid run. The solid never knows which source produced p.
//
// Sources:
//   static  p(t) = p0 min(1, t/ramp)
//   step    p = p0 where z ≤ z0 + U t, else 0 (a pressure front moving downstream)
//   cj_tz   Chapman–Jouguet front followed by the Taylor–Zel'dovich expansion from a closed end
//           (reference_data.md §3; Wintenberger et al.). The ignition (closed) end lies
//           `ignition_distance` upstream of z = 0 and the front reaches z = 0 at t = 0, so a station at
//           distance x = ignition_distance + z from the closed end sees t_ign = t + ignition_distance/U.
//   table   CSV p(z, t) on a rectangular grid, bilinear in between (gas runs; load.file)
//   gas     the same bilinear table, in memory, from the rigid-tube gas run (gas/stage.hpp). It follows
//           the cj_tz conventions: the wall carries the overpressure p − p0, and solid time t = 0 is the
//           moment the gas front reaches the specimen's upstream end z = 0 (gas time t_gas = t + t_arrival,
//           z = x − gas.driver_length). The run writes the same table as gas_pressure.csv, so
//           `load.source = "table"` with that file reproduces the load.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "detfrac/core/case.hpp"

namespace detfrac::load {

class WallPressure {
 public:
  virtual ~WallPressure() = default;
  virtual double pressure_Pa(double z_m, double t_s) const = 0;
  virtual std::string describe() const = 0;
};

// One-γ CJ state and the Taylor–Zel'dovich wave behind it (reference_data.md §3).
struct CjTaylor {
  double U_m_s, p_cj_Pa, gamma, p1_Pa;
  double u_cj_m_s() const;  // particle speed behind the front, from the one-γ jump conditions
  double c_cj_m_s() const;  // sound speed behind the front, U − u_CJ (CJ condition)
  double c3_m_s() const;    // sound speed of the plateau
  double p3_Pa() const;     // plateau pressure
  // The wave behind the front, 0 <= x <= U t: the plateau (u = 0, c = c3) for x/t <= c3, the centred fan
  // up to the front (c = c_CJ, u = u_CJ there), isentropic from the CJ state.
  struct State {
    double c_m_s, u_m_s, p_Pa;
  };
  State state(double x_m, double t_s) const;
  // Pressure at distance x from the closed end, time t after ignition (p1 ahead of the front).
  double pressure_Pa(double x_m, double t_s) const;
};

// A rectangular p(z, t) table: p_Pa[k * t_s.size() + j] at station z_m[k], time t_s[j] (both increasing).
struct PressureTable {
  std::vector<double> z_m, t_s, p_Pa;
  std::string description;
};
std::unique_ptr<WallPressure> make_table_pressure(PressureTable table);

// `gas` (load.source = "gas") needs the table of the gas run; every other source ignores it.
std::unique_ptr<WallPressure> make_wall_pressure(const Case& c, const PressureTable* gas = nullptr);

}  // namespace detfrac::load

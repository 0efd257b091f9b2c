// solver.hpp — the two 1D discretisations of the reactive Euler equations in a rigid tube behind one
// interface (DESIGN.md gas/):
//   finite_volume  MUSCL-Hancock (Toro §14.4) on primitive variables with minmod-limited slopes and the
//                  HLLC flux; Eulerian, uniform cells; second order in smooth flow.
//   particles      Lagrangian Godunov particles: each particle is a fixed mass with momentum, total
//                  energy and reactant; neighbouring particles interact through the pairwise Riemann
//                  problem (HLLC star state), whose pressure p* pushes both and whose velocity u* moves the
//                  face between them. Linear reconstruction in the mass coordinate (minmod) and SSP-RK2
//                  in time give second order in smooth flow; there is no mass flux, so contacts stay sharp
//                  and Y needs no advection. docs/theory.md "Gas dynamics" says why this and not SPH.
// Both apply the reaction by Strang splitting S_R(Δt/2) H(Δt) S_R(Δt/2) (methods.md §3.3).
// Boundaries: wall (reflective, u = 0), transmissive (zero-gradient outflow), inflow (a fixed state).
// Venting (set_vent, gas/vent.hpp): after the reaction, each cell or particle loses gas sideways through the
// open area of the wall over its extent (first-order splitting; the vent's time scale, ≳ 10 µs, is far above
// the gas step, ~0.3 µs).
#pragma once
#include <cmath>
#include <functional>
#include <memory>
#include <vector>

#include "detfrac/core/state_archive.hpp"
#include "detfrac/gas/eos.hpp"
#include "detfrac/gas/reaction.hpp"

namespace detfrac::gas {

enum class Boundary { wall, transmissive, inflow };
struct BoundaryCondition {
  Boundary kind = Boundary::transmissive;
  Prim state{1, 0, 1, 1};  // for inflow
};

// The state just outside a boundary: mirrored (wall), copied (transmissive) or the fixed inflow state.
inline Prim outside_state(const BoundaryCondition& bc, const Prim& edge) {
  if (bc.kind == Boundary::wall) return {edge.rho, -edge.u, edge.p, edge.Y};
  return bc.kind == Boundary::inflow ? bc.state : edge;
}

// The minmod limiter of two one-sided differences (Toro §13.8): zero at extrema, else the smaller.
inline double minmod(double a, double b) {
  return a * b <= 0 ? 0.0 : (std::abs(a) < std::abs(b) ? a : b);
}

enum class Scheme { particles, finite_volume };

// Openings of the tube wall seen by the gas: area_m2_per_m[k] is the open area per unit length of tube in
// the bin [x0 + k dx, x0 + (k + 1) dx) (zero outside the bins). The 1D gas stands for a bore of
// cross_section_m2; the vented gas goes to ambient_Pa through C_d = discharge.
struct Vent {
  double x0_m = 0, dx_m = 1;
  std::vector<double> area_m2_per_m;
  double cross_section_m2 = 1, discharge = 1, ambient_Pa = 0;
  // Open area between x_lo and x_hi, m² (exact integral of the piecewise-constant bins).
  double area_m2(double x_lo, double x_hi) const;
};

struct Problem {
  Eos eos{1.4, 0};
  ReactionModel reaction;
  double x0_m = 0, x1_m = 1;
  int cells = 100;  // cells, or particles at the initial uniform spacing
  BoundaryCondition left, right;
  std::function<Prim(double x_m)> initial;  // sampled at cell / particle centres
  double cfl = 0.8;
};

class Solver {
 public:
  virtual ~Solver() = default;
  virtual double stable_dt() const = 0;
  virtual void step(double dt_s) = 0;  // one Strang-split step
  virtual std::size_t size() const = 0;
  virtual double x(std::size_t i) const = 0;  // cell or particle centre, increasing in i
  virtual Prim w(std::size_t i) const = 0;
  virtual double width(std::size_t i) const = 0;  // cell width or particle extent

  double time_s() const { return t_; }
  long steps() const { return steps_; }
  // Linear interpolation between centres (constant beyond the first and last).
  double pressure_at(double x_m) const;
  // Largest x with p ≥ p_threshold, interpolated between the centres on either side (x0 if none).
  double front_position(double p_threshold_Pa) const;

  // Venting: the openings apply from the next step on (an empty area list, the default, vents nothing).
  void set_vent(const Vent& v) { vent_ = v; }
  const Vent& vent() const { return vent_; }
  // Mass vented so far, per unit bore area (kg/m²; times Vent::cross_section_m2 for kg).
  double vented_mass_kg_m2() const { return vented_kg_m2_; }
  // Mass per unit bore area in the tube (kg/m²).
  virtual double mass_kg_m2() const = 0;

  // Checkpoint/restart: every array the next step reads, under `prefix` (the vent openings are not saved:
  // the coupling sets them again before each step).
  virtual void save_state(StateArchive& a, const std::string& prefix) const = 0;
  virtual void restore_state(const StateArchive& a, const std::string& prefix) = 0;

 protected:
  double t_ = 0;
  long steps_ = 0;
  Vent vent_;
  double vented_kg_m2_ = 0;
  void save_common(StateArchive& a, const std::string& prefix) const;
  void restore_common(const StateArchive& a, const std::string& prefix);
};

std::unique_ptr<Solver> make_solver(Scheme scheme, const Problem& problem);

}  // namespace detfrac::gas

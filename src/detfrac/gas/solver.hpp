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
#pragma once
#include <cmath>
#include <functional>
#include <memory>
#include <vector>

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

 protected:
  double t_ = 0;
  long steps_ = 0;
};

std::unique_ptr<Solver> make_solver(Scheme scheme, const Problem& problem);

}  // namespace detfrac::gas

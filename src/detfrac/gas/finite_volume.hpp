// finite_volume.hpp — MUSCL-Hancock + HLLC finite volume on a uniform grid (see solver.hpp).
// Per step (Toro §14.4): minmod slopes of (ρ, u, p, Y); boundary-extrapolated values advanced by half a
// step with the primitive quasi-linear equations; HLLC fluxes at the faces; conservative update. A cell
// whose half-step values lose positivity falls back to first order. Two ghost cells a side.
#pragma once
#include "detfrac/gas/solver.hpp"

namespace detfrac::gas {

class FiniteVolume final : public Solver {
 public:
  explicit FiniteVolume(const Problem& problem);
  double stable_dt() const override;
  void step(double dt_s) override;
  std::size_t size() const override { return U_.size(); }
  double x(std::size_t i) const override { return pb_.x0_m + (static_cast<double>(i) + 0.5) * dx_; }
  Prim w(std::size_t i) const override { return pb_.eos.to_prim(U_[i]); }
  double width(std::size_t) const override { return dx_; }
  double mass_kg_m2() const override;
  void save_state(StateArchive& a, const std::string& prefix) const override;
  void restore_state(const StateArchive& a, const std::string& prefix) override;

 private:
  void transport(double dt);
  void react(double dt);
  void vent(double dt);
  Problem pb_;
  double dx_;
  std::vector<Cons> U_;
  std::vector<Prim> W_, WL_, WR_;  // with ghosts
  std::vector<Cons> F_;            // face fluxes
};

}  // namespace detfrac::gas

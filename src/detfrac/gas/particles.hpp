// particles.hpp — Lagrangian Godunov particle method (see solver.hpp).
// Particle i has a fixed mass m_i (fixed but for what venting takes, gas/vent.hpp), momentum m_i u_i, total
// energy m_i E_i (chemical part included) and reactant m_i Y_i, and occupies [x_{i−½}, x_{i+½}]. Between
// neighbours i and i+1 the Riemann problem of their reconstructed states gives (p*, u*); then
//   dx_{i+½}/dt = u*_{i+½},  d(m u)_i/dt = p*_{i−½} − p*_{i+½},  d(m E)_i/dt = (p*u*)_{i−½} − (p*u*)_{i+½},
// which conserves mass, momentum and energy exactly and changes each particle's volume by exactly the
// work term's velocity (no p dV inconsistency). Reconstruction: minmod-limited linear in the mass
// coordinate; time: SSP-RK2 (Heun). Time step: the fastest wave of the adjacent Riemann fans relative to
// the particle crosses at most `cfl` of its extent.
#pragma once
#include "detfrac/gas/solver.hpp"

namespace detfrac::gas {

class Particles final : public Solver {
 public:
  explicit Particles(const Problem& problem);
  double stable_dt() const override;
  void step(double dt_s) override;
  std::size_t size() const override { return m_.size(); }
  double x(std::size_t i) const override { return 0.5 * (xf_[i] + xf_[i + 1]); }
  Prim w(std::size_t i) const override { return pb_.eos.to_prim(cons(i, xf_, mom_, E_)); }
  double width(std::size_t i) const override { return xf_[i + 1] - xf_[i]; }
  double mass_kg_m2() const override;
  void save_state(StateArchive& a, const std::string& prefix) const override;
  void restore_state(const StateArchive& a, const std::string& prefix) override;

 private:
  void vent(double dt);
  Cons cons(std::size_t i, const std::vector<double>& xf, const std::vector<double>& mom,
            const std::vector<double>& E) const;
  // Face pressures and velocities of the state (xf, mom, E); second order unless `first_order`.
  void faces(const std::vector<double>& xf, const std::vector<double>& mom, const std::vector<double>& E,
             bool first_order) const;
  void rates(const std::vector<double>& xf, const std::vector<double>& mom, const std::vector<double>& E);
  void react(double dt);
  Problem pb_;
  std::vector<double> m_, xf_, mom_, E_, mY_;  // per particle (xf_: faces, one more)
  // scratch
  mutable std::vector<Prim> W_;
  mutable std::vector<double> pstar_, ustar_, smax_;
  std::vector<double> dxf_, dmom_, dE_, xf1_, mom1_, E1_;
};

}  // namespace detfrac::gas

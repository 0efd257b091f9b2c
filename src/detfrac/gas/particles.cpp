// particles.cpp — see particles.hpp.
#include "detfrac/gas/particles.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "detfrac/core/errors.hpp"
#include "detfrac/gas/riemann.hpp"
#include "detfrac/gas/vent.hpp"

namespace detfrac::gas {

Particles::Particles(const Problem& problem) : pb_(problem) {
  const auto n = static_cast<std::size_t>(pb_.cells);
  const double dx = (pb_.x1_m - pb_.x0_m) / pb_.cells;
  m_.resize(n);
  xf_.resize(n + 1);
  mom_.resize(n);
  E_.resize(n);
  mY_.resize(n);
  for (std::size_t j = 0; j <= n; ++j) xf_[j] = pb_.x0_m + static_cast<double>(j) * dx;
  for (std::size_t i = 0; i < n; ++i) {
    const Prim w0 = pb_.initial(x(i));
    const Cons U = pb_.eos.to_cons(w0);
    m_[i] = U.rho * dx;
    mom_[i] = U.mom * dx;
    E_[i] = U.E * dx;
    mY_[i] = U.rhoY * dx;
  }
  W_.resize(n);
  pstar_.resize(n + 1);
  ustar_.resize(n + 1);
  smax_.resize(n + 1);
  dxf_.resize(n + 1);
  dmom_.resize(n);
  dE_.resize(n);
}

Cons Particles::cons(std::size_t i, const std::vector<double>& xf, const std::vector<double>& mom,
                     const std::vector<double>& E) const {
  const double V = xf[i + 1] - xf[i];
  return {m_[i] / V, mom[i] / V, E[i] / V, mY_[i] / V};
}

void Particles::faces(const std::vector<double>& xf, const std::vector<double>& mom,
                      const std::vector<double>& E, bool first_order) const {
  const std::size_t n = m_.size();
  const Eos& eos = pb_.eos;
  for (std::size_t i = 0; i < n; ++i) {
    const Cons U = cons(i, xf, mom, E);
    if (!(U.rho > 0) || !(xf[i + 1] > xf[i]))
      throw NumericalError(fmt::format(
          "gas (particles): particle {} at x = {:.6g} m has a non-positive extent at t = {:.6g} s (step {}); "
          "lower gas.cfl",
          i, 0.5 * (xf[i] + xf[i + 1]), t_, steps_));
    W_[i] = eos.to_prim(U);
    if (!(W_[i].p > 0))
      throw NumericalError(fmt::format(
          "gas (particles): non-positive pressure in particle {} at x = {:.6g} m, t = {:.6g} s (step {}); "
          "lower gas.cfl",
          i, 0.5 * (xf[i] + xf[i + 1]), t_, steps_));
  }
  const Prim wl = outside_state(pb_.left, W_[0]), wr = outside_state(pb_.right, W_[n - 1]);
  // Face values of particle i: W_i ∓ σ_i m_i/2, σ the limited slope per unit mass.
  auto face_values = [&](std::size_t i, Prim& lo, Prim& hi) {
    lo = hi = W_[i];
    if (first_order) return;
    const Prim& a = i == 0 ? wl : W_[i - 1];
    const Prim& c = i + 1 == n ? wr : W_[i + 1];
    const double ma = i == 0 ? m_[i] : m_[i - 1], mc = i + 1 == n ? m_[i] : m_[i + 1];
    const double dl = 0.5 * (ma + m_[i]), dr = 0.5 * (mc + m_[i]), h = 0.5 * m_[i];
    const Prim& b = W_[i];
    const double sr = minmod((b.rho - a.rho) / dl, (c.rho - b.rho) / dr);
    const double su = minmod((b.u - a.u) / dl, (c.u - b.u) / dr);
    const double sp = minmod((b.p - a.p) / dl, (c.p - b.p) / dr);
    lo = {b.rho - h * sr, b.u - h * su, b.p - h * sp, b.Y};
    hi = {b.rho + h * sr, b.u + h * su, b.p + h * sp, b.Y};
    if (lo.rho <= 0 || lo.p <= 0 || hi.rho <= 0 || hi.p <= 0) lo = hi = b;
  };
  Prim prev_lo, prev_hi, lo, hi;
  face_values(0, prev_lo, prev_hi);
  {  // left boundary face
    if (pb_.left.kind == Boundary::transmissive) {
      pstar_[0] = prev_lo.p;
      ustar_[0] = prev_lo.u;
      smax_[0] = eos.sound_speed(prev_lo);
    } else {
      const WaveFan f = hllc_fan(eos, outside_state(pb_.left, prev_lo), prev_lo);
      pstar_[0] = f.pstar;
      ustar_[0] = pb_.left.kind == Boundary::wall ? 0.0 : f.Sstar;
      smax_[0] = std::max(std::abs(f.SL - f.Sstar), std::abs(f.SR - f.Sstar));
    }
  }
  for (std::size_t j = 1; j < n; ++j) {
    face_values(j, lo, hi);
    const WaveFan f = hllc_fan(eos, prev_hi, lo);
    pstar_[j] = f.pstar;
    ustar_[j] = f.Sstar;
    smax_[j] = std::max(std::abs(f.SL - f.Sstar), std::abs(f.SR - f.Sstar));
    prev_lo = lo;
    prev_hi = hi;
  }
  {  // right boundary face
    if (pb_.right.kind == Boundary::transmissive) {
      pstar_[n] = prev_hi.p;
      ustar_[n] = prev_hi.u;
      smax_[n] = eos.sound_speed(prev_hi);
    } else {
      const WaveFan f = hllc_fan(eos, prev_hi, outside_state(pb_.right, prev_hi));
      pstar_[n] = f.pstar;
      ustar_[n] = pb_.right.kind == Boundary::wall ? 0.0 : f.Sstar;
      smax_[n] = std::max(std::abs(f.SL - f.Sstar), std::abs(f.SR - f.Sstar));
    }
  }
}

void Particles::rates(const std::vector<double>& xf, const std::vector<double>& mom,
                      const std::vector<double>& E) {
  faces(xf, mom, E, false);
  const std::size_t n = m_.size();
  for (std::size_t j = 0; j <= n; ++j) dxf_[j] = ustar_[j];
  for (std::size_t i = 0; i < n; ++i) {
    dmom_[i] = pstar_[i] - pstar_[i + 1];
    dE_[i] = pstar_[i] * ustar_[i] - pstar_[i + 1] * ustar_[i + 1];
  }
}

double Particles::stable_dt() const {
  faces(xf_, mom_, E_, true);
  double dt = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < m_.size(); ++i) {
    const double s = std::max({smax_[i], smax_[i + 1], pb_.eos.sound_speed(W_[i])});
    dt = std::min(dt, (xf_[i + 1] - xf_[i]) / s);
  }
  return pb_.cfl * dt;
}

void Particles::react(double dt) {
  if (pb_.reaction.kind == ReactionKind::none) return;
  for (std::size_t i = 0; i < m_.size(); ++i) {
    const double V = xf_[i + 1] - xf_[i];
    Cons U{m_[i] / V, mom_[i] / V, E_[i] / V, mY_[i] / V};
    pb_.reaction.react(pb_.eos, U, dt);
    mY_[i] = U.rhoY * V;  // constant volume: ρ, ρu, ρE unchanged
  }
}

void Particles::vent(double dt) {
  if (vent_.area_m2_per_m.empty()) return;
  const Eos& eos = pb_.eos;
  for (std::size_t i = 0; i < m_.size(); ++i) {
    const double area = vent_.area_m2(xf_[i], xf_[i + 1]);
    if (!(area > 0)) continue;
    const double V = xf_[i + 1] - xf_[i];
    const Prim w = eos.to_prim(cons(i, xf_, mom_, E_));
    const double s = vent_mass_ratio(eos.gamma, w.rho, w.p, area, vent_.cross_section_m2 * V, vent_.discharge,
                                     vent_.ambient_Pa, dt);
    if (s >= 1) continue;
    vented_kg_m2_ += (1 - s) * m_[i];
    // The particle keeps its faces: the gas left behind fills it at the lower density.
    const Cons U = eos.to_cons(vented(eos, w, s));
    m_[i] = U.rho * V;
    mom_[i] = U.mom * V;
    E_[i] = U.E * V;
    mY_[i] = U.rhoY * V;
  }
}

double Particles::mass_kg_m2() const {
  double m = 0;
  for (double mi : m_) m += mi;
  return m;
}

void Particles::save_state(StateArchive& a, const std::string& prefix) const {
  a.put(prefix + ".mass", m_);
  a.put(prefix + ".faces", xf_);
  a.put(prefix + ".momentum", mom_);
  a.put(prefix + ".energy", E_);
  a.put(prefix + ".reactant", mY_);
  save_common(a, prefix);
}

void Particles::restore_state(const StateArchive& a, const std::string& prefix) {
  const std::size_t n = m_.size();
  m_ = a.get<double>(prefix + ".mass", 1, n);
  xf_ = a.get<double>(prefix + ".faces", 1, n + 1);
  mom_ = a.get<double>(prefix + ".momentum", 1, n);
  E_ = a.get<double>(prefix + ".energy", 1, n);
  mY_ = a.get<double>(prefix + ".reactant", 1, n);
  restore_common(a, prefix);
}

void Particles::step(double dt) {
  react(0.5 * dt);
  const std::size_t n = m_.size();
  // SSP-RK2: S1 = S0 + dt L(S0); S = ½ S0 + ½ (S1 + dt L(S1)).
  rates(xf_, mom_, E_);
  xf1_.resize(n + 1);
  mom1_.resize(n);
  E1_.resize(n);
  for (std::size_t j = 0; j <= n; ++j) xf1_[j] = xf_[j] + dt * dxf_[j];
  for (std::size_t i = 0; i < n; ++i) {
    mom1_[i] = mom_[i] + dt * dmom_[i];
    E1_[i] = E_[i] + dt * dE_[i];
  }
  rates(xf1_, mom1_, E1_);
  for (std::size_t j = 0; j <= n; ++j) xf_[j] = 0.5 * (xf_[j] + xf1_[j] + dt * dxf_[j]);
  for (std::size_t i = 0; i < n; ++i) {
    mom_[i] = 0.5 * (mom_[i] + mom1_[i] + dt * dmom_[i]);
    E_[i] = 0.5 * (E_[i] + E1_[i] + dt * dE_[i]);
  }
  react(0.5 * dt);
  vent(dt);
  t_ += dt;
  ++steps_;
}

}  // namespace detfrac::gas

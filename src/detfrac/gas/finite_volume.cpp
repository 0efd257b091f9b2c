// finite_volume.cpp — see finite_volume.hpp.
#include "detfrac/gas/finite_volume.hpp"

#include <fmt/format.h>

#include <cmath>

#include "detfrac/core/errors.hpp"
#include "detfrac/gas/riemann.hpp"
#include "detfrac/gas/vent.hpp"

namespace detfrac::gas {

FiniteVolume::FiniteVolume(const Problem& problem) : pb_(problem) {
  const auto n = static_cast<std::size_t>(pb_.cells);
  dx_ = (pb_.x1_m - pb_.x0_m) / pb_.cells;
  U_.resize(n);
  for (std::size_t i = 0; i < n; ++i) U_[i] = pb_.eos.to_cons(pb_.initial(x(i)));
  W_.resize(n + 4);
  WL_.resize(n + 4);
  WR_.resize(n + 4);
  F_.resize(n + 1);
}

double FiniteVolume::stable_dt() const {
  double smax = 0;
  for (const auto& U : U_) {
    const Prim w = pb_.eos.to_prim(U);
    smax = std::max(smax, std::abs(w.u) + pb_.eos.sound_speed(w));
  }
  return pb_.cfl * dx_ / smax;
}

void FiniteVolume::react(double dt) {
  if (pb_.reaction.kind == ReactionKind::none) return;
  for (auto& U : U_) pb_.reaction.react(pb_.eos, U, dt);
}

void FiniteVolume::transport(double dt) {
  const std::size_t n = U_.size();
  const Eos& eos = pb_.eos;
  for (std::size_t i = 0; i < n; ++i) W_[i + 2] = eos.to_prim(U_[i]);
  W_[1] = outside_state(pb_.left, W_[2]);
  W_[0] = outside_state(pb_.left, W_[3]);
  W_[n + 2] = outside_state(pb_.right, W_[n + 1]);
  W_[n + 3] = outside_state(pb_.right, W_[n]);
  const double lam = dt / dx_;
  for (std::size_t i = 1; i <= n + 2; ++i) {
    const Prim& a = W_[i - 1];
    const Prim& b = W_[i];
    const Prim& c = W_[i + 1];
    Prim d{minmod(b.rho - a.rho, c.rho - b.rho), minmod(b.u - a.u, c.u - b.u), minmod(b.p - a.p, c.p - b.p),
           minmod(b.Y - a.Y, c.Y - b.Y)};
    const double cs2 = eos.gamma * b.p / b.rho;
    // Half-step evolution of both boundary values: dW = −½ (Δt/Δx) A(W) ΔW.
    const Prim dw{-0.5 * lam * (b.u * d.rho + b.rho * d.u), -0.5 * lam * (b.u * d.u + d.p / b.rho),
                  -0.5 * lam * (b.rho * cs2 * d.u + b.u * d.p), -0.5 * lam * b.u * d.Y};
    Prim l{b.rho - 0.5 * d.rho + dw.rho, b.u - 0.5 * d.u + dw.u, b.p - 0.5 * d.p + dw.p,
           b.Y - 0.5 * d.Y + dw.Y};
    Prim r{b.rho + 0.5 * d.rho + dw.rho, b.u + 0.5 * d.u + dw.u, b.p + 0.5 * d.p + dw.p,
           b.Y + 0.5 * d.Y + dw.Y};
    if (l.rho <= 0 || l.p <= 0 || r.rho <= 0 || r.p <= 0) l = r = b;  // first order where needed
    WL_[i] = l;
    WR_[i] = r;
  }
  for (std::size_t j = 0; j <= n; ++j) F_[j] = hllc_flux(eos, WR_[j + 1], WL_[j + 2]);
  for (std::size_t i = 0; i < n; ++i) {
    Cons& U = U_[i];
    U.rho -= lam * (F_[i + 1].rho - F_[i].rho);
    U.mom -= lam * (F_[i + 1].mom - F_[i].mom);
    U.E -= lam * (F_[i + 1].E - F_[i].E);
    U.rhoY -= lam * (F_[i + 1].rhoY - F_[i].rhoY);
    U.rhoY = std::clamp(U.rhoY, 0.0, U.rho);
    if (!(U.rho > 0) || !(eos.pressure_with(U, U.rhoY / U.rho) > 0))
      throw NumericalError(fmt::format(
          "gas (finite volume): non-positive density or pressure in cell {} at x = {:.6g} m, t = {:.6g} s "
          "(step {}); lower gas.cfl",
          i, x(i), t_, steps_));
  }
}

void FiniteVolume::vent(double dt) {
  if (vent_.area_m2_per_m.empty()) return;
  const Eos& eos = pb_.eos;
  const double A_bore = vent_.cross_section_m2;
  for (std::size_t i = 0; i < U_.size(); ++i) {
    const double xc = x(i);
    const double area = vent_.area_m2(xc - 0.5 * dx_, xc + 0.5 * dx_);
    if (!(area > 0)) continue;
    const Prim w = eos.to_prim(U_[i]);
    const double s =
        vent_mass_ratio(eos.gamma, w.rho, w.p, area, A_bore * dx_, vent_.discharge, vent_.ambient_Pa, dt);
    if (s >= 1) continue;
    vented_kg_m2_ += (1 - s) * w.rho * dx_;
    U_[i] = eos.to_cons(vented(eos, w, s));
  }
}

double FiniteVolume::mass_kg_m2() const {
  double m = 0;
  for (const auto& U : U_) m += U.rho * dx_;
  return m;
}

void FiniteVolume::save_state(StateArchive& a, const std::string& prefix) const {
  std::vector<double> flat;
  flat.reserve(4 * U_.size());
  for (const auto& U : U_) flat.insert(flat.end(), {U.rho, U.mom, U.E, U.rhoY});
  a.put(prefix + ".cons", std::move(flat), 4);
  save_common(a, prefix);
}

void FiniteVolume::restore_state(const StateArchive& a, const std::string& prefix) {
  const auto& flat = a.get<double>(prefix + ".cons", 4, U_.size());
  for (std::size_t i = 0; i < U_.size(); ++i)
    U_[i] = {flat[4 * i], flat[4 * i + 1], flat[4 * i + 2], flat[4 * i + 3]};
  restore_common(a, prefix);
}

void FiniteVolume::step(double dt) {
  react(0.5 * dt);
  transport(dt);
  react(0.5 * dt);
  vent(dt);
  t_ += dt;
  ++steps_;
}

}  // namespace detfrac::gas

// solid.cpp — see solid.hpp.
#include "detfrac/solid/solid.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <random>
#include <string_view>

#include "detfrac/core/errors.hpp"
#include "detfrac/fracture/strength.hpp"
#include "detfrac/material/from_case.hpp"

namespace detfrac::solid {

namespace {
// The link loops work on 4-vectors of doubles: a fixed-size Eigen array is two SSE2 registers in the
// generic build and one AVX register with -march=native, and the compiler keeps it in registers.
using A4 = Eigen::Array4d;
const A4 kStressColumns(0, 1, 1, 1);  // of a StressBlock row: P_J is subtracted, c r_J is not
}  // namespace

double Energies::balance_error() const {
  return std::abs(imbalance_J()) / std::max(scale_J, 1e-300);
}

Solid::Solid(const Case& c, const geometry::TubeParticles& tube, const meshfree::NeighbourList& nbrs,
             const meshfree::ShapeTable& shapes, const load::WallPressure& load)
    : case_(c),
      nbrs_(nbrs),
      shapes_(shapes),
      load_(load),
      law_(material::NeoHookean::from_young(c.material.youngs_modulus_Pa, c.material.poisson_ratio)) {
  const std::size_t n = tube.size();
  X_ = tube.position_m;
  x_ = X_;
  v_half_.assign(n, Eigen::Vector3d::Zero());
  f_int_.assign(n, Eigen::Vector3d::Zero());
  f_ext_.assign(n, Eigen::Vector3d::Zero());
  F_.assign(n, Eigen::Matrix3d::Identity());
  P_.assign(n, Eigen::Matrix3d::Zero());
  cR_.assign(n, Eigen::Vector3d::Zero());
  u_.assign(n, Eigen::Vector4d::Zero());
  M_.assign(n, StressBlock::Zero());
  volume_ = tube.volume_m3;
  refresh_hot_tables();
  mass_.resize(n);
  for (std::size_t i = 0; i < n; ++i) mass_[i] = c.material.density_kg_m3 * volume_[i];
  inner_ = tube.inner;
  inner_area_ = tube.inner_area_m2;
  inner_normal_ = tube.inner_normal;
  const double ds = std::sqrt(c.tube.mean_radius_m() * tube.lattice.dtheta_rad * tube.lattice.dz_m);
  stab_c_ = c.meshfree.stabilisation * c.material.youngs_modulus_Pa / (ds * ds);
  spacing_m_ = ds;
  {
    const double E = c.material.youngs_modulus_Pa, nu = c.material.poisson_ratio;
    dilatational_m_s_ = std::sqrt(E * (1 - nu) / ((1 + nu) * (1 - 2 * nu) * c.material.density_kg_m3));
  }
  h_r_m_ = tube.lattice.dr_m;
  {
    const auto n_cols =
        static_cast<std::size_t>(tube.lattice.n_theta) * static_cast<std::size_t>(tube.lattice.n_z);
    column_of_.resize(n);
    column_offset_.assign(n_cols + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
      column_of_[i] = tube.i_z[i] * tube.lattice.n_theta + tube.i_theta[i];
      ++column_offset_[static_cast<std::size_t>(column_of_[i]) + 1];
    }
    for (std::size_t k = 0; k < n_cols; ++k) column_offset_[k + 1] += column_offset_[k];
    column_member_.resize(n);
    std::vector<std::int32_t> fill(column_offset_.begin(), column_offset_.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      column_member_[static_cast<std::size_t>(fill[static_cast<std::size_t>(column_of_[i])]++)] =
          static_cast<std::int32_t>(i);
    column_screen_.assign(n_cols, 0);
  }
  h_theta_m_ = c.tube.mean_radius_m() * tube.lattice.dtheta_rad;
  h_z_m_ = tube.lattice.dz_m;

  if (c.material.model == MaterialModel::thermo_viscoplastic) {
    vp_.emplace(material::viscoplastic_params(c));
    vp_state_.assign(n, vp_->initial_state());
    F_committed_.assign(n, Eigen::Matrix3d::Identity());
    energy_.hyperelastic = false;
  }
  wall_filter_ = vp_.has_value() && c.meshfree.through_wall_filter;
  if (wall_filter_) {
    column_split_.assign(column_offset_.size() - 1, 0);
    dF_trace_.assign(n, 0.0);
    column_ends_.assign(column_offset_.size() - 1, {-1, -1});
    for (std::size_t k = 0; k + 1 < column_offset_.size(); ++k) {
      if (column_offset_[k + 1] - column_offset_[k] != 3) continue;
      auto radius_m = [&](std::int32_t i) {
        const auto& X = X_[static_cast<std::size_t>(i)];
        return std::hypot(X.x(), X.y());
      };
      const auto* first = column_member_.data() + column_offset_[k];
      const auto [lo, hi] = std::minmax_element(
          first, first + 3, [&](std::int32_t a, std::int32_t b) { return radius_m(a) < radius_m(b); });
      column_ends_[k] = {*lo, *hi};
    }
  }

  fixed_.assign(n, 0);
  const bool pull = c.boundary.downstream_velocity_m_s != 0.0;
  // A pulled free tube is held axially only at its upstream end (a sliding grip, like the pulled end):
  // holding it radially too restrains the Poisson contraction there, and the clamp's bending boundary
  // layer raises the surface axial stress by ~ν√(3/(1−ν²)) ≈ 60 %, which is not the uniaxial test.
  // A pinned end ring is held radially and circumferentially only: its axial freedom lets the section
  // turn (u_z varying as cos theta), so the end carries no beam moment.
  const bool pinned = c.tube.ends == TubeEnds::pinned || c.tube.ends == TubeEnds::spring;
  if (c.tube.ends == TubeEnds::clamped || (pinned && pull))
    for (auto i : tube.upstream_end) fixed_[static_cast<std::size_t>(i)] = 1;
  else if (pinned)
    for (auto i : tube.upstream_end) fixed_[static_cast<std::size_t>(i)] = 4;
  else if (pull)
    for (auto i : tube.upstream_end) fixed_[static_cast<std::size_t>(i)] = 3;
  if (c.tube.ends == TubeEnds::clamped)
    for (auto i : tube.downstream_end) fixed_[static_cast<std::size_t>(i)] = 1;
  else if (pinned)
    for (auto i : tube.downstream_end) fixed_[static_cast<std::size_t>(i)] = 4;
  if (pull)
    for (auto i : tube.downstream_end) fixed_[static_cast<std::size_t>(i)] = 2;
  for (std::size_t i = 0; i < n; ++i)
    if (fixed_[i]) fixed_list_.push_back(static_cast<std::int32_t>(i));
  wall_lambda_ = c.time.through_wall_inertia - 1;
  if (wall_lambda_ > 0) {
    column_coupled_.assign(column_offset_.size() - 1, 0);
    for (std::size_t k = 0; k + 1 < column_offset_.size(); ++k) couple_column(k);
    acc_.assign(n, Eigen::Vector3d::Zero());
  }
  if (c.tube.ends == TubeEnds::spring) {
    std::vector<std::uint8_t> is_inner(n, 0);
    for (auto i : inner_) is_inner[static_cast<std::size_t>(i)] = 1;
    end_stiffness_N_m_per_rad_ = c.tube.end_rotational_stiffness_N_m_per_rad;
    for (const auto* ring : {&tube.upstream_end, &tube.downstream_end}) {
      // The section's turn is the volume-weighted least-squares slope (a, b) of u_z = c + a x̃ + b ỹ over
      // the ring, x̃ centred on the ring's centroid: (a, b) = G⁻¹ Σ w_i p_i u_z,i with p_i = (x̃_i, ỹ_i) and
      // G = Σ w p pᵀ, so g_i = G⁻¹ w_i p_i. Σ g_i = 0 and Σ g_i p_iᵀ = 1: the spring's forces
      // −K ψ·g_i have no resultant and their moment is exactly −K ψ.
      EndSpring e;
      Eigen::Vector2d centre = Eigen::Vector2d::Zero();
      double w_sum = 0;
      for (auto i : *ring) {
        const auto k = static_cast<std::size_t>(i);
        centre += volume_[k] * X_[k].head<2>();
        w_sum += volume_[k];
      }
      centre /= w_sum;
      Eigen::Matrix2d G = Eigen::Matrix2d::Zero();
      for (auto i : *ring) {
        const auto k = static_cast<std::size_t>(i);
        const Eigen::Vector2d p = X_[k].head<2>() - centre;
        G += volume_[k] * p * p.transpose();
      }
      const Eigen::Matrix2d G_inv = G.inverse();
      for (auto i : *ring) {
        const auto k = static_cast<std::size_t>(i);
        e.particle.push_back(i);
        e.g.push_back(G_inv * (volume_[k] * (X_[k].head<2>() - centre)));
        e.inner.push_back(is_inner[k]);
      }
      end_springs_.push_back(std::move(e));
    }
  }

  if (c.initial.radial_velocity_m_s != 0.0) {
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d er(X_[i].x(), X_[i].y(), 0.0);
      v_half_[i] = c.initial.radial_velocity_m_s * er.normalized();
    }
    apply_constraints(v_half_, 0.0);
  }
  save_good_state();
}

void Solid::refresh_hot_tables() {
  const std::size_t n = X_.size();
  const auto& off = nbrs_.offset;
  const auto& idx = nbrs_.index;
  kin_.resize(shapes_.N.size());
  frc_.resize(shapes_.N.size());
  b_.assign(n, Eigen::Vector3d::Zero());
#pragma omp parallel for schedule(static)
  for (std::size_t j = 0; j < n; ++j) {
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    for (auto k = off[j]; k < off[j + 1]; ++k) {
      const auto uk = static_cast<std::size_t>(k);
      const double VI = volume_[static_cast<std::size_t>(idx[uk])];
      kin_[uk] << static_cast<float>(shapes_.N[uk]), shapes_.dN[uk].cast<float>();
      frc_[uk] << static_cast<float>(VI * shapes_.N_t[uk]), (VI * shapes_.dN_t[uk]).cast<float>();
      b.noalias() += VI * shapes_.dN_t[uk];
    }
    b_[j] = b;
  }
}

double Solid::mass_kg() const {
  double m = 0;
  for (double v : mass_) m += v;
  return m - added_mass_kg_;
}

Eigen::Matrix3d Solid::cauchy_stress(std::size_t i) const {
  const double J = F_[i].determinant();
  return P_[i] * F_[i].transpose() / J;
}

Eigen::Matrix3d Solid::criterion_stress(std::size_t i) const {
  if (case_.fracture.stress == FractureStress::particle) return cauchy_stress(i);
  // The membrane stress of the wall at i's site: the volume average over the column through the thickness.
  // A bulging flap bends; its bending stress is equal and opposite on the two faces and averages out, while
  // the hoop and axial membrane stress that drives a through-crack in a thin wall (and the whole stress of
  // the notch ligament, a column of one particle) is kept. A member cut off from i (broken link, or cut
  // loose) belongs to another piece of wall and is left out.
  const auto col = static_cast<std::size_t>(column_of_[i]);
  const auto& off = nbrs_.offset;
  const auto& idx = nbrs_.index;
  Eigen::Matrix3d sum = volume_[i] * cauchy_stress(i);
  double vol = volume_[i];
  for (auto m = column_offset_[col]; m < column_offset_[col + 1]; ++m) {
    const auto j = static_cast<std::size_t>(column_member_[static_cast<std::size_t>(m)]);
    if (j == i || (screen_[j] == 2)) continue;
    bool linked = false;
    for (auto k = off[i]; k < off[i + 1]; ++k)
      if (static_cast<std::size_t>(idx[static_cast<std::size_t>(k)]) == j) {
        linked = breaker_->alive()[static_cast<std::size_t>(k)] != 0;
        break;
      }
    if (!linked) continue;
    sum += volume_[j] * cauchy_stress(j);
    vol += volume_[j];
  }
  return sum / vol;
}

double Solid::effective_stress_Pa(std::size_t i) const {
  const Eigen::Matrix3d sig = cauchy_stress(i);
  const Eigen::Matrix3d dev = sig - sig.trace() / 3.0 * Eigen::Matrix3d::Identity();
  return std::sqrt(1.5 * dev.cwiseProduct(dev).sum());
}

void Solid::hold(const std::vector<std::int32_t>& particles) {
  for (auto i : particles) {
    const auto k = static_cast<std::size_t>(i);
    if (!fixed_[k]) fixed_list_.push_back(i);
    fixed_[k] = 1;
    v_half_[k].setZero();
  }
  if (wall_lambda_ > 0)
    for (auto i : particles) couple_column(static_cast<std::size_t>(column_of_[static_cast<std::size_t>(i)]));
}

void Solid::couple_column(std::size_t k) {
  // Per Cartesian component M_c is the same matrix, so a column whose members are all held alike has each
  // component either prescribed for all of them or free for all: blending, then constraining, is then the
  // exact constrained update. A column of mixed constraints stays lumped.
  const auto b = static_cast<std::size_t>(column_offset_[k]),
             e = static_cast<std::size_t>(column_offset_[k + 1]);
  bool uniform = true;
  for (std::size_t q = b + 1; q < e; ++q)
    uniform = uniform && fixed_[static_cast<std::size_t>(column_member_[q])] ==
                             fixed_[static_cast<std::size_t>(column_member_[b])];
  column_coupled_[k] = uniform && e - b > 1;
}

void Solid::set_positions(const std::vector<Eigen::Vector3d>& x) {
  x_ = x;
  compute_forces(x_, t_, f_int_, f_ext_, nullptr, vp_ ? Mode::refresh : Mode::advance);
  forces_current_ = true;
}

void Solid::set_velocity(const std::vector<Eigen::Vector3d>& v) {
  v_half_ = v;
  apply_constraints(v_half_, t_);
}

double Solid::pulled_end_velocity(double t) const {
  const double V = case_.boundary.downstream_velocity_m_s, ramp = case_.boundary.ramp_s;
  return ramp > 0 ? V * std::min(1.0, t / ramp) : V;
}

void Solid::constrain(std::size_t i, Eigen::Vector3d& v, double vz) const {
  if (fixed_[i] == 1) {
    v.setZero();
  } else if (fixed_[i] == 2) {
    // Pulled end: axial velocity prescribed; held radially and circumferentially unless the ends are free.
    if (case_.tube.ends != TubeEnds::free) v.head<2>().setZero();
    v.z() = vz;
  } else if (fixed_[i] == 3) {
    v.z() = 0.0;
  } else if (fixed_[i] == 4) {
    v.head<2>().setZero();
  }
}

void Solid::apply_constraints(std::vector<Eigen::Vector3d>& v, double t) const {
  const double vz = pulled_end_velocity(t);
  for (auto i : fixed_list_) constrain(static_cast<std::size_t>(i), v[static_cast<std::size_t>(i)], vz);
}

void Solid::row_kinematics(std::size_t i, Eigen::Matrix3d& F, Eigen::Vector3d& r) const {
  // Row I of G = Σ_J (u_J − u_I) ⊗ (N_J, ∇N_J)(X_I), one 4-wide vector per displacement component, so
  // that each link is a few packed operations: G_r += (u_J − u_I)_r (N, ∇N). Local restrict pointers
  // keep the accumulators in registers (through the references the compiler had to assume aliasing).
  const auto b = static_cast<std::size_t>(nbrs_.offset[i]), e = static_cast<std::size_t>(nbrs_.offset[i + 1]);
  const std::int32_t* __restrict idx = nbrs_.index.data();
  const Eigen::Vector4f* __restrict kin = kin_.data();
  const Eigen::Vector4d* __restrict u = u_.data();
  const A4 ui = u[i].array();
  A4 gx = A4::Zero(), gy = A4::Zero(), gz = A4::Zero();
#pragma GCC unroll 2
  for (std::size_t k = b; k < e; ++k) {
    const A4 a = kin[k].cast<double>().array();
    const A4 du = u[static_cast<std::size_t>(idx[k])].array() - ui;
    gx += du[0] * a;
    gy += du[1] * a;
    gz += du[2] * a;
  }
  r << -gx[0], -gy[0], -gz[0];  // u_I − Σ N_J u_J = −Σ N_J (u_J − u_I)
  F << 1 + gx[1], gx[2], gx[3], gy[1], 1 + gy[2], gy[3], gz[1], gz[2], 1 + gz[3];
}

void Solid::compute_forces(const std::vector<Eigen::Vector3d>& x, double t,
                           std::vector<Eigen::Vector3d>& f_int, std::vector<Eigen::Vector3d>& f_ext,
                           PhaseTimers* timers, Mode mode) {
  const std::size_t n = x.size();
  const auto& off = nbrs_.offset;
  const auto& idx = nbrs_.index;
  std::int64_t bad = -1, eroded_now = 0, limited_now = 0;
  double energy = 0, eroded_J = 0, stress_work = 0;
  {
    std::optional<PhaseTimers::Scope> s;
    if (timers) s.emplace(*timers, "kinematics+material");
#pragma omp parallel
    {
#pragma omp for schedule(static)
      for (std::size_t i = 0; i < n; ++i) u_[i] << x[i] - X_[i], 0.0;
#pragma omp for schedule(static) reduction(+ : energy, eroded_now, eroded_J, stress_work, limited_now)
      for (std::size_t i = 0; i < n; ++i) {
        Eigen::Matrix3d F;
        Eigen::Vector3d r;
        row_kinematics(i, F, r);
        const bool corrected = !corrected_.empty() && corrected_[i];
        if (corrected) {
          F = F * Fc_[i];
          r += rc_[i];
        }
        const Eigen::Matrix3d F_old = F_[i];
        F_[i] = F;
        Eigen::Matrix3d P;
        bool ok = true;
        double psi = 0;
        bool limited = false;  // material.mean_stress_limit held this particle's mean stress
        const bool gone = !eroded_.empty() && eroded_[i];  // failed material: no stress, no update
        if (gone) {
          P.setZero();
        } else if (!vp_ || mode == Mode::elastic_probe) {
          ok = law_.first_piola(F, P);
          if (ok) psi = law_.energy_density(F);
        } else if (mode == Mode::advance) {
          // A cracked particle may be a flap or fragment under wild strain increments, where the bisection
          // ran to its 4096 sub-steps in every step (one such particle slowed a Chao run 40-fold); its
          // update is capped at 64 sub-steps.
          const int levels = breaker_ && breaker_->damage(i) > 0 ? kDamagedSubstepLevels : -1;
          material::Viscoplastic::UpdateInfo info;
          ok = vp_->update(F_committed_[i], F, dt_, vp_state_[i], P, &info, levels) ==
               material::Viscoplastic::Status::ok;
          if (ok) F_committed_[i] = F;
          limited = ok && info.mean_stress_limited;
          if (wall_filter_ && ok) dF_trace_[i] = 3.0 - F.inverse().cwiseProduct(F_old.transpose()).sum();
        } else {
          ok = F.determinant() > 0;
          if (ok) P = vp_state_[i].tau * F.inverse().transpose();
        }
        if (!eroded_.empty() && mode == Mode::advance && !gone && ok && erodes(i, F)) {
          eroded_[i] = 1;  // a fragment from now on
          screen_[i] = 2;
          ++eroded_now;
          // Its stored energy leaves the body: released, like broken links'. A fragment already waiting to be
          // cut loose (screen 2) carried none: its energy was released when it was screened, and its ψ(F)
          // here, at a kinematic F its neighbours no longer describe, was never in the stored energy (booking
          // it gave an elastic tube in fragments 519 J of fracture energy from 36 J of load work).
          if (screen_[i] != 2) eroded_J += volume_[i] * psi;
          P.setZero();
          psi = 0;
        } else if (breaker_ && screen_[i] == 2) {
          P.setZero();  // a fragment waiting to be cut loose (handle_fracture)
          psi = 0;
          ok = true;
        } else if (!ok && breaker_ && breaker_->damage(i) > 0) {
          // A cracked particle whose remaining neighbours have turned it inside out is a fragment, not a
          // blow-up: it carries no stress from now on and loses its last links (handle_fracture).
          P.setZero();
          screen_[i] = 2;
          ok = true;
        }
        if (!ok) {
#pragma omp critical
          bad = static_cast<std::int64_t>(i);
          P.setZero();
        }
        // Counted only where the limited stress is the one the particle carries (not eroded or screened).
        if (limited && !(P.array() == 0.0).all()) ++limited_now;
        const Eigen::Vector3d cR = stab_c_ * r;
        if (mode == Mode::advance) {
          // Trapezoidal Σ V P : dF over the step, with the stabilisation energy's change (½ c |r|²: its
          // force is linear in r, so the trapezoid is exact).
          const double stab = stab_c_ > 0 ? (cR.squaredNorm() - cR_[i].squaredNorm()) / (2 * stab_c_) : 0.0;
          stress_work += volume_[i] * (0.5 * (P_[i] + P).cwiseProduct(F - F_old).sum() + stab);
        }
        P_[i] = P;
        cR_[i] = cR;
        M_[i] << -cR, (conjugate_corrected_ && corrected ? Eigen::Matrix3d(P * Fc_[i].transpose()) : P);
        if (screen_Pa_ >= 0 && screen_[i] != 2) {
          // Gershgorin on the Kirchhoff stress τ = P Fᵀ = J σ (symmetric: six dot products): τ1 ≤
          // max_r (τ_rr + Σ_c≠r |τ_rc|), compared with J σ_threshold; ~35 flops instead of an eigen-solve.
          screen_[i] = breaker_->cracked(i) ? 0 : screen_of(P, F);
        }
        energy += volume_[i] * (psi + 0.5 * stab_c_ * r.squaredNorm());
      }
    }
  }
  if (wall_filter_ && mode == Mode::advance && bad < 0) {
    std::optional<PhaseTimers::Scope> s;
    if (timers) s.emplace(*timers, "kinematics+material");
    stress_work += filter_through_wall_mode(x);
  }
  strain_energy_ = energy;
  stress_work_step_J_ = stress_work;
  eroded_count_ += eroded_now;
  if (mode == Mode::advance) {
    mean_stress_limited_ = limited_now;
    mean_stress_limited_max_ = std::max(mean_stress_limited_max_, limited_now);
  }
  eroded_J_ = eroded_J;
  if (bad >= 0) {
    const auto i = static_cast<std::size_t>(bad);
    throw NumericalError(
        fmt::format("material point {} at X = ({:.4g}, {:.4g}, {:.4g}) m failed (det F = {:.3g}{}) at t = "
                    "{:.6g} s, step {}",
                    i, X_[i].x(), X_[i].y(), X_[i].z(), F_[i].determinant(),
                    vp_ ? ", or a non-finite viscoplastic update" : "", t, steps_));
  }
  {
    std::optional<PhaseTimers::Scope> s;
    if (timers) s.emplace(*timers, "forces");
      // Gather: f_J = Σ_{I ∈ nbr(J)} (V_I P_I ∇N_J(X_I) − V_I c N_J(X_I) r_I) + V_J c r_J, with P_J taken out
      // of the sum (see solid.hpp) so that float weights round only the stress differences.
#pragma omp parallel for schedule(static)
    for (std::size_t j = 0; j < n; ++j) {
      // Row r of the 3×4 block M_I = (−c r_I | P_I) against w = (V_I N_J, V_I ∇N_J)(X_I): one packed
      // multiply–add per row and link, P_J subtracted from the stress columns only.
      const auto b = static_cast<std::size_t>(off[j]), e = static_cast<std::size_t>(off[j + 1]);
      const std::int32_t* __restrict ix = idx.data();
      const Eigen::Vector4f* __restrict frc = frc_.data();
      const StressBlock* __restrict M = M_.data();
      const A4 p0 = M[j].row(0).transpose().array() * kStressColumns,
               p1 = M[j].row(1).transpose().array() * kStressColumns,
               p2 = M[j].row(2).transpose().array() * kStressColumns;
      A4 a0 = A4::Zero(), a1 = A4::Zero(), a2 = A4::Zero();
#pragma GCC unroll 2
      for (std::size_t k = b; k < e; ++k) {
        const A4 w = frc[k].cast<double>().array();
        const StressBlock& m = M[static_cast<std::size_t>(ix[k])];
        a0 += (m.row(0).transpose().array() - p0) * w;
        a1 += (m.row(1).transpose().array() - p1) * w;
        a2 += (m.row(2).transpose().array() - p2) * w;
      }
      const Eigen::Vector3d sum((a0[0] + a0[1]) + (a0[2] + a0[3]), (a1[0] + a1[1]) + (a1[2] + a1[3]),
                                (a2[0] + a2[1]) + (a2[2] + a2[3]));
      if (conjugate_corrected_) {
        const Eigen::Matrix3d Pg = M_[j].rightCols<3>();  // the gathered stress (P Fcᵀ on a corrected row)
        f_int[j] = Pg * b_[j] + volume_[j] * cR_[j] + sum;
      } else {
        f_int[j] = P_[j] * b_[j] + volume_[j] * cR_[j] + sum;
      }
    }
  }
  {
    std::optional<PhaseTimers::Scope> s;
    if (timers) s.emplace(*timers, "load");
    const std::size_t m = inner_.size();
    if (breaker_) {  // taken always, so the breaker's log stays short without venting too
      const auto separations = breaker_->take_separations();
      if (!vent_time_s_.empty())
        for (const auto& [begin, end] : separations) vent_from(begin, end);
    }
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < m; ++k) {
      const auto i = static_cast<std::size_t>(inner_[k]);
      const double p =
          detached(i) ? 0.0
                      : load_.pressure_Pa(x[i].z(), t) * vent_factor(k, t) * flap_release_factor(x[i], i);
      if (p == 0.0) {
        f_ext[i].setZero();
        continue;
      }
      const Eigen::Matrix3d& F = F_[i];
      const double J = F.determinant();
      // Nanson: n da = J F^-T N dA; traction −p n.
      f_ext[i] = -p * J * (F.inverse().transpose() * inner_normal_[k]) * inner_area_[k];
    }
    // The end springs: U = ½ K |ψ|², ψ = Σ g_i u_z,i, so f_z,i = −K ψ·g_i. An inner particle's f_ext was
    // just rewritten by the pressure; the others hold last call's spring force and start from zero.
    for (const auto& e : end_springs_) {
      Eigen::Vector2d psi = Eigen::Vector2d::Zero();
      for (std::size_t m = 0; m < e.particle.size(); ++m) {
        const auto i = static_cast<std::size_t>(e.particle[m]);
        psi += e.g[m] * (x[i].z() - X_[i].z());
      }
      for (std::size_t m = 0; m < e.particle.size(); ++m) {
        const auto i = static_cast<std::size_t>(e.particle[m]);
        if (!e.inner[m]) f_ext[i].setZero();
        f_ext[i].z() -= end_stiffness_N_m_per_rad_ * psi.dot(e.g[m]);
      }
    }
  }
}

double Solid::flap_release_factor(const Eigen::Vector3d& x_m, std::size_t i) const {
  const double release_m = case_.load.flap_release_distance_m;
  if (!(release_m > 0)) return 1.0;
  const double out_m = outward_displacement_m(x_m, i);
  // Full pressure to half the distance, so that the bulge of the intact wall near the notch (a few mm at
  // most) keeps its whole load and only wall that has left the bore loses it.
  return std::clamp(2.0 * (release_m - out_m) / release_m, 0.0, 1.0);
}

double Solid::vent_factor(std::size_t inner_k, double t_s) const {
  if (vent_time_s_.empty() || !(t_s > vent_time_s_[inner_k])) return 1.0;
  return std::exp(-(t_s - vent_time_s_[inner_k]) / case_.load.venting_time_s);
}

std::uint8_t Solid::screen_of(const Eigen::Matrix3d& P, const Eigen::Matrix3d& F) const {
  // Gershgorin on the Kirchhoff stress τ = P Fᵀ = J σ (symmetric: six dot products): τ1 ≤ max_r (τ_rr +
  // Σ_c≠r |τ_rc|), compared with J σ_threshold; ~35 flops instead of an eigen-solve.
  const double t00 = P.row(0).dot(F.row(0)), t11 = P.row(1).dot(F.row(1)), t22 = P.row(2).dot(F.row(2));
  const double t01 = std::abs(P.row(0).dot(F.row(1))), t02 = std::abs(P.row(0).dot(F.row(2))),
               t12 = std::abs(P.row(1).dot(F.row(2)));
  const double bound = std::max({t00 + t01 + t02, t11 + t01 + t12, t22 + t02 + t12});
  return bound >= screen_Pa_ * F.determinant() ? 1 : 0;
}

double Solid::filter_through_wall_mode(const std::vector<Eigen::Vector3d>& x) {
  // Three layers carry three mean stresses per column; compatible motions give them only a constant and a
  // linear part through the wall (their divergence is linear there for every field the MLS functions
  // reproduce), so the rest, d with Σ V d = 0 and Σ V d ρ = 0 on the column, does no work against any such
  // motion (exactly while F is uniform over the column): no smooth deformation relaxes it, and the
  // volume-preserving flow cannot. Beside the cracks it grows (docs/theory.md §3) until its hydrostatic
  // tension alone passes the flow stress. The V-weighted linear fit in the current through-wall coordinate ρ
  // keeps the column's Σ V τ_m and the linear part, and takes d off (the through_thickness criterion's
  // average of τ/J moves only by the layers' differences of J).
  if (breaker_) {
    const auto& broken = breaker_->broken();
    for (const auto end = static_cast<std::int64_t>(broken.size()); links_seen_by_filter_ < end;
         ++links_seen_by_filter_) {
      const auto& l = broken[static_cast<std::size_t>(links_seen_by_filter_)];
      const auto ka = column_of_[static_cast<std::size_t>(l.a)],
                 kb = column_of_[static_cast<std::size_t>(l.b)];
      if (ka == kb) column_split_[static_cast<std::size_t>(ka)] = 1;
    }
  }
  const std::size_t n_cols = column_offset_.size() - 1;
  const double limit_Pa = case_.material.mean_stress_limit_Pa;
  std::int64_t filtered = 0;
  double removed_max_Pa = 0, work = 0;
#pragma omp parallel for schedule(static) reduction(+ : filtered, work) reduction(max : removed_max_Pa)
  for (std::size_t k = 0; k < n_cols; ++k) {
    const auto b = static_cast<std::size_t>(column_offset_[k]),
               e = static_cast<std::size_t>(column_offset_[k + 1]);
    if (e - b != 3 || column_split_[k]) continue;
    std::size_t m[3];
    bool intact = true;
    for (std::size_t q = 0; q < 3; ++q) {
      m[q] = static_cast<std::size_t>(column_member_[b + q]);
      intact = intact && !eroded(m[q]) && !detached(m[q]) && (screen_.empty() || screen_[m[q]] != 2);
    }
    if (!intact) continue;
    // ρ along the chord from the innermost to the outermost member (by reference radius).
    const auto in = static_cast<std::size_t>(column_ends_[k][0]),
               out = static_cast<std::size_t>(column_ends_[k][1]);
    const Eigen::Vector3d chord = x[out] - x[in];
    if (!(chord.norm() > 0)) continue;
    const Eigen::Vector3d ehat = chord.normalized();
    double w = 0, wr = 0, wt = 0, rho[3], tm[3];
    for (std::size_t q = 0; q < 3; ++q) {
      rho[q] = (x[m[q]] - x[in]).dot(ehat);
      tm[q] = vp_state_[m[q]].tau.trace() / 3.0;
      w += volume_[m[q]];
      wr += volume_[m[q]] * rho[q];
      wt += volume_[m[q]] * tm[q];
    }
    const double rho_bar = wr / w, t_bar = wt / w;
    double srr = 0, srt = 0;
    for (std::size_t q = 0; q < 3; ++q) {
      srr += volume_[m[q]] * (rho[q] - rho_bar) * (rho[q] - rho_bar);
      srt += volume_[m[q]] * (rho[q] - rho_bar) * (tm[q] - t_bar);
    }
    if (!(srr > 0)) continue;
    const double slope = srt / srr;
    ++filtered;
    for (std::size_t q = 0; q < 3; ++q) {
      const std::size_t i = m[q];
      const Eigen::Matrix3d& F = F_[i];
      double d = tm[q] - (t_bar + slope * (rho[q] - rho_bar));
      if (limit_Pa > 0) {
        // The fit may carry a member past material.mean_stress_limit (three values at ±L fit to 4L/3 at a
        // face): the limit holds after the filter too.
        const double t_max = F.determinant() * limit_Pa, t_new = tm[q] - d;
        if (t_new > t_max) d = tm[q] - t_max;
        if (t_new < -t_max) d = tm[q] + t_max;
      }
      vp_state_[i].tau.diagonal().array() -= d;
      const Eigen::Matrix3d dP = -d * F.inverse().transpose();
      // The trapezoid of compute_forces booked ½ (P_old + P) : dF with the unfiltered P.
      work += volume_[i] * 0.5 * (-d) * dF_trace_[i];
      P_[i] += dP;
      const bool corrected = !corrected_.empty() && corrected_[i];
      M_[i].rightCols<3>() =
          conjugate_corrected_ && corrected ? Eigen::Matrix3d(P_[i] * Fc_[i].transpose()) : P_[i];
      if (screen_Pa_ >= 0 && !breaker_->cracked(i)) screen_[i] = screen_of(P_[i], F);
      removed_max_Pa = std::max(removed_max_Pa, std::abs(d) / F.determinant());
    }
  }
  wall_filtered_ = filtered;
  wall_removed_max_Pa_ = std::max(wall_removed_max_Pa_, removed_max_Pa);
  return work;
}

void Solid::vent_from(std::int64_t begin, std::int64_t end) {
  const double d = case_.load.venting_distance_m;
  const auto& links = breaker_->broken();
  auto z_of = [&](std::int32_t k) {
    return X_[static_cast<std::size_t>(inner_[static_cast<std::size_t>(k)])].z();
  };
  for (auto l = begin; l < end; ++l) {
    const auto& link = links[static_cast<std::size_t>(l)];
    if (!std::isfinite(link.separated_s)) continue;
    const Eigen::Vector3d& M = link.midpoint_m;
    auto it = std::lower_bound(inner_by_z_.begin(), inner_by_z_.end(), M.z() - d,
                               [&](std::int32_t k, double z) { return z_of(k) < z; });
    for (; it != inner_by_z_.end() && z_of(*it) <= M.z() + d; ++it) {
      const auto k = static_cast<std::size_t>(*it);
      if ((X_[static_cast<std::size_t>(inner_[k])] - M).norm() <= d)
        vent_time_s_[k] = std::min(vent_time_s_[k], link.separated_s);
    }
  }
}

void Solid::attach_fracture(fracture::LinkBreaker* breaker, fracture::CohesiveZones* cohesive,
                            FractureCriterion criterion, double threshold_Pa,
                            double critical_plastic_strain) {
  breaker_ = breaker;
  cohesive_ = breaker && cohesive && cohesive->energy_J_m2() > 0 ? cohesive : nullptr;
  if (breaker) breaker->set_delayed_separation(cohesive_ != nullptr);
  f_coh_.assign(x_.size(), Eigen::Vector3d::Zero());
  criterion_ = criterion;
  fracture_threshold_Pa_ = threshold_Pa;
  critical_plastic_strain_ = critical_plastic_strain;
  conjugate_corrected_ = breaker && case_.fracture.corrected_forces == CorrectedForces::conjugate;
  screen_.assign(x_.size(), 0);
  detached_.assign(x_.size(), 0);
  vent_time_s_.clear();
  if (breaker && case_.load.venting == Venting::exponential) {
    vent_time_s_.assign(inner_.size(), std::numeric_limits<double>::infinity());
    inner_by_z_.resize(inner_.size());
    std::iota(inner_by_z_.begin(), inner_by_z_.end(), 0);
    std::stable_sort(inner_by_z_.begin(), inner_by_z_.end(), [&](std::int32_t a, std::int32_t b) {
      return X_[static_cast<std::size_t>(inner_[static_cast<std::size_t>(a)])].z() <
             X_[static_cast<std::size_t>(inner_[static_cast<std::size_t>(b)])].z();
    });
  }
  measure_.assign(x_.size(), -std::numeric_limits<double>::infinity());
  over_since_s_.assign(x_.size(), std::numeric_limits<double>::infinity());
  // A column's members share its strength when the criterion reads the column's average (the wall point
  // is the column), else each particle has its own.
  const double scatter = case_.fracture.threshold_scatter;
  strength_.clear();
  if (breaker && scatter > 0) {
    const auto seed = static_cast<std::uint64_t>(case_.fracture.threshold_seed);
    const bool by_column = case_.fracture.stress == FractureStress::through_thickness;
    strength_.resize(x_.size());
    for (std::size_t i = 0; i < x_.size(); ++i)
      strength_[i] = fracture::strength_factor(
          seed, by_column ? static_cast<std::uint64_t>(column_of_[i]) : static_cast<std::uint64_t>(i),
          scatter);
  }
  // The plastic-strain criterion needs no stress screen: ε̄ is read directly. The screen is a bound, so it
  // uses the weakest point's threshold.
  screen_Pa_ = breaker && criterion == FractureCriterion::max_principal ? threshold_Pa * (1 - scatter) : -1;
  if (breaker) breaker->set_disc_radius(kDiscRadiusSpacings * spacing_m_);
  // Rayleigh wave speed (Viktorov's approximation c_R ≈ c_s (0.862 + 1.14ν)/(1 + ν)).
  const double nu = case_.material.poisson_ratio;
  const double c_s =
      std::sqrt(case_.material.youngs_modulus_Pa / (2 * (1 + nu) * case_.material.density_kg_m3));
  rayleigh_m_s_ = c_s * (0.862 + 1.14 * nu) / (1 + nu);
  forces_current_ = false;
  if (breaker && case_.fracture.erosion) eroded_.assign(x_.size(), 0);
  if (breaker) {
    const std::size_t n = x_.size();
    const double E = case_.material.youngs_modulus_Pa;
    p_wave_modulus_Pa_ = E * (1 - nu) / ((1 + nu) * (1 - 2 * nu));
    mass0_ = mass_;
    row_grad_sum_.resize(n);
    row_stab_sum_.resize(n);
    row_stiffening_.assign(n, 1.0);
    for (std::size_t i = 0; i < n; ++i) row_sums(i);
    gersh0_.resize(n);
    for (std::size_t j = 0; j < n; ++j) gersh0_[j] = gershgorin_row(j);
    scale_stamp_.assign(n, 0);
    if (wall_lambda_ > 0) {
      const std::size_t n_cols = column_coupled_.size();
      unit_g_.assign(n_cols + n, Eigen::Vector3d::Zero());
      unit_h_.assign(n_cols + n, 0.0);
      unit_stamp_.assign(n_cols + n, 0);
      row_g_.assign(n, Eigen::Vector3d::Zero());
      row_h_.assign(n, 0.0);
      row_stamp_.assign(n, 0);
      col_grad_sum_.resize(n);
      col_stab_sum_.resize(n);
      for (std::size_t i = 0; i < n; ++i) column_row_sums(i);
      column_gersh0_.assign(n_cols, 0.0);
      for (std::size_t k = 0; k < n_cols; ++k)
        if (column_coupled_[k]) column_gersh0_[k] = column_gershgorin(k);
    }
  }
}

bool Solid::erodes(std::size_t i, const Eigen::Matrix3d& F) const {
  const auto& f = case_.fracture;
  const double J = F.determinant();
  if (!(J < f.erosion_volume_ratio && J * f.erosion_volume_ratio > 1)) return true;
  return vp_ &&
         (vp_state_[i].eqps >= f.erosion_plastic_strain || vp_state_[i].T_K >= f.erosion_temperature_K);
}

void Solid::row_sums(std::size_t I) {
  double g = 0, b = 0;
  for (auto k = nbrs_.offset[I]; k < nbrs_.offset[I + 1]; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    g += shapes_.dN[uk].norm();
    b += std::abs((static_cast<std::size_t>(nbrs_.index[uk]) == I ? 1.0 : 0.0) - shapes_.N[uk]);
  }
  row_grad_sum_[I] = g;
  row_stab_sum_[I] = b;
}

double Solid::gershgorin_row(std::size_t J) const {
  // Row J of the column layout: entry k holds N_J(X_I), ∇N_J(X_I) for I = index[k].
  double G = 0;
  for (auto k = nbrs_.offset[J]; k < nbrs_.offset[J + 1]; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    const auto I = static_cast<std::size_t>(nbrs_.index[uk]);
    const double delta = I == J ? 1.0 : 0.0;
    G += volume_[I] * (p_wave_modulus_Pa_ * row_stiffening_[I] * shapes_.dN_t[uk].norm() * row_grad_sum_[I] +
                       stab_c_ * std::abs(delta - shapes_.N_t[uk]) * row_stab_sum_[I]);
  }
  return G;
}

namespace {
// A new stamp value for a "visited" array: marks from earlier passes stay valid until the counter wraps, when
// the array is cleared (so no pass need clear what it marked).
void next_stamp(std::vector<std::int32_t>& stamp, std::int32_t& value) {
  if (++value == std::numeric_limits<std::int32_t>::max()) {
    std::fill(stamp.begin(), stamp.end(), 0);
    value = 1;
  }
}
}  // namespace

void Solid::scale_masses(const std::vector<std::size_t>& rows, double step_reduction) {
  const double allowed = step_reduction * step_reduction;
  for (auto I : rows) row_sums(I);  // row_stiffening_ was set with the corrections (handle_fracture)
  next_stamp(scale_stamp_, scale_stamp_value_);
  for (auto I : rows)
    for (auto k = nbrs_.offset[I]; k < nbrs_.offset[I + 1]; ++k) {
      const auto J = static_cast<std::size_t>(nbrs_.index[static_cast<std::size_t>(k)]);
      if (scale_stamp_[J] == scale_stamp_value_) continue;
      scale_stamp_[J] = scale_stamp_value_;
      if (!(gersh0_[J] > 0)) continue;
      // The bound J is held to. Its own intact G0/m0 is safe but, where the intact bounds spread (a
      // jittered lattice: from 0.27 to 2.6 times omega_max^2 on the 1 in), it gives mass to particles whose
      // intact frequency was far below what the step allows; `step` lets those stiffen up to omega_max^2.
      // (The own bound keeps the operation order of the code before the option: a run made with it stays
      // bit-identical, and the chaotic Chao runs stay reproducible.)
      // A member of a coupled column (time.through_wall_inertia) moves relative to its column with the
      // inertia (1+λ)m: its row sum bounds that relative motion against (1+λ)m (the column's mean motion is
      // bound_column_translation's). The lumped particle keeps the arithmetic of the code before it.
      if (wall_lambda_ > 0 && column_coupled_[static_cast<std::size_t>(column_of_[J])]) {
        const double s_J = 1 + wall_lambda_;
        const bool to_step = case_.time.mass_scaling_bound == MassScalingBound::step &&
                             s_J * omega2_max_1_s2_ * mass0_[J] > gersh0_[J];
        add_mass(J, to_step ? gershgorin_row(J) / (s_J * omega2_max_1_s2_ * allowed)
                            : mass0_[J] * gershgorin_row(J) / (gersh0_[J] * allowed));
        continue;
      }
      const bool to_step = case_.time.mass_scaling_bound == MassScalingBound::step &&
                           omega2_max_1_s2_ * mass0_[J] > gersh0_[J];
      const double m_new = to_step ? gershgorin_row(J) / (omega2_max_1_s2_ * allowed)
                                   : mass0_[J] * gershgorin_row(J) / (gersh0_[J] * allowed);
      add_mass(J, m_new);
    }
}

void Solid::add_mass(std::size_t J, double m_new) {
  if (!(m_new > mass_[J])) return;
  const double m_old = mass_[J];
  if (m_old == mass0_[J]) ++mass_scaled_;
  // A member of a coupled column carries kinetic energy in the column's relative term too, which the mass
  // changes: the ledger takes the column's whole kinetic energy before and after (lumped: the closed form).
  const auto k = static_cast<std::size_t>(column_of_[J]);
  const bool coupled = wall_lambda_ > 0 && column_coupled_[k];
  const double ke_before_J = coupled ? column_kinetic_J(k, v_half_) : 0.0;
  if (!coupled) energy_.mass_scaling_J += 0.5 * m_old * v_half_[J].squaredNorm() * (1 - m_old / m_new);
  v_half_[J] *= m_old / m_new;
  added_mass_kg_ += m_new - m_old;
  mass_[J] = m_new;
  if (coupled) energy_.mass_scaling_J += ke_before_J - column_kinetic_J(k, v_half_);
}

double Solid::column_kinetic_J(std::size_t k, const std::vector<Eigen::Vector3d>& v) const {
  const Eigen::Vector3d v_mean = column_mean(k, v);
  double e_J = 0;
  for (auto q = column_offset_[k]; q < column_offset_[k + 1]; ++q) {
    const auto i = static_cast<std::size_t>(column_member_[static_cast<std::size_t>(q)]);
    e_J += 0.5 * mass_[i] * (v[i].squaredNorm() + wall_lambda_ * (v[i] - v_mean).squaredNorm());
  }
  return e_J;
}

std::vector<std::size_t> Solid::release_cut_columns(double step_reduction, bool book) {
  std::vector<std::size_t> released;
  const auto& broken = breaker_->broken();
  const auto end = static_cast<std::int64_t>(broken.size());
  const double allowed = step_reduction * step_reduction;
  for (; links_seen_by_columns_ < end; ++links_seen_by_columns_) {
    const auto& l = broken[static_cast<std::size_t>(links_seen_by_columns_)];
    const auto k = static_cast<std::size_t>(column_of_[static_cast<std::size_t>(l.a)]);
    if (column_of_[static_cast<std::size_t>(l.b)] != column_of_[static_cast<std::size_t>(l.a)] ||
        !column_coupled_[k])
      continue;
    ++columns_released_;
    released.push_back(k);
    const auto b = static_cast<std::size_t>(column_offset_[k]),
               e = static_cast<std::size_t>(column_offset_[k + 1]);
    if (book) {
      const Eigen::Vector3d v_mean = column_mean(k, v_half_);
      for (std::size_t q = b; q < e; ++q) {
        const auto i = static_cast<std::size_t>(column_member_[q]);
        energy_.mass_scaling_J += 0.5 * wall_lambda_ * mass_[i] * (v_half_[i] - v_mean).squaredNorm();
      }
    }
    column_coupled_[k] = 0;
    if (!book) continue;
    for (std::size_t q = b; q < e; ++q) {
      const auto J = static_cast<std::size_t>(column_member_[q]);
      add_mass(J, gershgorin_row(J) / (omega2_max_1_s2_ * allowed));
    }
  }
  return released;
}

void Solid::column_row_sums(std::size_t I) {
  const std::size_t n_cols = column_coupled_.size();
  next_stamp(unit_stamp_, unit_stamp_value_);
  thread_local std::vector<std::size_t> units;
  units.clear();
  for (auto k = nbrs_.offset[I]; k < nbrs_.offset[I + 1]; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    const auto K = static_cast<std::size_t>(nbrs_.index[uk]);
    const auto col = static_cast<std::size_t>(column_of_[K]);
    const std::size_t u = column_coupled_[col] ? col : n_cols + K;
    if (unit_stamp_[u] != unit_stamp_value_) {
      unit_stamp_[u] = unit_stamp_value_;
      unit_g_[u].setZero();
      unit_h_[u] = 0;
      units.push_back(u);
    }
    unit_g_[u] += shapes_.dN[uk];
    unit_h_[u] += (K == I ? 1.0 : 0.0) - shapes_.N[uk];
  }
  double g = 0, h = 0;
  for (auto u : units) {
    g += unit_g_[u].norm();
    h += std::abs(unit_h_[u]);
  }
  col_grad_sum_[I] = g;
  col_stab_sum_[I] = h;
}

double Solid::column_gershgorin(std::size_t c) {
  next_stamp(row_stamp_, row_stamp_value_);
  thread_local std::vector<std::size_t> rows;
  rows.clear();
  for (auto q = column_offset_[c]; q < column_offset_[c + 1]; ++q) {
    const auto J = static_cast<std::size_t>(column_member_[static_cast<std::size_t>(q)]);
    // Row J of the column layout: entry k holds N_J(X_I), ∇N_J(X_I) for I = index[k].
    for (auto k = nbrs_.offset[J]; k < nbrs_.offset[J + 1]; ++k) {
      const auto uk = static_cast<std::size_t>(k);
      const auto I = static_cast<std::size_t>(nbrs_.index[uk]);
      if (row_stamp_[I] != row_stamp_value_) {
        row_stamp_[I] = row_stamp_value_;
        row_g_[I].setZero();
        row_h_[I] = 0;
        rows.push_back(I);
      }
      row_g_[I] += shapes_.dN_t[uk];
      row_h_[I] += (I == J ? 1.0 : 0.0) - shapes_.N_t[uk];
    }
  }
  double G = 0;
  for (auto I : rows)
    G += volume_[I] * (p_wave_modulus_Pa_ * row_stiffening_[I] * row_g_[I].norm() * col_grad_sum_[I] +
                       stab_c_ * std::abs(row_h_[I]) * col_stab_sum_[I]);
  return G;
}

void Solid::bound_column_translation(const std::vector<std::size_t>& rows,
                                     const std::vector<std::size_t>& released, double step_reduction) {
  const double allowed = step_reduction * step_reduction;
  const std::size_t n_cols = column_coupled_.size();
  next_stamp(scale_stamp_, scale_stamp_value_);
  std::vector<std::size_t> touched;  // rows whose unit sums change
  auto touch = [&](std::size_t I) {
    if (scale_stamp_[I] == scale_stamp_value_) return;
    scale_stamp_[I] = scale_stamp_value_;
    touched.push_back(I);
  };
  for (auto I : rows) touch(I);
  for (auto k : released)
    for (auto q = column_offset_[k]; q < column_offset_[k + 1]; ++q) {
      const auto J = static_cast<std::size_t>(column_member_[static_cast<std::size_t>(q)]);
      for (auto e = nbrs_.offset[J]; e < nbrs_.offset[J + 1]; ++e)
        touch(static_cast<std::size_t>(nbrs_.index[static_cast<std::size_t>(e)]));
    }
  for (auto I : touched) column_row_sums(I);
  std::vector<std::uint8_t> seen(n_cols, 0);
  for (auto I : touched)
    for (auto e = nbrs_.offset[I]; e < nbrs_.offset[I + 1]; ++e) {
      const auto c = static_cast<std::size_t>(
          column_of_[static_cast<std::size_t>(nbrs_.index[static_cast<std::size_t>(e)])]);
      if (seen[c] || !column_coupled_[c] || !(column_gersh0_[c] > 0)) continue;
      seen[c] = 1;
      double m = 0, m0 = 0;
      for (auto q = column_offset_[c]; q < column_offset_[c + 1]; ++q) {
        const auto J = static_cast<std::size_t>(column_member_[static_cast<std::size_t>(q)]);
        m += mass_[J];
        m0 += mass0_[J];
      }
      double bound = column_gersh0_[c] / m0;
      if (case_.time.mass_scaling_bound == MassScalingBound::step) bound = std::max(bound, omega2_max_1_s2_);
      const double m_new = column_gershgorin(c) / (bound * allowed);
      if (!(m_new > m)) continue;
      const double factor = m_new / m;
      for (auto q = column_offset_[c]; q < column_offset_[c + 1]; ++q) {
        const auto J = static_cast<std::size_t>(column_member_[static_cast<std::size_t>(q)]);
        add_mass(J, factor * mass_[J]);
      }
    }
}

void Solid::refresh_rows(const std::vector<std::size_t>& rows) {
  const auto& off = nbrs_.offset;
  const auto& idx = nbrs_.index;
  for (auto i : rows) {
    for (auto k = off[i]; k < off[i + 1]; ++k) {
      const auto uk = static_cast<std::size_t>(k);
      kin_[uk] << static_cast<float>(shapes_.N[uk]), shapes_.dN[uk].cast<float>();
      const auto kt = static_cast<std::size_t>(shapes_.transpose[uk]);
      frc_[kt] << static_cast<float>(volume_[i] * shapes_.N_t[kt]),
          (volume_[i] * shapes_.dN_t[kt]).cast<float>();
    }
  }
  for (auto i : rows)
    for (auto k = off[i]; k < off[i + 1]; ++k) {
      const auto j = static_cast<std::size_t>(idx[static_cast<std::size_t>(k)]);
      Eigen::Vector3d b = Eigen::Vector3d::Zero();
      for (auto e = off[j]; e < off[j + 1]; ++e) {
        const auto ue = static_cast<std::size_t>(e);
        b.noalias() += volume_[static_cast<std::size_t>(idx[ue])] * shapes_.dN_t[ue];
      }
      b_[j] = b;
    }
}

bool Solid::may_crack(std::size_t i, const Eigen::Vector3d& N) const {
  const Eigen::Vector3d n = N.normalized();
  const auto& off = nbrs_.offset;
  const auto& idx = nbrs_.index;
  // Over the cracked particles m within two supports (i's neighbours' neighbours):
  // no disc parallel to a nearby crack's, off its plane and over it (within kShadowSpacings of its centre
  // along the plane). Two parallel discs a spacing apart cut out a one-spacing slab whose particles see
  // only one-sided supports on both faces (slivers; they shatter the body under a uniform stress). A crack
  // grows in its own plane or turns; a parallel crack stacks no nearer than two supports. One support was
  // not enough: a ring crack leaves most of its particles uncracked (the neighbours' discs cut their
  // links), so the nearest cracked particle of a ring one support away is often outside i's support, and a
  // second, parallel ring formed there in the same band of stress. The in-plane condition keeps a crack
  // that tilts by a few degrees along its length from blocking its own extension two supports on.
  for (auto k = off[i]; k < off[i + 1]; ++k) {
    const auto j = static_cast<std::size_t>(idx[static_cast<std::size_t>(k)]);
    for (auto e = off[j]; e < off[j + 1]; ++e) {
      const auto m = static_cast<std::size_t>(idx[static_cast<std::size_t>(e)]);
      if (m == i || !breaker_->cracked(m)) continue;
      const Eigen::Vector3d& nm = breaker_->crack_normal(m);
      const Eigen::Vector3d d = X_[i] - X_[m];
      const double off_plane = std::abs(nm.dot(d));
      if (std::abs(nm.dot(n)) > kParallelCos && off_plane > 0.5 * lattice_spacing_along(X_[m], nm) &&
          (d - nm.dot(d) * nm).norm() < kShadowSpacings * spacing_m_)
        return false;
    }
  }
  // A crack cannot reach i from a cracked neighbour j faster than the Rayleigh wave: link breaking itself
  // has no speed limit (a tip may advance a support per step), and without this bound the numerical crack
  // outruns every release wave. The bound is causal: it does not hold back a particle that met the
  // criterion before j cracked (a uniformly loaded ring nucleating at several points then closes at once,
  // instead of by tips creeping round at c_R while the load keeps rising everywhere ahead of them).
  for (auto k = off[i]; k < off[i + 1]; ++k) {
    const auto j = static_cast<std::size_t>(idx[static_cast<std::size_t>(k)]);
    if (j == i || !breaker_->cracked(j) || over_since_s_[i] <= breaker_->crack_time_s(j)) continue;
    if (t_ - breaker_->crack_time_s(j) < (X_[i] - X_[j]).norm() / rayleigh_m_s_) return false;
  }
  return true;
}

double Solid::lattice_spacing_along(const Eigen::Vector3d& X, const Eigen::Vector3d& n) const {
  const Eigen::Vector3d er = Eigen::Vector3d(X.x(), X.y(), 0.0).normalized();
  const Eigen::Vector3d et(-er.y(), er.x(), 0.0);
  return 1.0 / (std::abs(n.dot(er)) / h_r_m_ + std::abs(n.dot(et)) / h_theta_m_ + std::abs(n.z()) / h_z_m_);
}

void Solid::handle_fracture(PhaseTimers& timers) {
  const std::size_t n = x_.size();
  {
    auto s = timers.scope("fracture");
    // Candidates and their measure (σ1, or ε̄ for the plastic-strain criterion).
    candidates_.clear();
    // The column average never exceeds the largest member's σ1 (λ_max is convex), so a column none of whose
    // members passed the local screen cannot pass either.
    const bool averaged = case_.fracture.stress == FractureStress::through_thickness &&
                          criterion_ == FractureCriterion::max_principal;
    if (averaged) {
      std::fill(column_screen_.begin(), column_screen_.end(), 0);
      for (std::size_t i = 0; i < n; ++i)
        if (screen_[i] == 1) column_screen_[static_cast<std::size_t>(column_of_[i])] = 1;
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (screen_[i] == 2) {
        breaker_->cut_loose(i, t_);
        detached_[i] = 1;
        screen_[i] = 0;
        continue;
      }
      if (breaker_->cracked(i)) continue;
      constexpr double never = std::numeric_limits<double>::infinity();
      const bool screened =
          averaged ? column_screen_[static_cast<std::size_t>(column_of_[i])] != 0 : screen_[i] != 0;
      const double strength = strength_.empty() ? 1.0 : strength_[i];
      if ((criterion_ == FractureCriterion::max_principal && !screened) ||
          (criterion_ == FractureCriterion::plastic_strain &&
           plastic_strain(i) < critical_plastic_strain_ * strength)) {
        over_since_s_[i] = never;
        continue;
      }
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
      eig.computeDirect(criterion_stress(i));
      const double s1 = eig.eigenvalues()(2);
      if (criterion_ == FractureCriterion::max_principal && s1 < fracture_threshold_Pa_ * strength) {
        over_since_s_[i] = never;
        continue;
      }
      over_since_s_[i] = std::min(over_since_s_[i], t_);
      // Crack plane normal: the principal direction, mapped to the reference configuration (N ∝ Fᵀn).
      Eigen::Vector3d normal_ref = F_[i].transpose() * eig.eigenvectors().col(2);
      // One orientation for every disc of a crack (the eigenvector's sign is arbitrary): the component
      // of largest magnitude in the local (r, θ, z) frame is positive. With the coplanar tolerance of
      // LinkBreaker::crack, the lattice points on a plane then fall on the same side of every disc.
      {
        const Eigen::Vector3d er = Eigen::Vector3d(X_[i].x(), X_[i].y(), 0.0).normalized();
        const Eigen::Vector3d local(normal_ref.dot(er), normal_ref.dot(Eigen::Vector3d(-er.y(), er.x(), 0.0)),
                                    normal_ref.z());
        Eigen::Index a = 0;
        local.cwiseAbs().maxCoeff(&a);
        if (local[a] < 0) normal_ref = -normal_ref;
      }
      if (!may_crack(i, normal_ref)) continue;
      // Relative to the point's own threshold, so that of two neighbours the one further past its strength
      // cracks first (dividing by exactly 1 without scatter changes nothing).
      const double measure =
          (criterion_ == FractureCriterion::max_principal ? s1 : plastic_strain(i)) / strength;
      candidates_.push_back({i, measure, normal_ref});
      measure_[i] = measure;
    }
    // Only a local maximum of the measure among the candidates of its support cracks in a step (ties to
    // the lower index). Under a nearly uniform field every particle passes the threshold in the same step,
    // and cracking them all at once would shatter the body into one-spacing slices; the strongest point
    // cracks, and its neighbours decide in the next step under the redistributed stress.
    const auto& off = nbrs_.offset;
    const auto& idx = nbrs_.index;
    for (const auto& cand : candidates_) {
      bool is_max = true;
      for (auto k = off[cand.i]; k < off[cand.i + 1] && is_max; ++k) {
        const auto j = static_cast<std::size_t>(idx[static_cast<std::size_t>(k)]);
        if (j == cand.i || !breaker_->alive()[static_cast<std::size_t>(k)]) continue;
        is_max = !(measure_[j] > cand.measure || (measure_[j] == cand.measure && j < cand.i));
      }
      if (!is_max) continue;
      const int cut = breaker_->crack(cand.i, cand.normal_ref, t_,
                                      kCoplanarSpacings * lattice_spacing_along(X_[cand.i], cand.normal_ref));
      const std::int64_t end = breaker_->broken_links();
      if (cut > 0) discs_.push_back({cand.i, cand.normal_ref, end - cut, end});
    }
    for (const auto& cand : candidates_) measure_[cand.i] = -std::numeric_limits<double>::infinity();
  }
  const auto& rows = [&]() -> const std::vector<std::size_t>& {
    auto s = timers.scope("fracture");
    return breaker_->rebuild();
  }();
  if (rows.empty()) {
    discs_.clear();
    return;
  }
  refresh_rows(rows);
  // A rebuilt row describes the same material with other shape functions: F and the stabilisation residual
  // are kept continuous at the break, F = F_new(x) F_new(x_b)⁻¹ F(x_b) and r = r_new(x) − r_new(x_b) +
  // r(x_b), so breaking releases no energy by itself and later increments use the new, one-sided functions.
  // (Recomputing F outright from the one-sided functions in a deformed body raised the stored energy at
  // every rebuild and fed a fragmentation cascade.) A particle cut loose carries no stress.
  if (corrected_.empty()) {
    corrected_.assign(x_.size(), 0);
    Fc_.assign(x_.size(), Eigen::Matrix3d::Identity());
    rc_.assign(x_.size(), Eigen::Vector3d::Zero());
  }
  for (auto i : rows) {
    Eigen::Matrix3d F_new;
    Eigen::Vector3d r_new;
    row_kinematics(i, F_new, r_new);
    if (shapes_.basis_terms[i] == 0 || !(std::abs(F_new.determinant()) > 0)) {
      // No usable support of its own (too few visible neighbours for any basis): the particle cannot deform,
      // yet its remaining links keep it in its neighbours' rows, which then drive an undescribed point of
      // tiny mass (a Chao run blew up there: 2.3e9 m/s^2 internal acceleration on a particle with damage
      // 0.91, det F = 1). It is a fragment; it is cut loose in the next step, like an over-corrected row.
      if (shapes_.basis_terms[i] == 0 && breaker_->damage(i) < 1.0) screen_[i] = 2;
      Fc_[i].setIdentity();
      rc_[i].setZero();
      row_stiffening_[i] = 1.0;
    } else {
      Fc_[i] = F_new.inverse() * F_[i];
      rc_[i] = cR_[i] / stab_c_ - r_new;
      // The correction multiplies every later increment, δF = δF_new Fc, so the particle's stiffness grows
      // with |Fc|²: a rebuilt row whose one-sided functions see a very different F (a flap or a crack that
      // opened beside it) became unstable at the step size (a Chao run blew up from 100 m/s to 8 km/s within
      // 50 steps). Beyond kMaxCorrection the particle is a fragment and is cut loose; below it the step
      // shrinks with the largest correction.
      const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::Matrix3d>(Fc_[i]).singularValues();
      const double stretch = std::max(sv(0), 1.0 / std::max(sv(2), 1e-300));
      if (stretch > kMaxCorrection) {
        screen_[i] = 2;  // carries no stress from now on; handle_fracture cuts its links in the next step
        Fc_[i].setIdentity();
        rc_[i].setZero();
        row_stiffening_[i] = 1.0;
      } else {
        correction_max_ = std::max(correction_max_, stretch);
        // δF = δF_kin Fc: the row's stiffness grows with the square of the correction's largest stretch
        // (scale_masses).
        row_stiffening_[i] = sv(0) * sv(0);
      }
    }
    corrected_[i] = 1;
  }
  // Leapfrog with a shorter step from here on (a first-order blip at the change, once per growth): by the
  // largest gradient growth times the largest correction, up to time.max_step_reduction; the particles
  // stiffer than that step allows get mass instead.
  dt_ = std::min(
      dt_, dt_base_ / std::min(case_.time.max_step_reduction, breaker_->gradient_growth() * correction_max_));
  scale_masses(rows, dt_base_ / dt_);
  if (wall_lambda_ > 0)
    bound_column_translation(rows, release_cut_columns(dt_base_ / dt_, true), dt_base_ / dt_);
  const double U_before = strain_energy_;
  std::vector<Eigen::Vector3d> f_before;
  if (cohesive_ && !discs_.empty()) f_before = f_int_;
  compute_forces(x_, t_, f_int_, f_ext_, &timers, Mode::refresh);
  if (energy_.hyperelastic) energy_.fracture_J += U_before - strain_energy_;
  if (!f_before.empty()) {
    auto s = timers.scope("fracture");
    insert_ties(f_before, rows);
  }
  discs_.clear();
}

double Solid::disc_area_m2(std::size_t k, const Eigen::Vector3d& N) const {
  const Eigen::Vector3d n = N.normalized();
  return volume_[k] / lattice_spacing_along(X_[k], n);
}

void Solid::insert_ties(const std::vector<Eigen::Vector3d>& f_before, const std::vector<std::size_t>& rows) {
  // The force changed on the rebuilt rows and on every particle whose gather reads them (their
  // neighbours). Each such particle belongs to the tie of the nearest disc placed in this step.
  const auto& off = nbrs_.offset;
  const auto& idx = nbrs_.index;
  const double reach_m = 3 * case_.meshfree.support_inplane * spacing_m_;
  std::vector<fracture::CohesiveTie> ties(discs_.size());
  std::vector<std::uint8_t> seen(x_.size(), 0);
  for (auto i : rows)
    for (auto e = off[i]; e < off[i + 1]; ++e) {
      const auto j = static_cast<std::size_t>(idx[static_cast<std::size_t>(e)]);
      if (seen[j]) continue;
      seen[j] = 1;
      const Eigen::Vector3d R = f_before[j] - f_int_[j];
      if (!(R.squaredNorm() > 0)) continue;
      std::size_t best = 0;
      double best_d = std::numeric_limits<double>::infinity();
      for (std::size_t d = 0; d < discs_.size(); ++d) {
        const double dist = (X_[j] - X_[discs_[d].k]).norm();
        if (dist < best_d) best_d = dist, best = d;
      }
      if (best_d > reach_m) continue;
      ties[best].particle.push_back(static_cast<std::int32_t>(j));
      ties[best].force_N.push_back(R);
      ties[best].x0_m.push_back(x_[j]);
    }
  for (std::size_t d = 0; d < discs_.size(); ++d) {
    auto& tie = ties[d];
    // Splitting R between nearby discs leaves each part a small net force; remove it in proportion to mass
    // so that every tie conserves momentum by itself.
    Eigen::Vector3d net = Eigen::Vector3d::Zero();
    double m = 0;
    for (std::size_t a = 0; a < tie.particle.size(); ++a) {
      net += tie.force_N[a];
      m += mass_[static_cast<std::size_t>(tie.particle[a])];
    }
    for (std::size_t a = 0; a < tie.particle.size(); ++a)
      tie.force_N[a] -= net * (mass_[static_cast<std::size_t>(tie.particle[a])] / m);
    tie.area_m2 = disc_area_m2(discs_[d].k, discs_[d].normal_ref);
    tie.q_stable_m = fracture::CohesiveZones::stable_unload_length(tie, mass_, dt_);
    // The step's closing half-kick books ½ du·f_coh with the new tie's force over this step's displacement
    // du = Δt v_n+½, made before it existed (the links' work, which the refreshed f_int no longer books):
    // counted in the tie's share so that the shares add up to history.csv's cohesive_J exactly.
    for (std::size_t a = 0; a < tie.particle.size(); ++a)
      tie.work_J += 0.5 * dt_step_ * tie.force_N[a].dot(v_half_[static_cast<std::size_t>(tie.particle[a])]);
    tie.link_begin = discs_[d].link_begin;
    tie.link_end = discs_[d].link_end;
    const bool holds = !tie.particle.empty();
    const auto begin = tie.link_begin, end = tie.link_end;
    cohesive_->insert(std::move(tie));
    if (!holds) breaker_->separate(begin, end, t_);
  }
}

void Solid::cohesive_forces() {
  // Once every tie has opened, f_coh_ stays zero: no need to clear it every step.
  if (cohesive_->active() == 0 && !coh_nonzero_) return;
  std::fill(f_coh_.begin(), f_coh_.end(), Eigen::Vector3d::Zero());
  opened_.clear();
  cohesive_->add_forces(x_, f_coh_, opened_);
  coh_nonzero_ = cohesive_->active() > 0;
  for (const auto& [begin, end] : opened_) breaker_->separate(begin, end, t_);
}

void Solid::check_state() {
  // A blow-up is caught while the state is still finite: no material point of this problem moves faster
  // than the dilatational wave speed (wall speeds are ~100 m/s), so a particle above it is a numerical
  // instability, and the last good state (from the previous check) is still physical. Waiting for
  // non-finite numbers let one run carry a 1e301 J kinetic energy through its last "good" state.
  const std::size_t n = x_.size();
  double v2_max = 0;
  bool finite = std::isfinite(energy_.kinetic_J);
#pragma omp parallel for schedule(static) reduction(max : v2_max) reduction(&& : finite)
  for (std::size_t i = 0; i < n; ++i) {
    finite = finite && v_half_[i].allFinite() && x_[i].allFinite();
    v2_max = std::max(v2_max, v_half_[i].squaredNorm());
  }
  const double limit_m_s = dilatational_m_s_;
  // The balance: the first steps are left out, where the energies are round-off small and the half-kick
  // start dominates them (0.04-1 relative error in the first 10 steps of a Chao run, 7e-5 by step 100).
  const double err = energy_.scale_J > 0 ? energy_.balance_error() : 0.0;
  const bool balanced = steps_ < kBalanceSettleSteps || !(err > case_.time.max_energy_error);
  const bool bounded = finite && v2_max <= limit_m_s * limit_m_s;
  if (bounded && balanced) {
    save_good_state();
    return;
  }
  if (bounded) {
    // Where: the particle with the largest acceleration (an unstable mode grows its force fastest).
    std::size_t worst = 0;
    double a2_max = -1;
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d f =
          f_ext_[i] - f_int_[i] - (f_coh_.empty() ? Eigen::Vector3d::Zero() : f_coh_[i]);
      const double a2 = f.squaredNorm() / (mass_[i] * mass_[i]);
      if (a2 > a2_max) a2_max = a2, worst = i;
    }
    // (The row sums behind the Gershgorin bound exist where mass scaling can act: fracture on.)
    const double G_over_m = mass0_.empty() ? 0.0 : gershgorin_row(worst) / mass_[worst];
    throw NumericalError(fmt::format(
        "blow-up: energy balance error {:.3g} above time.max_energy_error = {:.3g} at t = {:.6g} s, step {}; "
        "the last good state is from t = {:.6g} s. Largest acceleration {:.3g} m/s^2 at particle {} (X = "
        "({:.4g}, {:.4g}, {:.4g}) m, damage {:.2f}, mass {:.3g} x its own, Gershgorin bound G/m {:.3g} x the "
        "step's omega^2{}); step {:.3g} s",
        err, case_.time.max_energy_error, t_, steps_, good_t_, std::sqrt(a2_max), worst, X_[worst].x(),
        X_[worst].y(), X_[worst].z(), breaker_ ? breaker_->damage(worst) : 0.0, mass_ratio(worst),
        omega2_max_1_s2_ > 0 ? G_over_m / omega2_max_1_s2_ : 0.0,
        wall_lambda_ > 0 ? (column_coupled_[static_cast<std::size_t>(column_of_[worst])] ? ", column coupled"
                                                                                         : ", column lumped")
                         : "",
        dt_));
  }
  std::size_t worst = 0;
  double worst_v2 = -1;
  for (std::size_t i = 0; i < n; ++i) {
    const double v2 = v_half_[i].allFinite() && x_[i].allFinite() ? v_half_[i].squaredNorm()
                                                                  : std::numeric_limits<double>::infinity();
    if (v2 > worst_v2) worst_v2 = v2, worst = i;
  }
  const double damage = breaker_ ? breaker_->damage(worst) : 0.0;
  // What drove it: the forces on the particle (per unit mass, to compare with the step) and its kinematics.
  const double m = mass_[worst];
  const double coh = f_coh_.empty() ? 0.0 : f_coh_[worst].norm();
  const bool corrected = !corrected_.empty() && corrected_[worst];
  throw NumericalError(fmt::format(
      "blow-up at particle {} (X = ({:.4g}, {:.4g}, {:.4g}) m, damage {:.2f}): speed {:.3g} m/s, above the "
      "dilatational wave speed {:.4g} m/s, at t = {:.6g} s, step {}; the last good state is from t = {:.6g} "
      "s. Accelerations there: internal {:.3g}, pressure {:.3g}, cohesive {:.3g} m/s^2; det F {:.3g}, basis "
      "terms {}, rebuilt row {}, step {:.3g} s",
      worst, X_[worst].x(), X_[worst].y(), X_[worst].z(), damage, std::sqrt(worst_v2), limit_m_s, t_, steps_,
      good_t_, f_int_[worst].norm() / m, f_ext_[worst].norm() / m, coh / m, F_[worst].determinant(),
      shapes_.basis_terms[worst], corrected ? "yes" : "no", dt_));
}

void Solid::save_good_state() {
  good_x_ = x_;
  good_v_ = v_half_;
  good_t_ = t_;
  good_steps_ = steps_;
  good_energy_ = energy_;
  good_vp_state_ = vp_state_;
  good_F_committed_ = F_committed_;
}

void Solid::restore_last_good() {
  x_ = good_x_;
  v_half_ = good_v_;
  t_ = good_t_;
  steps_ = good_steps_;
  energy_ = good_energy_;
  vp_state_ = good_vp_state_;
  F_committed_ = good_F_committed_;
  forces_current_ = false;
  std::vector<Eigen::Vector3d> fi(x_.size()), fe(x_.size(), Eigen::Vector3d::Zero());
  try {
    compute_forces(x_, t_, fi, fe, nullptr, Mode::refresh);  // F and stresses of that state, for output
  } catch (const NumericalError&) {
  }
}

template <class Self, class F>
void Solid::state_arrays(Self& self, F&& f) {
  f("solid.x", self.x_);
  f("solid.v_half", self.v_half_);
  // The forces of the last evaluation: the first step after a restart kicks with these very numbers.
  f("solid.f_int", self.f_int_);
  f("solid.f_ext", self.f_ext_);
  f("solid.F", self.F_);
  f("solid.P", self.P_);
  f("solid.cR", self.cR_);
  f("solid.mass", self.mass_);
  if (self.vp_) f("solid.F_committed", self.F_committed_);
  if (self.breaker_) {
    f("solid.screen", self.screen_);
    f("solid.over_since_s", self.over_since_s_);
    f("solid.f_coh", self.f_coh_);
    f("solid.corrected", self.corrected_);
    f("solid.Fc", self.Fc_);
    f("solid.rc", self.rc_);
    f("solid.row_stiffening", self.row_stiffening_);
    if (!self.eroded_.empty()) f("solid.eroded", self.eroded_);
    f("solid.detached", self.detached_);
  }
}

void Solid::save_state(StateArchive& a) const {
  const auto& e = energy_;
  a.put("solid.energies",
        std::vector<double>{e.kinetic_J, e.strain_energy_J, e.internal_work_J, e.external_work_J,
                            e.damping_work_J, e.fracture_J, e.cohesive_J, e.mass_scaling_J, e.initial_J,
                            e.hyperelastic ? 1.0 : 0.0, e.scale_J, e.stress_work_J});
  a.put("solid.times", std::vector<double>{t_, dt_, dt_base_, correction_max_, added_mass_kg_});
  a.put("solid.counts", std::vector<std::int64_t>{steps_, mass_scaled_, coh_nonzero_ ? 1 : 0});
  state_arrays(*this, [&](const char* name, const auto& v) { a.put_array(name, v); });
  if (vp_) {
    std::vector<Eigen::Matrix3d> tau(vp_state_.size());
    std::vector<Eigen::Vector3d> scalars(vp_state_.size());
    for (std::size_t i = 0; i < vp_state_.size(); ++i) {
      tau[i] = vp_state_[i].tau;
      scalars[i] << vp_state_[i].eqps, vp_state_[i].eqps_rate, vp_state_[i].T_K;
    }
    a.put_eigen("solid.vp_tau", tau);
    a.put_eigen("solid.vp_eqps_rate_T", scalars);
  }
}

void Solid::restore_state(const StateArchive& a) {
  const std::size_t n = x_.size();
  // A checkpoint written before the stress work was booked has 11 values: the stress work starts from the
  // internal work (their difference up to then is unknown).
  const auto& e = a.get<double>("solid.energies");
  if (e.size() != 11 && e.size() != 12)
    throw std::runtime_error("checkpoint entry 'solid.energies' has " + std::to_string(e.size()) +
                             " values, expected 11 or 12");
  energy_.kinetic_J = e[0];
  energy_.strain_energy_J = e[1];
  energy_.internal_work_J = e[2];
  energy_.external_work_J = e[3];
  energy_.damping_work_J = e[4];
  energy_.fracture_J = e[5];
  energy_.cohesive_J = e[6];
  energy_.mass_scaling_J = e[7];
  energy_.initial_J = e[8];
  energy_.hyperelastic = e[9] != 0;
  energy_.scale_J = e[10];
  energy_.stress_work_J = e.size() == 12 ? e[11] : e[2];
  const auto& tm = a.get<double>("solid.times", 1, 5);
  t_ = tm[0];
  dt_ = tm[1];
  dt_base_ = tm[2];
  correction_max_ = tm[3];
  added_mass_kg_ = tm[4];
  const auto& ct = a.get<std::int64_t>("solid.counts", 1, 3);
  steps_ = ct[0];
  mass_scaled_ = ct[1];
  coh_nonzero_ = ct[2] != 0;
  // Arrays that are empty until fracture starts (the continuity corrections) may be empty in the file.
  bool detached_missing = false;
  state_arrays(*this, [&](const char* name, auto& v) {
    const bool lazy = std::string_view(name) == "solid.corrected" || std::string_view(name) == "solid.Fc" ||
                      std::string_view(name) == "solid.rc";
    // A checkpoint written before erosion existed has no eroded particles.
    if (std::string_view(name) == "solid.eroded" && !a.has(name)) return;
    // One written before detached fragments lost their load: every particle with no link left was cut loose.
    if (std::string_view(name) == "solid.detached" && !a.has(name)) {
      detached_missing = true;
      return;
    }
    a.get_array(name, v, lazy ? StateArchive::kAnyRows : n);
  });
  eroded_count_ = std::count(eroded_.begin(), eroded_.end(), std::uint8_t{1});
  if (vp_) {
    std::vector<Eigen::Matrix3d> tau;
    std::vector<Eigen::Vector3d> scalars;
    a.get_eigen("solid.vp_tau", tau, n);
    a.get_eigen("solid.vp_eqps_rate_T", scalars, n);
    for (std::size_t i = 0; i < n; ++i) {
      vp_state_[i].tau = tau[i];
      vp_state_[i].eqps = scalars[i][0];
      vp_state_[i].eqps_rate = scalars[i][1];
      vp_state_[i].T_K = scalars[i][2];
    }
  }
  if (cohesive_) {
    cohesive_->restore_state(a, mass_, dt_);
    cohesive_->resume_at(x_);
  }
  if (breaker_) {
    // The fracture model restored the shape table: the float copies follow it, and the mass-scaling row
    // sums are those of the restored rows.
    refresh_hot_tables();
    if (!mass0_.empty())
      for (std::size_t i = 0; i < n; ++i) row_sums(i);
    if (detached_missing)
      for (std::size_t i = 0; i < n; ++i) detached_[i] = breaker_->damage(i) >= 1.0 ? 1 : 0;
    // Which columns are still coupled is a function of the broken links: released again from all of them,
    // and the column sums follow the flags.
    if (wall_filter_) {
      links_seen_by_filter_ = 0;  // the next filter rebuilds the split flags from all broken links
      std::fill(column_split_.begin(), column_split_.end(), 0);
    }
    if (wall_lambda_ > 0) {
      links_seen_by_columns_ = 0;
      release_cut_columns(1.0, false);
      for (std::size_t i = 0; i < n; ++i) column_row_sums(i);
    }
    // The vent times are a function of the separated links: rebuilt from all of them (the minimum over the
    // same set, so the run continues bit for bit).
    if (!vent_time_s_.empty()) {
      std::fill(vent_time_s_.begin(), vent_time_s_.end(), std::numeric_limits<double>::infinity());
      breaker_->take_separations();
      vent_from(0, breaker_->broken_links());
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const bool conj = conjugate_corrected_ && !corrected_.empty() && corrected_[i];
    M_[i] << -cR_[i], (conj ? Eigen::Matrix3d(P_[i] * Fc_[i].transpose()) : P_[i]);
  }
  forces_current_ = true;
  save_good_state();
}

void Solid::step(PhaseTimers& timers) {
  const std::size_t n = x_.size();
  if (!forces_current_) {
    compute_forces(x_, t_, f_int_, f_ext_, &timers, Mode::refresh);
    forces_current_ = true;
  }
  if (steps_ == 0) {
    double ke0 = wall_lambda_ > 0 ? column_relative_energy(v_half_) : 0.0;
    for (std::size_t i = 0; i < n; ++i) ke0 += 0.5 * mass_[i] * v_half_[i].squaredNorm();
    energy_.kinetic_J = ke0;
    energy_.strain_energy_J = strain_energy_;
    energy_.initial_J = ke0 + (energy_.hyperelastic ? strain_energy_ : 0.0);
    energy_.scale_J = std::max(ke0, strain_energy_);
  }
  const double dt = dt_;
  dt_step_ = dt;
  const double c = case_.time.damping_1_s;
  double dw_int = 0, dw_ext = 0, dw_damp = 0, dw_react = 0, dw_coh = 0;
  const bool ties = cohesive_ != nullptr;
  {
    auto s = timers.scope("update");
    // The initial velocity is v_0 at t = 0, so the first kick is a half step: v_1/2 = v_0 + dt/2 a_0.
    const double kick = steps_ == 0 ? 0.5 * dt : dt;
    const double a1 = 1 - 0.5 * c * kick, a2 = 1.0 / (1 + 0.5 * c * kick);
    const double vz = pulled_end_velocity(t_ + 0.5 * dt);
    const bool coupled = wall_lambda_ > 0;
    if (coupled) accelerations(acc_);
#pragma omp parallel for schedule(static) reduction(+ : dw_int, dw_ext, dw_damp, dw_react, dw_coh)
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d v_old = v_half_[i];
      const Eigen::Vector3d fc = ties ? f_coh_[i] : Eigen::Vector3d::Zero();
      Eigen::Vector3d v_new =
          coupled ? Eigen::Vector3d(a2 * (a1 * v_old + kick * acc_[i]))
                  : Eigen::Vector3d(a2 * (a1 * v_old + kick * (f_ext_[i] - f_int_[i] - fc) / mass_[i]));
      if (fixed_[i]) constrain(i, v_new, vz);
      v_half_[i] = v_new;
      const Eigen::Vector3d v_mid = 0.5 * (v_old + v_new);
      // First half of the trapezoidal work over [t_n, t_n+1]: forces at t_n times du = dt v_{n+1/2}.
      const Eigen::Vector3d du = dt * v_new;
      dw_int += 0.5 * du.dot(f_int_[i]);
      dw_ext += 0.5 * du.dot(f_ext_[i]);
      dw_damp += du.dot(c * mass_[i] * v_mid);
      dw_coh += 0.5 * du.dot(fc);
      if (fixed_[i]) {
        // Reaction that enforced the constraint: m Δv/dt = f_ext − f_int − f_coh − c m v_mid + R.
        Eigen::Vector3d R =
            mass_[i] * (v_new - v_old) / kick - f_ext_[i] + f_int_[i] + fc + c * mass_[i] * v_mid;
        if (coupled) {
          // Coupled: the lumped R is zero only summed over the column on its free components, where the
          // members move differently; on a prescribed component (the same for the whole column) its sum is
          // the exact one (1ᵀM_c = mᵀ). So only the prescribed components are booked.
          Eigen::Vector3d free = Eigen::Vector3d::Ones();
          constrain(i, free, 0.0);
          R = R.cwiseProduct(Eigen::Vector3d::Ones() - free);
        }
        dw_react += du.dot(R);
      }
      x_[i] += du;
    }
  }
  t_ += dt;
  ++steps_;
  compute_forces(x_, t_, f_int_, f_ext_, &timers);
  energy_.stress_work_J += stress_work_step_J_;
  // (An erosion in set_positions, before the first step, precedes the energy baseline and is not booked.)
  if (energy_.hyperelastic) energy_.fracture_J += eroded_J_;
  if (breaker_) handle_fracture(timers);
  if (ties) {
    auto s = timers.scope("fracture");
    cohesive_forces();
  }
  double ke = 0;
  {
    auto s = timers.scope("update");
    const bool coupled = wall_lambda_ > 0;
    if (coupled) accelerations(acc_);
    const double vz_n = pulled_end_velocity(t_);
#pragma omp parallel for schedule(static) reduction(+ : dw_int, dw_ext, dw_coh, ke)
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d du = dt * v_half_[i];
      const Eigen::Vector3d fc = ties ? f_coh_[i] : Eigen::Vector3d::Zero();
      dw_int += 0.5 * du.dot(f_int_[i]);
      dw_ext += 0.5 * du.dot(f_ext_[i]);
      dw_coh += 0.5 * du.dot(fc);
      Eigen::Vector3d v_n =
          coupled ? Eigen::Vector3d(v_half_[i] + 0.5 * dt * acc_[i])
                  : Eigen::Vector3d(v_half_[i] + 0.5 * dt * (f_ext_[i] - f_int_[i] - fc) / mass_[i]);
      // A held particle's free components (a pinned ring moves axially) are at t_n like the others'; taking
      // its v_n−½ whole (as before session 28) put a first-order error into the balance of pinned tubes.
      if (fixed_[i]) constrain(i, v_n, vz_n);
      ke += 0.5 * mass_[i] * v_n.squaredNorm();
      if (coupled) acc_[i] = v_n;  // for the columns' relative energy below
    }
    if (coupled) ke += column_relative_energy(acc_);
  }
  energy_.kinetic_J = ke;
  energy_.strain_energy_J = strain_energy_;
  energy_.internal_work_J += dw_int;
  energy_.external_work_J +=
      dw_ext + dw_react;  // a prescribed end does work on the tube like an external load
  energy_.damping_work_J += dw_damp;
  energy_.cohesive_J += dw_coh;
  energy_.scale_J = std::max(
      {energy_.scale_J, energy_.kinetic_J, energy_.strain_energy_J, std::abs(energy_.external_work_J)});
  if (steps_ % 50 == 0) check_state();
}

void Solid::accelerations(std::vector<Eigen::Vector3d>& a) const {
  const std::size_t n = a.size();
  const bool ties = cohesive_ != nullptr;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    a[i] = (f_ext_[i] - f_int_[i] - (ties ? f_coh_[i] : Eigen::Vector3d::Zero())) / mass_[i];
  blend_columns(a);
}

Eigen::Vector3d Solid::column_mean(std::size_t k, const std::vector<Eigen::Vector3d>& v) const {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  double m = 0;
  for (auto q = column_offset_[k]; q < column_offset_[k + 1]; ++q) {
    const auto i = static_cast<std::size_t>(column_member_[static_cast<std::size_t>(q)]);
    p += mass_[i] * v[i];
    m += mass_[i];
  }
  return p / m;
}

void Solid::blend_columns(std::vector<Eigen::Vector3d>& a) const {
  const std::size_t n_cols = column_coupled_.size();
  const double w = 1 / (1 + wall_lambda_), wl = wall_lambda_ * w;
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < n_cols; ++k) {
    if (!column_coupled_[k]) continue;
    const auto b = static_cast<std::size_t>(column_offset_[k]),
               e = static_cast<std::size_t>(column_offset_[k + 1]);
    const Eigen::Vector3d a_mean = column_mean(k, a);
    for (std::size_t q = b; q < e; ++q) {
      const auto i = static_cast<std::size_t>(column_member_[q]);
      a[i] = w * a[i] + wl * a_mean;
    }
  }
}

double Solid::column_relative_energy(const std::vector<Eigen::Vector3d>& v) const {
  const std::size_t n_cols = column_coupled_.size();
  double e_J = 0;
#pragma omp parallel for schedule(static) reduction(+ : e_J)
  for (std::size_t k = 0; k < n_cols; ++k) {
    if (!column_coupled_[k]) continue;
    const auto b = static_cast<std::size_t>(column_offset_[k]),
               e = static_cast<std::size_t>(column_offset_[k + 1]);
    const Eigen::Vector3d v_mean = column_mean(k, v);
    for (std::size_t q = b; q < e; ++q) {
      const auto i = static_cast<std::size_t>(column_member_[q]);
      e_J += 0.5 * wall_lambda_ * mass_[i] * (v[i] - v_mean).squaredNorm();
    }
  }
  return e_J;
}

double Solid::critical_time_step(int max_iterations) {
  const std::size_t n = x_.size();
  std::vector<Eigen::Vector3d> v(n), x(n), f0(n), f1(n), fe(n, Eigen::Vector3d::Zero());
  std::mt19937_64 rng(12345);
  std::normal_distribution<double> g;
  // With the through-wall scaling the partly held end rows (pinned: free axially) keep their free components,
  // so that their through-wall modes, now coupled, are in the iteration; the lumped run keeps its old start
  // (bit for bit).
  const bool partial = wall_lambda_ > 0;
  for (std::size_t i = 0; i < n; ++i) {
    v[i] = fixed_[i] && !partial ? Eigen::Vector3d::Zero() : Eigen::Vector3d(g(rng), g(rng), g(rng));
    if (fixed_[i] && partial) constrain(i, v[i], 0.0);
  }
  compute_forces(x_, t_, f0, fe, nullptr, Mode::elastic_probe);
  const double scale = 1e-9;  // metres of perturbation: linear response, far above round-off
  double lambda = 0, lambda_prev = 0;
  for (int it = 0; it < max_iterations; ++it) {
    double vmax = 0;
    for (const auto& vi : v) vmax = std::max(vmax, vi.cwiseAbs().maxCoeff());
    for (std::size_t i = 0; i < n; ++i) x[i] = x_[i] + (scale / vmax) * v[i];
    compute_forces(x, t_, f1, fe, nullptr, Mode::elastic_probe);
    double num = 0, den = wall_lambda_ > 0 ? 2 * column_relative_energy(v) : 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      if (fixed_[i] && !partial) continue;
      const Eigen::Vector3d Kv = (f1[i] - f0[i]) * (vmax / scale);
      num += v[i].dot(Kv);
      den += mass_[i] * v[i].squaredNorm();
      v[i] = Kv / mass_[i];  // next iterate: M⁻¹ K v
    }
    if (wall_lambda_ > 0) blend_columns(v);
    // M⁻¹K v grows by ω²_max (~1e16 1/s²) per iteration: normalise to keep it finite.
    double vnew_max = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (fixed_[i] && partial)
        constrain(i, v[i], 0.0);
      else if (fixed_[i])
        v[i].setZero();
      vnew_max = std::max(vnew_max, v[i].cwiseAbs().maxCoeff());
    }
    for (auto& vi : v) vi /= vnew_max;
    lambda = num / den;  // Rayleigh quotient vᵀKv / vᵀMv, a lower bound converging to ω²_max
    if (it > 20 && std::abs(lambda - lambda_prev) < 1e-5 * lambda) break;
    lambda_prev = lambda;
  }
  // Restore the stresses of the current state.
  compute_forces(x_, t_, f_int_, f_ext_, nullptr, Mode::refresh);
  forces_current_ = true;
  // The end springs' stiffness K Σ_c g^c g^cᵀ (g^c the n-vector of the c-th slope weights) is left out of
  // the probe, which holds the end rings still. Its M⁻¹-eigenvalues are those of the 2×2 matrix K H,
  // H_cd = Σ_i g^c_i g^d_i / m_i, and λ_max(A + B) <= λ_max(A) + λ_max(B): adding K λ_max(H) keeps the
  // step stable for any stiffness.
  for (const auto& e : end_springs_) {
    Eigen::Matrix2d H = Eigen::Matrix2d::Zero();
    for (std::size_t m = 0; m < e.particle.size(); ++m)
      H += e.g[m] * e.g[m].transpose() / mass_[static_cast<std::size_t>(e.particle[m])];
    lambda += end_stiffness_N_m_per_rad_ * Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(H).eigenvalues()(1);
  }
  return 2.0 / std::sqrt(lambda);
}

}  // namespace detfrac::solid

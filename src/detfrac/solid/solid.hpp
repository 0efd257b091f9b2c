// solid.hpp — the total-Lagrangian meshfree solid (seed §2; methods.md §2.2–2.6):
//   F_I = Σ_J x_J ⊗ ∇_X N_J(X_I)                       (stored reference gradients, nodal integration)
//   f^int_J = Σ_I V_I P(F_I) ∇_X N_J(X_I) + f^stab_J       (gathered through the transpose map, no atomics)
//   f^stab = ∂Π/∂x,  Π = ½ c Σ_I V_I |r_I|²,  r_I = x_I − Σ_K N_K(X_I) x_K,  c = G E/Δs²
//   f^ext_I = −p(z_I, t) J_I F_I⁻ᵀ N_I A_I                 (follower pressure on the inner surface, Nanson)
//   central differences with lumped mass m_I = ρ0 V_I and mass-proportional damping.
// The residual penalty vanishes for every field the MLS basis reproduces (rigid motions, homogeneous and
// quadratic deformations) and is objective; it lifts the near-zero-energy odd–even modes of nodal
// integration (efg_notes.md). docs/theory.md gives the reasons for this choice.
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "detfrac/core/case.hpp"
#include "detfrac/core/state_archive.hpp"
#include "detfrac/core/timer.hpp"
#include "detfrac/fracture/cohesive.hpp"
#include "detfrac/fracture/links.hpp"
#include "detfrac/geometry/tube.hpp"
#include "detfrac/load/wall_pressure.hpp"
#include "detfrac/material/elastic.hpp"
#include "detfrac/material/viscoplastic.hpp"
#include "detfrac/meshfree/mls.hpp"
#include "detfrac/meshfree/neighbours.hpp"

namespace detfrac::solid {

struct Energies {
  // At the integer time t_n: kinetic energy from v_n = v_{n−1/2} + dt/2 a_n; stored energy
  // U = Σ V ψ(F) + Π_stab; work of the internal, external, damping forces by the trapezoidal rule.
  double kinetic_J = 0, strain_energy_J = 0, internal_work_J = 0, external_work_J = 0, damping_work_J = 0;
  // The work the particles' own stresses did on their deformation, Σ V ∫ P : dF (trapezoidal in each
  // step, with the stabilisation energy's change): what the material stored or dissipated. With forces
  // work-conjugate to F it equals internal_work_J (Σ_J f_J · du_J = Σ_I V_I P_I : dF_I, an identity of the
  // discretisation); the difference is the energy the forces put in that the material never saw.
  double stress_work_J = 0;
  // Stored energy released when links break (U before − U after the rebuild, at fixed positions): the
  // link-breaking model dissipates it, so the balance counts it like damping.
  double fracture_J = 0;
  // Work done against the cohesive ties of crack discs (fracture/cohesive.hpp): dissipated by softening,
  // or held on their elastic unloading branch.
  double cohesive_J = 0;
  // Kinetic energy removed when selective mass scaling adds mass to a moving particle at fixed momentum
  // (time.max_step_reduction): counted like damping.
  double mass_scaling_J = 0;
  double initial_J = 0;      // KE + U at t = 0
  bool hyperelastic = true;  // false: no stored energy function, the balance uses the internal work
  double scale_J = 0;        // running maximum of max(KE, U, |W_ext|)
  // |KE + U + W_damp − W_ext − E_0| / scale (Belytschko, Liu & Moran, Nonlinear FE, §6.2.3): the energy
  // balance of the discrete system, relative to the largest energy reached so far. For a hyperelastic
  // solid this measures the consistency of forces and energy and the time-integration error.
  double balance_error() const;
  double imbalance_J() const {
    return kinetic_J + (hyperelastic ? strain_energy_J + fracture_J : internal_work_J) + cohesive_J +
           damping_work_J + mass_scaling_J - external_work_J - initial_J;
  }
};

class Solid {
 public:
  Solid(const Case& c, const geometry::TubeParticles& tube, const meshfree::NeighbourList& nbrs,
        const meshfree::ShapeTable& shapes, const load::WallPressure& load);

  // Largest ω² of M⁻¹K at the current state by power iteration (matrix-free, finite-differenced internal
  // force), over the free degrees of freedom. Returns the critical step 2/ω_max.
  double critical_time_step(int max_iterations = 300);
  // The step of the intact body; fracture may shorten it (LinkBreaker::gradient_growth). The critical step
  // it was taken from, when known, sets ω²_max of the intact tube for `time.mass_scaling_bound = "step"`.
  void set_time_step(double dt_s, double critical_dt_s = 0) {
    dt_ = dt_base_ = dt_s;
    omega2_max_1_s2_ = critical_dt_s > 0 ? 4 / (critical_dt_s * critical_dt_s) : 0;
  }

  // One central-difference step t -> t + dt. Throws NumericalError on a blow-up (state left at the
  // last good step, see last_good()).
  void step(PhaseTimers& timers);

  double time_s() const { return t_; }
  double time_step_s() const { return dt_; }
  std::int64_t steps() const { return steps_; }
  const Energies& energies() const { return energy_; }
  std::size_t size() const { return x_.size(); }

  const std::vector<Eigen::Vector3d>& position() const { return x_; }
  const std::vector<Eigen::Vector3d>& reference() const { return X_; }
  const std::vector<Eigen::Vector3d>& velocity() const { return v_half_; }  // at t − dt/2
  const std::vector<Eigen::Matrix3d>& deformation_gradient() const { return F_; }
  const std::vector<Eigen::Vector3d>& external_force() const { return f_ext_; }  // the gas load, N
  const std::vector<Eigen::Vector3d>& internal_force() const { return f_int_; }  // of the last evaluation, N
  // load.venting: the factor on the rigid-tube pressure at inner-surface particle `inner_k` (index into the
  // tube's inner list) at time t; 1 without venting.
  double vent_factor(std::size_t inner_k, double t_s) const;
  // load.flap_release_distance d: the factor on the pressure at particle i placed at x_m, from its outward
  // radial displacement u_r (distance from the axis at x_m less that in the reference configuration): 1 for
  // u_r ≤ d/2, falling linearly to 0 at u_r = d; 1 when d = 0 (off).
  double flap_release_factor(const Eigen::Vector3d& x_m, std::size_t i) const;
  // Outward radial displacement of particle i placed at x_m: its distance from the tube's axis at x_m less
  // that in the reference configuration, m.
  double outward_displacement_m(const Eigen::Vector3d& x_m, std::size_t i) const {
    return std::hypot(x_m.x(), x_m.y()) - std::hypot(X_[i].x(), X_[i].y());
  }
  // Cauchy stress σ = P Fᵀ / J at each particle.
  Eigen::Matrix3d cauchy_stress(std::size_t i) const;
  // The Cauchy stress the fracture criterion reads at i (fracture.stress): its own, or the volume average
  // over its column through the wall, over the members it still links to. Needs fracture attached.
  Eigen::Matrix3d criterion_stress(std::size_t i) const;
  double mass_kg() const;  // of the material (without the mass added by mass scaling)
  // Mass added by selective mass scaling (time.max_step_reduction) so far, and on how many particles.
  double added_mass_kg() const { return added_mass_kg_; }
  // Wall columns released from the through-wall mass scaling (time.through_wall_inertia) by broken links.
  std::int64_t columns_released() const { return columns_released_; }
  std::int64_t mass_scaled_particles() const { return mass_scaled_; }
  // Particles eroded so far (fracture.erosion): failed material, stress-free and cut loose.
  std::int64_t eroded_particles() const { return eroded_count_; }
  // Particles whose mean stress material.mean_stress_limit brought back in the last step, and the most in
  // any one step since the run (or its last restart) began.
  std::int64_t mean_stress_limited() const { return mean_stress_limited_; }
  std::int64_t mean_stress_limited_max() const { return mean_stress_limited_max_; }
  // meshfree.through_wall_filter: wall columns filtered in the last step, and the largest through-wall mode
  // (the Cauchy mean stress taken off one member) removed in any one step since the run (or its last
  // restart) began, Pa.
  std::int64_t through_wall_filtered() const { return wall_filtered_; }
  double through_wall_removed_max_Pa() const { return wall_removed_max_Pa_; }
  // Columns the filter has seen split by a broken link between two of their members (as of its last call).
  std::int64_t through_wall_split_columns() const {
    return static_cast<std::int64_t>(std::count(column_split_.begin(), column_split_.end(), std::uint8_t{1}));
  }
  bool eroded(std::size_t i) const { return !eroded_.empty() && eroded_[i] != 0; }
  bool detached(std::size_t i) const { return !detached_.empty() && detached_[i] != 0; }
  double mass_ratio(std::size_t i) const { return mass0_.empty() ? 1.0 : mass_[i] / mass0_[i]; }  // m / m0
  double particle_mass_kg(std::size_t i) const { return mass_[i]; }  // with any mass added by mass scaling
  // Material state at each particle: temperature (T0 for the elastic law), equivalent plastic strain and
  // effective (von Mises) Cauchy stress.
  double temperature_K(std::size_t i) const {
    return vp_ ? vp_state_[i].T_K : case_.material.reference_temperature_K;
  }
  double plastic_strain(std::size_t i) const { return vp_ ? vp_state_[i].eqps : 0.0; }
  double effective_stress_Pa(std::size_t i) const;

  void set_velocity(const std::vector<Eigen::Vector3d>& v);
  // Holds these particles where they are (velocity zero), in addition to the deck's end conditions.
  void hold(const std::vector<std::int32_t>& particles);
  // Starts from a deformed configuration (patch tests, restarts); recomputes F and the stresses.
  void set_positions(const std::vector<Eigen::Vector3d>& x);
  // Rolls the state back to the last good step (after a NumericalError).
  void restore_last_good();
  // Checkpoint/restart (io/checkpoint.hpp): everything the next step reads, under "solid.*" (the fracture
  // model saves its own). restore_state needs a solid built from the same case and set-up, with fracture
  // attached and the link breaker restored first (restore_state restores the cohesive ties itself, which need
  // the restored masses and step); the run then continues as if never stopped (the same
  // numbers, bit for bit, on the same thread count).
  void save_state(StateArchive& a) const;
  void restore_state(const StateArchive& a);

  // Fracture (fracture/links.hpp): after every step's force evaluation, particles whose criterion holds
  // crack through the breaker, which edits the shape table this solid reads; the solid then refreshes its
  // copies of the rebuilt rows and re-evaluates the forces. max_principal: σ1 ≥ threshold_Pa;
  // plastic_strain: ε̄ ≥ critical_plastic_strain. A cheap Gershgorin bound on σ1 screens every particle in
  // the kinematics loop, so the eigen-decomposition runs only where the bound reaches the threshold.
  // With `cohesive` (may be null) each crack disc keeps the force its links carried as a softening tie.
  void attach_fracture(fracture::LinkBreaker* breaker, fracture::CohesiveZones* cohesive,
                       FractureCriterion criterion, double threshold_Pa, double critical_plastic_strain);
  const fracture::LinkBreaker* fracture() const { return breaker_; }
  double rayleigh_speed_m_s() const { return rayleigh_m_s_; }

 private:
  // advance: the material moves from the committed F to F(x) over dt (once per step); refresh: stresses of
  // the committed state at F(x) without updating it; elastic_probe: the elastic law at F(x), for the
  // time-step estimate (the elastic moduli bound ω_max of the viscoplastic solid too).
  enum class Mode { advance, refresh, elastic_probe };
  // The per-particle arrays of a checkpoint, listed once for save_state and restore_state:
  // f(name, array) for each (Self = Solid or const Solid).
  template <class Self, class F>
  static void state_arrays(Self& self, F&& f);
  void refresh_hot_tables();  // float copies of the shape table and b_J, after any change of the table
  void refresh_rows(const std::vector<std::size_t>& rows);  // the same for rows rebuilt after fracture
  void handle_fracture(PhaseTimers& timers);
  // Selective mass scaling after a rebuild of `rows` (time.max_step_reduction). The stable step of
  // particle J is bounded through Gershgorin's theorem by its row sum of the stiffness over its mass,
  //   G_J = Σ_I V_I [C s_I |∇N_J(X_I)| Σ_K |∇N_K(X_I)| + c |δ_IJ − N_J(X_I)| Σ_K |δ_IK − N_K(X_I)|],
  // C = λ + 2μ, c the stabilisation modulus, s_I = |Fc_I|² the stiffening of a corrected row. A rebuilt
  // row's one-sided functions are steeper and G_J grows. With the step at dt_base/s, J is stable while
  // G_J/G0_J ≤ s²; beyond it J gets the mass m0_J G_J / (G0_J s²) (never less than it has), which keeps its
  // bound at what the step allows. With time.mass_scaling_bound = "step", G0_J/m0_J is replaced by
  // max(G0_J/m0_J, ω²_max of the intact tube) (docs/theory.md §6). Momentum is kept (v ← v m_old/m_new);
  // the kinetic energy that removes is booked in Energies::mass_scaling_J.
  void scale_masses(const std::vector<std::size_t>& rows, double step_reduction);
  double gershgorin_row(std::size_t J) const;  // G_J from the current table and row sums
  void row_sums(std::size_t I);                // Σ_K |∇N_K(X_I)| and Σ_K |δ_IK − N_K(X_I)| of row I
  // Whether particle i's material has certainly failed at F (fracture.erosion_*): det F outside [1/r, r],
  // ε̄ or T past its limit. Such a particle is eroded: stress-free, and cut loose by handle_fracture. (A
  // particle left between opened cracks keeps a full basis; at det F of 10 and ε̄ of 4 its stress
  // τ F⁻ᵀ reached 4e11 Pa and threw its neighbours out at 8-18 km/s: docs/validation.md.)
  bool erodes(std::size_t i, const Eigen::Matrix3d& F) const;
  // Ties for this step's discs from the force the rebuild removed, R = f_before − f_after (cohesive.hpp).
  void insert_ties(const std::vector<Eigen::Vector3d>& f_before, const std::vector<std::size_t>& rows);
  void cohesive_forces();  // f_coh_ at x_, and separation of the links of ties that opened
  // Crack area of particle k's disc with reference normal N: V_k Σ|N_a|/h_a over the lattice axes a
  // (exact for planes normal to an axis and for planes containing one).
  double disc_area_m2(std::size_t k, const Eigen::Vector3d& N) const;
  // Lattice spacing along the unit direction n at X: 1 / Σ|n_a|/h_a over the radial, circumferential and
  // axial lattice axes.
  double lattice_spacing_along(const Eigen::Vector3d& X, const Eigen::Vector3d& n) const;
  static constexpr double kParallelCos = 0.866;    // discs within 30° count as parallel
  static constexpr double kShadowSpacings = 2.0;   // a parallel disc is refused over a crack this near
  static constexpr int kDamagedSubstepLevels = 6;  // bisection depth of a cracked particle's material update
  // Largest stretch (singular value, or its inverse) of a rebuilt row's kinematic correction Fc kept; beyond
  // it the particle is cut loose.
  static constexpr double kMaxCorrection = 2.0;
  static constexpr std::int64_t kBalanceSettleSteps = 100;  // check_state's balance waits this long
  double correction_max_ = 1.0;  // the largest kept so far (the step shrinks by it)
  // Whether particle i may place a disc with reference normal N now (Rayleigh bound, no parallel slices).
  bool may_crack(std::size_t i, const Eigen::Vector3d& N) const;
  // F_I and r_I of row i from the float tables and the current u_ (no fracture correction).
  void row_kinematics(std::size_t i, Eigen::Matrix3d& F, Eigen::Vector3d& r) const;
  static constexpr double kDiscRadiusSpacings = 1.0;  // crack disc radius over the in-plane spacing
  // Lattice points closer to a disc's plane than this many spacings along its normal count as on it.
  static constexpr double kCoplanarSpacings = 0.25;
  void compute_forces(const std::vector<Eigen::Vector3d>& x, double t, std::vector<Eigen::Vector3d>& f_int,
                      std::vector<Eigen::Vector3d>& f_ext, PhaseTimers* timers, Mode mode = Mode::advance);
  void apply_constraints(std::vector<Eigen::Vector3d>& v, double t) const;
  void constrain(std::size_t i, Eigen::Vector3d& v, double vz) const;  // one particle's end condition
  double pulled_end_velocity(double t) const;
  void check_state();
  void save_good_state();

  const Case& case_;
  const meshfree::NeighbourList& nbrs_;
  const meshfree::ShapeTable& shapes_;
  const load::WallPressure& load_;
  material::NeoHookean law_;
  std::optional<material::Viscoplastic> vp_;
  std::vector<material::ViscoplasticState> vp_state_, good_vp_state_;
  std::vector<Eigen::Matrix3d> F_committed_, good_F_committed_;
  double stab_c_ = 0;  // Pa/m²

  std::vector<Eigen::Vector3d> X_, x_, v_half_, f_int_, f_ext_;
  std::vector<double> mass_, volume_;
  // Selective mass scaling: the material mass, G0_J of the intact table, per-row sums and stiffening.
  std::vector<double> mass0_, gersh0_, row_grad_sum_, row_stab_sum_, row_stiffening_;
  std::vector<std::int32_t> scale_stamp_;
  std::int32_t scale_stamp_value_ = 0;
  double p_wave_modulus_Pa_ = 0, added_mass_kg_ = 0;
  std::int64_t mass_scaled_ = 0;
  std::vector<Eigen::Matrix3d> F_, P_;  // F and the first Piola–Kirchhoff stress at each particle
  std::vector<Eigen::Vector3d> cR_;     // c r at each particle (stabilisation)
  // The hot loops read single-precision copies of the shape table (half the memory traffic of the
  // double table, which bounds the speed beyond ~100k particles), and form only differences with them so
  // that the rounding is relative to a gradient, never to a whole position or stress:
  //   F_I = I + Σ_J (u_J − u_I) ⊗ ∇N_J(X_I),    r_I = u_I − Σ_J N_J(X_I) u_J,
  //   f_J = Σ_I (P_I − P_J) V_I∇N_J(X_I) + P_J b_J − Σ_I V_I N_J(X_I) c r_I + V_J c r_J,
  // with b_J = Σ_I V_I ∇N_J(X_I) summed once in double. Exact identities of the double table (Σ∇N = 0,
  // Σ X⊗∇N = I) therefore hold to double precision whatever the float rounding.
  // Each link is one 4-vector of the table against 4-vectors of the particle data, so both loops run as
  // packed double arithmetic (the products and sums stay in double: summing the kinematics in float was
  // tried and raised the patch-test F error from 5.2e-10 to 5.5e-9, past its 1e-9 bound).
  std::vector<Eigen::Vector4f> kin_;  // row I: (N_J(X_I), ∇N_J(X_I))
  std::vector<Eigen::Vector4f> frc_;  // row J: (V_I N_J(X_I), V_I ∇N_J(X_I))
  std::vector<Eigen::Vector3d> b_;
  std::vector<Eigen::Vector4d> u_;  // (x − X, 0): one padded 4-vector per particle
  // (−c r_I | P_I) row by row, written with P_ and cR_ (P_I Fc_Iᵀ on a corrected row with
  // fracture.corrected_forces = conjugate), so that the gather reads one contiguous block per
  // link and forms row r of f as the dot product of (−c r_r, P_r − P_J,r) with frc_.
  using StressBlock = Eigen::Matrix<double, 3, 4, Eigen::RowMajor>;
  std::vector<StressBlock> M_;
  double strain_energy_ = 0;       // of the last compute_forces
  double stress_work_step_J_ = 0;  // Σ V P : dF of the last advance (Energies::stress_work_J)
  // fracture.corrected_forces = conjugate: a corrected row gathers P Fcᵀ (M_ holds it), not P.
  bool conjugate_corrected_ = false;
  fracture::LinkBreaker* breaker_ = nullptr;
  fracture::CohesiveZones* cohesive_ = nullptr;
  std::vector<Eigen::Vector3d> f_coh_;  // tie forces (internal-force convention)
  bool coh_nonzero_ = false;            // f_coh_ may hold forces from the last call
  struct Disc {
    std::size_t k;
    Eigen::Vector3d normal_ref;
    std::int64_t link_begin, link_end;
  };
  std::vector<Disc> discs_;  // placed in this step
  std::vector<std::pair<std::int64_t, std::int64_t>> opened_;
  double h_r_m_ = 0, h_theta_m_ = 0, h_z_m_ = 0;  // lattice spacings (mean radius for θ)
  FractureCriterion criterion_ = FractureCriterion::max_principal;
  double fracture_threshold_Pa_ = 0, critical_plastic_strain_ = 0;
  // Each particle's threshold factor (fracture/strength.hpp): its thresholds are the two above times it.
  // Empty without scatter.
  std::vector<double> strength_;
  double screen_Pa_ = -1;  // < 0: no screening in the kinematics loop
  double rayleigh_m_s_ = 0, dilatational_m_s_ = 0, spacing_m_ = 0;
  std::vector<std::uint8_t> screen_;  // per particle: the criterion may hold (2: cut loose in the next step)
  std::vector<std::uint8_t> eroded_;  // per particle (fracture.erosion; empty without it)
  // Per particle: a fragment cut loose (eroded, or a row left without support). It carries no gas pressure,
  // as an eroded element's faces leave an FE pressure surface: it has left the wall, and the rigid-tube
  // pressure would otherwise drive it without bound (a detached inner particle carries a whole column's
  // share of the load on a third of its mass).
  std::vector<std::uint8_t> detached_;
  // Venting (load.venting = exponential, methods.md §5 (ii)): per inner-surface particle (index into inner_),
  // the time the first separated crack link within load.venting_distance of it separated (+∞ while none
  // has); the load there falls as exp(−(t − t_v)/τ_v). inner_by_z_ orders inner_ by reference z, so a link
  // visits only the particles within the distance along the axis.
  std::vector<double> vent_time_s_;
  std::vector<std::int32_t> inner_by_z_;
  void vent_from(std::int64_t begin, std::int64_t end);  // broken() links [begin, end), separated ones
  std::int64_t eroded_count_ = 0;
  std::int64_t mean_stress_limited_ = 0, mean_stress_limited_max_ = 0;
  // meshfree.through_wall_filter (docs/theory.md §3, "The through-wall mean-stress mode"). A column is split
  // once a broken link joins two of its members; the flags are rebuilt from the broken-link list (not
  // checkpointed: a restart rescans it from the start). dF_trace_ holds tr(F⁻¹ (F − F_old)) of the step, for
  // the stress work of the filter's change of P.
  bool wall_filter_ = false;
  std::vector<std::uint8_t> column_split_;
  std::int64_t links_seen_by_filter_ = 0;
  std::vector<double> dF_trace_;
  // Per column, its innermost and outermost member by reference radius (−1: not a 3-member column), fixed
  // at construction: the filter's chord runs between them.
  std::vector<std::array<std::int32_t, 2>> column_ends_;
  std::int64_t wall_filtered_ = 0;
  double wall_removed_max_Pa_ = 0;
  // Takes the through-wall mode off the Kirchhoff mean stress of every intact 3-member column placed at x,
  // after the material update; returns the change of the step's stress work Σ V ½ ΔP : dF.
  double filter_through_wall_mode(const std::vector<Eigen::Vector3d>& x);
  // 1 if the Gershgorin bound on τ = P Fᵀ reaches J σ_screen (the local screen of the criterion).
  std::uint8_t screen_of(const Eigen::Matrix3d& P, const Eigen::Matrix3d& F) const;
  double eroded_J_ = 0;  // stored energy of the particles eroded in the last compute_forces (hyperelastic)
  // Columns through the wall (fracture.stress = through_thickness): the particles of one lattice site
  // (θ, z), all layers, as CSR; column_of_[i] is i's column.
  std::vector<std::int32_t> column_of_, column_offset_, column_member_;
  std::vector<std::uint8_t> column_screen_;  // a member passed the local screen this step
  // Through-wall mass scaling (time.through_wall_inertia = 1 + λ): M = (1+λ) diag(m) − λ m mᵀ/Σm on each
  // coupled column, whose inverse is a_i ← (a_i + λ ā)/(1+λ) with ā = Σ f/Σ m (Sherman–Morrison): the
  // column's mean acceleration is exact and its relative motion is slowed by 1+λ. A column whose members
  // are held differently stays lumped (couple_column).
  double wall_lambda_ = 0;
  std::vector<std::uint8_t> column_coupled_;
  std::vector<Eigen::Vector3d> acc_;  // scratch accelerations of the coupled step
  // Raises J's mass to m_new if that is more, at fixed momentum, booking the kinetic energy it removes.
  void add_mass(std::size_t J, double m_new);
  void couple_column(std::size_t k);  // sets column_coupled_[k] from its members and their constraints
  // a = M⁻¹ (f_ext − f_int − f_coh) with the columns' mass matrices.
  void accelerations(std::vector<Eigen::Vector3d>& a) const;
  // Σ m v / Σ m over column k's members: its mean velocity (or acceleration, for v = a).
  Eigen::Vector3d column_mean(std::size_t k, const std::vector<Eigen::Vector3d>& v) const;
  // a_i (= f_i/m_i on entry) ← M⁻¹ f on every coupled column.
  void blend_columns(std::vector<Eigen::Vector3d>& a) const;
  // ½ λ Σ m_i |v_i − v̄|² over the coupled columns: the kinetic energy the scaling adds to the lumped one.
  double column_relative_energy(const std::vector<Eigen::Vector3d>& v) const;
  // ½ Σ m_i |v_i|² + ½ λ Σ m_i |v_i − v̄|² over column k: its whole kinetic energy with the scaling.
  double column_kinetic_J(std::size_t k, const std::vector<Eigen::Vector3d>& v) const;
  // A column whose members a broken link separates (a fragment cut loose, an eroded particle, a crack
  // between layers) is released to lumped masses: coupling pieces that no longer touch would pass momentum
  // between them. Its relative kinetic energy leaves the kinetic ledger (booked as mass scaling), and a
  // member stiffer than the step allows a lumped particle gets mass by the `step` rule of scale_masses.
  // `book` false: only the flags (a restart, whose masses and energies come from the checkpoint). Returns
  // the columns released by this call.
  std::vector<std::size_t> release_cut_columns(double step_reduction, bool book);
  std::int64_t links_seen_by_columns_ = 0;  // broken() entries release_cut_columns has looked at
  std::int64_t columns_released_ = 0;
  // The column-translation bound of the through-wall scaling with fracture (docs/theory.md §6). A coupled
  // column's mean motion keeps its lumped inertia Σm, so the per-particle bounds, which hold the relative
  // motion (inertia (1+λ)m), do not bound it: a rebuilt row beside a crack stiffens the translation of the
  // columns in its support, and the test tube's critical step fell to 0.60 of the intact one that way. On the
  // space of motions rigid along each coupled column (lumped particles free), Gershgorin's theorem for the
  // column-summed stiffness gives
  //   G^c = Σ_I V_I [C s_I |g_c(I)| Σ_u |g_u(I)| + c |h_c(I)| Σ_u |h_u(I)|],
  // g_c(I) = Σ_{J∈c} ∇N_J(X_I), h_c(I) = Σ_{J∈c} (δ_IJ − N_J(X_I)), u over the units of row I (coupled
  // columns summed, lumped particles alone). Column c is held to max(G^c_0/Σm0, ω²_max)·s² like `step`,
  // its members' masses raised by one factor (so the column's mass matrix keeps its form).
  std::vector<double> col_grad_sum_, col_stab_sum_;  // per row I: Σ_u |g_u(I)|, Σ_u |h_u(I)|
  std::vector<double> column_gersh0_;                // G^c of the intact tube per column (0: not coupled)
  void column_row_sums(std::size_t I);
  double column_gershgorin(std::size_t c);
  // Rows whose column sums the change touched (rebuilt rows, and rows seeing a released column's members):
  // their sums are refreshed and every coupled column in their supports is held to the bound.
  void bound_column_translation(const std::vector<std::size_t>& rows,
                                const std::vector<std::size_t>& released, double step_reduction);
  std::vector<Eigen::Vector3d> unit_g_;  // scratch of column_row_sums, per unit (column or n_cols + particle)
  std::vector<double> unit_h_;
  std::vector<std::int32_t> unit_stamp_, row_stamp_;
  std::int32_t unit_stamp_value_ = 0, row_stamp_value_ = 0;
  std::vector<Eigen::Vector3d> row_g_;  // scratch of column_gershgorin, per row I
  std::vector<double> row_h_;
  struct Candidate {
    std::size_t i;
    double measure;
    Eigen::Vector3d normal_ref;
  };
  std::vector<Candidate> candidates_;
  std::vector<double> measure_;       // of this step's candidates, −∞ elsewhere
  std::vector<double> over_since_s_;  // since when the criterion has held without a break, +∞ if not now
  // Continuity corrections of rebuilt rows (handle_fracture): F = F_kin Fc, r = r_kin + rc.
  std::vector<std::uint8_t> corrected_;
  std::vector<Eigen::Matrix3d> Fc_;
  std::vector<Eigen::Vector3d> rc_;
  std::vector<std::int32_t> inner_;
  std::vector<double> inner_area_;
  std::vector<Eigen::Vector3d> inner_normal_;
  std::vector<std::uint8_t> fixed_;  // 1: held, 2: prescribed axial velocity, 3: held axially, 4: held
                                     // radially and circumferentially (pinned)
  std::vector<std::int32_t> fixed_list_;
  // tube.ends = "spring": per end ring, its particles, their slope weights g_i (the section's turn is
  // ψ = Σ g_i u_z,i) and whether the pressure also loads them (inner surface).
  struct EndSpring {
    std::vector<std::int32_t> particle;
    std::vector<Eigen::Vector2d> g;
    std::vector<std::uint8_t> inner;
  };
  std::vector<EndSpring> end_springs_;
  double end_stiffness_N_m_per_rad_ = 0;
  bool forces_current_ = false;

  double t_ = 0, dt_ = 0, dt_base_ = 0;
  double dt_step_ = 0;          // the step now being taken (dt_ may shrink within it, at a rebuild)
  double omega2_max_1_s2_ = 0;  // intact tube's largest ω² of M⁻¹K (set_time_step)
  std::int64_t steps_ = 0;
  Energies energy_;

  // Last good state, kept for a blow-up.
  std::vector<Eigen::Vector3d> good_x_, good_v_;
  double good_t_ = 0;
  std::int64_t good_steps_ = 0;
  Energies good_energy_;
};

}  // namespace detfrac::solid

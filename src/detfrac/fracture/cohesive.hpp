// cohesive.hpp — an extrinsic linear cohesive law on the crack discs of link breaking (the mission's
// "energy-based fracture"; methods.md §5 (i): "use a linear cohesive softening on the link", G_c of
// 6061-T6 thin sheet 10–30 kJ/m²). The law is that of Camacho & Ortiz 1996 (IJSS 33:2899) and Ortiz &
// Pandolfi 1999 (IJNME 44:1267): a cohesive surface is inserted when the stress criterion holds, it starts
// at the full traction the material carried, and the traction falls linearly to zero at a critical
// opening, which dissipates G_c per unit area.
//
// On a particle discretisation the disc of particle K breaks a set of links, and the rebuild of the shape
// functions removes the force R_i those links carried on each nearby particle i (R = f_int before − after,
// at the same positions; Σ R_i = 0). A tie keeps that force field and lets it soften:
//   f_coh,i = (1 − D) φ(q) R_i,   q = Σ_i R_i · (x_i − x_i,0) / |R|,   |R|² = Σ_i |R_i|²,
// q the generalised opening conjugate to the tie's force pattern (R resists opening, so q grows as the
// crack faces part), D = max(q)/q_c the damage, and q_c = 2 G_c A / |R| so that the work to open the tie
// fully, ∫ (1 − q/q_c)|R| dq = ½ |R| q_c, is G_c times the disc's crack area A. Unloading (q < max q) is
// elastic with a stiffness capped at |R|/q_u: φ = clamp((q − q_max + q_u)/q_u, 0, 1), q_u = kUnloadFraction
// q_c, or more where that stiffness would be unstable at the time step: the tie is the rank-one stiffness
// K = (1 − D) R Rᵀ/(|R| q_u), whose one non-zero eigenvalue of M⁻¹K is ω² = (1 − D) Σ_i |R_i|²/m_i / (|R|
// q_u) exactly; q_u ≥ q_stable = Σ_i |R_i|²/m_i Δt² / (|R| kTieOmegaDt²) keeps ω Δt ≤ kTieOmegaDt. (At 140k
// particles q_c is a few nanometres, the stiffness |R|/(0.1 q_c) of a tie put ω Δt near 1.5 and a Chao run
// blew up with the ties doing −65 J of work.) So the force is continuous when links break (no sudden release,
// no radiated shock), a tie that closes carries nothing, and a crack needs energy to open: under a nearly
// uniform stress the first tie to soften unloads the others (localisation), as in a softening bar.
// A tie whose opening falls below q_max − q_u − q_c (shut past its unloading branch by a whole critical
// opening, where it carries nothing) is dropped as open: its faces have moved across the pattern — on the
// Chao flaps, torn out of the wall's plane (mode III), which the in-plane pattern does not see — and before
// session 8 such ties stayed shut with their links stretched by millimetres, joining the two sides in the
// severance test and keeping their links out of the crack map.
// The force is exactly f = (1 − D) φ |R| ∂q/∂x, so the tie's work is the area under its traction-opening
// path. The law is not objective: R stays fixed in space, and a rotation α of the tie's neighbourhood moves q
// by about (1 − cos α) times its size (hundreds of µm on a Chao flap turned by 20°, against q_c of 7–50 µm;
// at 0.8 ms on the 3 in at 34.6k, 730 shut ties had turned by a median 22°). A co-rotated tie (q and R in the
// frame of the tie's best-fit rotation Q, Kabsch) was tried in session 8: with f = (1 − D) φ Q R, which drops
// ∂Q/∂x, it is not work-conjugate, and on the 3 in Chao case its ties did −13.6 J of work by 0.8 ms (energy
// into the flaps) while the internal work fell by 58 J within 50 µs. It was taken out; an objective and
// conjugate tie needs the derivative of the polar rotation.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <vector>

#include "detfrac/core/case.hpp"
#include "detfrac/core/state_archive.hpp"

namespace detfrac::fracture {

struct CohesiveTie {
  std::vector<std::int32_t> particle;
  std::vector<Eigen::Vector3d> force_N;  // R_i at insertion (internal-force convention: resists opening)
  std::vector<Eigen::Vector3d> x0_m;     // positions at insertion
  double norm_N = 0;                     // |R|
  double q_critical_m = 0, q_max_m = 0;  // q_c and the largest opening so far
  // Lower bound on the unloading length q_u from the stability of the explicit step (insert() takes the
  // larger of it and kUnloadFraction q_c).
  double q_stable_m = 0;
  double q_unload_m = 0;  // q_u
  double area_m2 = 0;
  std::int64_t link_begin = 0, link_end = 0;  // the disc's links in LinkBreaker::broken()
  bool open = false;                          // D reached 1, or dropped: the faces are free
  bool dropped = false;  // opened by being shut past q_max − q_u − q_c, not by softening
  // The tie's own share of the booked work ∫ f_coh · du (history.csv cohesive_J): the trapezoid
  // ½ (s_prev + s) |R| (q − q_prev) per call, s = (1 − D) φ, which is exactly what the leapfrog books, since
  // f = s R and R · du = |R| dq. A physical tie's net work is never below what it has dissipated (see
  // floor_J).
  double work_J = 0;
  double q_prev_m = 0, scale_prev = 1;  // q and s at the last call (at insertion: q = 0 at full force)
  // Bounded unloading: where the tie was held, a closing call in which its branch would have taken work_J
  // below floor_J. From then on its force is zero there and the branch starts from it:
  // φ = clamp((q − q_hold)/q_u, 0, 1), a spring from zero force that gives back only what it took since, as
  // long as q_hold is above the branch's own foot q_max − q_u. (A tie that reloaded on its old branch would
  // jump from zero to s |R| in one call, and that kick turns the faces round faster than they came: a source,
  // found in session 39.) On that spring D stays: damage grows only on the softening line, which the
  // spring meets beyond the old q_max; there the hold is cleared (−∞) and the tie goes on along the line.
  // NaN after a restore from a checkpoint that had only the held flag: set to the restored q by resume_at.
  double q_hold_m = -std::numeric_limits<double>::infinity();
  bool held = false;  // q_hold_m is above q_max − q_u: the tie is on the spring from its hold
  // Bounded: the net work below which a closing call is held: the work at the tie's last point on the
  // softening line less the ½ (1 − D) |R| q_max an unloading to the origin would return from there (for a
  // tie that only softened, its dissipation ½ |R| q_max, to the trapezoids' rounding).
  double floor_J = 0;
  // Exact (fracture.cohesive_unloading = "exact"): the softening line, s = line_scale (line_end − q) /
  // (line_end − line_q), from (line_q, line_scale) to zero force at line_end; at insertion (0, 1) to q_c,
  // and then these are not read. Where a held tie's spring meets the line, the line is redrawn from there to
  // the end at which the tie has taken exactly G_c A when it opens: what it gave back before the hold, and
  // what the spring, lower than the line, did not take, are taken again on the way out (a bounded tie held
  // once opens having taken less: 1/(1 + q_u/q_c) of G_c A, 0.91, for one held at insertion).
  double line_q_m = 0, line_scale = 1, line_end_m = 0;
  bool line_redrawn = false;
  bool prev_known = true;        // false after restore_state until resume_at
  bool source_reported = false;  // its net work fell below −G_c A (see CohesiveZones::take_sources)
};

class CohesiveZones {
 public:
  static constexpr double kUnloadFraction = 0.1;
  static constexpr double kTieOmegaDt = 0.5;  // the material's own ω Δt is up to 2 time.safety = 1.6

  // bounded: a tie is held at no force in a call where following its unloading branch would take its net
  // work below its floor (CohesiveTie::floor_J; ½ |R| q_max, what it has dissipated, for a tie that only
  // softened), and reloads from zero force there as a spring that keeps D until it meets the softening
  // line (CohesiveUnloading::bounded). So from its last point on the line it gives back at most the
  // ½ (1 − D) |R| q_max a physical tie unloading to the origin stores, and the half step of the force the
  // leapfrog has already applied, ½ s_prev |R| |Δq|, in the call where it is held; on the spring, no more
  // than it took since the hold, but for the leapfrog's error where the force's slope changes (at most
  // (ω Δt)²/4 of the faces' kinetic energy per crossing).
  // exact (bounded, and more): a held tie's line is redrawn where its spring meets it, so that every tie
  // that opens by softening has taken G_c A (CohesiveTie::line_redrawn).
  // mixed: bounded for a tie whose q_u the step's stability set (q_stable > kUnloadFraction q_c, where the
  // branch could give back more than a tenth of G_c A, and all of it and more where q_stable ≫ q_c), the
  // branch law for the others, which give back at most kUnloadFraction (1 − D) G_c A per closing. A
  // diagnostic: whether the hold's force jump, a tie's whole force taken off in one call, is what runs the
  // bounded law's cracks further than the branch's (docs/validation.md, session 42).
  CohesiveZones(double energy_J_m2, CohesiveUnloading law)
      : energy_J_m2_(energy_J_m2),
        bounded_(law != CohesiveUnloading::branch),
        exact_(law == CohesiveUnloading::exact),
        mixed_(law == CohesiveUnloading::mixed) {}
  double energy_J_m2() const { return energy_J_m2_; }

  // A tie for one crack disc. Forces of (nearly) zero norm make no tie.
  void insert(CohesiveTie tie);
  // Adds the tie forces at x into f (internal-force convention), updates the damage, and appends the link
  // ranges of ties that opened fully in this call to `opened`.
  void add_forces(const std::vector<Eigen::Vector3d>& x, std::vector<Eigen::Vector3d>& f,
                  std::vector<std::pair<std::int64_t, std::int64_t>>& opened);

  std::size_t active() const { return active_.size(); }
  std::size_t inserted() const { return ties_.size(); }
  std::size_t opened() const { return opened_; }  // dropped ones included
  std::size_t dropped() const { return dropped_; }
  // Energy dissipated by the softening so far: Σ |R| q_c (D − D²/2) (the elastic unloading branch stores
  // and returns energy; it is not counted here); for a redrawn line (exact), G_c A less the line's area
  // still ahead, which is the tie's net work there. So under exact it can fall where a held tie's line is
  // redrawn: until then the held tie is counted on its old line, with what it gave back before the hold.
  double dissipated_J() const;
  // The energy the ties gave back to the particles: the sum of the negative parts of their work per call.
  // A tie starts at the full force R at q = 0 on an unloading branch of length q_u, so one whose faces close
  // gives back up to ½ (1 − D) |R| q_u that no physical state stored (the material keeps its own stress
  // through the rebuild): with q_u = q_stable > q_c that is more than the tie's whole G_c A.
  double returned_J() const { return returned_J_; }
  // ½ (1 − D) |R| q_u summed over the live ties: what they could still give back that way (bounded: no more
  // than each tie's net work above its floor_J).
  double branch_potential_J() const;
  // Ties whose net work has fallen below −G_c A since the last call, each reported once: net energy
  // sources, gave back more than they can ever dissipate (the caller warns, with where and when).
  std::vector<std::size_t> take_sources();
  const std::vector<CohesiveTie>& ties() const { return ties_; }

  // q_stable of a tie (see above) for the particle masses and the step.
  static double stable_unload_length(const CohesiveTie& tie, const std::vector<double>& mass_kg, double dt_s);

  // Checkpoint/restart, under "cohesive.*". A checkpoint written before q_stable existed (four columns of tie
  // scalars) gets it from the masses and the step of the restored solid.
  void save_state(StateArchive& a) const;
  void restore_state(const StateArchive& a, const std::vector<double>& mass_kg, double dt_s);
  // After restore_state, with the restored positions: the q and s of each live tie's last call, so that the
  // run continued books each tie's work as the run made in one go does.
  void resume_at(const std::vector<Eigen::Vector3d>& x);

 private:
  double energy_J_m2_;
  bool bounded_ = false, exact_ = false, mixed_ = false;
  // The tie is held by the bounded law's floor (all ties under bounded and exact; under mixed, those
  // whose q_u the stability set).
  bool holds(const CohesiveTie& t) const {
    return bounded_ && (!mixed_ || t.q_unload_m > kUnloadFraction * t.q_critical_m);
  }
  std::vector<CohesiveTie> ties_;
  std::vector<std::size_t> active_;  // ties not yet open
  std::size_t opened_ = 0, dropped_ = 0;
  // Adds the trapezoid work since the last call to the tie's and to returned_J_ (see CohesiveTie::work_J).
  void book_work(CohesiveTie& t, double q, double scale);
  // s = (1 − D) φ(q) on the softening line and its unloading branch, D = damage(t).
  static double branch_scale(const CohesiveTie& t, double q);
  // The softening line's s at q: 1 − q/q_c, or the redrawn line (exact); never below zero on a redrawn one.
  static double line_scale_at(const CohesiveTie& t, double q);
  // D = 1 − the line's s at q_max: q_max/q_c until the line is redrawn.
  static double damage(const CohesiveTie& t) {
    return t.line_redrawn ? 1 - line_scale_at(t, t.q_max_m) : t.q_max_m / t.q_critical_m;
  }
  // Redraws t's line from (q, s) so that the tie's work, w_J at q, reaches G_c A at its end.
  void redraw_line(CohesiveTie& t, double q, double s, double w_J) const;
  // The hold lies above the branch's own foot q_max − q_u: the tie is on the spring from its hold (held).
  static bool on_hold_spring(const CohesiveTie& t) { return t.q_hold_m > t.q_max_m - t.q_unload_m; }
  // ½ |R| q_max: what a linear tie softened to q_max has dissipated for good, whatever way it unloads; the
  // floor of a tie that only softened (given to ties restored from checkpoints without tie_floor_J).
  static double dissipated_floor_J(const CohesiveTie& t) { return 0.5 * t.norm_N * t.q_max_m; }
  // q = Σ R_k · (x_k − x_0,k) / |R|.
  static double opening_m(const CohesiveTie& t, const std::vector<Eigen::Vector3d>& x);
  double returned_J_ = 0;
  std::vector<std::size_t> sources_;
};

}  // namespace detfrac::fracture

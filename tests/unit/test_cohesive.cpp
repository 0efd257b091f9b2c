// test_cohesive.cpp — the cohesive ties of fracture/cohesive.* (Camacho & Ortiz 1996 linear softening on the
// generalised opening q of a tie's force pattern) against exact statements:
//  * a translation (Σ R = 0) neither opens nor closes a tie (the law is not objective under rotation: R stays
//    fixed in space; cohesive.hpp says why a co-rotated tie was taken out);
//  * the law: an opening s along the pattern gives the force (1 − s/q_c) R_k, and the tie opens fully at
//    s = q_c;
//  * a tie shut past its unloading branch (q < q_max − q_u) carries nothing, and one shut a whole q_c further
//    is dropped as open;
//  * the work booked per tie is the area under its force–opening path: ½ (1 − D) |R| q_u given back when it
//    shuts (returned_J), the softening's |R| q_c (D − D²/2) absorbed when it opens, and a tie whose unloading
//    branch is longer than 2 q_c gives back more than its G_c A and is reported as a source once;
//  * the bounded unloading (fracture.cohesive_unloading = "bounded"): the same forces as long as the tie's
//    net work stays above the ½ |R| q_max its softening dissipated for good, then none, so a tie gives back
//    no more than a linear tie unloading to the origin stores, ½ (1 − D) |R| q_max, but the half step of
//    the force already applied; a branch shorter than q_max is physical and followed to its end; only a call
//    that gives back is held, so a new tie starts at its full force and a held tie loads again as soon as
//    its faces part; a restart continues it exactly;
//  * the exact unloading ("exact"): bounded, but a held tie opens having taken G_c A, where a bounded one
//    held at insertion takes G_c A/(1 + q_u/q_c).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <vector>

#include "detfrac/core/state_archive.hpp"
#include "detfrac/fracture/cohesive.hpp"

using namespace detfrac;
using fracture::CohesiveTie;
using fracture::CohesiveZones;

namespace {

// Eight particles on the corners of a 3 × 2 × 1 mm box; the pattern pulls the two x-faces together with
// 100 N per particle (the internal-force convention: R resists the faces' parting). Σ R = 0, Σ x × R = 0.
CohesiveTie box_tie() {
  CohesiveTie t;
  int k = 0;
  for (double sx : {-1.0, 1.0})
    for (double sy : {-1.0, 1.0})
      for (double sz : {-1.0, 1.0}) {
        t.particle.push_back(k++);
        t.x0_m.emplace_back(1.5e-3 * sx, 1e-3 * sy, 0.5e-3 * sz);
        t.force_N.emplace_back(100.0 * sx, 0.0, 0.0);
      }
  t.area_m2 = 2e-6;
  t.link_begin = 0;
  t.link_end = 4;
  return t;
}

struct Applied {
  std::vector<Eigen::Vector3d> f;
  bool opened = false;
};

Applied apply_tie(CohesiveZones& z, const std::vector<Eigen::Vector3d>& x) {
  Applied a;
  a.f.assign(x.size(), Eigen::Vector3d::Zero());
  std::vector<std::pair<std::int64_t, std::int64_t>> opened;
  z.add_forces(x, a.f, opened);
  a.opened = !opened.empty();
  return a;
}

// Positions after an opening s along the pattern (each particle moves by s R_k/|R|, so that
// q = Σ R_k·(s R_k/|R|)/|R| = s; on the box a pure stretch along x), then a translation.
std::vector<Eigen::Vector3d> moved(const CohesiveTie& t, double s_m,
                                   const Eigen::Vector3d& shift_m = Eigen::Vector3d::Zero()) {
  double n2 = 0;
  for (const auto& r : t.force_N) n2 += r.squaredNorm();
  std::vector<Eigen::Vector3d> x;
  for (std::size_t k = 0; k < t.particle.size(); ++k)
    x.push_back(t.x0_m[k] + s_m * t.force_N[k] / std::sqrt(n2) + shift_m);
  return x;
}

const double kG = 12e3;  // J/m^2

}  // namespace

TEST(Cohesive, ATranslationNeitherOpensNorClosesATie) {
  CohesiveZones z(kG, CohesiveUnloading::branch);
  z.insert(box_tie());
  const auto& t = z.ties().front();
  const auto a = apply_tie(z, moved(t, 0.0, Eigen::Vector3d(4e-3, -2e-3, 7e-3)));
  EXPECT_FALSE(a.opened);
  for (std::size_t k = 0; k < a.f.size(); ++k)
    EXPECT_LT((a.f[k] - t.force_N[k]).norm(), 1e-9 * t.force_N[k].norm()) << "particle " << k;
  EXPECT_LT(z.ties().front().q_max_m, 1e-12 * t.q_critical_m) << "Σ R = 0: no damage from a translation";
}

TEST(Cohesive, OpeningSoftensLinearlyAndOpensAtTheCriticalOpening) {
  CohesiveZones z(kG, CohesiveUnloading::branch);
  z.insert(box_tie());
  const auto& t = z.ties().front();
  // q_c = 2 G_c A / |R|: the work to open the tie, ½ |R| q_c, is G_c A.
  const double nR = std::sqrt(8.0) * 100.0;
  ASSERT_NEAR(t.q_critical_m, 2 * kG * 2e-6 / nR, 1e-15);
  const double s = 0.4 * t.q_critical_m;
  const auto a = apply_tie(z, moved(t, s, Eigen::Vector3d(1e-3, 0, 0)));
  EXPECT_FALSE(a.opened);
  for (std::size_t k = 0; k < a.f.size(); ++k)
    EXPECT_LT((a.f[k] - 0.6 * t.force_N[k]).norm(), 1e-6 * 100.0) << "(1 − D) R, D = 0.4";
  EXPECT_TRUE(apply_tie(z, moved(t, 1.0001 * t.q_critical_m)).opened) << "open at q = q_c";
}

TEST(Cohesive, ATieShutByACriticalOpeningPastItsUnloadingBranchIsDropped) {
  for (double past : {0.99, 1.01}) {
    CohesiveZones z(kG, CohesiveUnloading::branch);
    z.insert(box_tie());
    const auto& t = z.ties().front();
    const double qc = t.q_critical_m, qu = t.q_unload_m;
    ASSERT_GT(qu, 0);
    EXPECT_FALSE(apply_tie(z, moved(t, 0.3 * qc)).opened);
    // Back below the unloading branch: no force, still shut.
    const auto shut = apply_tie(z, moved(t, 0.3 * qc - qu - 0.5 * qc));
    EXPECT_FALSE(shut.opened);
    for (const auto& f : shut.f) EXPECT_EQ(f.norm(), 0.0) << "a shut tie carries nothing";
    const auto a = apply_tie(z, moved(t, 0.3 * qc - qu - past * qc));
    EXPECT_EQ(a.opened, past > 1) << past << " q_c past the unloading branch";
    EXPECT_EQ(z.ties().front().dropped, past > 1);
    EXPECT_EQ(z.dropped(), past > 1 ? 1u : 0u);
  }
}

namespace {

// Drives the tie along q_k = q_from + (q_to − q_from) k/steps, k = 1..steps.
void sweep(CohesiveZones& z, const CohesiveTie& t, double q_from, double q_to, int steps) {
  for (int k = 1; k <= steps; ++k) apply_tie(z, moved(t, q_from + (q_to - q_from) * k / steps));
}

}  // namespace

TEST(Cohesive, ATieShutFromFullForceGivesBackHalfItsForceTimesTheUnloadingLength) {
  CohesiveZones z(kG, CohesiveUnloading::branch);
  z.insert(box_tie());
  const auto& t = z.ties().front();
  const double nR = t.norm_N, qu = t.q_unload_m;
  EXPECT_NEAR(z.branch_potential_J(), 0.5 * nR * qu, 1e-12 * nR * qu);
  // To −q_u in 1000 steps, then on to −1.5 q_u (short of the drop at −q_u − q_c): the force is linear in q
  // on each side of the kink at −q_u, where a step ends, so the trapezoid is exact.
  sweep(z, t, 0.0, -qu, 1000);
  sweep(z, t, -qu, -1.5 * qu, 500);
  EXPECT_FALSE(t.open);
  EXPECT_NEAR(z.returned_J(), 0.5 * nR * qu, 1e-9 * nR * qu);
  EXPECT_NEAR(t.work_J, -0.5 * nR * qu, 1e-9 * nR * qu) << "a net source: no physical state held it";
  EXPECT_EQ(z.take_sources().size(), 0u) << "q_u = 0.1 q_c: ½ |R| q_u is a tenth of G_c A";
}

TEST(Cohesive, OpenedThenShutTheTieKeepsWhatItDissipatedLessWhatTheBranchGivesBack) {
  CohesiveZones z(kG, CohesiveUnloading::branch);
  z.insert(box_tie());
  const auto& t = z.ties().front();
  const double nR = t.norm_N, qc = t.q_critical_m, qu = t.q_unload_m, D = 0.3;
  sweep(z, t, 0.0, D * qc, 3000);
  EXPECT_NEAR(t.work_J, nR * qc * (D - 0.5 * D * D), 1e-6 * nR * qc) << "softening, (1 − q/q_c)|R| dq";
  EXPECT_NEAR(z.returned_J(), 0.0, 1e-12 * nR * qc);
  sweep(z, t, D * qc, D * qc - qu, 1000);
  EXPECT_NEAR(z.returned_J(), 0.5 * (1 - D) * nR * qu, 1e-9 * nR * qc);
  EXPECT_NEAR(t.work_J, z.dissipated_J() - 0.5 * (1 - D) * nR * qu, 1e-6 * nR * qc);
}

TEST(Cohesive, ATieWhoseBranchGivesBackMoreThanItsFractureEnergyIsReportedOnce) {
  CohesiveZones z(kG, CohesiveUnloading::branch);
  auto tie = box_tie();
  const double nR = std::sqrt(8.0) * 100.0, qc = 2 * kG * tie.area_m2 / nR;
  tie.q_stable_m = 3 * qc;  // ½ |R| q_u = 3 G_c A
  z.insert(tie);
  const auto& t = z.ties().front();
  ASSERT_NEAR(t.q_unload_m, 3 * qc, 1e-15);
  sweep(z, t, 0.0, -0.3 * qc, 30);  // gives back 0.3 |R| q_c − ½ 0.09 |R| q_c / 3 = 0.285 |R| q_c < G_c A
  EXPECT_EQ(z.take_sources().size(), 0u);
  sweep(z, t, -0.3 * qc, -1.5 * qc, 120);  // 1.5 − 0.375 = 1.125 |R| q_c > ½ |R| q_c = G_c A
  const auto s = z.take_sources();
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0], 0u);
  sweep(z, t, -1.5 * qc, -2.0 * qc, 50);
  EXPECT_EQ(z.take_sources().size(), 0u) << "reported once";
}

TEST(Cohesive, ABoundedTieShutFromFullForceGivesBackOnlyTheHalfStepAlreadyApplied) {
  CohesiveZones z(kG, CohesiveUnloading::bounded);
  z.insert(box_tie());
  const auto& t = z.ties().front();
  const double nR = t.norm_N, qu = t.q_unload_m;
  // The first call after insertion: the leapfrog has applied the full force R over the step to q = −q_u/1000,
  // booked as ½ (1 + s) |R| Δq < 0, so the tie is held at no force; the step's booked work is then ½ |R| Δq.
  const auto first = apply_tie(z, moved(t, -qu / 1000));
  for (const auto& f : first.f) EXPECT_EQ(f.norm(), 0.0);
  EXPECT_TRUE(t.held);
  sweep(z, t, -qu / 1000, -1.5 * qu, 1499);
  EXPECT_FALSE(t.open);
  EXPECT_NEAR(z.returned_J(), 0.5 * nR * qu / 1000, 1e-12 * nR * qu)
      << "against ½ |R| q_u on the branch (ATieShutFromFullForce…)";
  EXPECT_NEAR(t.work_J, -0.5 * nR * qu / 1000, 1e-12 * nR * qu);
}

namespace {

// A tie whose unloading branch, from D = 0.1, holds ½ 0.9 |R| 3 q_c = 1.35 |R| q_c, 30 times the
// ½ (1 − D) |R| q_max = 0.045 |R| q_c a linear tie unloading to the origin from there stores.
CohesiveTie long_branch_tie() {
  auto tie = box_tie();
  tie.q_stable_m = 3 * 2 * kG * tie.area_m2 / (std::sqrt(8.0) * 100.0);
  return tie;
}

// The bounded zones as restored from a checkpoint of z written without the entries `drop` (an older layout).
CohesiveZones restored_without(const CohesiveZones& z, std::initializer_list<const char*> drop) {
  StateArchive a;
  z.save_state(a);
  for (const char* k : drop) a.erase(k);
  CohesiveZones r(kG, CohesiveUnloading::bounded);
  r.restore_state(a, std::vector<double>(8, 1e-6), 1e-8);
  return r;
}

// Opens the tie to D q_c in 1000 steps, then shuts it in steps of q_u/4000 until it is held; the opening
// then.
double open_then_hold(CohesiveZones& z, const CohesiveTie& t, double D) {
  sweep(z, t, 0.0, D * t.q_critical_m, 1000);
  double q = D * t.q_critical_m;
  while (!t.held) apply_tie(z, moved(t, q -= t.q_unload_m / 4000));
  return q;
}

}  // namespace

TEST(Cohesive, ABoundedTieFollowsTheBranchWhileItsWorkLastsThenCarriesNothingAndLoadsAgain) {
  CohesiveZones bounded(kG, CohesiveUnloading::bounded), branch(kG, CohesiveUnloading::branch);
  bounded.insert(long_branch_tie());
  branch.insert(long_branch_tie());
  const auto& t = bounded.ties().front();
  const double nR = t.norm_N, qc = t.q_critical_m, qu = t.q_unload_m, D = 0.1;
  ASSERT_NEAR(qu, 3 * qc, 1e-15);
  const int n = 4000;
  const double dq = (D * qc - (D * qc - qu)) / n;
  sweep(bounded, t, 0.0, D * qc, 1000);
  sweep(branch, branch.ties().front(), 0.0, D * qc, 1000);
  const double absorbed = nR * qc * (D - 0.5 * D * D);
  ASSERT_NEAR(t.work_J, absorbed, 1e-6 * absorbed);
  // Shut along the branch: the forces are the branch's until the net work would fall below the
  // ½ |R| q_max = 0.05 |R| q_c the softening dissipated for good.
  int held_from = -1;
  for (int k = 1; k <= n; ++k) {
    const auto x = moved(t, D * qc - dq * k);
    const auto a = apply_tie(bounded, x), b = apply_tie(branch, x);
    if (t.held) {
      if (held_from < 0) held_from = k;
      for (const auto& f : a.f) EXPECT_EQ(f.norm(), 0.0) << "step " << k;
    } else {
      ASSERT_LT(held_from, 0) << "held once, held until the faces part again";
      for (std::size_t i = 0; i < a.f.size(); ++i) EXPECT_EQ((a.f[i] - b.f[i]).norm(), 0.0) << "step " << k;
    }
  }
  ASSERT_GT(held_from, 0);
  // The branch's force falls as s = (1 − D)(1 − x), x = j/n at step j, so it has given back
  // (1 − D) |R| q_u (x − x²/2); that reaches the stored ½ D (1 − D) |R| q_c = 0.045 |R| q_c at
  // x = 1 − √(1 − 2 · 0.045/2.7), step 67.2 of the 4000: the tie is held from the step after.
  const double floor = 0.5 * nR * D * qc, stored = absorbed - floor;
  ASSERT_NEAR(stored, 0.5 * D * (1 - D) * nR * qc, 1e-12 * absorbed);
  EXPECT_NEAR(held_from, n * (1 - std::sqrt(1 - 2 * stored / ((1 - D) * nR * qu))), 1);
  const double half_step = 0.5 * (1 - D) * nR * dq;
  EXPECT_GT(t.work_J, floor - half_step)
      << "gave back what it stored, and at most the half step already applied";
  EXPECT_LT(t.work_J, floor + 1e-12 * absorbed + half_step);
  EXPECT_LT(branch.ties().front().work_J, -absorbed) << "the branch itself is a net source here";
  // The faces part again: below the hold nothing; above it the tie loads as a spring from zero force at
  // the hold, q_h = D q_c − 68 dq, with the branch's stiffness, on the same q_max.
  const double q_h = D * qc - held_from * dq;
  EXPECT_NEAR(t.q_hold_m, q_h, 1e-12 * qc);
  const auto below = apply_tie(bounded, moved(t, q_h - 0.01 * qu));
  for (const auto& f : below.f) EXPECT_EQ(f.norm(), 0.0);
  const auto up = apply_tie(bounded, moved(t, q_h + 0.01 * qu));  // still below q_max = q_h + 0.017 q_u
  EXPECT_TRUE(t.held) << "on the branch from its hold";
  for (std::size_t i = 0; i < up.f.size(); ++i)
    EXPECT_NEAR((up.f[i] - 0.01 * (1 - D) * t.force_N[i]).norm(), 0.0, 1e-9 * 100)
        << "s = (1 − D) φ, φ = 0.01";
}

// A branch shorter than the opening (q_u = 0.55 q_c < q_max = 0.6 q_c) gives back ½ (1 − D) |R| q_u =
// 0.11 |R| q_c, just less than the ½ (1 − D) |R| q_max = 0.12 |R| q_c an unloading to the origin stores: a
// physical path, which the bounded law follows force for force, past its foot too (where both carry
// nothing), ending 0.01 |R| q_c above its floor.
TEST(Cohesive, ABoundedTieWhoseBranchIsShorterThanItsOpeningIsTheBranch) {
  CohesiveZones bounded(kG, CohesiveUnloading::bounded), branch(kG, CohesiveUnloading::branch);
  auto tie = box_tie();
  tie.q_stable_m = 0.55 * 2 * kG * tie.area_m2 / (std::sqrt(8.0) * 100.0);
  bounded.insert(tie);
  branch.insert(tie);
  const auto& t = bounded.ties().front();
  const double nR = t.norm_N, qc = t.q_critical_m, qu = t.q_unload_m, D = 0.6;
  ASSERT_NEAR(qu, 0.55 * qc, 1e-15 * qc);
  sweep(bounded, t, 0.0, D * qc, 1000);
  sweep(branch, branch.ties().front(), 0.0, D * qc, 1000);
  const double w_open = t.work_J, r_open = bounded.returned_J();
  const int n = 2000;
  const double q_end = D * qc - 2 * qu;  // the branch's foot at step 1000; the drop is at q_max − q_u − q_c
  for (int k = 1; k <= n; ++k) {
    const auto x = moved(t, D * qc + (q_end - D * qc) * k / n);
    const auto a = apply_tie(bounded, x), b = apply_tie(branch, x);
    ASSERT_FALSE(t.held) << "step " << k;
    for (std::size_t i = 0; i < a.f.size(); ++i) ASSERT_EQ((a.f[i] - b.f[i]).norm(), 0.0) << "step " << k;
  }
  EXPECT_FALSE(t.open);
  const double given = bounded.returned_J() - r_open;
  EXPECT_NEAR(given, 0.5 * (1 - D) * nR * qu, 1e-9 * nR * qu);
  EXPECT_NEAR(t.work_J, w_open - given, 1e-12 * w_open);
  EXPECT_NEAR(t.work_J - 0.5 * nR * D * qc, 0.01 * nR * qc, 1e-9 * nR * qc) << "0.01 |R| q_c above the floor";
}

// Two ways a tie's net work sits a little below zero without the tie giving anything back in the call: the
// insertion's pre-booked half-kick of closing faces (Solid books ½ Δt R · v½ into work_J before the first
// call, at q = 0), and the half step a held call leaves. Neither call lowers the net work, so neither is
// held: the new tie carries its full force, and a held tie whose faces part, however slowly, loads at once.
TEST(Cohesive, ABoundedTieIsHeldOnlyInACallThatGivesBack) {
  {
    CohesiveZones z(kG, CohesiveUnloading::bounded);
    auto tie = box_tie();
    tie.work_J = -1e-9;  // faces closing during the insertion step
    z.insert(tie);
    const auto& t = z.ties().front();
    const auto a = apply_tie(z, moved(t, 0.0));
    EXPECT_FALSE(t.held);
    for (std::size_t k = 0; k < a.f.size(); ++k) EXPECT_EQ((a.f[k] - t.force_N[k]).norm(), 0.0) << k;
  }
  // A new tie whose faces close in its first call: held, its net work the half step below zero.
  CohesiveZones z(kG, CohesiveUnloading::bounded);
  z.insert(box_tie());
  const auto& t = z.ties().front();
  const double qu = t.q_unload_m, q_shut = -0.01 * qu;
  apply_tie(z, moved(t, q_shut));
  ASSERT_TRUE(t.held);
  ASSERT_NEAR(t.work_J, 0.5 * t.norm_N * q_shut, 1e-12 * t.norm_N * qu) << "the held call's half step";
  // Part the faces at a twentieth of the closing speed: loaded from the first call, as a spring from zero
  // force at the hold, the work rising by the area under it.
  const double w_held = t.work_J;
  double w = t.work_J, q = q_shut;
  for (int k = 1; k <= 40; ++k) {
    q -= q_shut / 20;
    const auto a = apply_tie(z, moved(t, q));
    const double s = std::clamp((q - q_shut) / qu, 0.0, 1.0) * (1 - t.q_max_m / t.q_critical_m);
    ASSERT_GT(s, 0.0);
    for (std::size_t i = 0; i < a.f.size(); ++i)
      EXPECT_NEAR((a.f[i] - s * t.force_N[i]).norm(), 0.0, 1e-9 * 100) << "call " << k;
    EXPECT_GT(t.work_J, w) << "call " << k;
    w = t.work_J;
  }
  // Past q = 0 the spring is still far below the softening line, so D stays 0 and the area is that of the
  // spring, ½ |R| (q − q_shut)²/q_u (exact trapezoids on a line).
  EXPECT_EQ(t.q_max_m, 0.0);
  const double spring = 0.5 * t.norm_N * (q - q_shut) * (q - q_shut) / qu;
  EXPECT_NEAR(t.work_J - w_held, spring, 1e-9 * spring);
}

TEST(Cohesive, ABoundedTieHeldAtACheckpointContinuesExactlyAfterTheRestart) {
  CohesiveZones z(kG, CohesiveUnloading::bounded);
  z.insert(long_branch_tie());
  const auto& t = z.ties().front();
  const double qc = t.q_critical_m, qu = t.q_unload_m;
  sweep(z, t, 0.0, 0.1 * qc, 100);
  sweep(z, t, 0.1 * qc, 0.1 * qc - 0.5 * qu, 500);
  ASSERT_TRUE(t.held);
  StateArchive a;
  z.save_state(a);
  const std::vector<double> mass(8, 1e-6);
  CohesiveZones r(kG, CohesiveUnloading::bounded);
  r.restore_state(a, mass, 1e-8);
  const double q_now = 0.1 * qc - 0.5 * qu;
  r.resume_at(moved(t, q_now));
  ASSERT_TRUE(r.ties().front().held);
  // Down a little more (no force on both), then up past the hold (both load from it), and down again: the
  // same forces and work to the last bit.
  const double q_h = t.q_hold_m;
  ASSERT_GT(q_h, q_now + 0.4 * qu);
  bool loaded = false;
  for (double q :
       {q_now - 0.01 * qu, q_now - 0.02 * qu, q_h + 0.01 * qu, q_h + 0.02 * qu, q_h + 0.005 * qu}) {
    const auto x = moved(t, q);
    const auto fa = apply_tie(z, x), fb = apply_tie(r, x);
    for (std::size_t i = 0; i < fa.f.size(); ++i) EXPECT_EQ((fa.f[i] - fb.f[i]).norm(), 0.0) << q;
    EXPECT_EQ(z.ties().front().work_J, r.ties().front().work_J) << q;
    EXPECT_EQ(z.ties().front().held, r.ties().front().held) << q;
    loaded = loaded || fa.f.front().norm() > 0;
  }
  EXPECT_TRUE(loaded);
  EXPECT_EQ(r.ties().front().q_hold_m, q_h);
}

// A checkpoint from before session 34 has no work per tie. Restored, a tie takes the softening's work
// |R| q_c (D − D²/2) as if it had given nothing back (the least it can have booked at that q_max on a
// branch-free path), not zero, which would leave it below the bounded floor ½ |R| q_max and hold it at once.
TEST(Cohesive, ATieFromACheckpointWithoutItsWorkTakesTheSofteningsWork) {
  CohesiveZones z(kG, CohesiveUnloading::bounded);
  z.insert(box_tie());
  const auto& t = z.ties().front();
  const double nR = t.norm_N, qc = t.q_critical_m, D = 0.3;
  sweep(z, t, 0.0, D * qc, 300);
  CohesiveZones r = restored_without(z, {"cohesive.tie_work_J", "cohesive.tie_source_reported"});
  EXPECT_NEAR(r.ties().front().work_J, nR * qc * (D - 0.5 * D * D), 1e-12 * nR * qc);
  r.resume_at(moved(t, D * qc));
  apply_tie(r, moved(t, D * qc - 0.001 * t.q_unload_m));
  EXPECT_FALSE(r.ties().front().held) << "a short closing on the branch is well above the floor";
}

// A held tie nudged open, in the leapfrog's own dynamics. The box's particles (1 mg each) get a small parting
// speed v0 along the pattern and no force but the tie's. A physical tie at zero force is a spring from zero:
// it turns the faces back and returns at most the kinetic energy they brought, whatever the step. A tie that
// reloads on its old branch instead jumps from zero to s |R| in one call, and the kick s |R| Δt/m turns the
// faces round at up to that speed: here 10 times v0, a hundredfold kinetic energy, from nothing (the source
// ties of session 39's first floored runs). The step is the stability limit's ω Δt = 0.5 of the branch.
TEST(Cohesive, AHeldTieNudgedOpenReturnsNoMoreThanTheKineticEnergyItWasGiven) {
  CohesiveZones z(kG, CohesiveUnloading::bounded);
  z.insert(long_branch_tie());
  const auto& t = z.ties().front();
  const double nR = t.norm_N, qc = t.q_critical_m, qu = t.q_unload_m, D = 0.1;
  double q = open_then_hold(z, t, D);
  const double m_kg = 1e-6, s = 1 - D;
  const double omega = std::sqrt(s * nR / (qu * m_kg)), dt = 0.5 / omega;
  // q is a coordinate along the unit pattern R_k/|R|, so its mass is each particle's m.
  const double v0 = 0.1 * s * nR * dt / m_kg;
  auto x = moved(t, q);
  std::vector<Eigen::Vector3d> v(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) v[k] = v0 * t.force_N[k] / nR;
  auto ke = [&] {
    double e = 0;
    for (const auto& vk : v) e += 0.5 * m_kg * vk.squaredNorm();
    return e;
  };
  const double ke0 = ke();
  double ke_max = ke0;
  for (int n = 0; n < 400; ++n) {
    for (std::size_t k = 0; k < x.size(); ++k) x[k] += dt * v[k];
    const auto a = apply_tie(z, x);
    for (std::size_t k = 0; k < x.size(); ++k) v[k] -= dt * a.f[k] / m_kg;  // f resists the parting
    ke_max = std::max(ke_max, ke());
  }
  // The swing, v0/ω = 0.05 q_u, stays far below where the spring meets the softening line (0.24 q_u above
  // the hold), so D stays and the spring is linear. The leapfrog conserves a linear spring's discrete energy;
  // what it does not is the call that straddles the foot, where the force's slope changes, which can move
  // the kinetic energy by up to (ω Δt)²/4 = 1/16 of itself each way (review of 511d9fa; its scan of v0 found
  // at most 4.5 %).
  const double leapfrog = 1 + 0.25 * 0.25;
  EXPECT_NEAR(t.q_max_m, D * qc, 1e-12 * qc) << "no damage on the spring";
  EXPECT_LT(ke_max, leapfrog * ke0) << "the tie gave the faces " << ke_max / ke0
                                    << " times their kinetic energy";
  EXPECT_GT(ke(), ke0 / leapfrog) << "and turned them back elastically: the faces leave the hold closing";
  EXPECT_LT(v.front().dot(t.force_N.front()), 0.0);
}

// A held tie opened all the way. On the spring from its hold D stays (q_max = 0.1 q_c) until the spring
// (1 − D)(q − q_hold)/q_u meets the softening line 1 − q/q_c at q* = (q_c + 0.3 q_hold)/1.3 (q_u = 3 q_c);
// from there it softens along the line and opens at q_c. So it takes the spring's ½ (1 − D) |R| (q* −
// q_hold)²/q_u and the line's ½ |R| q_c (1 − q*/q_c)² more: a tie held once still dissipates its G_c A on the
// way out, but for what it gave back before the hold. (Letting D grow on the spring opened it at q_c having
// taken a fifth of that: review of 511d9fa.)
TEST(Cohesive, AHeldTieOpenedAllTheWayMeetsTheSofteningLineAndOpensAtTheCriticalOpening) {
  CohesiveZones z(kG, CohesiveUnloading::bounded);
  z.insert(long_branch_tie());
  const auto& t = z.ties().front();
  const double nR = t.norm_N, qc = t.q_critical_m, qu = t.q_unload_m, D = 0.1;
  double q = open_then_hold(z, t, D);
  const double q_hold = t.q_hold_m, w_hold = t.work_J;
  ASSERT_NEAR(q_hold, q, 1e-12 * qc);
  const double q_star = (qc + (1 - D) * q_hold * qc / qu) / (1 + (1 - D) * qc / qu);
  const double spring = 0.5 * (1 - D) * nR * (q_star - q_hold) * (q_star - q_hold) / qu;
  const double line = 0.5 * nR * qc * (1 - q_star / qc) * (1 - q_star / qc);
  const int n = 200000;
  double s_prev = 0, jump = 0;
  bool opened = false;
  for (int k = 1; k <= n && !opened; ++k) {
    const double qk = q_hold + (1.001 * qc - q_hold) * k / n;
    const auto a = apply_tie(z, moved(t, qk));
    opened = a.opened;
    if (!opened) {
      const double s = a.f.front().norm() / t.force_N.front().norm();
      jump = std::max(jump, std::abs(s - s_prev));
      s_prev = s;
      if (qk < q_star * (1 - 1e-6)) {
        EXPECT_TRUE(t.held) << qk / qc;
      } else if (qk > q_star * (1 + 1e-6)) {
        EXPECT_FALSE(t.held) << qk / qc;
      }
    }
  }
  ASSERT_TRUE(opened);
  EXPECT_FALSE(t.dropped);
  EXPECT_NEAR(t.work_J - w_hold, spring + line, 1e-4 * (spring + line));
  EXPECT_LT(jump, 1e-4) << "the force is continuous where the spring meets the line";
}

// A checkpoint written before the hold and the floor were kept (before 511d9fa and this change) has only
// the held flag. Restored, the tie's hold is put at the restored opening (no force below it, the spring
// above) and its floor at ½ |R| q_max.
TEST(Cohesive, AHeldTieFromACheckpointWithoutItsHoldIsHeldWhereItIsRestored) {
  CohesiveZones z(kG, CohesiveUnloading::bounded);
  z.insert(long_branch_tie());
  const auto& t = z.ties().front();
  const double nR = t.norm_N, qc = t.q_critical_m, qu = t.q_unload_m, D = 0.1;
  sweep(z, t, 0.0, D * qc, 100);
  sweep(z, t, D * qc, D * qc - 0.5 * qu, 500);
  ASSERT_TRUE(t.held);
  CohesiveZones r = restored_without(z, {"cohesive.tie_hold_m", "cohesive.tie_floor_J"});
  const auto& u = r.ties().front();
  EXPECT_NEAR(u.floor_J, 0.5 * nR * D * qc, 1e-15 * nR * qc);
  const double q_now = D * qc - 0.5 * qu;
  r.resume_at(moved(t, q_now));
  EXPECT_NEAR(u.q_hold_m, q_now, 1e-12 * qc);
  EXPECT_TRUE(u.held);
  for (const auto& f : apply_tie(r, moved(t, q_now - 0.01 * qu)).f) EXPECT_EQ(f.norm(), 0.0);
  const auto up = apply_tie(r, moved(t, q_now + 0.01 * qu));
  for (std::size_t i = 0; i < up.f.size(); ++i)
    EXPECT_NEAR((up.f[i] - 0.01 * (1 - D) * t.force_N[i]).norm(), 0.0, 1e-9 * 100);
}

namespace {

// Opens the tie from q in steps of q_c/20000 until it opens; its net work then.
double open_from(CohesiveZones& z, const CohesiveTie& t, double q) {
  while (!apply_tie(z, moved(t, q += t.q_critical_m / 20000)).opened) {
  }
  return t.work_J;
}

}  // namespace

// A tie held at insertion (its faces close in the first call, as for half the ties of the Chao runs) and then
// opened all the way. Bounded: the spring from the hold h, (q − h)/q_u, meets the line 1 − q/q_c at
// q* = (q_u + h) q_c/(q_u + q_c), and the tie opens having taken ½ |R| h (the half step) + ½ |R| (q* −
// h)²/q_u
// + ½ |R| q_c (1 − q*/q_c)², which for h → 0 is G_c A/(1 + q_u/q_c): 0.909 G_c A at q_u = 0.1 q_c (the
// median of the opened ties of the shipped 1 in and the regression deck: 0.910 and 0.909). Exact: the line
// is redrawn from the call q_l where the spring is found past it, with s_l = 1 − q_l/q_c, to
// q_end = q_l + 2 (G_c A − W_l)/(s_l |R|), W_l = ½ |R| h + ½ |R| (q_l − h)²/q_u (the half step and the
// spring), which for h → 0 is q_c + q_u; the tie opens there having taken G_c A. The trapezoids are exact
// but in the calls that straddle a kink (≈ |R| Δq²/q_u, 1e-8 G_c A at Δq = q_c/20000), so the figures are
// held to 1e-8 of G_c A, well below the half step (1e-4) and this call's trapezoid (0.9e-4), which a
// redraw that left either out would miss by.
TEST(Cohesive, AnExactTieHeldAtInsertionOpensHavingTakenItsWholeFractureEnergy) {
  for (bool exact : {false, true}) {
    CohesiveZones z(kG, exact ? CohesiveUnloading::exact : CohesiveUnloading::bounded);
    z.insert(box_tie());
    const auto& t = z.ties().front();
    const double nR = t.norm_N, qc = t.q_critical_m, qu = t.q_unload_m, GcA = kG * t.area_m2;
    ASSERT_NEAR(qu, 0.1 * qc, 1e-12 * qc);
    const double h = -qu / 1000;
    apply_tie(z, moved(t, h));
    ASSERT_TRUE(t.held);
    double q = h;
    while (t.held) apply_tie(z, moved(t, q += qc / 20000));
    if (exact) {
      ASSERT_TRUE(t.line_redrawn);
      const double ql = t.line_q_m, wl = 0.5 * nR * h + 0.5 * nR * (ql - h) * (ql - h) / qu;
      EXPECT_NEAR(ql, q, 1e-12 * qc);
      EXPECT_NEAR(t.line_scale, 1 - ql / qc, 1e-12);
      EXPECT_NEAR(t.line_end_m, ql + 2 * (GcA - wl) / ((1 - ql / qc) * nR), 1e-6 * qc);
      EXPECT_NEAR(t.line_end_m, qc + qu, 2e-3 * qc) << "h → 0: q_c + q_u";
    }
    const double w = open_from(z, t, q);
    EXPECT_FALSE(t.dropped);
    const double q_star = (qu + h) * qc / (qu + qc);
    const double bounded = 0.5 * nR * h + 0.5 * nR * (q_star - h) * (q_star - h) / qu +
                           0.5 * nR * qc * (1 - q_star / qc) * (1 - q_star / qc);
    if (exact) {
      EXPECT_NEAR(w, GcA, 1e-8 * GcA) << "the bounded law's " << bounded / GcA << " of G_c A";
    } else {
      EXPECT_NEAR(w, bounded, 1e-8 * GcA);
      EXPECT_NEAR(bounded / GcA, 1 / 1.1, 2e-3);
      EXPECT_FALSE(t.line_redrawn);
    }
    EXPECT_NEAR(z.dissipated_J(), GcA, 1e-12 * GcA) << "opened by softening: the whole line behind it";
  }
}

// Held twice: from D = 0.1 (q_u = 3 q_c, so the spring meets the line near 0.78 q_c), then, softened on by
// 0.02 q_c, again. An exact tie still opens having taken G_c A (to 1e-8, as above), with its line redrawn
// twice, and a bounded one short of it. A tie that is shut and opened again without a hold (its branch
// shorter than q_max) is the same under both laws to the last bit, force for force.
TEST(Cohesive, AnExactTieHeldTwiceStillOpensHavingTakenItsFractureEnergy) {
  CohesiveZones exact(kG, CohesiveUnloading::exact), bounded(kG, CohesiveUnloading::bounded);
  exact.insert(long_branch_tie());
  bounded.insert(long_branch_tie());
  std::vector<double> w;
  for (CohesiveZones* z : {&exact, &bounded}) {
    const auto& t = z->ties().front();
    const double qc = t.q_critical_m, qu = t.q_unload_m;
    double q = open_then_hold(*z, t, 0.1);
    while (t.held) apply_tie(*z, moved(t, q += qc / 20000));  // the spring meets the line
    const double first_line_q = t.line_q_m;
    EXPECT_EQ(t.line_redrawn, z == &exact);
    const double q_soft = q + 0.02 * qc;
    sweep(*z, t, q, q_soft, 400);
    q = q_soft;
    for (int k = 0; k < 40000 && !t.held; ++k) apply_tie(*z, moved(t, q -= qu / 4000));
    ASSERT_TRUE(t.held) << "held again";
    ASSERT_FALSE(t.open);
    w.push_back(open_from(*z, t, q));
    if (z == &exact) {
      EXPECT_GT(t.line_q_m, first_line_q) << "redrawn a second time";
    }
  }
  const double GcA = kG * exact.ties().front().area_m2;
  EXPECT_NEAR(w[0], GcA, 1e-8 * GcA);
  EXPECT_LT(w[1], 0.95 * GcA) << "bounded: " << w[1] / GcA;

  CohesiveZones e2(kG, CohesiveUnloading::exact), b2(kG, CohesiveUnloading::bounded);
  e2.insert(box_tie());
  b2.insert(box_tie());
  const auto& te = e2.ties().front();
  const double qc = te.q_critical_m, qu = te.q_unload_m;
  std::vector<double> path;
  for (int k = 1; k <= 600; ++k) path.push_back(0.3 * qc * k / 600);             // soften to D = 0.3
  for (int k = 1; k <= 500; ++k) path.push_back(0.3 * qc - 0.5 * qu * k / 500);  // half way down the branch
  for (int k = 1; k <= 3000; ++k) path.push_back(0.3 * qc - 0.5 * qu + 0.8 * qc * k / 3000);  // past q_c
  for (double qk : path) {
    const auto x = moved(te, qk);
    const auto fe = apply_tie(e2, x), fb = apply_tie(b2, x);
    for (std::size_t i = 0; i < x.size(); ++i) ASSERT_EQ(fe.f[i], fb.f[i]);
    ASSERT_FALSE(b2.ties().front().held) << "a branch shorter than q_max is followed, not held";
  }
  EXPECT_EQ(te.work_J, b2.ties().front().work_J);
  EXPECT_TRUE(te.open);
  EXPECT_FALSE(te.line_redrawn);
}

// A checkpoint written while an exact tie is on its redrawn line continues it exactly.
TEST(Cohesive, AnExactTieOnItsRedrawnLineContinuesExactlyAfterARestart) {
  CohesiveZones z(kG, CohesiveUnloading::exact);
  z.insert(box_tie());
  const auto& t = z.ties().front();
  const double qc = t.q_critical_m;
  double q = -t.q_unload_m / 1000;
  apply_tie(z, moved(t, q));
  while (t.held) apply_tie(z, moved(t, q += qc / 20000));
  sweep(z, t, q, 0.5 * qc, 1000);
  ASSERT_TRUE(t.line_redrawn);
  StateArchive a;
  z.save_state(a);
  CohesiveZones r(kG, CohesiveUnloading::exact);
  r.restore_state(a, std::vector<double>(8, 1e-6), 1e-8);
  r.resume_at(moved(t, 0.5 * qc));
  const auto& u = r.ties().front();
  EXPECT_TRUE(u.line_redrawn);
  EXPECT_EQ(u.line_end_m, t.line_end_m);
  EXPECT_EQ(open_from(r, u, 0.5 * qc), open_from(z, t, 0.5 * qc));
}

// The dissipation booked for an exact tie on a redrawn line is G_c A less the line's area still ahead, which
// is its net work there; dropped from there (shut past its branch by a whole q_c) it keeps that, not G_c A
// (review: counting every open redrawn tie as fully softened booked 1.0 G_c A for a tie that had taken 0.19
// of it).
TEST(Cohesive, AnExactTieDroppedAfterItsRedrawKeepsOnlyWhatItDissipated) {
  CohesiveZones z(kG, CohesiveUnloading::exact);
  z.insert(box_tie());
  const auto& t = z.ties().front();
  const double qc = t.q_critical_m, qu = t.q_unload_m, GcA = kG * t.area_m2;
  double q = -qu / 1000;
  apply_tie(z, moved(t, q));
  while (t.held) apply_tie(z, moved(t, q += qc / 20000));
  sweep(z, t, q, 0.2 * qc, 2000);
  ASSERT_TRUE(t.line_redrawn);
  const double w_line = t.work_J;
  EXPECT_NEAR(z.dissipated_J(), w_line, 1e-8 * GcA) << "on the line: its net work";
  EXPECT_LT(w_line, 0.3 * GcA);
  for (int k = 0; k < 100000 && !t.open; ++k) apply_tie(z, moved(t, 0.2 * qc - (k + 1) * qc / 2000));
  ASSERT_TRUE(t.dropped);
  EXPECT_NEAR(z.dissipated_J(), w_line, 1e-8 * GcA) << "dropped: the line behind it, not G_c A";
}

// mixed: a tie whose q_u is the law's own tenth of q_c follows the branch law force for force, one whose q_u
// the stability set (3 q_c) the bounded law's, on the same path: opened to 0.05 q_c (below q_u, so that the
// bounded law holds even the short one: a branch no longer than the opening returns no more than the origin
// stores, and is never held), shut past the hold, reopened and opened fully. The path must tell the two laws
// apart for both ties (review): the law mixed does not follow is held there and differs in some force.
TEST(Cohesive, AMixedTieIsTheBranchLawWhereItsUnloadingIsItsOwnAndBoundedWhereTheStepSetIt) {
  const std::vector<double> path_qc = {0.05, -0.1, 0.3, 0.2, 1.01};  // q / q_c at the path's corners
  for (const bool stiff_step : {false, true}) {
    const auto tie = stiff_step ? long_branch_tie() : box_tie();
    CohesiveZones mixed(kG, CohesiveUnloading::mixed), branch(kG, CohesiveUnloading::branch),
        bounded(kG, CohesiveUnloading::bounded);
    for (auto* z : {&mixed, &branch, &bounded}) z->insert(tie);
    CohesiveZones& same = stiff_step ? bounded : branch;
    CohesiveZones& other = stiff_step ? branch : bounded;
    const auto& t = mixed.ties().front();
    const double qc = t.q_critical_m;
    ASSERT_NEAR(t.q_unload_m, stiff_step ? 3 * qc : 0.1 * qc, 1e-15 * qc);
    bool mixed_held = false, bounded_held = false, other_differs = false;
    double q = 0;
    for (const double corner : path_qc) {
      const double dq = (corner * qc - q) / 2000;
      for (int k = 0; k < 2000 && !t.open; ++k) {
        const auto x = moved(t, q += dq);
        const auto a = apply_tie(mixed, x), b = apply_tie(same, x), c = apply_tie(other, x);
        mixed_held |= t.held;
        bounded_held |= bounded.ties().front().held;
        ASSERT_EQ(a.opened, b.opened);
        for (std::size_t i = 0; i < a.f.size(); ++i) {
          ASSERT_EQ((a.f[i] - b.f[i]).norm(), 0.0) << q / qc;
          other_differs |= (a.f[i] - c.f[i]).norm() > 1e-6 * 100;
        }
      }
    }
    EXPECT_TRUE(bounded_held) << "the path holds this tie under the bounded law";
    EXPECT_EQ(mixed_held, stiff_step) << "under mixed the long branch is held, the short one never";
    EXPECT_TRUE(other_differs) << "the path tells the law mixed does not follow from the one it does";
    EXPECT_TRUE(t.open);
    EXPECT_EQ(t.work_J, same.ties().front().work_J);
    EXPECT_EQ(mixed.returned_J(), same.returned_J());
  }
}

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
//    branch is longer than 2 q_c gives back more than its G_c A and is reported as a source once.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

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
  CohesiveZones z(kG);
  z.insert(box_tie());
  const auto& t = z.ties().front();
  const auto a = apply_tie(z, moved(t, 0.0, Eigen::Vector3d(4e-3, -2e-3, 7e-3)));
  EXPECT_FALSE(a.opened);
  for (std::size_t k = 0; k < a.f.size(); ++k)
    EXPECT_LT((a.f[k] - t.force_N[k]).norm(), 1e-9 * t.force_N[k].norm()) << "particle " << k;
  EXPECT_LT(z.ties().front().q_max_m, 1e-12 * t.q_critical_m) << "Σ R = 0: no damage from a translation";
}

TEST(Cohesive, OpeningSoftensLinearlyAndOpensAtTheCriticalOpening) {
  CohesiveZones z(kG);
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
    CohesiveZones z(kG);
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
  CohesiveZones z(kG);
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
  CohesiveZones z(kG);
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
  CohesiveZones z(kG);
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

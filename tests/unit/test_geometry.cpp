// test_geometry.cpp — notched-tube particles: nodal volumes sum to the exact annular wall volume
// π(r_o² − r_i²)L minus the slot's annular-sector volume α(r_o² − (r_o − d)²)L_n (α = w/(2 r_o));
// inner areas to 2π r_i L minus the slot footprint; no particle in the slot; end sets.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "detfrac/core/deck.hpp"
#include "detfrac/geometry/tube.hpp"

using namespace detfrac;
constexpr double kPi = std::numbers::pi;

namespace {

Case make_case(const std::vector<std::string>& sets) {
  return deck::load_text("", "test.toml", sets).value;
}

double exact_volume(const Case& c) {
  const double ri = c.tube.inner_radius_m, ro = c.tube.outer_radius_m();
  double v = kPi * (ro * ro - ri * ri) * c.tube.length_m;
  if (c.notch.enabled) {
    const double alpha = c.notch.width_m / (2 * ro), rn = ro - c.notch.depth_m;
    v -= alpha * (ro * ro - rn * rn) * c.notch.length_m;
  }
  return v;
}

double exact_inner_area(const Case& c) {
  const double ri = c.tube.inner_radius_m, ro = c.tube.outer_radius_m();
  double a = 2 * kPi * ri * c.tube.length_m;
  if (c.notch.enabled && c.notch.depth_m >= c.tube.wall_thickness_m)
    a -= c.notch.width_m / ro * ri * c.notch.length_m;  // 2α r_i L_n
  return a;
}

bool in_slot_independent(const Case& c, const Eigen::Vector3d& x) {
  if (!c.notch.enabled) return false;
  const double r = std::hypot(x.x(), x.y());
  double dth = std::atan2(x.y(), x.x()) - c.notch.theta_rad;
  dth = std::remainder(dth, 2 * kPi);
  return r > c.tube.outer_radius_m() - c.notch.depth_m &&
         std::abs(dth) * c.tube.outer_radius_m() < 0.5 * c.notch.width_m &&
         std::abs(x.z() - c.notch.z_center_m) < 0.5 * c.notch.length_m;
}

void check_tube(const Case& c) {
  const auto t = geometry::build_tube(c);
  double v = 0, a = 0;
  for (double x : t.volume_m3) v += x;
  for (double x : t.inner_area_m2) a += x;
  EXPECT_NEAR(v / exact_volume(c), 1.0, 1e-9);
  EXPECT_NEAR(a / exact_inner_area(c), 1.0, 1e-9);
  for (std::size_t i = 0; i < t.size(); ++i) {
    ASSERT_FALSE(in_slot_independent(c, t.position_m[i])) << "particle " << i << " lies in the slot";
    ASSERT_GT(t.volume_m3[i], 0.0);
    const double r = std::hypot(t.position_m[i].x(), t.position_m[i].y());
    ASSERT_GT(r, c.tube.inner_radius_m);
    ASSERT_LT(r, c.tube.outer_radius_m());
  }
  for (std::size_t k = 0; k < t.inner.size(); ++k) {
    EXPECT_EQ(t.layer[static_cast<std::size_t>(t.inner[k])], 0);
    const auto& x = t.position_m[static_cast<std::size_t>(t.inner[k])];
    const Eigen::Vector3d er(x.x(), x.y(), 0.0);
    EXPECT_NEAR(t.inner_normal[k].dot(er.normalized()), -1.0, 1e-12);
  }
}

}  // namespace

TEST(Tube, ChaoNotchesVolumesAndAreas) {
  for (const char* len : {"25.4 mm", "50.8 mm", "76.2 mm"}) {
    SCOPED_TRACE(len);
    const Case c = make_case({std::string("notch.length=\"") + len + "\"", "particles.spacing=\"1.5 mm\""});
    check_tube(c);
    const auto t = geometry::build_tube(c);
    EXPECT_GT(t.removed, 0) << "the notch removed no lattice site";
  }
}

TEST(Tube, MoreLayersJitterAndOffsetNotch) {
  check_tube(make_case({"particles.layers=5", "particles.spacing=\"2 mm\"", "particles.jitter=0.3",
                        "particles.seed=7", "notch.theta=\"33 deg\"", "notch.width=\"1.7 mm\"",
                        "notch.z_center=\"300 mm\""}));
}

TEST(Tube, ThroughWallSlotRemovesInnerArea) {
  const Case c =
      make_case({"notch.depth=\"0.89 mm\"", "notch.width=\"2.5 mm\"", "particles.spacing=\"1.5 mm\"",
                 "tube.length=\"0.2 m\"", "notch.z_center=\"0.1 m\"", "notch.length=\"30 mm\""});
  check_tube(c);
  const auto t = geometry::build_tube(c);
  EXPECT_GT(t.slot_footprint_m2, 0.0);
}

TEST(Tube, IntactLatticeCountsAndEnds) {
  const Case c = make_case({"notch.enabled=false", "particles.spacing=\"1.5 mm\""});
  const auto t = geometry::build_tube(c);
  const int nt = static_cast<int>(std::lround(2 * kPi * c.tube.mean_radius_m() / 1.5e-3));
  const int nz = static_cast<int>(std::lround(c.tube.length_m / 1.5e-3));
  EXPECT_EQ(t.lattice.n_theta, nt);
  EXPECT_EQ(t.lattice.n_z, nz);
  EXPECT_EQ(t.size(), static_cast<std::size_t>(nt) * nz * 3);
  EXPECT_EQ(t.upstream_end.size(), static_cast<std::size_t>(nt) * 3);
  EXPECT_EQ(t.downstream_end.size(), static_cast<std::size_t>(nt) * 3);
  EXPECT_EQ(t.inner.size(), static_cast<std::size_t>(nt) * nz);
  EXPECT_EQ(t.removed, 0);
  check_tube(c);
}

TEST(Tube, SlotSegmentTest) {
  const Case c = make_case({});
  const double ro = c.tube.outer_radius_m(), rm = ro - 0.1e-3, z = c.notch.z_center_m;
  const double dth = 1.5e-3 / c.tube.mean_radius_m();
  // A link across the slot near the outer surface crosses it; one through the ligament below does not.
  EXPECT_TRUE(geometry::segment_crosses_slot(c, rm, -dth, z, rm, dth, z));
  EXPECT_FALSE(geometry::segment_crosses_slot(c, c.tube.inner_radius_m + 0.1e-3, -dth, z,
                                              c.tube.inner_radius_m + 0.1e-3, dth, z));
  // Beyond the notch ends nothing is blocked.
  EXPECT_FALSE(geometry::segment_crosses_slot(c, rm, -dth, z + 0.03, rm, dth, z + 0.03));
}

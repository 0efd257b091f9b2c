// test_openings.cpp — the open area of a cracked wall (fracture/openings.*, the vent area of
// load.venting = "coupled", docs/theory.md §5) against the geometry of a prescribed opening.
//
// A straight crack of length L opened by w (the two faces translated apart along its normal) has the open
// area L w, whatever its direction. Each case cuts the lattice along a line of particles with crack discs
// (LinkBreaker::crack, the faces' particles kept on the − side), moves the two sides apart by w, and
// checks WallOpenings::measure against L w:
//  * a ring cut (normal e_z): the links along z are parallel to the opening, so the total is 2π r₀ w
//    exactly (r₀ the inner layer's radius);
//  * an axial cut the whole length (normal e_θ): the links round the tube are chords at dθ/2 to e_θ, so
//    every bin holds w cos(dθ/2) per unit length exactly;
//  * a helical cut along the lattice diagonal (one column and one ring per step, at atan(r₀dθ/dz) to the
//    axis): per step one link round the tube (gap w dz/ℓ, standing for h_z) and one along it (gap
//    w r₀dθ/ℓ, standing for r₀dθ) together give w ℓ, ℓ the diagonal step, so away from the tube ends every
//    bin holds w ℓ/dz per unit length, to within the chord factor 1 − cos(dθ/2);
// and that a crack closed again (w = 0) opens nothing, that a link broken after the time measured does not
// count, and that a bin never opens more than the circumference 2π R_i.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "detfrac/fracture/openings.hpp"
#include "sim.hpp"

using namespace detfrac;
using detfrac::test::Sim;

namespace {

constexpr double kBin_m = 1e-3;
constexpr double kOpening_m = 1e-8;  // w ≪ h: a link's gap is w times its projection on the normal, to O(w/h)

std::vector<std::string> tube_deck() {
  return {"tube.length=\"60 mm\"",        "tube.ends=\"free\"",    "notch.enabled=false",
          "particles.spacing=\"1.5 mm\"", "fracture.enabled=true", "time.end=\"1 us\""};
}

Eigen::Vector3d e_theta(double th) {
  return {-std::sin(th), std::cos(th), 0.0};
}

// A cut: which particles lie on it (their discs are placed with `normal`), which side the rest are on, and
// the opening direction of a particle (the relative displacement across the cut is w times it).
struct Cut {
  std::function<bool(std::size_t)> on;
  std::function<bool(std::size_t)> plus;  // strictly on the side the normal points to
  std::function<Eigen::Vector3d(std::size_t)> normal;
};

struct Opened {
  std::vector<double> area_m2_per_m;
  int inner_nn_broken = 0;  // nearest-neighbour links of the inner layer that the cut broke
};

Opened open_cut(Sim& sim, const Cut& cut, double w_m, double measure_at_s = 0.0) {
  const auto& tube = sim.setup.tube;
  const auto& X = tube.position_m;
  const auto& lat = tube.lattice;
  auto& br = *sim.breaker;
  const double coplanar_m = 0.05 * std::min(lat.dz_m, lat.dtheta_rad * sim.c().tube.inner_radius_m);
  for (std::size_t k = 0; k < X.size(); ++k)
    if (cut.on(k)) br.crack(k, cut.normal(k), 0.0, coplanar_m);
  std::vector<Eigen::Vector3d> x(X);
  for (std::size_t k = 0; k < X.size(); ++k) x[k] += 0.5 * w_m * (cut.plus(k) ? 1.0 : -1.0) * cut.normal(k);
  Opened out;
  for (const auto& l : br.broken()) {
    const auto a = static_cast<std::size_t>(l.a), b = static_cast<std::size_t>(l.b);
    if (tube.layer[a] != 0 || tube.layer[b] != 0) continue;
    const int dth = std::abs(tube.i_theta[a] - tube.i_theta[b]), dz = std::abs(tube.i_z[a] - tube.i_z[b]);
    out.inner_nn_broken += (dz == 0 && (dth == 1 || dth == lat.n_theta - 1)) || (dth == 0 && dz == 1);
  }
  fracture::WallOpenings openings(tube, sim.c().tube.inner_radius_m);
  out.area_m2_per_m.assign(static_cast<std::size_t>(std::ceil(sim.c().tube.length_m / kBin_m)), 0.0);
  openings.measure(br, x, measure_at_s, kBin_m, out.area_m2_per_m);
  return out;
}

double total_m2(const std::vector<double>& a) {
  double s = 0;
  for (double v : a) s += v * kBin_m;
  return s;
}

double inner_layer_radius_m(const Sim& sim) {
  const auto& tube = sim.setup.tube;
  for (std::size_t k = 0; k < tube.size(); ++k)
    if (tube.layer[k] == 0) return std::hypot(tube.position_m[k].x(), tube.position_m[k].y());
  return 0;
}

int mod(int a, int n) {
  return ((a % n) + n) % n;
}

Cut ring_cut(const Sim& sim) {
  const auto& tube = sim.setup.tube;
  const int m = tube.lattice.n_z / 2;  // the cut runs through ring m; ring m + 1 is across it
  return {[&tube, m](std::size_t k) { return tube.i_z[k] == m; },
          [&tube, m](std::size_t k) { return tube.i_z[k] > m; },
          [](std::size_t) { return Eigen::Vector3d(0, 0, 1); }};
}

}  // namespace

TEST(Openings, RingCutOpensTheCircumferenceTimesTheGap) {
  Sim sim(tube_deck());
  const auto& lat = sim.setup.tube.lattice;
  const auto out = open_cut(sim, ring_cut(sim), kOpening_m);
  EXPECT_EQ(out.inner_nn_broken, lat.n_theta) << "one link along z per column crosses the cut";
  const double r0 = inner_layer_radius_m(sim);
  const double expected = 2 * std::numbers::pi * r0 * kOpening_m;
  EXPECT_NEAR(total_m2(out.area_m2_per_m) / expected, 1.0, 1e-9);
  std::printf("ring cut: %.6e m^2 against 2 pi r0 w = %.6e m^2\n", total_m2(out.area_m2_per_m), expected);
}

TEST(Openings, AxialCutOpensTheLengthTimesTheGapInEveryBin) {
  Sim sim(tube_deck());
  const auto& tube = sim.setup.tube;
  const auto& lat = tube.lattice;
  const int j = 0;
  const double th_j = lat.theta0_rad + j * lat.dtheta_rad;
  const Cut cut{[&tube, j](std::size_t k) { return tube.i_theta[k] == j; },
                [&tube, j, &lat](std::size_t k) {
                  const int d = mod(tube.i_theta[k] - j, lat.n_theta);
                  return d >= 1 && d <= lat.n_theta / 2;
                },
                [th_j](std::size_t) { return e_theta(th_j); }};
  const auto out = open_cut(sim, cut, kOpening_m);
  EXPECT_EQ(out.inner_nn_broken, lat.n_z) << "one link round the tube per ring crosses the cut";
  const double per_m = kOpening_m * std::cos(0.5 * lat.dtheta_rad);
  double worst = 0;
  for (double v : out.area_m2_per_m) worst = std::max(worst, std::abs(v / per_m - 1));
  EXPECT_LT(worst, 1e-6) << "every bin: w cos(dθ/2) per unit length";
  EXPECT_NEAR(total_m2(out.area_m2_per_m) / (sim.c().tube.length_m * per_m), 1.0, 1e-6);
  std::printf("axial cut: worst bin off w cos(dtheta/2) by %.2e\n", worst);
}

TEST(Openings, HelicalCutOpensItsLengthTimesTheGapAwayFromTheEnds) {
  Sim sim(tube_deck());
  const auto& tube = sim.setup.tube;
  const auto& lat = tube.lattice;
  const int n = lat.n_theta;
  // On the cut: i_z − i_θ ≡ 0 (mod n_θ), a helix of n_θ dz pitch. The next site along it is one column and
  // one ring on; the + side is one ring up or one column back.
  auto d = [&tube, n](std::size_t k) { return mod(tube.i_z[k] - tube.i_theta[k], n); };
  auto normal = [&tube, &lat](std::size_t k) {
    const double th = lat.theta0_rad + tube.i_theta[k] * lat.dtheta_rad;
    const double r = std::hypot(tube.position_m[k].x(), tube.position_m[k].y());
    return Eigen::Vector3d(-lat.dz_m * e_theta(th) + r * lat.dtheta_rad * Eigen::Vector3d::UnitZ())
        .normalized();
  };
  const Cut cut{[d](std::size_t k) { return d(k) == 0; },
                [d, n](std::size_t k) { return d(k) >= 1 && d(k) < n / 2; }, normal};
  const auto out = open_cut(sim, cut, kOpening_m);
  EXPECT_EQ(out.inner_nn_broken, 2 * lat.n_z - 1)
      << "per ring one link round the tube and one along it (none past the last ring)";
  const double r0 = inner_layer_radius_m(sim);
  const double step_m = std::hypot(r0 * lat.dtheta_rad, lat.dz_m);
  const double angle_deg = std::atan2(r0 * lat.dtheta_rad, lat.dz_m) * 180 / std::numbers::pi;
  const double per_m = kOpening_m * step_m / lat.dz_m;  // crack length per unit length of tube × w
  const double chord = 1 - std::cos(0.5 * lat.dtheta_rad);
  double worst = 0;
  int interior = 0;
  for (std::size_t k = 0; k < out.area_m2_per_m.size(); ++k) {
    const double z_lo = k * kBin_m, z_hi = z_lo + kBin_m;
    if (z_lo < 2 * lat.dz_m || z_hi > sim.c().tube.length_m - 2 * lat.dz_m) continue;
    worst = std::max(worst, std::abs(out.area_m2_per_m[k] / per_m - 1));
    ++interior;
  }
  EXPECT_GT(interior, 40);
  EXPECT_LT(worst, chord + 1e-6) << "interior bins: w × crack length per unit length";
  std::printf(
      "helical cut at %.1f deg to the axis: worst interior bin off w l/dz by %.2e (chord bound %.2e)\n",
      angle_deg, worst, chord);
}

TEST(Openings, ClosedOrLaterCracksOpenNothingAndABinNeverExceedsTheCircumference) {
  {
    Sim sim(tube_deck());
    EXPECT_EQ(total_m2(open_cut(sim, ring_cut(sim), 0.0).area_m2_per_m), 0.0) << "a closed crack";
  }
  {
    Sim sim(tube_deck());
    EXPECT_EQ(total_m2(open_cut(sim, ring_cut(sim), kOpening_m, -1e-9).area_m2_per_m), 0.0)
        << "links cut at t = 0 do not count at t < 0";
  }
  {
    Sim sim(tube_deck());
    const auto& lat = sim.setup.tube.lattice;
    const auto out = open_cut(sim, ring_cut(sim), 10 * lat.dz_m);  // 2π r₀ w / dz ≫ 2π R_i per metre
    double top = 0;
    for (double v : out.area_m2_per_m) top = std::max(top, v);
    EXPECT_DOUBLE_EQ(top, 2 * std::numbers::pi * sim.c().tube.inner_radius_m);
  }
}

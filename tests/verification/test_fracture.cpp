// test_fracture.cpp — link-breaking fracture (fracture/links.*, issue 6) against exact statements:
//  * one crack disc through a particle of a stretched tube breaks exactly the links of its support whose
//    endpoints lie on opposite sides of the plane and which meet it within one spacing of the particle (the
//    particle's own links to the + side included), both directions of each;
//  * after that, the MLS functions of every rebuilt particle still reproduce linear fields exactly
//    (Σ N_J = 1, Σ N_J X_J = X_I, Σ X_J ⊗ ∇N_J = I) over its remaining neighbours, and every broken link
//    carries zero N and ∇N in both directions (no coupling across the crack); the rebuild leaves the stored
//    energy unchanged (F and r are continued across it); the run then stays finite;
//  * with the threshold above the peak stress of a run, not one link breaks.
//  * a notched tube under static pressure cracks first in the notch ligament, the crack runs axially past
//    both notch ends slower than the Rayleigh wave, reproduction holds after breaking, and the energy
//    balance (released energy and cohesive work counted) stays within 1 %; with a cohesive law the opened
//    ties have dissipated G_c times their area.
//  * the through-thickness stress of the criterion (fracture.stress = "through_thickness") keeps the membrane
//    stress of a uniform expansion exactly and removes the bending stress of an inextensional ovalisation
//    (Kirchhoff-Love kinematics: hoop strain 3cζ cos2θ/(R(R+ζ)), zero on the mid-surface, whose volume
//    average over cell-centred layers vanishes identically);
//  * a particle left with no basis (linked only to its own column) is cut loose in the step after its
//    rebuild;
//  * erosion makes a particle past a failure limit stress-free and cuts it loose, and no other;
//  * an intact tube pulled at one end severs in one circumferential crack where the reflected wave first
//    passes the threshold, and nowhere else;
//  * the work of the nodal forces equals the work of the particles' stresses on their own deformation
//    (Σ_J f_J · du_J = Σ_I V_I P_I : dF_I, an identity of the discretisation) on a notched
//    thermo-viscoplastic tube, to round-off before cracking and, with fracture.corrected_forces =
//    "conjugate", after it; the kinematic gather of the rebuilt rows breaks it;
//  * the ligament (the fewest particles whose removal severs two sets, Menger) is exactly the number of
//    particles left bridging a cut, and 0 exactly when severed.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "sim.hpp"

using namespace detfrac;
using detfrac::test::Sim;

namespace {

// Al tube, held axially upstream, pulled downstream at `speed` (ramped over 1 µs). The pull sends an axial
// wave σ_i = ρ c0 v upstream (c0 = √(E/ρ) = 5.04 km/s); at the held end it reflects with the same sign and
// the stress there doubles. At 13 m/s σ_i = 178 MPa = 0.65 σ0: the incident wave, with its numerical
// overshoot, stays below the threshold σ0 everywhere, and only the reflection (2σ_i = 1.3 σ0) passes it, in a
// narrow band at the held end. One ring cracks there, the wave reflects from the fresh free surface as a
// release, and nothing else may break. (Under a slow pull the whole tube reaches σ0 together and the
// location of the break is decided by round-off, which makes no test.)
std::vector<std::string> pulled(double threshold_factor, const std::string& end,
                                const std::string& speed = "13 m/s", const std::string& length = "60 mm") {
  return {"tube.length=\"" + length + "\"",
          "tube.ends=\"free\"",
          "notch.enabled=false",
          "particles.spacing=\"1.5 mm\"",
          "boundary.downstream_velocity=\"" + speed + "\"",
          "boundary.ramp=\"1 us\"",
          "fracture.enabled=true",
          "fracture.threshold_factor=" + std::to_string(threshold_factor),
          "time.end=\"" + end + "\"",
          R"(probe=[{name="ez", z="30 mm", theta="90 deg", quantity="axial_strain"}])"};
}

// Linear reproduction over the remaining neighbours of every damaged particle with a regular basis, and the
// largest |N|, |∇N| left on a broken link (both directions).
struct Reproduction {
  double worst = 0, worst_dead = 0;
  int checked = 0;
};
Reproduction check_reproduction(const Sim& sim) {
  const auto& X = sim.setup.tube.position_m;
  const auto& nb = sim.setup.neighbours;
  const auto& sh = sim.setup.shapes;
  const auto& br = *sim.breaker;
  Reproduction out;
  for (std::size_t i = 0; i < X.size(); ++i) {
    if (br.damage(i) == 0 || sh.basis_terms[i] == 0) continue;
    double pu = 0;
    Eigen::Vector3d xr = Eigen::Vector3d::Zero();
    Eigen::Matrix3d G = Eigen::Matrix3d::Zero();
    for (auto k = nb.offset[i]; k < nb.offset[i + 1]; ++k) {
      const auto uk = static_cast<std::size_t>(k);
      const auto& Xj = X[static_cast<std::size_t>(nb.index[uk])];
      if (!br.alive()[uk]) {
        out.worst_dead = std::max({out.worst_dead, std::abs(sh.N[uk]), sh.dN[uk].norm(),
                                   std::abs(sh.N_t[static_cast<std::size_t>(sh.transpose[uk])])});
        continue;
      }
      pu += sh.N[uk];
      xr += sh.N[uk] * (Xj - X[i]);
      G += (Xj - X[i]) * sh.dN[uk].transpose();
    }
    out.worst =
        std::max({out.worst, std::abs(pu - 1), xr.norm() / 1.5e-3, (G - Eigen::Matrix3d::Identity()).norm()});
    ++out.checked;
  }
  return out;
}

void expect_reproduction(const Reproduction& rep, int min_checked) {
  EXPECT_GT(rep.checked, min_checked);
  EXPECT_LT(rep.worst, 1e-10) << "linear reproduction after breaking";
  EXPECT_EQ(rep.worst_dead, 0.0) << "a broken link still couples its particles";
}

}  // namespace

TEST(Fracture, PulledTubeSeversCircumferentially) {
  Sim sim(pulled(1.0, "30 us"));
  const auto& tube = sim.setup.tube;
  double t_sever = -1, incident = 0;
  std::int64_t steps = 0;
  sim.run([&](double t, const std::vector<double>& v) {
    // The incident wave at mid-length (the reflection reaches it only after 17 µs): the test's premise.
    if (t < 15e-6) incident = std::max(incident, v[0] * 69e9);
    if (t_sever < 0 && sim.breaker->broken_links() > 0 && ++steps % 20 == 0 &&
        sim.breaker->severed(tube.upstream_end, tube.downstream_end))
      t_sever = t;
  });
  EXPECT_GT(incident, 0.5 * 275e6) << "premise: the reflection doubles the incident wave past σ0";
  EXPECT_LT(incident, 0.8 * 275e6) << "premise: the incident wave stays well below σ0";
  const auto& br = *sim.breaker;
  ASSERT_GT(br.broken_links(), 0) << "nothing broke";
  EXPECT_TRUE(br.severed(tube.upstream_end, tube.downstream_end)) << "the tube is still in one piece";
  const auto cracks = br.cracks();
  ASSERT_FALSE(cracks.empty());
  const auto biggest =
      *std::max_element(cracks.begin(), cracks.end(), [](auto& a, auto& b) { return a.links < b.links; });
  EXPECT_GT(biggest.theta_extent_deg, 340.0) << "a severing crack must run round the tube";
  EXPECT_EQ(cracks.size(), 1u) << "one crack, nothing else breaks";
  EXPECT_LT(biggest.z_max_m - biggest.z_min_m, 4 * 1.5e-3) << "circumferential: narrow in z";
  EXPECT_LT(biggest.z_max_m, 10e-3) << "at the held end, where the reflection first passes σ0";
  EXPECT_LT(br.free_particles(), 10);
  std::printf(
      "pulled tube: %lld broken links, %zu cracks, biggest %lld links, theta extent %.1f deg, "
      "z %.2f..%.2f mm, severed at %.2f us, rebuilt rows %lld, incident wave %.0f MPa\n",
      static_cast<long long>(br.broken_links()), cracks.size(), static_cast<long long>(biggest.links),
      biggest.theta_extent_deg, 1e3 * biggest.z_min_m, 1e3 * biggest.z_max_m, 1e6 * t_sever,
      static_cast<long long>(br.rebuilt_rows_total()), incident / 1e6);
  RecordProperty("broken_links", std::to_string(br.broken_links()));
  RecordProperty("theta_extent_deg", std::to_string(biggest.theta_extent_deg));

  const auto rep = check_reproduction(sim);
  expect_reproduction(rep, 50);
  const int checked = rep.checked;
  const double worst = rep.worst;
  EXPECT_LT(sim.solid->energies().balance_error(), 0.01) << "energy balance with breaking";
  std::printf("reproduction after breaking: %d particles, worst %.2e; energy balance %.2e, released %.3g J\n",
              checked, worst, sim.solid->energies().balance_error(), sim.solid->energies().fracture_J);
}

TEST(Fracture, ThresholdAboveThePeakBreaksNothing) {
  // The severing run with the threshold at 3σ0. The test's premise, checked: the largest σ1 anywhere in
  // the tube (sampled every 10 steps) passes σ0, which broke the tube at factor 1, and stays below 3σ0.
  Sim sim(pulled(3.0, "30 us"));
  double peak = 0;
  std::int64_t steps = 0;
  sim.run([&](double, const std::vector<double>&) {
    if (++steps % 10) return;
    for (std::size_t i = 0; i < sim.solid->size(); ++i) {
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
      eig.computeDirect(sim.solid->cauchy_stress(i), Eigen::EigenvaluesOnly);
      peak = std::max(peak, eig.eigenvalues()(2));
    }
  });
  EXPECT_GT(peak, 275e6) << "the run must load the tube past the factor-1 threshold";
  EXPECT_LT(peak, 3 * 275e6) << "the test's premise: the peak stays below the threshold";
  EXPECT_EQ(sim.breaker->broken_links(), 0);
  std::printf("threshold 3 sigma0: largest sigma_1 in the tube %.0f MPa, %lld broken links\n", peak / 1e6,
              static_cast<long long>(sim.breaker->broken_links()));
}

namespace {
// A 40 mm clamped tube, fracture on but a threshold no stress reaches (the tests place discs themselves),
// stretched axially by 0.2 % so that breaking links releases force.
const std::vector<std::string> kStretchedTube = {"tube.length=\"40 mm\"",
                                                 "tube.ends=\"clamped\"",
                                                 "notch.enabled=false",
                                                 "particles.spacing=\"1.5 mm\"",
                                                 "time.end=\"1 s\"",
                                                 "fracture.enabled=true",
                                                 "fracture.threshold_factor=100",
                                                 "probe=[]"};

void stretch_axially(Sim& sim) {
  std::vector<Eigen::Vector3d> x = sim.solid->reference();
  for (auto& xi : x) xi.z() *= 1.002;
  sim.solid->set_positions(x);
}

// The mid-wall particle nearest (z = 20 mm, θ = 0).
std::size_t mid_wall_particle(const std::vector<Eigen::Vector3d>& X) {
  std::size_t K = 0;
  double best = 1e9;
  for (std::size_t i = 0; i < X.size(); ++i) {
    const double d =
        std::abs(X[i].z() - 0.02) + std::abs(X[i].y()) + std::abs(std::hypot(X[i].x(), X[i].y()) - 0.0202);
    if (d < best) best = d, K = i;
  }
  return K;
}
}  // namespace

TEST(Fracture, OneDiscBreaksCrossingLinksAndKeepsReproduction) {
  Sim sim(kStretchedTube);
  stretch_axially(sim);
  const auto& X = sim.setup.tube.position_m;
  const auto& nb = sim.setup.neighbours;
  const auto& sh = sim.setup.shapes;
  // Cracked with a tilted normal (no lattice symmetry).
  const std::size_t K = mid_wall_particle(X);
  const Eigen::Vector3d normal = Eigen::Vector3d(0.1, 0.2, 1.0).normalized();
  auto& br = *sim.breaker;
  const int n_broken = br.crack(K, normal, 0.0);
  ASSERT_GT(n_broken, 20);
  // Independent count: members of K's support (K included), pairs linked, opposite sides (K on the − side).
  std::vector<std::int32_t> members(nb.index.begin() + nb.offset[K], nb.index.begin() + nb.offset[K + 1]);
  auto side = [&](std::int32_t j) { return (X[static_cast<std::size_t>(j)] - X[K]).dot(normal); };
  auto side_plus = [&](std::int32_t j) { return side(j) > 1e-12; };
  // The disc: one in-plane spacing √(R̄ Δθ Δz) around X_K (Solid::kDiscRadiusSpacings).
  const auto& lat = sim.setup.tube.lattice;
  const double disc = std::sqrt(sim.c().tube.mean_radius_m() * lat.dtheta_rad * lat.dz_m);
  auto within_disc = [&](std::int32_t a, std::int32_t b) {
    const auto& Xa = X[static_cast<std::size_t>(a)];
    const auto& Xb = X[static_cast<std::size_t>(b)];
    const Eigen::Vector3d hit = Xa + side(a) / (side(a) - side(b)) * (Xb - Xa);
    return (hit - X[K]).norm() <= disc;
  };
  int expected = 0;
  for (auto a : members)
    for (auto k = nb.offset[static_cast<std::size_t>(a)]; k < nb.offset[static_cast<std::size_t>(a) + 1];
         ++k) {
      const auto b = nb.index[static_cast<std::size_t>(k)];
      if (b <= a || !std::binary_search(members.begin(), members.end(), b)) continue;
      const bool crosses = side_plus(a) != side_plus(b) && within_disc(a, b);
      expected += crosses;
      const bool dead = !br.alive()[static_cast<std::size_t>(k)];
      EXPECT_EQ(dead, crosses) << "link " << a << "-" << b;
      EXPECT_EQ(dead, !br.alive()[static_cast<std::size_t>(sh.transpose[static_cast<std::size_t>(k)])]);
    }
  EXPECT_EQ(n_broken, expected);

  for (int k = 0; k < 200; ++k) sim.solid->step(sim.timers);  // rebuild happens in the first step
  for (std::size_t i = 0; i < X.size(); ++i)
    if (br.damage(i) > 0) {
      ASSERT_NE(sh.basis_terms[i], 0) << "one disc must not cut a particle loose";
    }
  const auto rep = check_reproduction(sim);
  expect_reproduction(rep, 20);
  const int checked = rep.checked;
  const double worst = rep.worst;
  for (const auto& xi : sim.solid->position()) ASSERT_TRUE(xi.allFinite());
  // F and the stabilisation residual are continued across the rebuild, so the rebuild itself neither stores
  // nor releases energy (exact up to round-off).
  const auto& en = sim.solid->energies();
  EXPECT_LT(std::abs(en.fracture_J), 1e-9 * en.strain_energy_J) << "the rebuild changed the stored energy";
  std::printf("one disc: %d links broken (independent count %d), %d rebuilt particles, reproduction %.2e\n",
              n_broken, expected, checked, worst);
  RecordProperty("reproduction_after_breaking", std::to_string(worst));
}

namespace {

// A 60 mm clamped Al tube with a 10 mm axial notch (0.6 mm of the 0.89 mm wall) at mid-length under a
// static internal pressure ramped to 5 MPa over 50 µs (about two breathing periods, so the overshoot is
// small). The intact wall's hoop stress p R̄/h = 114 MPa × (1 + overshoot) stays below the threshold
// σ0 = 275 MPa; the notch's 0.29 mm ligament carries about three times as much and breaks first.
std::vector<std::string> notched(const std::string& energy) {
  return {"tube.length=\"60 mm\"",
          "tube.ends=\"clamped\"",
          "notch.z_center=\"30 mm\"",
          "notch.length=\"10 mm\"",
          "notch.depth=\"0.6 mm\"",
          "notch.width=\"0.3 mm\"",
          "particles.spacing=\"1.5 mm\"",
          "load.source=\"static\"",
          "load.pressure=\"5 MPa\"",
          "load.ramp=\"50 us\"",
          "fracture.enabled=true",
          "fracture.threshold_factor=1",
          "fracture.energy=\"" + energy + "\"",
          "time.end=\"75 us\"",
          R"(probe=[{name="hoop", z="10 mm", theta="180 deg", quantity="hoop_strain"}])"};
}

struct NotchedRun {
  double hoop_peak_before_break = 0;
  std::vector<fracture::Crack> cracks;
  double first_break_s = 0, first_z_m = 0, first_theta_deg = 0;
};

NotchedRun run_notched(Sim& sim) {
  NotchedRun out;
  double first = -1;
  sim.run([&](double t, const std::vector<double>& v) {
    if (sim.breaker->separated_links() == 0)
      out.hoop_peak_before_break = std::max(out.hoop_peak_before_break, v[0]);
    if (first < 0 && sim.breaker->separated_links() > 0) first = t;
  });
  out.cracks = sim.breaker->cracks();
  double t0 = std::numeric_limits<double>::infinity();
  for (const auto& l : sim.breaker->broken())
    if (l.separated_s < t0) {
      t0 = l.separated_s;
      out.first_z_m = l.midpoint_m.z();
      out.first_theta_deg = std::atan2(l.midpoint_m.y(), l.midpoint_m.x()) * 180 / std::numbers::pi;
    }
  out.first_break_s = t0;
  return out;
}

// The checks of issue 6 on a notched tube, whatever the fracture energy.
void expect_notch_cracks(const Sim& sim, const NotchedRun& r) {
  const double E = 69e9, nu = 0.33, rho = 2719, h = 0.89e-3, Rm = 0.01975 + 0.5 * h, p = 5e6;
  // The premise: the intact wall stays below the threshold (hoop strain far from the notch).
  EXPECT_LT(r.hoop_peak_before_break * E, 275e6) << "the intact wall must not reach the threshold";
  EXPECT_GT(r.hoop_peak_before_break * E, 0.8 * p * Rm / h) << "the pressure must load the wall";
  ASSERT_FALSE(r.cracks.empty()) << "the notch did not break";
  // The first separated link lies in the notch's ligament: within one support (2.5 × 1.5 mm) of the slot
  // (z = 25..35 mm, θ = 0).
  const double support = 2.5 * 1.5e-3;
  EXPECT_GT(r.first_z_m, 0.025 - support) << "first break at z = " << r.first_z_m;
  EXPECT_LT(r.first_z_m, 0.035 + support) << "first break at z = " << r.first_z_m;
  EXPECT_LT(std::abs(r.first_theta_deg) * std::numbers::pi / 180 * Rm, support);
  const auto biggest =
      *std::max_element(r.cracks.begin(), r.cracks.end(), [](auto& a, auto& b) { return a.links < b.links; });
  // Axial cracks from both ends, beyond the notch by more than one lattice spacing (one ring of particles
  // broken past each end), narrow in θ. How far each tip runs by 75 µs depends on rounding-level detail
  // (the two tips compete; the summation-order change of the kernels in session 3 moved them by several
  // millimetres), so the test asserts only that both ran past the notch.
  EXPECT_LT(biggest.z_min_m, 0.025 - 1.5e-3);
  EXPECT_GT(biggest.z_max_m, 0.035 + 1.5e-3);
  // Running along the tube more than round it. Past the notch the tips turn helical (as the experiments'
  // low-amplitude cracks did, reference_data.md §1c), and the notch flaps crack late, so the cluster's θ
  // extent grows to 50-90° by 75 µs; its z extent stays the larger.
  const double arc_m = biggest.theta_extent_deg * std::numbers::pi / 180 * Rm;
  EXPECT_GT(biggest.z_max_m - biggest.z_min_m, arc_m) << "an axial crack: longer in z than round the tube";
  // Crack speed below the Rayleigh speed (Viktorov: c_R = c_s (0.862 + 1.14ν)/(1 + ν)), as the mean speed
  // of each tip over the middle 80 % of its advance. The fastest 1 µs window (printed) is no speed of
  // propagation: on a 1.5 mm lattice one row per event reads as 1500 m/s, and a crack nucleated ahead of a
  // tip by the notch end's own concentration (not held to c_R: Solid::may_crack) joins it in one step.
  const double cR = std::sqrt(E / (2 * (1 + nu) * rho)) * (0.862 + 1.14 * nu) / (1 + nu);
  EXPECT_GT(std::min(biggest.tip_speed_mean_low_m_s, biggest.tip_speed_mean_high_m_s), 0.0);
  EXPECT_LT(std::max(biggest.tip_speed_mean_low_m_s, biggest.tip_speed_mean_high_m_s), cR);
  const auto rep = check_reproduction(sim);
  expect_reproduction(rep, 50);
  EXPECT_LT(sim.solid->energies().balance_error(), 0.01) << "energy balance with breaking";
  std::printf(
      "notched tube: first break %.2f us at z = %.2f mm, theta = %.1f deg; biggest crack %lld links, z "
      "%.2f..%.2f mm, theta extent %.1f deg, tip speed max %.0f m/s, means %.0f / %.0f m/s (c_R %.0f); hoop "
      "peak before %.3g "
      "MPa; energy balance %.2e (released %.3g J, cohesive work %.3g J); reproduction %.2e over %d\n",
      1e6 * r.first_break_s, 1e3 * r.first_z_m, r.first_theta_deg, static_cast<long long>(biggest.links),
      1e3 * biggest.z_min_m, 1e3 * biggest.z_max_m, biggest.theta_extent_deg, biggest.tip_speed_max_m_s,
      biggest.tip_speed_mean_low_m_s, biggest.tip_speed_mean_high_m_s, cR,
      1e-6 * r.hoop_peak_before_break * E, sim.solid->energies().balance_error(),
      sim.solid->energies().fracture_J, sim.solid->energies().cohesive_J, rep.worst, rep.checked);
}

}  // namespace

TEST(Fracture, NotchedTubeUnderPressureCracksFromTheNotchEnds) {
  Sim sim(notched("0 J/m^2"));
  const auto r = run_notched(sim);
  expect_notch_cracks(sim, r);
  EXPECT_EQ(sim.fracture.cohesive, nullptr);
}

TEST(Fracture, CohesiveNotchedTubeDissipatesTheFractureEnergy) {
  // A small G_c (δ_c = 2 G_c/σ_c ≈ 15 µm) so that ties open within the run; the Chao cases use 10–30 kJ/m².
  const double Gc = 2e3;
  Sim sim(notched("2 kJ/m^2"));
  const auto r = run_notched(sim);
  expect_notch_cracks(sim, r);
  ASSERT_NE(sim.fracture.cohesive, nullptr);
  const auto& coh = *sim.fracture.cohesive;
  ASSERT_GT(coh.opened(), 0u);
  // Every link separated through a tie that opened fully by softening: its disc dissipated G_c A_disc. (A
  // tie dropped shut did only part of that work; its area counts in the crack surface below.)
  double opened_area = 0, dropped_area = 0;
  for (const auto& t : coh.ties())
    if (t.open && t.q_critical_m > 0) (t.dropped ? dropped_area : opened_area) += t.area_m2;
  // The crack surface an axial through-crack of the measured length leaves (one face: length × wall);
  // discs tile it only approximately (zig-zag, cracks in two columns), hence the band.
  const auto biggest =
      *std::max_element(r.cracks.begin(), r.cracks.end(), [](auto& a, auto& b) { return a.links < b.links; });
  const double crack_area = (biggest.z_max_m - biggest.z_min_m - 0.010) * 0.89e-3;
  EXPECT_GT(opened_area + dropped_area, 0.5 * crack_area);
  EXPECT_LT(opened_area + dropped_area, 3.0 * crack_area);
  // The work done on the ties covers the energy dissipated by the opened ones (the rest holds in ties
  // still softening or unloaded).
  EXPECT_GE(sim.solid->energies().cohesive_J, 0.99 * Gc * opened_area);
  // The ties' own shares of that work add up to it: the leapfrog books ½ du·(f_n + f_n+1) and a tie's force
  // is s R with R·du = |R| dq, so each tie's share is the trapezoid ½ (s_n + s_n+1) |R| Δq. That is an
  // identity but on the steps where the mass scaling adds mass to a tie's particle: it rescales v_n+½ at
  // fixed momentum within the step, so the closing half-kick books ½ f·Δt v' for a displacement Δt v made
  // with v, a difference of the order of Δm/m on those particles: 3.0e-4 of the work here with the mixed tie
  // law (session 43; 7.7e-5 bounded, 2.3e-5 branch, 3.0e-5 exact), and 1.1e-5 mixed, 0.9e-5 bounded with the
  // mass scaling off (time.max_step_reduction = 1e9), so the rest is the added mass on the tie particles,
  // which the crack path each law takes sets.
  double tie_work = 0;
  for (const auto& t : coh.ties()) tie_work += t.work_J;
  EXPECT_NEAR(tie_work, sim.solid->energies().cohesive_J, 1e-3 * std::abs(sim.solid->energies().cohesive_J));
  std::printf("ties: work %.6g J summed per tie (booked %.6g J), given back %.3g J\n", tie_work,
              sim.solid->energies().cohesive_J, coh.returned_J());
  // Every tie's unloading stiffness is stable at the step: the rank-one K = R Rᵀ/(|R| q_u) has the single
  // eigenvalue ω² = Σ |R_i|²/m_i / (|R| q_u) of M⁻¹K, held to ω Δt ≤ kTieOmegaDt; with q_u = 0.1 q_c alone
  // some ties would pass it (what made a 140k Chao run blow up).
  double omega_dt_max = 0, omega_dt_plain_max = 0;
  const double dt = sim.solid->time_step_s();
  for (const auto& t : coh.ties()) {
    if (!(t.q_critical_m > 0)) continue;
    double s = 0;
    for (std::size_t a = 0; a < t.particle.size(); ++a) {
      const auto i = static_cast<std::size_t>(t.particle[a]);
      const double m =
          sim.c().material.density_kg_m3 * sim.setup.tube.volume_m3[i] * sim.solid->mass_ratio(i);
      s += t.force_N[a].squaredNorm() / m;
    }
    omega_dt_max = std::max(omega_dt_max, std::sqrt(s / (t.norm_N * t.q_unload_m)) * dt);
    omega_dt_plain_max =
        std::max(omega_dt_plain_max,
                 std::sqrt(s / (t.norm_N * fracture::CohesiveZones::kUnloadFraction * t.q_critical_m)) * dt);
  }
  EXPECT_LE(omega_dt_max, fracture::CohesiveZones::kTieOmegaDt * (1 + 1e-9));
  std::printf("ties: largest omega dt on the unloading branch %.3f (%.3f with q_u = 0.1 q_c alone)\n",
              omega_dt_max, omega_dt_plain_max);
  std::printf(
      "cohesive: %zu ties, %zu open (%zu dropped shut), opened area %.3g mm^2 (+ %.3g dropped; axial crack "
      "%.3g mm^2), dissipated %.3g J, work %.3g J, G_c A_open %.3g J\n",
      coh.inserted(), coh.opened(), coh.dropped(), 1e6 * opened_area, 1e6 * dropped_area, 1e6 * crack_area,
      coh.dissipated_J(), sim.solid->energies().cohesive_J, Gc * opened_area);
}

// Membrane kept, bending removed: an elastic tube is put into (a) a uniform radial expansion x = (1+e)X in
// the cross-section (homogeneous F: every particle carries the same stress), (b) an inextensional ovalisation
// of amplitude c (u_r = c cos 2θ, u_θ = −(c/2) sin 2θ + 1.5 c ζ/R sin 2θ with ζ = r − R: zero mid-surface
// strain, hoop bending strain 3cζ cos2θ/(R(R+ζ))), and (c) both. The column average of (a) equals the
// particle stress to the round-off of the float kinematics tables (1e-6, as the patch test); that of (b) is a
// small fraction of the surface bending stress (the MLS approximation error of the trigonometric field;
// exactly zero for the continuum field); that of (c) is (a)'s.
TEST(Fracture, ThroughThicknessStressKeepsMembraneAndDropsBending) {
  Sim sim({"tube.length=\"40 mm\"", "notch.enabled=false", "particles.spacing=\"1.5 mm\"", "probe=[]",
           "fracture.enabled=true", "fracture.stress=\"through_thickness\""});
  const double R = sim.c().tube.mean_radius_m();
  const double e = 1e-3, c = 2e-5;  // c: surface bending strain 3c(h/3)/R² ≈ 1.5e-4
  const auto& X = sim.solid->reference();
  auto hoop = [&](const Eigen::Matrix3d& s, const Eigen::Vector3d& Xi) {
    const Eigen::Vector3d et = Eigen::Vector3d(-Xi.y(), Xi.x(), 0).normalized();
    return et.dot(s * et);
  };
  auto configure = [&](double expansion, double oval) {
    std::vector<Eigen::Vector3d> x(X.size());
    for (std::size_t i = 0; i < X.size(); ++i) {
      const double r = std::hypot(X[i].x(), X[i].y()), th = std::atan2(X[i].y(), X[i].x()), zeta = r - R;
      const double ur = oval * std::cos(2 * th);
      const double ut = -0.5 * oval * std::sin(2 * th) + 1.5 * oval * zeta / R * std::sin(2 * th);
      const Eigen::Vector3d er(std::cos(th), std::sin(th), 0), et(-std::sin(th), std::cos(th), 0);
      x[i] = X[i] + expansion * Eigen::Vector3d(X[i].x(), X[i].y(), 0) + ur * er + ut * et;
    }
    sim.solid->set_positions(x);
  };
  const double zone = 2 * sim.setup.support.a_z_m;  // away from the ends' incomplete supports
  auto interior = [&](std::size_t i) { return X[i].z() > zone && X[i].z() < 0.04 - zone; };

  configure(e, 0);
  double membrane = 0, worst_a = 0;
  for (std::size_t i = 0; i < X.size(); ++i) {
    if (!interior(i)) continue;
    membrane = hoop(sim.solid->cauchy_stress(i), X[i]);
    worst_a = std::max(worst_a, (sim.solid->criterion_stress(i) - sim.solid->cauchy_stress(i)).norm());
  }
  ASSERT_GT(membrane, 1e8);                                                       // 2(λ+μ)e ≈ 1.5e8 Pa
  EXPECT_LT(worst_a, 1e-6 * membrane) << "the average changed a uniform stress";  // float kinematics tables

  configure(0, c);
  double surface = 0, averaged = 0;
  for (std::size_t i = 0; i < X.size(); ++i) {
    if (!interior(i)) continue;
    surface = std::max(surface, std::abs(hoop(sim.solid->cauchy_stress(i), X[i])));
    averaged = std::max(averaged, std::abs(hoop(sim.solid->criterion_stress(i), X[i])));
  }
  const double lam_2mu = 69e9 * (1 - 0.33) / ((1 + 0.33) * (1 - 2 * 0.33));
  const double h_layer = sim.c().tube.wall_thickness_m / 3;
  EXPECT_NEAR(surface, lam_2mu * 3 * c * h_layer / (R * (R + h_layer)), 0.15 * surface)
      << "the particle stress is not the bending stress of the ovalisation";
  EXPECT_LT(averaged, 0.05 * surface) << "the through-thickness average kept the bending stress";

  configure(e, c);
  double worst_c = 0;
  for (std::size_t i = 0; i < X.size(); ++i)
    if (interior(i))
      worst_c = std::max(worst_c, std::abs(hoop(sim.solid->criterion_stress(i), X[i]) - membrane));
  EXPECT_LT(worst_c, 0.05 * surface) << "membrane plus bending: the average is not the membrane stress";
  std::printf(
      "membrane %.4g Pa (uniform: average - particle %.2e Pa); bending: surface %.4g Pa, averaged %.3g Pa; "
      "both: average - membrane %.3g Pa\n",
      membrane, worst_a, surface, averaged, worst_c);
}

// A particle whose remaining links cannot carry any basis is a fragment: with every neighbour of a mid-wall
// particle K outside its own column cut loose, K is linked only to the particles of its column (collinear
// with it: no basis), yet those links keep it in their rows. The next step's rebuild marks it, the step after
// cuts it loose (damage 1), and the run stays finite.
TEST(Fracture, ParticleLeftWithoutBasisIsCutLoose) {
  Sim sim(kStretchedTube);
  stretch_axially(sim);
  const auto& X = sim.setup.tube.position_m;
  const std::size_t K = mid_wall_particle(X);
  // Every neighbour of K outside its column is cut loose; K keeps only its links to its column.
  auto& br = *sim.breaker;
  const auto& nb = sim.setup.neighbours;
  const auto& tube = sim.setup.tube;
  for (auto e = nb.offset[K]; e < nb.offset[K + 1]; ++e) {
    const auto j = static_cast<std::size_t>(nb.index[static_cast<std::size_t>(e)]);
    if (tube.i_theta[j] != tube.i_theta[K] || tube.i_z[j] != tube.i_z[K]) br.cut_loose(j, 0.0);
  }
  sim.solid->step(sim.timers);  // rebuilds K's row
  ASSERT_EQ(sim.setup.shapes.basis_terms[K], 0) << "premise: K has no basis left";
  const double damage_before = br.damage(K);
  ASSERT_LT(damage_before, 1.0) << "premise: K still has links (to its column)";
  sim.solid->step(sim.timers);
  EXPECT_EQ(br.damage(K), 1.0) << "a particle without a basis was not cut loose";
  for (int k = 0; k < 50; ++k) sim.solid->step(sim.timers);
  bool finite = true;
  for (const auto& v : sim.solid->velocity()) finite = finite && v.allFinite();
  EXPECT_TRUE(finite);
  std::printf("particle without a basis: damage %.3f after the rebuild, %.3f a step later\n", damage_before,
              br.damage(K));
}

namespace {
struct CrackOutcome {
  double critical_ratio, step_ratio, added_kg, damaged_kg, intact_step_s = 0;
};

// The stretched tube with two tilted ring cracks through the lattice row of its mid-wall particle and the
// next, over a quarter of the circumference, every layer: the row between them is a sliver. Returns the
// critical step after the rebuild over the intact one (power iteration both), the step taken over the
// intact one, the mass added, the mass of the particles that lost links and the intact critical step.
CrackOutcome after_sliver_crack(const std::vector<std::string>& extra_sets) {
  std::vector<std::string> sets = kStretchedTube;
  sets.insert(sets.end(), extra_sets.begin(), extra_sets.end());
  Sim sim(sets);
  stretch_axially(sim);
  const double intact = sim.solid->critical_time_step();
  const double dt_base = sim.solid->time_step_s();
  const auto& X = sim.setup.tube.position_m;
  const std::size_t K = mid_wall_particle(X);
  const auto& tube = sim.setup.tube;
  const Eigen::Vector3d normal = Eigen::Vector3d(0.0, 0.3, 1.0).normalized();
  for (std::size_t i = 0; i < X.size(); ++i)
    if ((tube.i_z[i] == tube.i_z[K] || tube.i_z[i] == tube.i_z[K] + 1) &&
        std::abs(std::atan2(X[i].y(), X[i].x())) < std::numbers::pi / 4)
      sim.breaker->crack(i, normal, 0.0);
  sim.solid->step(sim.timers);  // rebuilds the rows
  double damaged_kg = 0;
  for (std::size_t i = 0; i < X.size(); ++i)
    if (sim.breaker->damage(i) > 0) damaged_kg += sim.c().material.density_kg_m3 * tube.volume_m3[i];
  return CrackOutcome{sim.solid->critical_time_step() / intact, sim.solid->time_step_s() / dt_base,
                      sim.solid->added_mass_kg(), damaged_kg, intact};
}
}  // namespace

// Selective mass scaling (time.max_step_reduction): cracks leave the particles beside them with steeper,
// one-sided shape functions, which raises ω_max of M⁻¹K; worst is a one-spacing sliver between two parallel
// cracks, as the Chao runs make where cracks branch. Measured by power iteration (Solid::critical_time_step,
// an estimate independent of the Gershgorin bounds the scaling uses): without mass scaling the critical step
// of the cracked tube falls well below the intact one (and the step the solver takes, shortened by the
// largest gradient growth, is below it); with the step held at the intact one (reduction 1) or shortened by
// 1.5 only, the step the solver then takes stays stable (critical step above it, within the
// 5 % of the power iteration's convergence), and the mass added is a fraction of the mass of the particles
// that lost links, smaller the more the step may shrink.
TEST(Fracture, MassScalingKeepsTheStepStableAfterCracking) {
  auto after_crack = [](const char* max_reduction) {
    return after_sliver_crack({std::string("time.max_step_reduction=") + max_reduction});
  };
  const CrackOutcome free = after_crack("1e9"), held = after_crack("1"), part = after_crack("1.5");
  EXPECT_LT(free.critical_ratio, 0.8) << "premise: the cracks stiffen the particles beside them";
  EXPECT_EQ(held.step_ratio, 1.0);
  EXPECT_GT(held.critical_ratio, 0.95)
      << "mass scaling left the cracked tube stiffer than the intact step allows";
  EXPECT_NEAR(part.step_ratio, 1 / 1.5, 1e-12) << "premise: the sliver asks for a shorter step than 1/1.5";
  EXPECT_LT(free.step_ratio, free.critical_ratio) << "the step shortened by the largest growth is unstable";
  EXPECT_LT(free.critical_ratio, part.step_ratio) << "premise: the step 1/1.5 is unstable without mass";
  EXPECT_GT(part.critical_ratio, 0.95 * part.step_ratio) << "the step shortened by 1.5 is unstable";
  EXPECT_LT(held.added_kg, 0.5 * held.damaged_kg)
      << "mass scaling added more than half the cracked particles' mass";
  EXPECT_LT(part.added_kg, 0.5 * held.added_kg) << "a step shortened by 1.5 should need far less added mass";
  std::printf(
      "critical step after two parallel ring cracks / intact: %.3f without mass scaling (step %.3f of "
      "the intact); %.3f with the intact step held (added mass %.3g %% of the particles that lost links); "
      "%.3f with the step shortened by 1.5 (added %.3g %%)\n",
      free.critical_ratio, free.step_ratio, held.critical_ratio, 100 * held.added_kg / held.damaged_kg,
      part.critical_ratio, 100 * part.added_kg / part.damaged_kg);
}

// The through-wall scaling (time.through_wall_inertia = s) with fracture. The sliver's rebuilt rows stiffen
// the translation of the coupled columns beside it, whose inertia is the lumped Σm, not s·m: before the
// column-translation bound the critical step at s = 9, by power iteration, fell to 0.60 of the intact scaled
// one with the step held (session 29). With it (and the per-particle bound against the relative inertia s·m)
// the held step must stay stable within the power iteration's 5 %, at s = 3 and 9. The intact step must gain
// more than nothing and at most √s (M_lumped ≤ M_scaled ≤ s M_lumped in the Loewner order, so ω²_max falls
// by at most s; 2 % for the power iteration). The added mass can only grow with s (a longer step allows less
// stiffening), and at s = 3, the factor the Chao ensembles use, it must stay within half again the lumped
// tube's: more would buy the speed-up with inertia at the crack faces, which shortens cracks
// (docs/validation.md "Regression run").
TEST(Fracture, ThroughWallScalingKeepsTheStepStableAfterCracking) {
  const CrackOutcome lumped = after_sliver_crack({"time.max_step_reduction=1"});
  std::printf(
      "lumped: intact step %.3g s; after the sliver cracks, critical step / intact %.3f, added mass %.3g %% "
      "of the particles that lost links\n",
      lumped.intact_step_s, lumped.critical_ratio, 100 * lumped.added_kg / lumped.damaged_kg);
  double added_before = lumped.added_kg;
  for (const double s : {3.0, 9.0}) {
    const CrackOutcome scaled =
        after_sliver_crack({"time.max_step_reduction=1", "time.through_wall_inertia=" + std::to_string(s)});
    SCOPED_TRACE("through_wall_inertia = " + std::to_string(s));
    const double gain = scaled.intact_step_s / lumped.intact_step_s;
    EXPECT_GT(gain, 1.0);
    EXPECT_LE(gain, 1.02 * std::sqrt(s)) << "the scaled step gained more than the inertia allows";
    EXPECT_EQ(scaled.step_ratio, 1.0);
    EXPECT_GT(scaled.critical_ratio, 0.95) << "the cracked scaled tube is stiffer than the held step allows";
    EXPECT_GE(scaled.added_kg, added_before) << "a longer step needed less mass";
    if (s == 3.0) {
      EXPECT_LT(scaled.added_kg, 1.5 * lumped.added_kg) << "s = 3 buys its step with inertia at the cracks";
    }
    added_before = scaled.added_kg;
    std::printf(
        "s = %g: intact step %.3g s (%.3f x lumped, sqrt(s) = %.3f); after the sliver cracks, critical "
        "step / intact %.3f, added mass %.3g %% of the particles that lost links\n",
        s, scaled.intact_step_s, gain, std::sqrt(s), scaled.critical_ratio,
        100 * scaled.added_kg / scaled.damaged_kg);
  }
}

// time.mass_scaling_bound = "step": a particle is held to the larger of its own intact Gershgorin bound
// G0/m0 and the intact tube's ω²_max (power iteration) rather than to its own bound alone. On a jittered
// lattice the intact bounds spread widely (most particles sit far below ω²_max), so `own` gives mass to
// particles whose stiffening the step still allows. Both bounds must keep the held step stable after the
// sliver cracks, measured by power iteration, an estimate independent of the Gershgorin bounds both rules
// use; `step` can only add less mass than `own` (its bound is never lower), and on the jittered lattice
// it must add markedly less, or the option would have no reason to exist.
TEST(Fracture, MassScalingToTheStepBoundIsStableWithLessMass) {
  for (const char* jitter : {"0", "0.15"}) {
    const std::string j = std::string("particles.jitter=") + jitter;
    const CrackOutcome own = after_sliver_crack({j, "time.mass_scaling_bound=\"own\""});
    const CrackOutcome step = after_sliver_crack({j, "time.mass_scaling_bound=\"step\""});
    SCOPED_TRACE(j);
    EXPECT_GT(own.critical_ratio, 0.95) << "own bound: the cracked tube is stiffer than the step allows";
    EXPECT_GT(step.critical_ratio, 0.95) << "step bound: the cracked tube is stiffer than the step allows";
    EXPECT_EQ(step.step_ratio, 1.0);
    EXPECT_GT(own.added_kg, 0.0) << "premise: the sliver needs mass";
    EXPECT_LE(step.added_kg, own.added_kg);
    if (std::string(jitter) != "0") {
      EXPECT_LT(step.added_kg, 0.8 * own.added_kg)
          << "the step bound saved little mass on a jittered lattice";
    }
    std::printf(
        "jitter %s: critical step after the sliver cracks / intact %.3f (own bound) %.3f (step bound); added "
        "mass %.3g %% and %.3g %% of the particles that lost links\n",
        jitter, own.critical_ratio, step.critical_ratio, 100 * own.added_kg / own.damaged_kg,
        100 * step.added_kg / step.damaged_kg);
  }
}

// Erosion (fracture.erosion): a particle whose material has certainly failed carries no stress from the step
// it fails and is cut loose in the next; every other particle keeps its stress. Three limits, each tested on
// a deformation that puts a known set of particles past it:
//  * volume: an axial stretch λ(z) rising smoothly from 1 to 2.4 over 15-25 mm (F = diag(1, 1, λ) exactly,
//    which the quadratic basis reproduces to O(λ'' h²)), elastic law: exactly the particles with det F = λ >
//    2 erode (a band of ±0.05 around the limit, where the MLS error could decide, is left out of the count);
//  * plastic strain, temperature: a sudden uniform 4 % axial stretch of the viscoplastic tube, limits a
//    factor of two below and above what the first step produces (the rate law lets ε̄ ≈ 0.02 of the 4 % flow
//    in one step; ΔT = χσε̄/(ρc_p) ≈ 3 K): all or none erode.
namespace {
double smoothstep(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * (3 - 2 * s);
}
}  // namespace

TEST(Fracture, ErosionMakesFailedMaterialStressFreeAndCutsItLoose) {
  std::vector<std::string> sets = kStretchedTube;
  // A uniform internal pressure, so that the eroded inner-surface particles would be driven by it (they
  // must not be: a fragment has left the wall).
  sets.push_back("load.source=\"static\"");
  sets.push_back("load.pressure=\"5 MPa\"");
  Sim sim(sets);
  const auto& X = sim.setup.tube.position_m;
  const std::size_t n = X.size();
  // λ(z) = 1 + 1.4 S((z − 15 mm)/10 mm); x_z = ∫ λ dz.
  auto lambda = [](double z) { return 1 + 1.4 * smoothstep((z - 0.015) / 0.010); };
  std::vector<Eigen::Vector3d> x = sim.solid->reference();
  for (auto& xi : x) {
    const double z = xi.z();
    double u = 0;  // ∫_0^z (λ − 1), by Simpson on fine sub-intervals
    const int m = 400;
    for (int k = 0; k < m; ++k) {
      const double a = z * k / m, b = z * (k + 1) / m;
      u += (b - a) / 6 * (lambda(a) - 1 + 4 * (lambda(0.5 * (a + b)) - 1) + lambda(b) - 1);
    }
    xi.z() = z + u;
  }
  sim.solid->set_positions(x);
  sim.solid->step(sim.timers);
  int over = 0, under = 0, wrong = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double l = lambda(X[i].z());
    if (std::abs(l - 2.0) < 0.05) continue;
    const bool should = l > 2.0;
    over += should;
    under += !should;
    wrong += sim.solid->eroded(i) != should;
    if (sim.solid->eroded(i)) {
      EXPECT_EQ(sim.solid->cauchy_stress(i).norm(), 0.0);
    }
  }
  ASSERT_GT(over, 50);
  ASSERT_GT(under, 50);
  EXPECT_EQ(wrong, 0) << "particles eroded against the volume limit";
  sim.solid->step(sim.timers);
  for (std::size_t i = 0; i < n; ++i)
    if (sim.solid->eroded(i)) {
      EXPECT_EQ(sim.breaker->damage(i), 1.0) << "an eroded particle kept links";
    }
  // Cut loose, an eroded particle is a fragment: no stress, no links, no gas pressure, so it coasts. Its
  // velocity over the next 20 steps must not change, where the pressure on an inner-surface particle would
  // add p A Δt / m.
  const auto& tube = sim.setup.tube;
  std::vector<std::pair<std::size_t, double>> inner_eroded;  // particle, its pressure force p A (N)
  for (std::size_t k = 0; k < tube.inner.size(); ++k) {
    const auto i = static_cast<std::size_t>(tube.inner[k]);
    if (sim.solid->eroded(i)) inner_eroded.emplace_back(i, 5e6 * tube.inner_area_m2[k]);
  }
  ASSERT_GT(inner_eroded.size(), 10u) << "premise: eroded particles on the loaded inner surface";
  const std::vector<Eigen::Vector3d> v_before = sim.solid->velocity();
  const double t_before = sim.solid->time_s();
  for (int k = 0; k < 20; ++k) sim.solid->step(sim.timers);
  const double elapsed_s = sim.solid->time_s() - t_before;
  double worst = 0;  // largest velocity change of a fragment / the one the pressure would give it
  for (const auto& [i, force_N] : inner_eroded) {
    EXPECT_TRUE(sim.solid->detached(i));
    worst = std::max(worst, (sim.solid->velocity()[i] - v_before[i]).norm() /
                                (force_N * elapsed_s / sim.solid->particle_mass_kg(i)));
  }
  EXPECT_LT(worst, 1e-9) << "a fragment on the inner surface was still driven (by the pressure or a force)";
  bool finite = true;
  for (const auto& v : sim.solid->velocity()) finite = finite && v.allFinite();
  EXPECT_TRUE(finite);
  std::printf(
      "erosion, volume limit 2: %lld eroded (%d past the limit, %d below, %d wrong); %zu on the inner "
      "surface coast (velocity change %.1e of what the pressure would give)\n",
      static_cast<long long>(sim.solid->eroded_particles()), over, under, wrong, inner_eroded.size(), worst);

  // The viscoplastic limits.
  auto eroded_after_stretch = [&](const std::string& key, const std::string& value) {
    std::vector<std::string> vp = kStretchedTube;
    vp.push_back("material.model=\"thermo_viscoplastic\"");
    vp.push_back(key + "=" + value);
    Sim s(vp);
    std::vector<Eigen::Vector3d> y = s.solid->reference();
    for (auto& yi : y) yi.z() *= 1.04;
    // F_committed stays the reference one: the first step carries the whole stretch plastically.
    s.solid->set_positions(y);
    s.solid->step(s.timers);
    double eqps = 0, dT = 0;
    for (std::size_t i = 0; i < s.solid->size(); ++i) {
      eqps = std::max(eqps, s.solid->plastic_strain(i));
      dT = std::max(dT, s.solid->temperature_K(i) - 295);
    }
    std::printf("  %s = %s: %lld of %zu eroded (largest eps_p %.4f, dT %.2f K)\n", key.c_str(), value.c_str(),
                static_cast<long long>(s.solid->eroded_particles()), s.solid->size(), eqps, dT);
    // Cut loose, an eroded particle's own row is N = δ (F = I, a jump from its committed F): it must stay
    // out of the material update rather than fail in it.
    const auto eroded = s.solid->eroded_particles();
    for (int k = 0; k < 20; ++k) EXPECT_NO_THROW(s.solid->step(s.timers));
    return std::pair{eroded, static_cast<std::int64_t>(s.solid->size())};
  };
  const auto [e_low, n_vp] = eroded_after_stretch("fracture.erosion_plastic_strain", "0.01");
  EXPECT_EQ(e_low, n_vp) << "every particle is past a plastic-strain limit of 0.01";
  EXPECT_EQ(eroded_after_stretch("fracture.erosion_plastic_strain", "0.04").first, 0);
  EXPECT_EQ(eroded_after_stretch("fracture.erosion_temperature", "\"296.5 K\"").first, n_vp);
  EXPECT_EQ(eroded_after_stretch("fracture.erosion_temperature", "\"301 K\"").first, 0);
}

// material.mean_stress_limit (docs/theory.md §4) on the whole solid: a wall dilated uniformly by 1 %, x
// = 1.01 X, has the homogeneous F = 1.01 I, which the MLS kinematics reproduce (patch test), so every
// particle would carry the elastic mean stress K·3·2·0.01/2.01 ≈ 2.0 GPa (the mid-point L of the update, no
// deviator, no flow). With a limit of 0.5 GPa every particle stops at exactly 0.5 GPa, and the solid counts
// all of them.
TEST(Fracture, MeanStressLimitHoldsAUniformlyDilatedWallAtTheLimit) {
  for (const bool limited : {false, true}) {
    std::vector<std::string> sets = kStretchedTube;
    sets.push_back("material.model=\"thermo_viscoplastic\"");
    sets.push_back("material.thermal_expansion=\"0 1/K\"");
    if (limited) sets.push_back("material.mean_stress_limit=\"0.5 GPa\"");
    Sim s(sets);
    std::vector<Eigen::Vector3d> y = s.solid->reference();
    for (auto& yi : y) yi *= 1.01;
    s.solid->set_positions(y);
    s.solid->step(s.timers);
    const double E = 69e9, nu = 0.33, K = E / (3 * (1 - 2 * nu));
    const double free_Pa = K * 3 * 2 * 0.01 / 2.01 / std::pow(1.01, 3);  // Cauchy σ_m = τ_m / J
    const double expect_Pa = limited ? 0.5e9 : free_Pa;
    double worst = 0, dev = 0;
    for (std::size_t i = 0; i < s.solid->size(); ++i) {
      const Eigen::Matrix3d sig = s.solid->cauchy_stress(i);
      worst = std::max(worst, std::abs(sig.trace() / 3 - expect_Pa) / expect_Pa);
      dev = std::max(dev, s.solid->effective_stress_Pa(i) / expect_Pa);
    }
    std::printf(
        "  %s: sigma_m within %.1e of %.4g GPa at every particle, sigma_bar/sigma_m <= %.1e, %lld limited\n",
        limited ? "limit 0.5 GPa" : "no limit", worst, expect_Pa / 1e9, dev,
        static_cast<long long>(s.solid->mean_stress_limited()));
    EXPECT_LT(worst, 1e-6);  // the float kinematics tables reproduce F to ~1e-6 of the strain
    EXPECT_LT(dev, 1e-6);
    EXPECT_EQ(s.solid->mean_stress_limited(), limited ? static_cast<std::int64_t>(s.solid->size()) : 0);
  }
}

// Venting (load.venting = "exponential", methods.md §5 (ii)): on the inner surface within the venting
// distance d of a separated crack link the pressure falls as exp(−(t − t_v)/τ_v) from the time t_v that link
// separated; farther away it is the rigid-tube load. A ring crack is placed by hand at t = 0 under 5 MPa, and
// after ~3 τ_v each inner particle's load must be the Nanson traction −p φ J F⁻ᵀN A with φ from an
// independent brute-force distance check over every separated link (exact up to rounding), on both sides of
// d.
TEST(Fracture, VentingLowersThePressureNearOpenedCracks) {
  std::vector<std::string> sets = kStretchedTube;
  for (const char* kv : {"load.source=\"static\"", "load.pressure=\"5 MPa\"", "load.venting=\"exponential\"",
                         "load.venting_time=\"2 us\"", "load.venting_distance=\"6 mm\""})
    sets.emplace_back(kv);
  Sim sim(sets);
  const auto& X = sim.setup.tube.position_m;
  const auto& tube = sim.setup.tube;
  const std::size_t K = mid_wall_particle(X);
  ASSERT_GT(sim.breaker->crack(K, Eigen::Vector3d(0, 0, 1), 0.0), 10);
  const double p = 5e6, tau = 2e-6, d = 6e-3;
  while (sim.solid->time_s() < 3 * tau) sim.solid->step(sim.timers);
  const double t = sim.solid->time_s();
  int near = 0, far = 0;
  double worst = 0;  // largest |f − f_expected| / (p A)
  for (std::size_t k = 0; k < tube.inner.size(); ++k) {
    const auto i = static_cast<std::size_t>(tube.inner[k]);
    double t_v = std::numeric_limits<double>::infinity();
    for (const auto& l : sim.breaker->broken())
      if (std::isfinite(l.separated_s) && (X[i] - l.midpoint_m).norm() <= d)
        t_v = std::min(t_v, l.separated_s);
    const double phi = t > t_v ? std::exp(-(t - t_v) / tau) : 1.0;
    (phi < 1 ? near : far) += 1;
    const Eigen::Matrix3d& F = sim.solid->deformation_gradient()[i];
    const Eigen::Vector3d f_expected =
        -p * phi * F.determinant() * (F.inverse().transpose() * tube.inner_normal[k]) * tube.inner_area_m2[k];
    worst =
        std::max(worst, (sim.solid->external_force()[i] - f_expected).norm() / (p * tube.inner_area_m2[k]));
    EXPECT_DOUBLE_EQ(sim.solid->vent_factor(k, t), phi) << "inner particle " << i;
  }
  EXPECT_GT(near, 10) << "premise: particles within the venting distance";
  EXPECT_GT(far, 100) << "premise: particles beyond it";
  EXPECT_LT(worst, 1e-12) << "the load differs from the vented Nanson traction";
  std::printf(
      "venting: at t = %.2f tau_v, %d inner particles vented (factor %.3f), %d at the full load; "
      "largest load error %.1e of p A\n",
      t / tau, near, std::exp(-t / tau), far, worst);
}

// The work identity Σ_J f_J · du_J = Σ_I V_I P_I : dF_I (f_J = Σ_I V_I P_I ∇N_J(X_I), F_I = I + Σ_J u_J ⊗
// ∇N_J(X_I)) holds for any P, so in every step the forces' work (internal_work_J) must equal the stress work
// (stress_work_J), to the round-off of the tables' float weights (relative 6e-8 each). A rebuilt row
// continues F as F_kin Fc; gathering P there does P : dF_kin against the material's P : dF, and only P Fcᵀ
// keeps the identity. The steps that rebuild rows are left out of the sum: their second half-step reads the
// new rows' forces on the old rows' increment, an error of one step's work of the rebuilt rows per event.
TEST(Fracture, ConjugateGatherKeepsTheForcesWorkEqualToTheStressWork) {
  struct Work {
    double iw = 0, sw = 0;                    // at the end
    double clean_abs = 0;                     // Σ |ΔW_int − ΔW_stress| over steps that rebuild nothing
    double clean_scale = 0;                   // Σ |ΔW_int| over the same steps
    double events_abs = 0;                    // the same over the steps that break links
    std::int64_t links = 0, clean_after = 0;  // links at the end; clean steps after the first break
  };
  auto run = [](const std::string& gather) {
    Sim sim({"tube.length=\"60 mm\"", "tube.ends=\"clamped\"", "notch.z_center=\"30 mm\"",
             "notch.length=\"25.4 mm\"", "notch.depth=\"0.6 mm\"", "notch.width=\"0.3 mm\"",
             "particles.spacing=\"2 mm\"", "material.model=\"thermo_viscoplastic\"", "load.source=\"static\"",
             "load.pressure=\"5 MPa\"", "load.ramp=\"50 us\"", "fracture.enabled=true",
             "fracture.stress=\"through_thickness\"", "fracture.threshold_factor=1",
             "fracture.energy=\"12 kJ/m^2\"", "fracture.corrected_forces=\"" + gather + "\"",
             "time.end=\"150 us\""});
    Work w;
    std::int64_t links_prev = 0;
    sim.run([&](double, const std::vector<double>&) {
      const auto& e = sim.solid->energies();
      const double d = std::abs((e.internal_work_J - w.iw) - (e.stress_work_J - w.sw));
      const std::int64_t links = sim.breaker->broken_links();
      if (links == links_prev) {
        w.clean_abs += d;
        w.clean_scale += std::abs(e.internal_work_J - w.iw);
        if (links > 0) ++w.clean_after;
      } else {
        w.events_abs += d;
      }
      links_prev = links;
      w.iw = e.internal_work_J;
      w.sw = e.stress_work_J;
    });
    w.links = links_prev;
    return w;
  };
  const Work kin = run("kinematic"), conj = run("conjugate");
  for (const Work* w : {&kin, &conj}) {
    EXPECT_GT(w->iw, 1.0) << "premise: the wall is loaded";
    EXPECT_GT(w->links, 1000) << "premise: the tube cracks";
    EXPECT_GT(w->clean_after, 1000) << "premise: steps after cracking that rebuild nothing";
  }
  EXPECT_LT(conj.clean_abs, 1e-6 * conj.clean_scale) << "conjugate gather: the identity in every clean step";
  EXPECT_GT(kin.clean_abs, 1e-4 * kin.clean_scale) << "the stress work must see the kinematic gather";
  std::printf(
      "work identity over the steps that rebuild nothing (sum |dW_int - dW_stress| / sum |dW_int|): "
      "conjugate "
      "%.1e, kinematic %.1e; at 150 us W_int %.4f / %.4f J, W_stress %.4f / %.4f J (the rebuild steps: %.1e "
      "/ "
      "%.1e J); %lld / %lld links\n",
      conj.clean_abs / conj.clean_scale, kin.clean_abs / kin.clean_scale, conj.iw, kin.iw, conj.sw, kin.sw,
      conj.events_abs, kin.events_abs, static_cast<long long>(conj.links), static_cast<long long>(kin.links));
}

TEST(Fracture, LigamentCountsTheParticlesStillHoldingTheEndsTogether) {
  // Menger's theorem made exact on the lattice: cut loose every particle of two neighbouring rings except k
  // of them, far apart round the tube. No link reaches over two rings (support 2.5 spacings < 3), so every
  // chain from one end to the other passes one of the k, and each of them carries one: the ligament is k,
  // 0 exactly when severed. The uncracked tube: between one chain per column and two whole rings.
  Sim sim(pulled(1.0, "1 us"));
  const auto& tube = sim.setup.tube;
  const auto& X = tube.position_m;
  auto& br = *sim.breaker;
  using Links = fracture::LinkBreaker::Links;
  ASSERT_EQ(tube.upstream_end.size(), tube.downstream_end.size());
  const auto ring_size = static_cast<std::int64_t>(tube.upstream_end.size());
  const auto intact = br.ligament_particles(tube.upstream_end, tube.downstream_end);
  EXPECT_GE(intact, ring_size) << "intact: at least one chain along each column";
  EXPECT_LE(intact, 2 * ring_size) << "intact: two whole rings always separate (no link reaches three)";
  EXPECT_EQ(br.ligament_particles(tube.upstream_end, tube.downstream_end, Links::intact), intact);
  std::printf("intact tube: ligament %lld particles, ring %lld\n", static_cast<long long>(intact),
              static_cast<long long>(ring_size));
  const double dz = tube.lattice.dz_m;
  const double z0 = X[static_cast<std::size_t>(tube.upstream_end[0])].z();
  const double z_mid =
      z0 + dz * std::round(0.5 * (sim.c().tube.length_m - 2 * z0) / dz);  // a ring near mid-length
  std::vector<std::size_t> ring, keep;
  for (std::size_t i = 0; i < X.size(); ++i)
    if (X[i].z() > z_mid - 0.5 * dz && X[i].z() < z_mid + 1.5 * dz) ring.push_back(i);
  ASSERT_EQ(ring.size(), 2 * tube.upstream_end.size()) << "two whole rings";
  // Up to three particles of the first ring, on the mid layer, 120° apart.
  const double r_mid = sim.c().tube.mean_radius_m();
  for (double th_deg : {0.0, 120.0, 240.0}) {
    std::size_t best = ring[0];
    double d_best = 1e9;
    for (auto i : ring) {
      if (X[i].z() > z_mid + 0.5 * dz) continue;
      const Eigen::Vector3d want(r_mid * std::cos(th_deg * std::numbers::pi / 180),
                                 r_mid * std::sin(th_deg * std::numbers::pi / 180), X[i].z());
      if ((X[i] - want).norm() < d_best) d_best = (X[i] - want).norm(), best = i;
    }
    keep.push_back(best);
  }
  for (std::size_t k = keep.size() + 1; k-- > 0;) {
    for (auto i : ring)
      if (std::find(keep.begin(), keep.begin() + static_cast<std::ptrdiff_t>(k), i) ==
          keep.begin() + static_cast<std::ptrdiff_t>(k))
        br.cut_loose(i, 0.0);
    std::vector<std::int32_t> cut;
    EXPECT_EQ(br.ligament_particles(tube.upstream_end, tube.downstream_end, Links::joining, &cut),
              static_cast<std::int64_t>(k))
        << k << " particles left across the cut";
    std::vector<std::int32_t> kept(keep.begin(), keep.begin() + static_cast<std::ptrdiff_t>(k));
    std::sort(kept.begin(), kept.end());
    EXPECT_EQ(cut, kept) << "the smallest cut is the particles left";
    EXPECT_EQ(br.severed(tube.upstream_end, tube.downstream_end), k == 0);
    EXPECT_EQ(br.ligament_particles(tube.downstream_end, tube.upstream_end), static_cast<std::int64_t>(k))
        << "symmetric";
    EXPECT_EQ(br.ligament_particles(tube.upstream_end, tube.downstream_end, Links::unbroken),
              static_cast<std::int64_t>(k))
        << "without a cohesive law every cut link is separated: the uncracked wall is the same ligament";
    EXPECT_EQ(br.ligament_particles(tube.upstream_end, tube.downstream_end, Links::intact), intact)
        << "the uncracked reference ignores the cuts";
  }
}

// test_tube_mechanics.cpp — the elastic EFG tube against closed forms computed here:
//  * Lamé thick cylinder, open ends (σ_z = 0): σ_r,θ = A ∓ B/r², A = p r_i²/(r_o² − r_i²), B = A r_o²;
//    ε_θ = (σ_θ − ν σ_r)/E at mid-wall;
//  * breathing of a short free tube: the ring frequency √(E/ρ)/(2π R̄) (plane stress, σ_z ≈ 0 since the
//    first axial mode is far above);
//  * energy conservation of free vibration and boundedness of a random velocity field over 20,000 steps;
//  * a pressure step moving at 2374 m/s: peak hoop strain ≈ 2.0 pR/(Eh) and a trailing ring at ≈ 39.8 kHz
//    (reference_data.md §4, Tang 1965 shell model: Φ = 2.01, 39.76 kHz);
//  * the tube as a beam: a pinned 0.2 m tube swings sideways at the first frequency of a pinned-pinned
//    Timoshenko beam (Cowper's shear coefficient), a clamped one far faster; with rotational springs on
//    its end sections (tube.ends = "spring") at the frequency of a Timoshenko beam with those springs,
//    from a 1D finite-element eigen-solve that is itself checked here against the pinned closed form;
//  * the pressure letting go of a wall thrown out of the bore (load.flap_release_distance d): a free tube of
//    a soft Neo-Hookean with ν = 0 (so P_zz = μ(λ_z − 1/λ_z) = 0 keeps its length) blown out by a static
//    pressure p. The follower load's area grows as (R_i + δ)/R_i, so the work it has done when the inner
//    surface has moved out by δ is the potential Φ(δ) = p A [I0(δ) + I1(δ)/R_i], I0 = ∫ w, I1 = ∫ δ' w,
//    w the release factor (1 to d/2, linear to 0 at d): whatever path δ(t) took, and constant once every
//    particle is beyond d. Checked with d = 0 (w = 1) too, which fixes what the discretisation alone gives;
//  * the through-wall mass scaling (time.through_wall_inertia, Olovsson et al. 2005): the step grows by at
//    most the square root of the factor (D ≤ M ≤ s D), each step changes the momentum by exactly Δt Σ f,
//    and a random velocity field stays bounded over 20,000 steps of the scaled step.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <tuple>

#include "sim.hpp"

using namespace detfrac;
using detfrac::test::Sim;

namespace {
constexpr double kE = 69e9, kNu = 0.33, kRho = 2719.0, kRi = 19.75e-3, kH = 0.89e-3;
const double kRm = kRi + 0.5 * kH, kRo = kRi + kH;

double lame_hoop_strain(double p, double r) {
  const double A = p * kRi * kRi / (kRo * kRo - kRi * kRi), B = A * kRo * kRo;
  return ((A + B / (r * r)) - kNu * (A - B / (r * r))) / kE;
}
}  // namespace

TEST(Static, LameHoopStrainOpenEnds) {
  Sim sim(
      {"tube.length=\"30 mm\"", "tube.ends=\"free\"", "notch.enabled=false", "particles.spacing=\"1.5 mm\"",
       "load.source=\"static\"", "load.pressure=\"3.378 MPa\"", "load.ramp=\"40 us\"", "time.end=\"150 us\"",
       "time.damping=\"3e5 1/s\"",
       R"(probe=[{name="hoop", z="15 mm", theta="10 deg"}, {name="ur", z="15 mm", theta="100 deg", quantity="radial_displacement"}])"});
  std::vector<double> last;
  sim.run([&](double, const std::vector<double>& v) { last = v; });
  const double eps = lame_hoop_strain(3.378e6, kRm);
  EXPECT_NEAR(last[0] / eps, 1.0, 0.01) << "hoop strain " << last[0] << " vs Lamé " << eps;
  EXPECT_NEAR(last[1] / (kRm * eps), 1.0, 0.01) << "u_r " << last[1] << " vs Lamé " << kRm * eps;
  EXPECT_LT(sim.solid->energies().kinetic_J, 1e-6 * sim.solid->energies().strain_energy_J) << "not at rest";
  RecordProperty("hoop_strain_rel_error", std::to_string(last[0] / eps - 1));
}

TEST(Static, ViscoplasticTubeBelowYieldIsLame) {
  // σ̄ ≈ 77 MPa ≪ g = 275 MPa: the overstress law flows at ε̇0 (σ̄/g)^m ≈ 1e-58 1/s, so the hypoelastic
  // Jaumann response must give the elastic Lamé strain, and no heat.
  Sim sim(
      {"tube.length=\"30 mm\"", "tube.ends=\"free\"", "notch.enabled=false", "particles.spacing=\"2 mm\"",
       "material.model=\"thermo_viscoplastic\"", "load.source=\"static\"", "load.pressure=\"3.378 MPa\"",
       "load.ramp=\"40 us\"", "time.end=\"150 us\"", "time.damping=\"3e5 1/s\"",
       R"(probe=[{name="hoop", z="15 mm", theta="10 deg"}, {name="T", z="15 mm", quantity="temperature"}, {name="ep", z="15 mm", quantity="plastic_strain"}])"});
  std::vector<double> last;
  sim.run([&](double, const std::vector<double>& v) { last = v; });
  const double eps = lame_hoop_strain(3.378e6, kRm);
  EXPECT_NEAR(last[0] / eps, 1.0, 0.01) << "hoop strain " << last[0] << " vs Lamé " << eps;
  EXPECT_NEAR(last[1], 295.0, 1e-6);
  EXPECT_LT(last[2], 1e-12);
  EXPECT_LT(sim.solid->energies().balance_error(), 1e-3);
}

TEST(Dynamic, BreathingFrequencyFreeShortTube) {
  Sim sim({"tube.length=\"15 mm\"", "tube.ends=\"free\"", "notch.enabled=false", "particles.spacing=\"1 mm\"",
           "initial.radial_velocity=\"1 m/s\"", "time.end=\"200 us\"",
           R"(probe=[{name="ur", z="7.5 mm", theta="30 deg", quantity="radial_displacement"}])"});
  std::vector<double> t, u;
  sim.run([&](double ts, const std::vector<double>& v) {
    t.push_back(ts);
    u.push_back(v[0]);
  });
  double mean = 0;
  for (double x : u) mean += x;
  mean /= static_cast<double>(u.size());
  const double f = test::crossing_frequency(t, u, 0.0, mean);
  const double f_ring = std::sqrt(kE / kRho) / (2 * std::numbers::pi * kRm);
  EXPECT_NEAR(f / f_ring, 1.0, 0.02) << "f = " << f << " Hz, ring " << f_ring << " Hz";
  RecordProperty("breathing_rel_error", std::to_string(f / f_ring - 1));
}

TEST(Dynamic, FreeVibrationConservesEnergyOver20000Steps) {
  Sim sim({"tube.length=\"12 mm\"", "tube.ends=\"clamped\"", "notch.enabled=false",
           "particles.spacing=\"1.5 mm\"", "initial.radial_velocity=\"2 m/s\"", "time.end=\"1 s\"",
           "probe=[]"});
  double worst = 0;
  for (int k = 0; k < 20000; ++k) {
    sim.solid->step(sim.timers);
    if (k > 100) worst = std::max(worst, sim.solid->energies().balance_error());
  }
  EXPECT_LT(worst, 0.005) << "energy balance error";
  RecordProperty("energy_error_max", std::to_string(worst));
}

namespace {
// The energy envelope of a random velocity field (0.1 m/s per component, seeded) over 20,000 steps.
// Leapfrog's measured energy oscillates for modes near the stability limit, so envelopes are compared: the
// largest energy of the first and of the last 2,000 steps. An unstable mode grows exponentially (the
// non-variational hourglass penalty of efg_notes.md grew 250-fold over 20,000 steps). `step(k)` takes step k
// (and may check around it); the balance error is read from step 100 on.
struct Envelope {
  double early = 0, late = 0, balance_max = 0;
  double ratio() const { return late / early; }
};
template <class Step>
Envelope random_velocity_envelope(Sim& sim, unsigned seed, Step&& step) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 0.1);
  std::vector<Eigen::Vector3d> v(sim.solid->size());
  for (auto& vi : v) vi = Eigen::Vector3d(g(rng), g(rng), g(rng));
  sim.solid->set_velocity(v);
  Envelope env;
  for (int k = 0; k < 20000; ++k) {
    step(k);
    const auto& e = sim.solid->energies();
    const double total = e.kinetic_J + e.strain_energy_J;
    if (k < 2000) env.early = std::max(env.early, total);
    if (k >= 18000) env.late = std::max(env.late, total);
    if (k > 100) env.balance_max = std::max(env.balance_max, e.balance_error());
  }
  return env;
}
}  // namespace

TEST(Dynamic, RandomVelocityStaysBoundedOver20000Steps) {
  Sim sim({"tube.length=\"12 mm\"", "tube.ends=\"clamped\"", "notch.enabled=false",
           "particles.spacing=\"1.5 mm\"", "time.end=\"1 s\"", "probe=[]"});
  double umax = 0;
  const Envelope env = random_velocity_envelope(sim, 3, [&](int k) {
    sim.solid->step(sim.timers);
    if (k % 1000 == 999)
      for (std::size_t i = 0; i < sim.solid->size(); ++i)
        umax = std::max(umax, (sim.solid->position()[i] - sim.solid->reference()[i]).norm());
  });
  EXPECT_LT(env.ratio(), 1.02) << "energy envelope grew: a mode is unstable";
  RecordProperty("energy_envelope_ratio", std::to_string(env.ratio()));
  // A 0.1 m/s field in a tube ringing at tens of kHz moves by micrometres, never by a wall thickness.
  EXPECT_LT(umax, 1e-5);
}

TEST(Dynamic, MovingStepLoadAmplificationAndRing) {
  // Clamped 0.25 m tube; gauge 0.1 m from the loaded end, past the start-up transient of the clamped end.
  Sim sim({"tube.length=\"0.25 m\"", "tube.ends=\"clamped\"", "notch.enabled=false",
           "particles.spacing=\"1.5 mm\"", "load.source=\"step\"", "load.pressure=\"3.378 MPa\"",
           "load.speed=\"2374 m/s\"", "time.end=\"100 us\"",
           R"(probe=[{name="h1", z="0.1 m", theta="45 deg"}, {name="h2", z="0.12 m", theta="200 deg"}])"});
  std::vector<double> t, h1, h2;
  sim.run([&](double ts, const std::vector<double>& v) {
    t.push_back(ts);
    h1.push_back(v[0]);
    h2.push_back(v[1]);
  });
  const double eps_s = 3.378e6 * kRm / (kE * kH);
  const double peak =
      0.5 * (*std::max_element(h1.begin(), h1.end()) + *std::max_element(h2.begin(), h2.end()));
  EXPECT_NEAR(peak / eps_s, 2.0, 0.1) << "amplification";
  // Behind the front the hoop strain rings about ε_s.
  const double f = test::crossing_frequency(t, h1, 0.1 / 2374 + 5e-6, eps_s);
  EXPECT_NEAR(f / 39.8e3, 1.0, 0.05) << "ring frequency " << f;
  RecordProperty("amplification", std::to_string(peak / eps_s));
  RecordProperty("ring_frequency_Hz", std::to_string(f));
}

TEST(Dynamic, CjTaylorLoadAtTheNotchStation) {
  // A 0.2 m segment centred on the Chao notch station (1.975 m from the closed end): the gauge sees the CJ
  // front followed by the Taylor–Zel'dovich decay. Tang FD on the full geometry: Φ = 1.97 (reference_data.md
  // §4); the wall carries p − p1, so the static reference is (p_CJ − p1) R/(Eh).
  Sim sim({"tube.length=\"0.2 m\"", "tube.ends=\"clamped\"", "notch.enabled=false",
           "particles.spacing=\"1.5 mm\"", "load.source=\"cj_tz\"", "load.ignition_distance=\"1.875 m\"",
           "time.end=\"70 us\"",
           R"(probe=[{name="h1", z="0.1 m", theta="45 deg"}, {name="h2", z="0.1 m", theta="225 deg"}])"});
  std::vector<double> h;
  sim.run([&](double, const std::vector<double>& v) { h.push_back(0.5 * (v[0] + v[1])); });
  const double eps_s = (3.378e6 - 100e3) * kRm / (kE * kH);
  const double phi = *std::max_element(h.begin(), h.end()) / eps_s;
  EXPECT_NEAR(phi, 1.97, 0.1);
  RecordProperty("amplification", std::to_string(phi));
}

namespace {
// The tube as a Timoshenko beam: exact area and second moment of its section, and the shear stiffness with
// Cowper's coefficient of a thin circular tube, κ = 2(1 + ν)/(4 + 3ν) (J. Appl. Mech. 33, 1966).
struct BeamSection {
  double A, I, kGA;
};
BeamSection tube_section() {
  const double A = std::numbers::pi * (kRo * kRo - kRi * kRi);
  return {A, std::numbers::pi * (std::pow(kRo, 4) - std::pow(kRi, 4)) / 4,
          2 * (1 + kNu) / (4 + 3 * kNu) * kE / (2 * (1 + kNu)) * A};
}

// The first bending mode of a pinned-pinned Timoshenko beam (Timoshenko 1921; the determinant of his two
// equations for w = W sin kz, ψ = Ψ cos kz, k = π/L), for the tube's exact A and I and Cowper's shear
// coefficient of a thin circular tube, κ = 2(1 + ν)/(4 + 3ν) (J. Appl. Mech. 33, 1966). For L = 0.2 m it is
// 12 % below the Euler-Bernoulli (π/L)² √(EI/ρA), so the test tells the two apart.
double timoshenko_pinned_hz(double L) {
  const auto [A, I, kGA] = tube_section();
  const double k = std::numbers::pi / L;
  const double c2 = kRho * A * kRho * I;
  const double c1 = -(kGA * k * k * kRho * I + kRho * A * (kE * I * k * k + kGA));
  const double c0 = kGA * k * k * (kE * I * k * k + kGA) - kGA * k * kGA * k;
  return std::sqrt((-c1 - std::sqrt(c1 * c1 - 4 * c2 * c0)) / (2 * c2)) / (2 * std::numbers::pi);
}

// The first bending mode of a Timoshenko beam with w = 0 at both ends and a rotational spring of stiffness
// K on each end section (moment EI ψ' = ±K ψ): a finite-element eigen-solve, n two-node elements, linear w
// and ψ, the shear term at the element's midpoint (no locking; the frequency converges as 1/n²), consistent
// translational and rotary mass. K = 0 is the pinned beam above, K → ∞ the clamped one. Returns the
// frequency and the mode's w at the n + 1 nodes, scaled to a largest |w| of 1.
struct BeamMode {
  double hz;
  std::vector<double> w;
};
BeamMode timoshenko_spring_mode(double L, double K, int n) {
  const auto [A, I, kGA] = tube_section();
  const double h = L / n;
  const int dofs = 2 * (n + 1);  // (w, ψ) per node
  Eigen::MatrixXd Kg = Eigen::MatrixXd::Zero(dofs, dofs), Mg = Eigen::MatrixXd::Zero(dofs, dofs);
  for (int e = 0; e < n; ++e) {
    const Eigen::Vector4d b(-1 / h, -0.5, 1 / h, -0.5);  // γ = w' − ψ at the midpoint
    Eigen::Matrix4d ke = kGA * h * b * b.transpose(), me = Eigen::Matrix4d::Zero();
    const int w1 = 0, p1 = 1, w2 = 2, p2 = 3;
    ke(p1, p1) += kE * I / h, ke(p2, p2) += kE * I / h, ke(p1, p2) -= kE * I / h, ke(p2, p1) -= kE * I / h;
    for (auto [a, c, rho_x] : {std::tuple{w1, w2, kRho * A}, std::tuple{p1, p2, kRho * I}}) {
      me(a, a) = me(c, c) = rho_x * h / 3;
      me(a, c) = me(c, a) = rho_x * h / 6;
    }
    Kg.block<4, 4>(2 * e, 2 * e) += ke;
    Mg.block<4, 4>(2 * e, 2 * e) += me;
  }
  Kg(1, 1) += K;
  Kg(dofs - 1, dofs - 1) += K;
  // w = 0 at both ends: drop dofs 0 and dofs − 2.
  std::vector<int> keep;
  for (int d = 0; d < dofs; ++d)
    if (d != 0 && d != dofs - 2) keep.push_back(d);
  const auto m = static_cast<Eigen::Index>(keep.size());
  Eigen::MatrixXd Kr(m, m), Mr(m, m);
  for (Eigen::Index a = 0; a < m; ++a)
    for (Eigen::Index c = 0; c < m; ++c) {
      Kr(a, c) = Kg(keep[static_cast<std::size_t>(a)], keep[static_cast<std::size_t>(c)]);
      Mr(a, c) = Mg(keep[static_cast<std::size_t>(a)], keep[static_cast<std::size_t>(c)]);
    }
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(Kr, Mr);
  BeamMode mode{std::sqrt(es.eigenvalues()(0)) / (2 * std::numbers::pi), std::vector<double>(n + 1, 0.0)};
  double w_max = 0;
  for (Eigen::Index a = 0; a < m; ++a)
    if (keep[static_cast<std::size_t>(a)] % 2 == 0) {
      const double w = es.eigenvectors()(a, 0);
      mode.w[static_cast<std::size_t>(keep[static_cast<std::size_t>(a)] / 2)] = w;
      if (std::abs(w) > std::abs(w_max)) w_max = w;
    }
  for (auto& w : mode.w) w /= w_max;
  return mode;
}

// Released with a beam's first mode shape as its velocity, v = V φ(z) e_x, a tube swings sideways as
// u_mid(t) = (V/ω) sin ωt: the first time the mid-span section's mean u_x comes back through zero is half a
// period. φ is sin(πz/L) (the pinned mode) unless `shape` gives the mode at equally spaced nodes. Returns
// the frequency 1/(2 t_half), or 0 if it never comes back by time.end; `balance` gets the largest energy
// balance error of the swing.
double first_bending_hz(const char* ends, const char* spacing, const char* end_time,
                        const std::vector<std::string>& extra = {}, const std::vector<double>& shape = {},
                        double* balance = nullptr) {
  const double L = 0.2;
  std::vector<std::string> sets{"tube.length=\"0.2 m\"",
                                std::string("tube.ends=\"") + ends + "\"",
                                "notch.enabled=false",
                                std::string("particles.spacing=\"") + spacing + "\"",
                                std::string("time.end=\"") + end_time + "\"",
                                "probe=[]"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  Sim sim(sets);
  auto phi = [&](double z) {
    if (shape.empty()) return std::sin(std::numbers::pi * z / L);
    const double s = std::clamp(z / L, 0.0, 1.0) * static_cast<double>(shape.size() - 1);
    const auto k = std::min(static_cast<std::size_t>(s), shape.size() - 2);
    return shape[k] + (s - static_cast<double>(k)) * (shape[k + 1] - shape[k]);
  };
  const auto& X = sim.solid->reference();
  std::vector<Eigen::Vector3d> v(X.size());
  std::vector<std::size_t> mid;
  double dz = 1e9;
  for (const auto& x : X) dz = std::min(dz, std::abs(x.z() - 0.5 * L));
  for (std::size_t i = 0; i < X.size(); ++i) {
    v[i] = Eigen::Vector3d(0.1 * phi(X[i].z()), 0, 0);
    if (std::abs(std::abs(X[i].z() - 0.5 * L) - dz) < 1e-6) mid.push_back(i);
  }
  sim.solid->set_velocity(v);
  double t_prev = 0, u_prev = 0, u_max = 0;
  while (sim.solid->time_s() < sim.c().time.end_s - 1e-12) {
    sim.solid->step(sim.timers);
    double u = 0;
    for (auto i : mid) u += sim.solid->position()[i].x() - X[i].x();
    u /= static_cast<double>(mid.size());
    const double t = sim.solid->time_s();
    u_max = std::max(u_max, u);
    if (balance) *balance = std::max(*balance, sim.solid->energies().balance_error());
    if (u_max > 0 && u_prev > 0 && u <= 0) {
      return 1.0 / (2 * (t_prev + (t - t_prev) * u_prev / (u_prev - u)));
    }
    t_prev = t;
    u_prev = u;
  }
  return 0.0;
}
}  // namespace

TEST(Dynamic, PinnedTubeSwingsAtTimoshenkosFrequencyAndClampedFaster) {
  // tube.ends = "pinned" must leave the end sections free to turn: the pinned beam's frequency, and a
  // clamped tube (no turning) much stiffer (Euler-Bernoulli: 22.37 / π² = 2.27 times).
  const double f_ref = timoshenko_pinned_hz(0.2);
  // At 2.24 mm in plane (56 particles round, 3 layers); at the Chao default of 3.16 mm the swing is 3.5 %
  // fast, one resolution coarser than this check. The clamped twin needs only the gross ratio.
  const double f_pinned = first_bending_hz("pinned", "2.24 mm", "0.26 ms");
  EXPECT_NEAR(f_pinned / f_ref, 1.0, 0.03) << "pinned " << f_pinned << " Hz, Timoshenko " << f_ref << " Hz";
  const double f_clamped = first_bending_hz("clamped", "3.16 mm", "0.12 ms");
  EXPECT_GT(f_clamped / f_pinned, 1.6) << "clamped " << f_clamped << " Hz against pinned " << f_pinned;
  RecordProperty("pinned_rel_error", std::to_string(f_pinned / f_ref - 1));
  RecordProperty("clamped_over_pinned", std::to_string(f_clamped / f_pinned));
}

TEST(Dynamic, SpringEndedTubeSwingsAtTheSpringBeamsFrequency) {
  // The reference first: the eigen-solve with K = 0 is the pinned closed form, and its frequency grows
  // with K towards the clamped beam's.
  const double L = 0.2;
  const double f_pinned_fe = timoshenko_spring_mode(L, 0.0, 200).hz, f_pinned = timoshenko_pinned_hz(L);
  EXPECT_NEAR(f_pinned_fe / f_pinned, 1.0, 1e-3) << "FE " << f_pinned_fe << " Hz, closed form " << f_pinned;
  // K L/EI = 3.8 (EI = 1.59 kN m^2): the frequency lies a third of the way up from pinned (2,486 Hz) to
  // clamped (4,220 Hz), where an end that ignored its spring, or held its section still, is 24 % or 28 %
  // off.
  const double K = 3e4;
  const BeamMode mode = timoshenko_spring_mode(L, K, 200);
  const double f_clamped_fe = timoshenko_spring_mode(L, 1e12, 200).hz;
  ASSERT_GT(mode.hz, 1.2 * f_pinned);
  ASSERT_LT(mode.hz, 0.85 * f_clamped_fe);
  double balance = 0;
  const double f = first_bending_hz("spring", "2.24 mm", "0.2 ms",
                                    {"tube.end_rotational_stiffness=\"30 kN m/rad\""}, mode.w, &balance);
  EXPECT_NEAR(f / mode.hz, 1.0, 0.03)
      << "spring ends " << f << " Hz, Timoshenko with springs " << mode.hz << " Hz";
  // The springs' work is booked with the external work: the balance closes through the quarter period
  // where the springs hold their largest energy.
  EXPECT_LT(balance, 1e-4) << "energy balance error";
  RecordProperty("spring_rel_error", std::to_string(f / mode.hz - 1));
  RecordProperty("spring_reference_Hz", std::to_string(mode.hz));
  char text[32];
  std::snprintf(text, sizeof text, "%.3e", balance);
  RecordProperty("energy_balance_error", text);
}

namespace {
// ∫0^δ w and ∫0^δ δ' w dδ' for the release factor w = 1 (δ ≤ d/2), 2(d − δ)/d (d/2 < δ ≤ d), 0 beyond; d = 0:
// w = 1 everywhere.
std::pair<double, double> release_integrals(double delta, double d) {
  if (!(d > 0) || delta <= 0.5 * d) return {delta, 0.5 * delta * delta};
  const double a = std::min(delta, d), h = 0.5 * d;
  const double i0 = h + (2 / d) * (d * (a - h) - 0.5 * (a * a - h * h));
  const double i1 = 0.5 * h * h + (2 / d) * (0.5 * d * (a * a - h * h) - (a * a * a - h * h * h) / 3);
  return {i0, i1};
}

struct ReleaseRun {
  double worst_rel = 0;        // largest |W_ext − Φ| / Φ over the samples with δ > 0.5 mm
  double delta_max_m = 0;      // largest mean outward motion of the inner surface
  double w_at_release = 0;     // W_ext when the last inner particle passed d (0 when none did)
  double w_end = 0;            // W_ext at the end
  double delta_min_end_m = 0;  // smallest outward motion of an inner particle at the end
};

ReleaseRun blow_out(const std::string& release) {
  Sim sim({"tube.length=\"15 mm\"", "tube.ends=\"free\"", "notch.enabled=false",
           "particles.spacing=\"1.5 mm\"", "material.youngs_modulus=\"100 MPa\"", "material.poisson_ratio=0",
           "load.source=\"static\"", "load.pressure=\"3.378 MPa\"", "load.ramp=\"0 s\"",
           "time.end=\"120 us\"", "load.flap_release_distance=" + release, "probe=[]"});
  const double p = 3.378e6, d = sim.c().load.flap_release_distance_m;
  const auto& tube = sim.setup.tube;
  ReleaseRun r;
  bool released = false;
  while (sim.solid->time_s() < sim.c().time.end_s - 1e-12) {
    sim.solid->step(sim.timers);
    const auto& x = sim.solid->position();
    double phi = 0, mean = 0, lowest = 1e9;
    for (std::size_t k = 0; k < tube.inner.size(); ++k) {
      const auto i = static_cast<std::size_t>(tube.inner[k]);
      const auto& X = tube.position_m[i];
      const double r0 = std::hypot(X.x(), X.y()), delta = std::hypot(x[i].x(), x[i].y()) - r0;
      const auto [i0, i1] = release_integrals(delta, d);
      phi += p * tube.inner_area_m2[k] * (i0 + i1 / r0);
      mean += delta;
      lowest = std::min(lowest, delta);
    }
    mean /= static_cast<double>(tube.inner.size());
    const double w = sim.solid->energies().external_work_J;
    if (mean > 0.5e-3) r.worst_rel = std::max(r.worst_rel, std::abs(w - phi) / phi);
    r.delta_max_m = std::max(r.delta_max_m, mean);
    if (d > 0 && !released && lowest > d) {
      released = true;
      r.w_at_release = w;
    }
    r.w_end = w;
    r.delta_min_end_m = lowest;
  }
  return r;
}
}  // namespace

TEST(Load, FlapReleaseWorkIsThePotentialOfTheTaper) {
  const ReleaseRun off = blow_out("\"0 m\""), on = blow_out("\"4 mm\"");
  // The work of the follower pressure on the MLS kinematics against the closed form, no release: what the
  // discretisation and the leapfrog leave (the MLS F at the inner surface, λ_z of the discrete wall).
  EXPECT_LT(off.worst_rel, 1e-3) << "W_ext against p A (δ + δ²/2R), no release";
  // With the release the tube must get past d, and the work must follow Φ as closely as without it.
  ASSERT_GT(on.delta_min_end_m, 4e-3)
      << "the tube did not get past the release distance (max mean δ " << on.delta_max_m << " m)";
  EXPECT_LT(on.worst_rel, 1e-3) << "W_ext against Φ(δ) of the linear taper";
  // Beyond d no pressure acts: the work stands still, to rounding.
  ASSERT_GT(on.w_at_release, 0.0);
  EXPECT_LT(std::abs(on.w_end - on.w_at_release), 1e-9 * on.w_at_release);
  RecordProperty("flap_release_work_rel_error", std::to_string(on.worst_rel));
  RecordProperty("no_release_work_rel_error", std::to_string(off.worst_rel));
  std::printf("flap release: W_ext vs Φ(δ) worst %.2e (no release %.2e); max mean δ %.2f mm, W %.4g J\n",
              on.worst_rel, off.worst_rel, 1e3 * on.delta_max_m, on.w_end);
}

TEST(Dynamic, ThroughWallInertiaIsStableAndKeepsMomentum) {
  // time.through_wall_inertia = 9: the layers of a column move against each other with 9 times their inertia,
  // the column's mean keeps its mass. The blend a_i <- (a_i + λ ā)/(1 + λ) keeps Σ m a = Σ f exactly, so each
  // step changes the momentum by Δt Σ f to round-off; the larger step must stay stable over 20,000 steps (an
  // unstable mode grows exponentially, efg_notes.md), and the scaled kinetic energy must close the balance.
  const std::vector<std::string> base = {"tube.length=\"12 mm\"", "tube.ends=\"free\"",
                                         "notch.enabled=false",   "particles.spacing=\"1.5 mm\"",
                                         "time.end=\"1 s\"",      "probe=[]"};
  auto with = [&](const std::string& s) {
    auto v = base;
    v.push_back("time.through_wall_inertia=" + s);
    return v;
  };
  const double dt1 = Sim(with("1")).dt_crit;
  Sim sim(with("9"));
  EXPECT_GT(sim.dt_crit / dt1, 1.5) << "the step did not grow: " << dt1 << " -> " << sim.dt_crit;
  EXPECT_LE(sim.dt_crit / dt1, 3.0 * (1 + 1e-3)) << "the step grew beyond sqrt(9)";
  const auto& s = *sim.solid;
  auto momentum = [&]() {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < s.size(); ++i) p += s.particle_mass_kg(i) * s.velocity()[i];
    return p;
  };
  auto force = [&]() {
    Eigen::Vector3d f = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < s.size(); ++i) f += s.external_force()[i] - s.internal_force()[i];
    return f;
  };
  double worst_dp = 0, f_scale = 0;
  const Envelope env = random_velocity_envelope(sim, 5, [&](int k) {
    const Eigen::Vector3d p0 = momentum(), f0 = force();
    double fs = 0;
    for (std::size_t i = 0; i < s.size(); ++i) fs += s.internal_force()[i].norm();
    sim.solid->step(sim.timers);
    if (k > 0) {  // the first kick is half a step
      worst_dp = std::max(worst_dp, (momentum() - p0 - s.time_step_s() * f0).norm());
      f_scale = std::max(f_scale, s.time_step_s() * fs);
    }
  });
  EXPECT_LT(worst_dp / f_scale, 1e-13) << "a step changed the momentum by other than dt times the net force";
  EXPECT_LT(env.ratio(), 1.02) << "energy envelope grew: a mode is unstable at the scaled step";
  RecordProperty("step_growth", std::to_string(sim.dt_crit / dt1));
  // (No balance check here: a random field fills the modes near the step's limit, whose kinetic energy at
  // whole steps, from v_n = v_n−½ + ½Δt a_n, oscillates; the free-vibration test below checks the balance.)
  RecordProperty("energy_error_max", std::to_string(env.balance_max));
}

TEST(Dynamic, FreeVibrationWithThroughWallInertiaConservesEnergyOver20000Steps) {
  // As FreeVibrationConservesEnergyOver20000Steps, at time.through_wall_inertia = 9 with clamped rings and
  // with pinned ones (coupled on their free axial component, reactions booked on the held ones). The balance
  // "error" of leapfrog is the fluctuation of the kinetic energy taken at whole steps, ⅛Δt² aᵀMa, which
  // grows as Δt² for the breathing mode: so the scaled run is compared at the lumped run's step, where any
  // error of the scaled kinetic energy or of the reactions would show. (At its own step, 2.87 times longer,
  // the clamped tube's error is 5.3e-3 against 6.7e-4: the Δt² growth, 2.87² = 8.2.)
  for (const std::string ends : {"clamped", "pinned"}) {
    auto deck = [&](const std::string& s, const std::string& safety) {
      return std::vector<std::string>{"tube.length=\"12 mm\"",
                                      "tube.ends=\"" + ends + "\"",
                                      "notch.enabled=false",
                                      "particles.spacing=\"1.5 mm\"",
                                      "initial.radial_velocity=\"2 m/s\"",
                                      "time.end=\"1 s\"",
                                      "probe=[]",
                                      "time.through_wall_inertia=" + s,
                                      "time.safety=" + safety};
    };
    auto worst_error = [](Sim& sim) {
      double worst = 0;
      for (int k = 0; k < 20000; ++k) {
        sim.solid->step(sim.timers);
        if (k > 100) worst = std::max(worst, sim.solid->energies().balance_error());
      }
      return worst;
    };
    Sim lumped(deck("1", "0.8"));
    const double dt9 = Sim(deck("9", "0.8")).dt_crit;
    Sim same(deck("9", std::to_string(0.8 * lumped.dt_crit / dt9)));
    const double e1 = worst_error(lumped), e_same = worst_error(same);
    EXPECT_NEAR(same.solid->time_step_s() / lumped.solid->time_step_s(), 1.0, 1e-6);
    EXPECT_LT(e1, 0.005) << "lumped, " << ends << " ends";
    EXPECT_LT(e_same, 0.005) << "scaled at the lumped step, " << ends << " ends (lumped: " << e1 << ")";
    RecordProperty("energy_error_lumped_" + ends, std::to_string(e1));
    RecordProperty("energy_error_scaled_same_step_" + ends, std::to_string(e_same));
    std::printf("%s: balance error lumped %.3g, scaled at the lumped step %.3g\n", ends.c_str(), e1, e_same);
  }
}

TEST(Dynamic, ThroughWallInertiaIsStableWithPinnedEnds) {
  // A pinned end ring is held radially and circumferentially, free axially: its columns are coupled on the
  // axial component only, and the power iteration must see their axial through-wall modes, or the scaled
  // step would be unstable there.
  Sim sim({"tube.length=\"12 mm\"", "tube.ends=\"pinned\"", "notch.enabled=false",
           "particles.spacing=\"1.5 mm\"", "time.end=\"1 s\"", "probe=[]", "time.through_wall_inertia=9"});
  const Envelope env = random_velocity_envelope(sim, 7, [&](int) { sim.solid->step(sim.timers); });
  EXPECT_LT(env.ratio(), 1.02) << "energy envelope grew: a mode is unstable at the scaled step";
  RecordProperty("energy_error_max", std::to_string(env.balance_max));
}

// test_patch.cpp — patch test: a homogeneous uniaxial stretch F = diag(a, a, b) prescribed on the
// particles within two support radii of either end (the meshfree "boundary" of the patch: every free
// particle then has a complete, symmetric neighbourhood) of a tube with free lateral surfaces is the exact
// solution (σ_rr = σ_θθ = 0); the free interior must stay in it, with uniform F and the closed-form
// Neo-Hookean axial stress
//   σ_zz = [μ(b − 1/b) + λ ln(a²b)/b] b/J,  a from σ_xx = μ(a − 1/a) + λ ln(a²b)/a = 0 (Newton, here).
#include <gtest/gtest.h>

#include <cmath>

#include "sim.hpp"

using namespace detfrac;

TEST(Patch, UniaxialStretchStaysHomogeneous) {
  test::Sim sim({"tube.length=\"40 mm\"", "tube.ends=\"clamped\"", "notch.enabled=false",
                 "particles.spacing=\"1.5 mm\"", "time.end=\"1 s\"", "time.damping=\"3e5 1/s\"", "probe=[]"});
  const double E = 69e9, nu = 0.33, mu = E / (2 * (1 + nu)), lam = E * nu / ((1 + nu) * (1 - 2 * nu));
  const double b = 1.002;
  double a = 1.0;
  for (int it = 0; it < 50; ++it) {
    const double g = mu * (a - 1 / a) + lam * std::log(a * a * b) / a;
    const double dg = mu * (1 + 1 / (a * a)) + lam * (2 - std::log(a * a * b)) / (a * a);
    a -= g / dg;
  }
  const double J = a * a * b;
  const double szz = (mu * (b - 1 / b) + lam * std::log(J) / b) * b / J;
  const Eigen::Matrix3d A = Eigen::Vector3d(a, a, b).asDiagonal();
  std::vector<Eigen::Vector3d> x = sim.solid->reference();
  for (auto& xi : x) xi = A * xi;
  sim.solid->set_positions(x);
  const double zone = 2 * sim.setup.support.a_z_m;
  std::vector<std::int32_t> boundary;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double z = sim.solid->reference()[i].z();
    if (z < zone || z > 0.04 - zone) boundary.push_back(static_cast<std::int32_t>(i));
  }
  sim.solid->hold(boundary);
  for (int k = 0; k < 500; ++k) sim.solid->step(sim.timers);
  double worst_F = 0, worst_s = 0;
  for (std::size_t i = 0; i < sim.solid->size(); ++i) {
    worst_F = std::max(worst_F, (sim.solid->deformation_gradient()[i] - A).norm());
    const Eigen::Matrix3d s = sim.solid->cauchy_stress(i);
    Eigen::Matrix3d expect = Eigen::Matrix3d::Zero();
    expect(2, 2) = szz;
    worst_s = std::max(worst_s, (s - expect).norm() / szz);
  }
  EXPECT_LT(worst_F, 1e-9) << "F left the homogeneous state";
  EXPECT_LT(worst_s, 1e-6) << "stress differs from the uniaxial closed form";
}

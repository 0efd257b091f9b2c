// test_mls.cpp — MLS shape functions on the 3-layer tube lattice: partition of unity and exact
// reproduction of every linear and quadratic field and its gradient (the defining property of an MLS
// approximant with a complete quadratic basis, Belytschko et al. 1994), at interior, surface, end and
// notch-edge particles, with and without jitter; the linear basis reproduces linear fields.
#include <gtest/gtest.h>

#include <cmath>

#include "detfrac/core/deck.hpp"
#include "detfrac/core/errors.hpp"
#include "detfrac/core/timer.hpp"
#include "detfrac/run/pipeline.hpp"

using namespace detfrac;

namespace {

// A quadratic field with O(1) coefficients in millimetres and its gradient.
struct Quad {
  Eigen::Vector3d c{0.3, -0.7, 1.1};
  Eigen::Matrix3d Q;
  Quad() { Q << 0.5, 0.2, -0.1, 0.2, -0.8, 0.3, -0.1, 0.3, 0.4; }
  double f(const Eigen::Vector3d& X) const {
    const Eigen::Vector3d y = 1e3 * X;
    return 2.0 + c.dot(y) + y.dot(Q * y);
  }
  Eigen::Vector3d grad(const Eigen::Vector3d& X) const { return 1e3 * (c + 2 * Q * (1e3 * X)); }
};

void check_reproduction(const std::vector<std::string>& sets, bool quadratic) {
  const Case c = deck::load_text("", "t.toml", sets).value;
  PhaseTimers timers;
  const auto s = run::build_setup(c, timers);
  const auto& X = s.tube.position_m;
  const auto& nb = s.neighbours;
  const Quad q;
  double worst_val = 0, worst_grad = 0;
  for (std::size_t i = 0; i < X.size(); ++i) {
    double sum = 0, val = 0, lin = 0;
    Eigen::Vector3d gsum = Eigen::Vector3d::Zero(), grad = Eigen::Vector3d::Zero();
    Eigen::Matrix3d gx = Eigen::Matrix3d::Zero();
    for (auto k = nb.offset[i]; k < nb.offset[i + 1]; ++k) {
      const auto uk = static_cast<std::size_t>(k);
      const auto& Xj = X[static_cast<std::size_t>(nb.index[uk])];
      const double N = s.shapes.N[uk];
      const Eigen::Vector3d& dN = s.shapes.dN[uk];
      sum += N;
      gsum += dN;
      gx += Xj * dN.transpose();
      val += N * q.f(Xj);
      grad += q.f(Xj) * dN;
      lin += N * (1e3 * Xj).sum();
    }
    ASSERT_NEAR(sum, 1.0, 1e-10) << "partition of unity at " << i;
    ASSERT_LT(gsum.norm() * 1e-3, 1e-10) << "gradient of unity at " << i;  // 1/m -> 1/mm
    ASSERT_LT((gx - Eigen::Matrix3d::Identity()).norm(), 1e-10) << "gradient of x at " << i;
    ASSERT_NEAR(lin, (1e3 * X[i]).sum(), 1e-10 * std::abs((1e3 * X[i]).sum())) << "linear field at " << i;
    if (quadratic && s.shapes.basis_terms[i] == 10) {
      worst_val = std::max(worst_val, std::abs(val - q.f(X[i])) / std::abs(q.f(X[i])));
      worst_grad = std::max(worst_grad, (grad - q.grad(X[i])).norm() / q.grad(X[i]).norm());
    }
  }
  if (quadratic) {
    EXPECT_LT(worst_val, 1e-10) << "quadratic field";
    EXPECT_LT(worst_grad, 1e-10) << "gradient of the quadratic field";
  }
}

}  // namespace

TEST(Mls, QuadraticBasisReproducesQuadraticsOnNotchedTube) {
  check_reproduction({"tube.length=\"40 mm\"", "notch.z_center=\"20 mm\"", "notch.length=\"10 mm\"",
                      "particles.spacing=\"1.5 mm\""},
                     true);
}

TEST(Mls, QuadraticBasisWithJitterAndFiveLayers) {
  check_reproduction({"tube.length=\"30 mm\"", "notch.enabled=false", "particles.spacing=\"2 mm\"",
                      "particles.layers=5", "particles.jitter=0.25"},
                     true);
}

TEST(Mls, LinearBasisReproducesLinearFields) {
  check_reproduction(
      {"tube.length=\"30 mm\"", "notch.enabled=false", "particles.spacing=\"2 mm\"",
       "meshfree.basis=\"linear\"", "meshfree.support_inplane=2.0", "meshfree.support_thickness=2.0"},
      false);
}

TEST(Mls, TooSmallSupportIsAnInputErrorNamingTheParticle) {
  const Case c =
      deck::load_text("", "t.toml",
                      {"tube.length=\"20 mm\"", "notch.enabled=false", "particles.spacing=\"2 mm\"",
                       "meshfree.support_inplane=1.0", "meshfree.support_thickness=1.0"})
          .value;
  PhaseTimers timers;
  try {
    run::build_setup(c, timers);
    FAIL() << "a support of one spacing cannot fix even a linear basis";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("particle"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("support_inplane"), std::string::npos);
  }
}

// mls.cpp — see mls.hpp for the formulas.
#include "detfrac/meshfree/mls.hpp"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "detfrac/core/angles.hpp"
#include "detfrac/core/errors.hpp"

namespace detfrac::meshfree {
namespace {

template <int NB>
Eigen::Matrix<double, NB, 1> basis_of(const Eigen::Vector3d& xi) {
  Eigen::Matrix<double, NB, 1> p;
  p(0) = 1.0;
  p(1) = xi(0);
  p(2) = xi(1);
  p(3) = xi(2);
  if constexpr (NB == 10) {
    p(4) = xi(0) * xi(0);
    p(5) = xi(1) * xi(1);
    p(6) = xi(2) * xi(2);
    p(7) = xi(0) * xi(1);
    p(8) = xi(1) * xi(2);
    p(9) = xi(2) * xi(0);
  }
  return p;
}

// Kernel values and gradients (with V_J folded in) for every neighbour of the point.
struct Weights {
  std::vector<double> w;
  std::vector<Eigen::Vector3d> dw;
  std::vector<Eigen::Vector3d> xi;
};

template <int NB>
bool solve(const Weights& W, const Eigen::Matrix3d& M, PointShape& out) {
  using Vec = Eigen::Matrix<double, NB, 1>;
  using Mat = Eigen::Matrix<double, NB, NB>;
  const std::size_t n = W.w.size();
  Mat A = Mat::Zero();
  Mat dA[3] = {Mat::Zero(), Mat::Zero(), Mat::Zero()};
  for (std::size_t j = 0; j < n; ++j) {
    const Vec p = basis_of<NB>(W.xi[j]);
    const Mat ppt = p * p.transpose();
    A.noalias() += W.w[j] * ppt;
    for (int i = 0; i < 3; ++i) dA[i].noalias() += W.dw[j](i) * ppt;
  }
  Eigen::LLT<Mat> llt(A);
  if (llt.info() != Eigen::Success) return false;
  const double rc = llt.rcond();
  if (!(rc > kMinRcond)) {
    out.rcond = rc;
    return false;
  }
  Vec e1 = Vec::Zero();
  e1(0) = 1.0;
  const Vec g = llt.solve(e1);
  Vec dg[3];
  for (int i = 0; i < 3; ++i) {
    Vec dp0 = Vec::Zero();
    for (int k = 0; k < 3; ++k) dp0(1 + k) = M(k, i);
    dg[i] = llt.solve(dp0 - dA[i] * g);
  }
  out.N.resize(n);
  out.dN.resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    const Vec p = basis_of<NB>(W.xi[j]);
    const double gp = g.dot(p);
    out.N[j] = gp * W.w[j];
    for (int i = 0; i < 3; ++i) out.dN[j](i) = dg[i].dot(p) * W.w[j] + gp * W.dw[j](i);
  }
  out.basis_terms = NB;
  out.rcond = rc;
  return true;
}

}  // namespace

bool shape_at(const Eigen::Vector3d& X, double r, double theta, double z, std::span<const std::int32_t> nbrs,
              const std::vector<Eigen::Vector3d>& Xn, const Cylindrical& cyl,
              const std::vector<double>& volume, const Support& sup, Basis basis, PointShape& out) {
  thread_local Weights W;
  const std::size_t n = nbrs.size();
  W.w.resize(n);
  W.dw.resize(n);
  W.xi.resize(n);
  const double c = std::cos(theta), s = std::sin(theta);
  const Eigen::Vector3d er(c, s, 0.0), et(-s, c, 0.0), ez(0.0, 0.0, 1.0);
  Eigen::Matrix3d M;
  M.row(0) = er.transpose() / sup.a_r_m;
  M.row(1) = et.transpose() / sup.a_theta_m;
  M.row(2) = ez.transpose() / sup.a_z_m;
  for (std::size_t j = 0; j < n; ++j) {
    const auto J = static_cast<std::size_t>(nbrs[j]);
    const double dr = r - cyl.r_m[J];
    const double dth = angle_difference(theta, cyl.theta_rad[J]);
    const double dz = z - cyl.z_m[J];
    const double a = dr / sup.a_r_m, b = sup.mean_radius_m * dth / sup.a_theta_m, cc = dz / sup.a_z_m;
    const double sv = std::sqrt(a * a + b * b + cc * cc);
    W.w[j] = QuarticSpline::w(sv) * volume[J];
    // ∇w = w'(s)/(2s) ∇s², with ∇r = e_r, ∇θ = e_θ / r.
    const Eigen::Vector3d grad_s2 =
        2.0 * (dr / (sup.a_r_m * sup.a_r_m) * er +
               sup.mean_radius_m * sup.mean_radius_m * dth / (sup.a_theta_m * sup.a_theta_m * r) * et +
               dz / (sup.a_z_m * sup.a_z_m) * ez);
    W.dw[j] = 0.5 * QuarticSpline::dw_over_s(sv) * volume[J] * grad_s2;
    W.xi[j] = M * (Xn[J] - X);
  }
  if (basis == Basis::quadratic && solve<10>(W, M, out)) return true;
  const double rc_quadratic = out.rcond;
  if (solve<4>(W, M, out)) return true;
  out.basis_terms = 0;
  out.rcond = std::min(rc_quadratic, out.rcond);
  return false;
}

ShapeTable build_shape_table(const std::vector<Eigen::Vector3d>& X, const Cylindrical& cyl,
                             const std::vector<double>& volume, const Support& sup, const NeighbourList& nbrs,
                             Basis basis) {
  const std::size_t n = X.size();
  const std::size_t nnz = nbrs.index.size();
  ShapeTable t;
  t.N.resize(nnz);
  t.dN.resize(nnz);
  t.transpose.resize(nnz);
  t.basis_terms.resize(n);
  std::vector<double> rcond(n, 1.0);
  std::int64_t failed = -1;
#pragma omp parallel
  {
    PointShape ps;
#pragma omp for schedule(dynamic, 512)
    for (std::size_t i = 0; i < n; ++i) {
      const auto b = nbrs.offset[i], e = nbrs.offset[i + 1];
      std::span<const std::int32_t> row(nbrs.index.data() + b, static_cast<std::size_t>(e - b));
      const bool ok =
          shape_at(X[i], cyl.r_m[i], cyl.theta_rad[i], cyl.z_m[i], row, X, cyl, volume, sup, basis, ps);
      rcond[i] = ps.rcond;
      t.basis_terms[i] = static_cast<std::uint8_t>(ps.basis_terms);
      if (!ok) {
#pragma omp critical
        failed = failed < 0 ? static_cast<std::int64_t>(i)
                            : std::min<std::int64_t>(failed, static_cast<std::int64_t>(i));
        continue;
      }
      for (auto k = b; k < e; ++k) {
        t.N[static_cast<std::size_t>(k)] = ps.N[static_cast<std::size_t>(k - b)];
        t.dN[static_cast<std::size_t>(k)] = ps.dN[static_cast<std::size_t>(k - b)];
        // Rows are sorted, so the partner entry is a binary search in row J.
        const auto J = static_cast<std::size_t>(nbrs.index[static_cast<std::size_t>(k)]);
        const auto* first = nbrs.index.data() + nbrs.offset[J];
        const auto* last = nbrs.index.data() + nbrs.offset[J + 1];
        const auto* pos = std::lower_bound(first, last, static_cast<std::int32_t>(i));
        t.transpose[static_cast<std::size_t>(k)] = pos - nbrs.index.data();
      }
    }
  }
  if (failed >= 0) {
    const auto i = static_cast<std::size_t>(failed);
    throw InputError(fmt::format(
        "meshfree: the MLS moment matrix is singular at particle {} (x, y, z) = ({:.4g}, {:.4g}, {:.4g}) m "
        "with {} neighbours "
        "(reciprocal condition {:.2e}); enlarge meshfree.support_inplane / meshfree.support_thickness",
        i, X[i].x(), X[i].y(), X[i].z(), nbrs.offset[i + 1] - nbrs.offset[i], rcond[i]));
  }
  t.N_t.resize(nnz);
  t.dN_t.resize(nnz);
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < nnz; ++k) {
    t.N_t[k] = t.N[static_cast<std::size_t>(t.transpose[k])];
    t.dN_t[k] = t.dN[static_cast<std::size_t>(t.transpose[k])];
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (t.basis_terms[i] == 4 && basis == Basis::quadratic) ++t.linear_fallbacks;
    if (rcond[i] < t.min_rcond) {
      t.min_rcond = rcond[i];
      t.min_rcond_particle = static_cast<std::int64_t>(i);
    }
  }
  return t;
}

int rebuild_row(ShapeTable& t, std::size_t i, const NeighbourList& nbrs,
                const std::vector<std::uint8_t>& alive, const std::vector<Eigen::Vector3d>& X,
                const Cylindrical& cyl, const std::vector<double>& volume, const Support& sup, Basis basis,
                std::vector<std::int32_t>& scratch_row, PointShape& scratch) {
  const auto b = static_cast<std::size_t>(nbrs.offset[i]), e = static_cast<std::size_t>(nbrs.offset[i + 1]);
  scratch_row.clear();
  for (std::size_t k = b; k < e; ++k)
    if (alive[k]) scratch_row.push_back(nbrs.index[k]);
  const bool ok = shape_at(X[i], cyl.r_m[i], cyl.theta_rad[i], cyl.z_m[i], scratch_row, X, cyl, volume, sup,
                           basis, scratch);
  std::size_t m = 0;
  for (std::size_t k = b; k < e; ++k) {
    const bool self = static_cast<std::size_t>(nbrs.index[k]) == i;
    if (!ok) {
      t.N[k] = self ? 1.0 : 0.0;
      t.dN[k].setZero();
    } else if (alive[k]) {
      t.N[k] = scratch.N[m];
      t.dN[k] = scratch.dN[m];
      ++m;
    } else {
      t.N[k] = 0.0;
      t.dN[k].setZero();
    }
    const auto kt = static_cast<std::size_t>(t.transpose[k]);
    t.N_t[kt] = t.N[k];
    t.dN_t[kt] = t.dN[k];
  }
  const int terms = ok ? scratch.basis_terms : 0;
  t.basis_terms[i] = static_cast<std::uint8_t>(terms);
  return terms;
}

}  // namespace detfrac::meshfree

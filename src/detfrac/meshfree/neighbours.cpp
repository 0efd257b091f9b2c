// neighbours.cpp — see neighbours.hpp. nanoflann 1.4 API (KDTreeSingleIndexAdaptor, radiusSearch).
#include "detfrac/meshfree/neighbours.hpp"

#include <algorithm>
#include <nanoflann.hpp>
#include <numbers>

#include "detfrac/core/angles.hpp"

namespace detfrac::meshfree {
namespace {

struct Cloud {
  const std::vector<Eigen::Vector3d>& pts;
  std::size_t kdtree_get_point_count() const { return pts.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t d) const { return pts[i][static_cast<Eigen::Index>(d)]; }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const {
    return false;
  }
};

using Tree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud>, Cloud, 3, std::uint32_t>;

}  // namespace

Cylindrical Cylindrical::from(const std::vector<Eigen::Vector3d>& X) {
  Cylindrical c;
  c.r_m.resize(X.size());
  c.theta_rad.resize(X.size());
  c.z_m.resize(X.size());
  for (std::size_t i = 0; i < X.size(); ++i) {
    c.r_m[i] = std::hypot(X[i].x(), X[i].y());
    c.theta_rad[i] = std::atan2(X[i].y(), X[i].x());
    c.z_m[i] = X[i].z();
  }
  return c;
}

double support_s2(const Support& sup, double r1, double t1, double z1, double r2, double t2, double z2) {
  const double a = (r1 - r2) / sup.a_r_m;
  const double b = sup.mean_radius_m * angle_difference(t1, t2) / sup.a_theta_m;
  const double c = (z1 - z2) / sup.a_z_m;
  return a * a + b * b + c * c;
}

std::int64_t NeighbourList::min_row() const {
  std::int64_t m = rows() ? offset[1] - offset[0] : 0;
  for (std::size_t i = 0; i < rows(); ++i) m = std::min(m, offset[i + 1] - offset[i]);
  return m;
}

std::int64_t NeighbourList::max_row() const {
  std::int64_t m = 0;
  for (std::size_t i = 0; i < rows(); ++i) m = std::max(m, offset[i + 1] - offset[i]);
  return m;
}

NeighbourList find_neighbours(const std::vector<Eigen::Vector3d>& X, const Cylindrical& cyl,
                              const Support& sup, const LinkFilter& blocked) {
  const std::size_t n = X.size();
  Cloud cloud{X};
  Tree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  tree.buildIndex();
  // A chord between two points of the outer layer can exceed R̄Δθ by (r_o/R̄)-1, a few per cent on a thin
  // wall; a 15 % margin on the search radius keeps every true neighbour.
  const double search_r = 1.15 * sup.max_axis_m();
  const double search_r2 = search_r * search_r;

  std::vector<std::vector<std::int32_t>> rows(n);
#pragma omp parallel
  {
    std::vector<std::pair<std::uint32_t, double>> hits;
#pragma omp for schedule(dynamic, 256)
    for (std::size_t i = 0; i < n; ++i) {
      hits.clear();
      tree.radiusSearch(X[i].data(), search_r2, hits, nanoflann::SearchParams(32, 0.0f, false));
      auto& row = rows[i];
      row.reserve(hits.size());
      for (const auto& [j, d2] : hits) {
        (void)d2;
        if (support_s2(sup, cyl.r_m[i], cyl.theta_rad[i], cyl.z_m[i], cyl.r_m[j], cyl.theta_rad[j],
                       cyl.z_m[j]) < 1.0 &&
            (!blocked || j == i || !blocked(i, j)))
          row.push_back(static_cast<std::int32_t>(j));
      }
      std::sort(row.begin(), row.end());
    }
  }
  NeighbourList out;
  out.offset.resize(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
    out.offset[i + 1] = out.offset[i] + static_cast<std::int64_t>(rows[i].size());
  out.index.resize(static_cast<std::size_t>(out.offset[n]));
  for (std::size_t i = 0; i < n; ++i)
    std::copy(rows[i].begin(), rows[i].end(), out.index.begin() + out.offset[i]);
  return out;
}

}  // namespace detfrac::meshfree

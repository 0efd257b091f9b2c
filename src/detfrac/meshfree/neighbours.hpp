// neighbours.hpp — neighbour (support) lists of the particles in CSR form, found with a nanoflann
// k-d tree and filtered by the anisotropic cylindrical support of kernel.hpp.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <vector>

#include "detfrac/meshfree/kernel.hpp"

namespace detfrac::meshfree {

// Cylindrical reference coordinates of each particle.
struct Cylindrical {
  std::vector<double> r_m, theta_rad, z_m;
  static Cylindrical from(const std::vector<Eigen::Vector3d>& X);
};

// Squared normalised support distance between two points given in cylindrical coordinates.
double support_s2(const Support& sup, double r1, double t1, double z1, double r2, double t2, double z2);

struct NeighbourList {
  // Row I holds every J (I itself included) with s(X_I; J) < 1, sorted by index.
  std::vector<std::int64_t> offset;  // size n + 1
  std::vector<std::int32_t> index;
  std::size_t rows() const { return offset.empty() ? 0 : offset.size() - 1; }
  std::int64_t links() const {
    return static_cast<std::int64_t>((index.size() - rows()) / 2);
  }  // pairs I < J
  std::int64_t min_row() const;
  std::int64_t max_row() const;
};

// `blocked(i, j)`, when given, removes pairs whose straight link is obstructed (the notch slot).
using LinkFilter = std::function<bool(std::size_t, std::size_t)>;
NeighbourList find_neighbours(const std::vector<Eigen::Vector3d>& X, const Cylindrical& cyl,
                              const Support& sup, const LinkFilter& blocked = {});

}  // namespace detfrac::meshfree

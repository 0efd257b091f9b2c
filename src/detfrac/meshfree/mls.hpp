// mls.hpp — moving-least-squares shape functions and their reference gradients (seed eq. (2);
// methods.md §2.1; Belytschko, Lu & Gu 1994 IJNME 37:229; Liu, Li & Belytschko 1997 CMAME 143:113).
//
// At an evaluation point X with neighbours J (weights w_J = w(s(X; J)) V_J, kernel.hpp):
//   basis      p(ξ), ξ = M (X_J − X), M = diag(1/a_r, 1/a_θ, 1/a_z) Rᵀ,  R = [e_r e_θ e_z](X)
//              quadratic: [1, ξ1, ξ2, ξ3, ξ1², ξ2², ξ3², ξ1ξ2, ξ2ξ3, ξ3ξ1];  linear: the first four
//   moment     A = Σ_J w_J p_J p_Jᵀ,    γ = A⁻¹ p(0) = A⁻¹ e₁   (Cholesky, A⁻¹ never formed)
//   value      N_J = γᵀ p_J w_J
//   gradient   A γ_,i = p_,i(0) − A_,i γ,   A_,i = Σ_J w_J,i p_J p_Jᵀ,   p_,i(0) = Σ_k e_{1+k} M_ki
//              N_J,i = γ_,iᵀ p_J w_J + γᵀ p_J w_J,i
// The basis is shifted to X and scaled per direction only for conditioning: the MLS approximant does not
// change under an invertible linear map of the polynomial space, so holding M fixed while differentiating
// is exact. The reciprocal condition number of the scaled A is checked at every point; where the
// quadratic basis is ill-conditioned the linear basis is used (efg_notes.md: clamped end rings with
// a_p ≤ 2 see only two axial positions), and a point where that fails too is an input error.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "detfrac/core/case.hpp"
#include "detfrac/meshfree/kernel.hpp"
#include "detfrac/meshfree/neighbours.hpp"

namespace detfrac::meshfree {

// Reciprocal condition estimate below which the quadratic basis falls back to linear.
constexpr double kMinRcond = 1e-10;

struct PointShape {
  std::vector<double> N;            // one per neighbour
  std::vector<Eigen::Vector3d> dN;  // ∇_X N_J
  int basis_terms = 0;              // 10 or 4 (0: failed)
  double rcond = 0.0;               // of the scaled moment matrix that was used
};

// Shape functions at an arbitrary point (r, θ, z given for the kernel) over the listed neighbours.
// Returns false when even the linear basis is singular.
bool shape_at(const Eigen::Vector3d& X, double r, double theta, double z, std::span<const std::int32_t> nbrs,
              const std::vector<Eigen::Vector3d>& Xn, const Cylindrical& cyl,
              const std::vector<double>& volume, const Support& sup, Basis basis, PointShape& out);

// N and ∇N of every particle's neighbours at the particle (nodal integration), in the CSR layout of
// the neighbour list, plus the transpose map used for gather-based assembly.
struct ShapeTable {
  std::vector<double> N;                // N_J(X_I) at entry k of row I
  std::vector<Eigen::Vector3d> dN;      // ∇_X N_J(X_I)
  std::vector<std::int64_t> transpose;  // entry (J, I) for entry (I, J)
  // The same values laid out by columns: entry k of row J holds N_J(X_I) and ∇N_J(X_I) for the I of that
  // entry, so the force gather f_J = Σ_I V_I P_I ∇N_J(X_I) reads memory in order.
  std::vector<double> N_t;
  std::vector<Eigen::Vector3d> dN_t;
  std::vector<std::uint8_t> basis_terms;  // per particle
  std::int64_t linear_fallbacks = 0;
  double min_rcond = 1.0;
  std::int64_t min_rcond_particle = -1;
};

// Throws InputError naming the particle, its position and the condition number where no basis works.
ShapeTable build_shape_table(const std::vector<Eigen::Vector3d>& X, const Cylindrical& cyl,
                             const std::vector<double>& volume, const Support& sup, const NeighbourList& nbrs,
                             Basis basis);

// After links are removed (fracture): recompute the shape functions of particle i over the neighbours
// whose entry is still alive (alive[k] != 0 for CSR entry k), write them into row i with zeros at the dead
// entries, and mirror them into the column layout (N_t, dN_t). `scratch` avoids allocation. When not even
// the linear basis is regular over what is left (a particle cut loose), the row becomes N = δ_ii,
// ∇N = 0: the particle carries no stress and moves as a free mass. Returns the basis terms used (10, 4,
// or 0 for that fallback).
int rebuild_row(ShapeTable& t, std::size_t i, const NeighbourList& nbrs,
                const std::vector<std::uint8_t>& alive, const std::vector<Eigen::Vector3d>& X,
                const Cylindrical& cyl, const std::vector<double>& volume, const Support& sup, Basis basis,
                std::vector<std::int32_t>& scratch_row, PointShape& scratch);

}  // namespace detfrac::meshfree

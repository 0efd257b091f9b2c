// tube.hpp — particles of a notched thin-walled tube (DESIGN.md geometry/; issue 2 item 5).
//
// A structured cylindrical lattice: `layers` cell-centred layers through the wall (Δr = h/layers),
// n_θ columns around the mean circumference and n_z rings along the length, each a whole number
// nearest to the target spacing. Each particle owns its annular-sector cell; nodal volumes are the
// exact cell volumes ½Δθ(r₁² − r₀²)Δz, so they sum to the exact wall volume (methods.md §2.4 lumped
// mass ρ₀V_I). The notch is an axial slot on the outer surface, an annular sector
//   r ≥ r_o − depth, |θ − θ_n| ≤ width/(2 r_o), |z − z_c| ≤ length/2,
// whose lattice sites are removed. Cells cut by the slot keep their exact volume outside it; the part
// of a removed cell outside the slot is handed to the nearest kept particles of the same ring (half
// to each side), so the volumes sum to wall − notch exactly and the mass of the ligament is kept.
// The lattice is rotated so a particle column lies on the notch centre line, otherwise a slot
// narrower than one cell would remove nothing.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "detfrac/core/angles.hpp"
#include "detfrac/core/case.hpp"

namespace detfrac::geometry {

struct Lattice {
  int n_theta = 0, n_z = 0, layers = 0;
  double dtheta_rad = 0, dz_m = 0, dr_m = 0;
  double theta0_rad = 0;  // angle of column 0 (= notch.theta)
};

struct TubeParticles {
  Lattice lattice;
  // Per particle (structure of arrays).
  std::vector<Eigen::Vector3d> position_m;  // reference positions X (x, y, z), z along the axis
  std::vector<double> volume_m3;
  std::vector<std::int32_t> layer;    // 0 = inner surface layer, layers-1 = outer
  std::vector<std::int32_t> i_theta;  // lattice column
  std::vector<std::int32_t> i_z;      // lattice ring

  // Inner-surface particles (where the pressure acts) with their reference area and the body's outward
  // unit normal there (pointing to the axis, -e_r), so the pressure force is -p J F^-T N A.
  std::vector<std::int32_t> inner;
  std::vector<double> inner_area_m2;
  std::vector<Eigen::Vector3d> inner_normal;

  std::vector<std::int32_t> upstream_end, downstream_end;  // the first and last rings, all layers

  // Exact reference figures of the continuum geometry, for checks.
  double wall_volume_m3 = 0, notch_volume_m3 = 0, inner_area_exact_m2 = 0, slot_footprint_m2 = 0;
  std::int64_t removed = 0;  // lattice sites inside the slot

  std::size_t size() const { return position_m.size(); }
};

TubeParticles build_tube(const Case& c);

// Whether a point (cylindrical coordinates) lies inside the notch slot of the case (false when the
// notch is disabled). Boundaries count as outside, so a particle exactly on the slot face is kept.
bool inside_slot(const Case& c, double r_m, double theta_rad, double z_m);

}  // namespace detfrac::geometry

namespace detfrac::geometry {
// Whether the straight segment between two points, taken in the cylindrical coordinates (r, R̄θ, z)
// in which the supports are defined, passes through the slot. Links that do are cut at set-up, so the
// notch acts as a traction-free crack from t = 0 (visibility criterion, methods.md §2.7).
bool segment_crosses_slot(const Case& c, double r1, double t1, double z1, double r2, double t2, double z2);
}  // namespace detfrac::geometry

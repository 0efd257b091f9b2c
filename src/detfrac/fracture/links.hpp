// links.hpp — fracture by breaking links between particles (seed §2: "break the links between
// neighbouring particles when the maximum principal stress exceeds 3σ0", similar to the visibility
// method; methods.md §2.7, recommended algorithm steps 1–3).
//
// A particle K whose criterion holds places one planar crack disc through X_K with reference normal
// N ∝ Fᵀn (n: the principal direction in the current configuration), of radius set_disc_radius (default:
// the whole support). It breaks
//   * every link (A, B) between members of K's support (K included) whose endpoints lie strictly on
//     opposite sides of the plane and which meets the plane within the disc, and
//   * K's own links to the side N points to (K itself stays with the other side; a disc through a particle
//     must put it somewhere).
// Links never heal, and a particle cracks once (one disc per particle, as in the cracking-particle method
// of Rabczuk & Belytschko 2004). The MLS shape functions of every particle whose neighbour set changed are
// rebuilt over its remaining neighbours (meshfree::rebuild_row, with its conditioning fallback) — only
// those. The notch is a crack from t = 0 because no link crosses the slot (geometry/tube.*).
//
// Measuring cracks: damage per particle (broken / initial links), every broken link with its reference
// midpoint and time, clusters of broken links (two links belong together when they share a particle,
// union–find), and severance (the unbroken-link graph no longer joins the two end rings, union–find).
#pragma once
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "detfrac/core/case.hpp"
#include "detfrac/core/state_archive.hpp"
#include "detfrac/meshfree/mls.hpp"
#include "detfrac/meshfree/neighbours.hpp"

namespace detfrac::fracture {

struct BrokenLink {
  std::int32_t a, b;
  double time_s;               // when the link was cut
  Eigen::Vector3d midpoint_m;  // reference configuration
  // When the crack faces came apart: time_s without a cohesive law; with one (cohesive.hpp), when the tie
  // of the link's disc opened fully, +∞ while it still holds.
  double separated_s;
};

struct Crack {
  std::int64_t links = 0;
  double z_min_m = 0, z_max_m = 0;
  double theta_min_deg = 0, theta_max_deg = 0, theta_extent_deg = 0;  // about the cluster's mean angle
  double first_time_s = 0, last_time_s = 0;
  Eigen::Vector3d tip_low_m = Eigen::Vector3d::Zero(), tip_high_m = Eigen::Vector3d::Zero();  // z extremes
  // Axial extent against time: (t, z_min, z_max) whenever a separated link widened it.
  std::vector<std::array<double, 3>> tip_history;
  // Fastest axial tip advance over any window of at least kTipSpeedWindow (shorter windows measure the
  // lattice, a support per event, not the crack).
  double tip_speed_max_m_s = 0;
  // Mean speed of each axial tip over the middle 80 % of its advance (0.8 × advance / the time between 10 %
  // and 90 % of it, as crack_growth.png); 0 when the tip advanced less than 1 mm.
  double tip_speed_mean_low_m_s = 0, tip_speed_mean_high_m_s = 0;
  static constexpr double kTipSpeedWindow_s = 1e-6;
};

class LinkBreaker {
 public:
  // The table is modified in place when links break; the solver reading it must refresh its copies of the
  // rows `rebuilt()` lists (solid::Solid::refresh_rows).
  LinkBreaker(const std::vector<Eigen::Vector3d>& X, const meshfree::Cylindrical& cyl,
              const std::vector<double>& volume, const meshfree::Support& support,
              const meshfree::NeighbourList& nbrs, meshfree::ShapeTable& shapes, Basis basis);

  bool cracked(std::size_t k) const { return cracked_[k] != 0; }
  double crack_time_s(std::size_t k) const { return crack_time_[k]; }  // +∞ until k cracks
  // Unit reference normal of k's disc (zero until k cracks, and for a particle cut loose).
  const Eigen::Vector3d& crack_normal(std::size_t k) const { return normal_[k]; }
  // Radius of a particle's crack disc: the links it cuts must meet its plane within this distance of X_k.
  // A disc as wide as the whole support (≈ 2.5 spacings) overlaps its neighbours' discs, and neighbours
  // cracking on parallel planes then slice the body into one-spacing slivers.
  void set_disc_radius(double r_m) { disc_radius_m_ = r_m; }
  // Places the disc of particle k (reference normal N, any length) at time t. Returns the number of links
  // it broke. Rows to rebuild accumulate until rebuild() is called. Particles within coplanar_m of the
  // plane (on either side) count as on k's side, the side N points away from: a plane through a lattice
  // row, tilted by a degree or two, must not put the row's particles on alternating sides of neighbouring
  // discs, or the row bridges the crack (in-row links cross none of the planes).
  int crack(std::size_t k, const Eigen::Vector3d& normal_ref, double time_s, double coplanar_m = 0.0);
  // Breaks every remaining link of particle k (a fragment whose F has failed). Returns the count.
  int cut_loose(std::size_t k, double time_s);
  // Rebuilds the shape functions of every particle that lost a link since the last call; returns them.
  const std::vector<std::size_t>& rebuild();

  // With a cohesive law a cut link still transmits its tie's force until separate() is called for it;
  // severance, clusters and separated_links() count only separated links.
  void set_delayed_separation(bool on) { delayed_separation_ = on; }
  void separate(std::int64_t begin, std::int64_t end, double time_s);
  std::int64_t separated_links() const { return separated_; }
  // The ranges [begin, end) of broken() in which links separated since the last call (with or without a
  // cohesive law); the venting of the wall load (solid::Solid) follows them. Not checkpointed: a restored
  // breaker starts with none, and its reader rebuilds from broken() itself.
  std::vector<std::pair<std::int64_t, std::int64_t>> take_separations() {
    std::vector<std::pair<std::int64_t, std::int64_t>> out;
    out.swap(separations_);
    return out;
  }

  const std::vector<std::uint8_t>& alive() const { return alive_; }  // per CSR entry
  double damage(std::size_t i) const;
  std::int64_t broken_links() const { return static_cast<std::int64_t>(broken_.size()); }
  const std::vector<BrokenLink>& broken() const { return broken_; }
  std::int64_t rebuilt_rows_total() const { return rebuilt_total_; }
  std::int64_t free_particles() const { return free_particles_; }  // rows left with no regular basis
  // max_I |∇N(X_I)| now over its value in the intact table (Frobenius norm of the row's gradients). The
  // explicit stable step scales with its inverse: a particle left with a thin one-sided support has
  // steeper shape functions. Rows that would exceed kMaxGradientGrowth are cut loose instead (slivers).
  double gradient_growth() const { return gradient_growth_; }
  static constexpr double kMaxGradientGrowth = 3.0;

  // True when no chain of unbroken (or cut but not yet separated) links joins a particle of `end_a` to one of
  // `end_b`.
  bool severed(const std::vector<std::int32_t>& end_a, const std::vector<std::int32_t>& end_b) const;
  // Which links a ligament count walks: `joining` those severed() counts (unbroken, and cut but still tied);
  // `unbroken` the uncracked material's alone (a tie that carries no force any more still joins, so this is
  // the wall that certainly holds); `intact` every link of the uncracked tube, the reference both fall from.
  enum class Links { joining, unbroken, intact };
  // How far from severed: the largest number of chains of links from `end_a` to `end_b` that share no
  // particle outside the two sets; by Menger's theorem, the fewest other particles whose removal would sever
  // the two. 0 for `joining` exactly when severed(). As links reach two rings, an uncracked tube needs about
  // two rings' particles removed. Dinic's blocking flows on the particle graph split into entry/exit nodes.
  // `cut`, when given, receives one such smallest set of particles: where the tube still holds.
  std::int64_t ligament_particles(const std::vector<std::int32_t>& end_a,
                                  const std::vector<std::int32_t>& end_b, Links links = Links::joining,
                                  std::vector<std::int32_t>* cut = nullptr) const;
  std::vector<Crack> cracks() const;  // of separated links, with their separation times

  // Checkpoint/restart: the links, cracks and every rebuilt row of the shape table, under "fracture.*".
  // Call between steps (no rebuild pending); restore into a breaker built on the intact table.
  void save_state(StateArchive& a) const;
  void restore_state(const StateArchive& a);

 private:
  const std::vector<Eigen::Vector3d>& X_;
  const meshfree::Cylindrical& cyl_;
  const std::vector<double>& volume_;
  const meshfree::Support& support_;
  const meshfree::NeighbourList& nbrs_;
  meshfree::ShapeTable& shapes_;
  Basis basis_;
  std::vector<std::uint8_t> alive_, cracked_, dirty_;
  std::vector<std::int32_t> initial_links_, broken_count_;
  std::vector<BrokenLink> broken_;
  std::vector<std::size_t> pending_, rebuilt_;
  std::vector<std::int32_t> stamp_, scratch_row_;
  std::int32_t stamp_value_ = 0;
  std::vector<double> side_;
  meshfree::PointShape scratch_;
  std::int64_t rebuilt_total_ = 0, free_particles_ = 0;
  double gradient_ref_ = 0, gradient_growth_ = 1;
  double disc_radius_m_ = std::numeric_limits<double>::infinity();
  std::vector<double> crack_time_;
  std::vector<Eigen::Vector3d> normal_;
  bool delayed_separation_ = false;
  std::int64_t separated_ = 0;
  std::vector<std::pair<std::int64_t, std::int64_t>> separations_;
  void log_separation(std::int64_t begin, std::int64_t end);
  double row_gradient(std::size_t i) const;

  void break_entry(std::size_t a, std::int64_t k, double time_s);
};

}  // namespace detfrac::fracture

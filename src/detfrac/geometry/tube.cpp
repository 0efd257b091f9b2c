// tube.cpp — notched-tube particle generator (see tube.hpp for the construction and its reasons).
#include "detfrac/geometry/tube.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace detfrac::geometry {
namespace {

constexpr double kPi = std::numbers::pi;

double overlap(double a0, double a1, double b0, double b1) {
  return std::max(0.0, std::min(a1, b1) - std::max(a0, b0));
}

struct Slot {
  bool on = false;
  double r_min = 0, r_max = 0, half_angle = 0, theta = 0, z_min = 0, z_max = 0;
};

Slot slot_of(const Case& c) {
  Slot s;
  s.on = c.notch.enabled;
  s.r_max = c.tube.outer_radius_m();
  s.r_min = s.r_max - c.notch.depth_m;
  s.half_angle = 0.5 * c.notch.width_m / s.r_max;
  s.theta = c.notch.theta_rad;
  s.z_min = c.notch.z_center_m - 0.5 * c.notch.length_m;
  s.z_max = c.notch.z_center_m + 0.5 * c.notch.length_m;
  return s;
}

}  // namespace

bool inside_slot(const Case& c, double r_m, double theta_rad, double z_m) {
  const Slot s = slot_of(c);
  if (!s.on) return false;
  return r_m > s.r_min && z_m > s.z_min && z_m < s.z_max &&
         std::abs(angle_difference(theta_rad, s.theta)) < s.half_angle;
}

TubeParticles build_tube(const Case& c) {
  TubeParticles out;
  const double ri = c.tube.inner_radius_m, h = c.tube.wall_thickness_m, ro = ri + h, L = c.tube.length_m;
  Lattice& lat = out.lattice;
  lat.layers = c.particles.layers;
  lat.n_theta =
      std::max(8, static_cast<int>(std::lround(2 * kPi * c.tube.mean_radius_m() / c.particles.spacing_m)));
  lat.n_z = std::max(4, static_cast<int>(std::lround(L / c.particles.spacing_m)));
  lat.dtheta_rad = 2 * kPi / lat.n_theta;
  lat.dz_m = L / lat.n_z;
  lat.dr_m = h / lat.layers;
  lat.theta0_rad = c.notch.theta_rad;

  const Slot s = slot_of(c);
  out.wall_volume_m3 = kPi * (ro * ro - ri * ri) * L;
  out.inner_area_exact_m2 = 2 * kPi * ri * L;
  if (s.on) {
    out.notch_volume_m3 = s.half_angle * (ro * ro - s.r_min * s.r_min) * c.notch.length_m;
    out.slot_footprint_m2 = s.r_min <= ri ? 2 * s.half_angle * ri * c.notch.length_m : 0.0;
  }

  const int nt = lat.n_theta, nz = lat.n_z, nl = lat.layers;
  const std::size_t n_sites = static_cast<std::size_t>(nt) * nz * nl;
  auto site = [&](int it, int iz, int il) { return (static_cast<std::size_t>(iz) * nl + il) * nt + it; };

  // Volumes and inner areas of every lattice site outside the slot; removed sites keep their remainder
  // for redistribution.
  std::vector<double> vol(n_sites), area(n_sites, 0.0);
  std::vector<char> kept(n_sites, 1);
  for (int iz = 0; iz < nz; ++iz) {
    const double z0 = iz * lat.dz_m, z1 = z0 + lat.dz_m, zc = z0 + 0.5 * lat.dz_m;
    for (int il = 0; il < nl; ++il) {
      const double r0 = ri + il * lat.dr_m, r1 = r0 + lat.dr_m, rc = r0 + 0.5 * lat.dr_m;
      const double cell = 0.5 * lat.dtheta_rad * (r1 * r1 - r0 * r0) * lat.dz_m;
      for (int it = 0; it < nt; ++it) {
        const std::size_t k = site(it, iz, il);
        const double th = lat.theta0_rad + it * lat.dtheta_rad;
        double v = cell, a = il == 0 ? ri * lat.dtheta_rad * lat.dz_m : 0.0;
        if (s.on) {
          const double d = angle_difference(th, s.theta);
          const double ov_t =
              overlap(d - 0.5 * lat.dtheta_rad, d + 0.5 * lat.dtheta_rad, -s.half_angle, s.half_angle);
          const double ov_z = overlap(z0, z1, s.z_min, s.z_max);
          const double ra = std::max(r0, s.r_min), rb = std::min(r1, s.r_max);
          if (rb > ra) v -= 0.5 * ov_t * (rb * rb - ra * ra) * ov_z;
          if (il == 0 && s.r_min <= ri) a -= ri * ov_t * ov_z;
          if (inside_slot(c, rc, th, zc)) kept[k] = 0;
        }
        vol[k] = std::max(0.0, v);
        area[k] = std::max(0.0, a);
      }
    }
  }

  // Hand the remainder of each removed site to the nearest kept sites of its ring, half to each side.
  for (int iz = 0; iz < nz; ++iz)
    for (int il = 0; il < nl; ++il)
      for (int it = 0; it < nt; ++it) {
        const std::size_t k = site(it, iz, il);
        if (kept[k] || (vol[k] == 0.0 && area[k] == 0.0)) continue;
        int plus = -1, minus = -1;
        for (int step = 1; step < nt && (plus < 0 || minus < 0); ++step) {
          if (plus < 0 && kept[site((it + step) % nt, iz, il)]) plus = (it + step) % nt;
          if (minus < 0 && kept[site((it - step + nt) % nt, iz, il)]) minus = (it - step + nt) % nt;
        }
        if (plus < 0) continue;  // whole ring removed: cannot happen, the slot is narrower than half the tube
        const std::size_t kp = site(plus, iz, il), km = site(minus, iz, il);
        vol[kp] += 0.5 * vol[k];
        vol[km] += 0.5 * vol[k];
        area[kp] += 0.5 * area[k];
        area[km] += 0.5 * area[k];
        vol[k] = area[k] = 0.0;
      }

  std::mt19937_64 rng(static_cast<std::uint64_t>(c.particles.seed));
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const double jit = c.particles.jitter;
  out.position_m.reserve(n_sites);
  for (int iz = 0; iz < nz; ++iz)
    for (int il = 0; il < nl; ++il)
      for (int it = 0; it < nt; ++it) {
        const std::size_t k = site(it, iz, il);
        if (!kept[k]) {
          ++out.removed;
          continue;
        }
        const double r_site = ri + (il + 0.5) * lat.dr_m;
        const double t_site = lat.theta0_rad + it * lat.dtheta_rad;
        const double z_site = (iz + 0.5) * lat.dz_m;
        double r = r_site, t = t_site, z = z_site;
        if (jit > 0) {
          // Redraw a jitter that would land in the slot; a kept site itself is always outside it.
          for (int attempt = 0; attempt < 16; ++attempt) {
            r = r_site + jit * lat.dr_m * uni(rng);
            t = t_site + jit * lat.dtheta_rad * uni(rng);
            z = z_site + jit * lat.dz_m * uni(rng);
            if (!inside_slot(c, r, t, z)) break;
            r = r_site, t = t_site, z = z_site;
          }
        }
        const auto idx = static_cast<std::int32_t>(out.position_m.size());
        out.position_m.emplace_back(r * std::cos(t), r * std::sin(t), z);
        out.volume_m3.push_back(vol[k]);
        out.layer.push_back(il);
        out.i_theta.push_back(it);
        out.i_z.push_back(iz);
        if (il == 0) {
          out.inner.push_back(idx);
          out.inner_area_m2.push_back(area[k]);
          out.inner_normal.emplace_back(-std::cos(t), -std::sin(t), 0.0);
        }
        if (iz == 0) out.upstream_end.push_back(idx);
        if (iz == nz - 1) out.downstream_end.push_back(idx);
      }
  return out;
}

}  // namespace detfrac::geometry

namespace detfrac::geometry {

bool segment_crosses_slot(const Case& c, double r1, double t1, double z1, double r2, double t2, double z2) {
  const Slot s = slot_of(c);
  if (!s.on) return false;
  // Slab test on the box [r_min, r_max] x [-half_angle, half_angle] x [z_min, z_max], angles relative to the
  // notch line; the segment runs from p(0) to p(1).
  const double p0[3] = {r1, angle_difference(t1, s.theta), z1};
  const double dp[3] = {r2 - r1, angle_difference(t2, t1), z2 - z1};
  const double lo[3] = {s.r_min, -s.half_angle, s.z_min};
  const double hi[3] = {s.r_max + 1.0, s.half_angle, s.z_max};  // open to the outside: the slot is open there
  double t_in = 0.0, t_out = 1.0;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(dp[k]) < 1e-300) {
      if (p0[k] <= lo[k] || p0[k] >= hi[k]) return false;
      continue;
    }
    double a = (lo[k] - p0[k]) / dp[k], b = (hi[k] - p0[k]) / dp[k];
    if (a > b) std::swap(a, b);
    t_in = std::max(t_in, a);
    t_out = std::min(t_out, b);
    if (t_in >= t_out) return false;
  }
  return true;
}

}  // namespace detfrac::geometry

// pipeline.cpp — see pipeline.hpp.
#include "detfrac/run/pipeline.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <ostream>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>

#include "detfrac/core/deck.hpp"
#include "detfrac/core/errors.hpp"
#include "detfrac/core/progress.hpp"
#include "detfrac/core/version.hpp"
#include "detfrac/fracture/openings.hpp"
#include "detfrac/gas/coupled.hpp"
#include "detfrac/gas/stage.hpp"
#include "detfrac/io/atomic_file.hpp"
#include "detfrac/io/checkpoint.hpp"
#include "detfrac/io/csv.hpp"
#include "detfrac/io/vtu.hpp"
#include "detfrac/load/wall_pressure.hpp"
#include "detfrac/run/report.hpp"
#include "detfrac/solid/probes.hpp"
#include "detfrac/solid/solid.hpp"

namespace detfrac::run {
namespace fs = std::filesystem;
namespace {

double dilatational_speed(const Case& c) {
  const double E = c.material.youngs_modulus_Pa, nu = c.material.poisson_ratio,
               rho = c.material.density_kg_m3;
  return std::sqrt(E * (1 - nu) / (rho * (1 + nu) * (1 - 2 * nu)));
}

// The deck's own list of probe quantities names them (the enum follows its order), so there is one list.
const std::string& probe_quantity_name(ProbeQuantity q) {
  for (const auto& k : deck::probe_schema())
    if (k.path == "quantity") return k.choices.at(static_cast<std::size_t>(q));
  throw std::logic_error("probe schema has no quantity key");
}

}  // namespace

void require_supported(const Case& c) {
  if (c.load.source == LoadSource::table && c.load.file.empty())
    throw InputError("load.file: load.source = \"table\" needs a CSV file (load.file = \"p_zt.csv\")");
  if (c.load.source == LoadSource::cj_tz && c.load.cj_pressure_Pa <= c.load.initial_pressure_Pa)
    throw InputError("load.cj_pressure: must exceed load.initial_pressure");
}

FractureModel attach_fracture(const Case& c, Setup& s, solid::Solid& sol) {
  FractureModel m;
  if (!c.fracture.enabled) return m;
  m.breaker = std::make_unique<fracture::LinkBreaker>(s.tube.position_m, s.cyl, s.tube.volume_m3, s.support,
                                                      s.neighbours, s.shapes, c.meshfree.basis);
  if (c.fracture.energy_J_m2 > 0)
    m.cohesive =
        std::make_unique<fracture::CohesiveZones>(c.fracture.energy_J_m2, c.fracture.cohesive_unloading);
  sol.attach_fracture(m.breaker.get(), m.cohesive.get(), c.fracture.criterion,
                      c.fracture.threshold_factor * c.material.yield_stress_Pa,
                      c.fracture.critical_plastic_strain);
  return m;
}

Setup build_setup(const Case& c, PhaseTimers& timers) {
  Setup s;
  {
    auto t = timers.scope("geometry");
    s.tube = geometry::build_tube(c);
    s.cyl = meshfree::Cylindrical::from(s.tube.position_m);
  }
  {
    auto t = timers.scope("neighbours");
    const auto& lat = s.tube.lattice;
    s.support.mean_radius_m = c.tube.mean_radius_m();
    s.support.a_r_m = c.meshfree.support_thickness * lat.dr_m;
    s.support.a_theta_m = c.meshfree.support_inplane * c.tube.mean_radius_m() * lat.dtheta_rad;
    s.support.a_z_m = c.meshfree.support_inplane * lat.dz_m;
    const auto& cyl = s.cyl;
    meshfree::LinkFilter blocked;
    if (c.notch.enabled)
      blocked = [&c, &cyl](std::size_t i, std::size_t j) {
        return geometry::segment_crosses_slot(c, cyl.r_m[i], cyl.theta_rad[i], cyl.z_m[i], cyl.r_m[j],
                                              cyl.theta_rad[j], cyl.z_m[j]);
      };
    s.neighbours = meshfree::find_neighbours(s.tube.position_m, s.cyl, s.support, blocked);
  }
  {
    auto t = timers.scope("shape functions");
    s.shapes = meshfree::build_shape_table(s.tube.position_m, s.cyl, s.tube.volume_m3, s.support,
                                           s.neighbours, c.meshfree.basis);
  }
  return s;
}

void print_derived(const Case& c, const Setup& s, std::ostream& os) {
  // The probes are placed now so that `check` rejects a probe in the notch slot as `run` does.
  const solid::ProbeSet probes(c, s.tube.position_m, s.cyl, s.tube.volume_m3, s.support);
  const auto& t = s.tube;
  const auto& lat = t.lattice;
  double vsum = 0, asum = 0;
  for (double v : t.volume_m3) vsum += v;
  for (double a : t.inner_area_m2) asum += a;
  const double vexact = t.wall_volume_m3 - t.notch_volume_m3;
  const double aexact = t.inner_area_exact_m2 - t.slot_footprint_m2;
  const double cd = dilatational_speed(c);
  fmt::print(os, "# derived figures\n");
  fmt::print(os, "nodes                  {}\n", t.size());
  fmt::print(os, "lattice                {} around x {} along x {} layers ({} sites removed by the notch)\n",
             lat.n_theta, lat.n_z, lat.layers, t.removed);
  fmt::print(os,
             "spacing                circumferential {:.4g} mm (at mean radius), axial {:.4g} mm, radial "
             "{:.4g} mm\n",
             1e3 * c.tube.mean_radius_m() * lat.dtheta_rad, 1e3 * lat.dz_m, 1e3 * lat.dr_m);
  fmt::print(
      os,
      "wall volume            {:.9g} m^3 exact, notch {:.9g} m^3, particles {:.9g} m^3 (rel. diff {:.2e})\n",
      t.wall_volume_m3, t.notch_volume_m3, vsum, std::abs(vsum - vexact) / vexact);
  fmt::print(os, "inner surface          {} particles, area {:.9g} m^2 (exact {:.9g} m^2)\n", t.inner.size(),
             asum, aexact);
  fmt::print(os, "end sets               upstream {} particles, downstream {}\n", t.upstream_end.size(),
             t.downstream_end.size());
  if (c.tube.ends == TubeEnds::spring) {
    // K L/EI places the spring between pinned (0) and clamped (∞) for a beam of the specimen's length.
    const double ro = c.tube.outer_radius_m(), ri = c.tube.inner_radius_m;
    const double EI =
        c.material.youngs_modulus_Pa * std::numbers::pi * (std::pow(ro, 4) - std::pow(ri, 4)) / 4;
    fmt::print(os,
               "end springs            K = {:.4g} N m/rad on each end section; K L / EI = {:.3g} (EI of the "
               "intact section {:.4g} N m^2)\n",
               c.tube.end_rotational_stiffness_N_m_per_rad,
               c.tube.end_rotational_stiffness_N_m_per_rad * c.tube.length_m / EI, EI);
  }
  fmt::print(os, "support semi-axes      radial {:.4g} mm, circumferential {:.4g} mm, axial {:.4g} mm\n",
             1e3 * s.support.a_r_m, 1e3 * s.support.a_theta_m, 1e3 * s.support.a_z_m);
  fmt::print(os, "links                  {} (neighbours per particle {} to {}, mean {:.1f}, self included)\n",
             s.neighbours.links(), s.neighbours.min_row(), s.neighbours.max_row(),
             t.size() ? static_cast<double>(s.neighbours.index.size()) / static_cast<double>(t.size()) : 0.0);
  fmt::print(os,
             "shape functions        {} basis; {} particles fell back to linear; smallest reciprocal "
             "condition {:.2e} (particle {})\n",
             c.meshfree.basis == Basis::quadratic ? "quadratic" : "linear", s.shapes.linear_fallbacks,
             s.shapes.min_rcond, s.shapes.min_rcond_particle);
  fmt::print(os, "wave speed             dilatational c_d = {:.1f} m/s; layer transit dr/c_d = {:.3g} ns\n",
             cd, 1e9 * lat.dr_m / cd);
  fmt::print(os, "mass                   {:.6g} kg\n", vsum * c.material.density_kg_m3);
  // `check` does not run the gas: a zero table stands in for its p(z, t) (the solid's figures need a load).
  const load::PressureTable no_gas{
      {0, c.tube.length_m}, {0, 1}, {0, 0, 0, 0}, "gas run (made by `detfrac run`)"};
  const auto load = load::make_wall_pressure(c, &no_gas);
  fmt::print(os, "load                   {}\n", load->describe());
  if (c.load.source == LoadSource::gas) gas::print_gas_derived(c, os);
  if (c.load.source == LoadSource::cj_tz) {
    const load::CjTaylor cj{c.load.cj_speed_m_s, c.load.cj_pressure_Pa, c.load.gamma,
                            c.load.initial_pressure_Pa};
    fmt::print(os,
               "CJ state               u_CJ = {:.1f} m/s, c_CJ = {:.1f} m/s; plateau p3 = {:.4g} MPa, c3 = "
               "{:.1f} m/s\n",
               cj.u_cj_m_s(), cj.c_cj_m_s(), 1e-6 * cj.p3_Pa(), cj.c3_m_s());
  }
  solid::Solid sol(c, s.tube, s.neighbours, s.shapes, *load);
  const double dt_crit = sol.critical_time_step();
  const double dt = c.time.safety * dt_crit;
  fmt::print(os,
             "stable time step       {:.4g} ns (power iteration on M^-1 K) = {:.3f} dr/c_d; dt = {:.4g} ns, "
             "{} steps to {:.4g} s\n",
             1e9 * dt_crit, dt_crit * cd / lat.dr_m, 1e9 * dt,
             static_cast<long long>(std::ceil(c.time.end_s / dt)), c.time.end_s);
}

namespace {

// Point fields of one snapshot, in the order the deck lists them.
struct Snapshot {
  std::vector<double> points, displacement, velocity, stress, effective, volume, layer, damage, temperature,
      plastic, mass_ratio, eroded;
};

void write_snapshot(const Case& c, const Setup& s, const solid::Solid& sol, const fs::path& dir,
                    const std::string& name, io::PvdSeries& pvd) {
  const std::size_t n = sol.size();
  Snapshot sn;
  sn.points.resize(3 * n);
  sn.displacement.resize(3 * n);
  sn.velocity.resize(3 * n);
  sn.stress.resize(6 * n);
  sn.effective.resize(n);
  sn.volume = s.tube.volume_m3;
  sn.layer.resize(n);
  sn.damage.assign(n, 0.0);
  if (const auto* br = sol.fracture())
    for (std::size_t i = 0; i < n; ++i) sn.damage[i] = br->damage(i);
  sn.temperature.resize(n);
  sn.plastic.resize(n);
  sn.mass_ratio.resize(n);
  sn.eroded.resize(n);
  const auto& x = sol.position();
  const auto& X = sol.reference();
  const auto& v = sol.velocity();
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      sn.points[3 * i + k] = x[i][k];
      sn.displacement[3 * i + k] = x[i][k] - X[i][k];
      sn.velocity[3 * i + k] = v[i][k];
    }
    const Eigen::Matrix3d sig = sol.cauchy_stress(i);
    const double comp[6] = {sig(0, 0), sig(1, 1), sig(2, 2), sig(0, 1), sig(1, 2), sig(0, 2)};
    std::copy(comp, comp + 6, sn.stress.begin() + static_cast<std::ptrdiff_t>(6 * i));
    sn.effective[i] = sol.effective_stress_Pa(i);
    sn.temperature[i] = sol.temperature_K(i);
    sn.plastic[i] = sol.plastic_strain(i);
    sn.mass_ratio[i] = sol.mass_ratio(i);
    sn.eroded[i] = sol.eroded(i) ? 1.0 : 0.0;
    sn.layer[i] = s.tube.layer[i];
  }
  std::vector<io::PointField> fields;
  for (const auto& f : c.output.fields) {
    if (f == "displacement")
      fields.push_back({f, 3, sn.displacement});
    else if (f == "velocity")
      fields.push_back({f, 3, sn.velocity});
    else if (f == "stress")
      fields.push_back({f, 6, sn.stress});
    else if (f == "effective_stress")
      fields.push_back({f, 1, sn.effective});
    else if (f == "volume")
      fields.push_back({f, 1, sn.volume});
    else if (f == "layer")
      fields.push_back({f, 1, sn.layer});
    else if (f == "damage")
      fields.push_back({f, 1, sn.damage});  // broken / initial links (0 without fracture)
    else if (f == "temperature")
      fields.push_back({f, 1, sn.temperature});
    else if (f == "plastic_strain")
      fields.push_back({f, 1, sn.plastic});
    else if (f == "mass_ratio")
      fields.push_back({f, 1, sn.mass_ratio});  // m / m0: the mass scaling near cracks
    else if (f == "eroded")
      fields.push_back({f, 1, sn.eroded});  // 1: failed material, cut loose (fracture.erosion)
  }
  io::write_vtu(dir / name, sn.points, fields, sol.time_s());
  pvd.add(sol.time_s(), name);
}

// atan2(y, x) in degrees, in [0, 360): the angle convention of crack_map.csv and ligament.csv.
double theta_deg_0_360(const Eigen::Vector3d& x) {
  const double th = std::atan2(x.y(), x.x()) * 180 / std::numbers::pi;
  return th < 0 ? th + 360 : th;
}

// A tie that has given back more than its G_c A is an energy source the cohesive law should not be
// (CohesiveZones::returned_J): say where and when, the first few times; summary.json counts them all.
void warn_tie_sources(fracture::CohesiveZones& coh, double t_s, std::int64_t step, int& warned) {
  static constexpr int kMaxWarnings = 10;
  for (auto k : coh.take_sources()) {
    if (++warned > kMaxWarnings) continue;
    const auto& tie = coh.ties()[k];
    const double gca = coh.energy_J_m2() * tie.area_m2;
    spdlog::warn(
        "cohesive tie {} (inserted at z = {:.1f} mm, θ = {:.0f}°) has given back {:.3g} J net by "
        "t = {:.6g} s (step {}), more than the {:.3g} J it can dissipate: its unloading branch "
        "(q_u = {:.3g} µm = {:.2g} q_c) holds energy no physical state stored (docs/theory.md §6b){}",
        k, 1e3 * tie.x0_m[0].z(), theta_deg_0_360(tie.x0_m[0]), -tie.work_J, t_s, step, gca,
        1e6 * tie.q_unload_m, tie.q_unload_m / tie.q_critical_m,
        warned == kMaxWarnings ? "; further ones are counted in summary.json fracture.cohesive.source_ties"
                               : "");
  }
}

// One row per separated link: reference midpoint (z, θ in [0, 360), r) and the time its faces came apart.
void write_crack_map(const fracture::LinkBreaker& br, const fs::path& path) {
  io::CsvTable t({"z_m", "theta_deg", "r_m", "time_s"});
  for (const auto& l : br.broken()) {
    if (!std::isfinite(l.separated_s)) continue;
    const auto& m = l.midpoint_m;
    t.add_row({m.z(), theta_deg_0_360(m), std::hypot(m.x(), m.y()), l.separated_s});
  }
  t.write(path);
}

// The wall behind the notch: the ring at the notch centre, within 45° of the side opposite the notch. Each
// side of the notch is severed on its own (the 3 in Chao tube failed on both) when no chain of links joins
// this set to that end of the tube.
std::vector<std::int32_t> wall_behind_notch(const Case& c, const Setup& s) {
  std::vector<std::int32_t> back;
  const auto& X = s.tube.position_m;
  const double half_dz = 0.5 * s.tube.lattice.dz_m;
  for (std::size_t i = 0; i < X.size(); ++i) {
    const double dth = std::remainder(std::atan2(X[i].y(), X[i].x()) - c.notch.theta_rad - std::numbers::pi,
                                      2 * std::numbers::pi);
    if (std::abs(X[i].z() - c.notch.z_center_m) <= half_dz && std::abs(dth) < std::numbers::pi / 4)
      back.push_back(static_cast<std::int32_t>(i));
  }
  return back;
}

// When the tube first came apart: end to end, and on each side of the notch. Checked at the output frames
// only, not at every step (each check is a union-find over every link), so each time is that of the first
// frame at which the side was found severed: the severance happened within one output.interval before it.
// Links never heal, so once severed a side stays severed.
struct SeveranceTimes {
  static constexpr double kNever = std::numeric_limits<double>::infinity();
  std::array<double, 3> at_s{kNever, kNever, kNever};  // end to end, upstream, downstream
  static constexpr std::array<const char*, 3> kWhat{"end to end", "upstream of the notch",
                                                    "downstream of the notch"};

  void check(const Case& c, const Setup& s, const fracture::LinkBreaker& br, double t_s) {
    if (br.broken_links() == 0) return;
    if (back.empty() && c.notch.enabled) back = wall_behind_notch(c, s);
    const auto& up = s.tube.upstream_end;
    const auto& down = s.tube.downstream_end;
    for (std::size_t k = 0; k < at_s.size(); ++k) {
      if (std::isfinite(at_s[k]) || (k > 0 && !c.notch.enabled)) continue;
      const bool cut = k == 0 ? br.severed(up, down) : k == 1 ? br.severed(up, back) : br.severed(back, down);
      if (!cut) continue;
      at_s[k] = t_s;
      spdlog::info("the tube is severed {} by t = {:.6g} s (first output frame found so)", kWhat[k], t_s);
    }
  }
  static nlohmann::ordered_json json(double t_s) {
    return std::isfinite(t_s) ? nlohmann::ordered_json(t_s) : nlohmann::ordered_json();
  }

 private:
  std::vector<std::int32_t> back;
};

// How near each side is to severed over the run (ligament_history.csv): at the snapshots the run loop picks
// (output.ligament_interval, and each leg's end), the ligament of each side (LinkBreaker::ligament_particles
// through joining links, the summary's ligament_particles_*), so that a long run's approach to severance or
// arrest can be read while it runs and at any time after (the summary holds only the end). The file is
// rewritten at each row; it is small.
struct LigamentHistory {
  io::CsvTable table{{"time_s", "ligament_upstream", "ligament_downstream"}};

  void record(const Case& c, const Setup& s, const fracture::LinkBreaker& br, double t_s) {
    using L = fracture::LinkBreaker::Links;
    if (back.empty()) back = wall_behind_notch(c, s);
    const auto& up = s.tube.upstream_end;
    const auto& down = s.tube.downstream_end;
    // Until the first break the value is the uncracked tube's: one max-flow per side for the whole run.
    if (br.broken_links() == 0 && intact[0] >= 0) {
      table.add_row({t_s, intact[0], intact[1]});
      return;
    }
    const auto lu = static_cast<double>(br.ligament_particles(up, back, L::joining));
    const auto ld = static_cast<double>(br.ligament_particles(back, down, L::joining));
    if (br.broken_links() == 0) intact = {lu, ld};
    table.add_row({t_s, lu, ld});
    // A long run's approach to severance or arrest, in the log as it happens (the same figures as the row).
    if (br.broken_links() > 0) {
      auto side = [](double v) { return v > 0 ? fmt::format("{:.0f}", v) : std::string("0 (severed)"); };
      spdlog::info("ligament at t = {:.6g} s: upstream {}, downstream {} particles", t_s, side(lu), side(ld));
    }
  }

 private:
  std::vector<std::int32_t> back;
  std::array<double, 2> intact{-1, -1};
};

// How far the wall has been thrown radially outward (distance from the tube's axis now less that in the
// reference configuration): the largest such motion, and how many particles moved out farther than the
// tube's inner radius. The rigid-tube load (load.venting = "none") presses on a flap with the bore's pressure
// however far it has opened, where a real tube's gas escapes through the cracks; a flap thrown farther than
// the radius has left the bore that pressure belongs to (docs/validation.md, "What shreds the flaps late").
struct OutwardMotion {
  double max_m = 0;
  std::int64_t beyond_inner_radius = 0;
};
OutwardMotion outward_motion(const solid::Solid& sol, double inner_radius_m) {
  OutwardMotion m;
  const auto& x = sol.position();
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double out_m = sol.outward_displacement_m(x[i], i);
    m.max_m = std::max(m.max_m, out_m);
    if (out_m > inner_radius_m) ++m.beyond_inner_radius;
  }
  return m;
}

void add_fracture_summary(const Case& c, const FractureModel& f, const solid::Solid& sol, const Setup& s,
                          const SeveranceTimes& sev, const OutwardMotion& out, nlohmann::ordered_json& fj,
                          const fs::path& ligament_csv) {
  const auto& br = *f.breaker;
  double first = std::numeric_limits<double>::infinity();
  for (const auto& l : br.broken()) first = std::min(first, l.separated_s);
  fj["broken_links"] = br.separated_links();
  fj["cut_links"] = br.broken_links();
  fj["severed"] = br.severed(s.tube.upstream_end, s.tube.downstream_end);
  fj["severed_time_s"] = SeveranceTimes::json(sev.at_s[0]);
  if (c.notch.enabled) {
    const std::vector<std::int32_t> back = wall_behind_notch(c, s);
    const auto& X = s.tube.position_m;
    fj["severed_upstream"] = br.severed(s.tube.upstream_end, back);
    fj["severed_downstream"] = br.severed(back, s.tube.downstream_end);
    fj["severed_upstream_time_s"] = SeveranceTimes::json(sev.at_s[1]);
    fj["severed_downstream_time_s"] = SeveranceTimes::json(sev.at_s[2]);
    // How near each side is to severed: the fewest particles whose removal would cut the wall behind the
    // notch off from that end (0 = severed); the same through the uncracked wall alone (ties ignored), and on
    // the uncracked tube for reference; ligament.csv: where.
    using L = fracture::LinkBreaker::Links;
    std::vector<std::int32_t> cut_up, cut_down;
    const auto& up = s.tube.upstream_end;
    const auto& down = s.tube.downstream_end;
    fj["ligament_particles_upstream"] = br.ligament_particles(up, back, L::joining, &cut_up);
    fj["ligament_particles_downstream"] = br.ligament_particles(back, down, L::joining, &cut_down);
    fj["ligament_unbroken_particles_upstream"] = br.ligament_particles(up, back, L::unbroken);
    fj["ligament_unbroken_particles_downstream"] = br.ligament_particles(back, down, L::unbroken);
    fj["ligament_intact_particles_upstream"] = br.ligament_particles(up, back, L::intact);
    fj["ligament_intact_particles_downstream"] = br.ligament_particles(back, down, L::intact);
    io::CsvTable t({"z_m", "theta_deg", "r_m", "side"});
    for (const auto& [cut, side] : {std::pair{&cut_up, -1.0}, std::pair{&cut_down, 1.0}})
      for (auto i : *cut) {
        const auto& x = X[static_cast<std::size_t>(i)];
        t.add_row({x.z(), theta_deg_0_360(x), std::hypot(x.x(), x.y()), side});
      }
    t.write(ligament_csv);
  }
  fj["first_break_time_s"] = std::isfinite(first) ? nlohmann::ordered_json(first) : nlohmann::ordered_json();
  fj["rayleigh_speed_m_s"] = sol.rayleigh_speed_m_s();
  fj["free_particles"] = br.free_particles();
  fj["rebuilt_rows"] = br.rebuilt_rows_total();
  fj["released_stored_energy_J"] = sol.energies().fracture_J;
  fj["max_outward_displacement_m"] = out.max_m;
  fj["particles_beyond_inner_radius"] = out.beyond_inner_radius;
  if (f.cohesive) {
    auto& cj = fj["cohesive"];
    cj["energy_J_m2"] = f.cohesive->energy_J_m2();
    cj["ties"] = f.cohesive->inserted();
    cj["open_ties"] = f.cohesive->opened();
    cj["dropped_ties"] = f.cohesive->dropped();
    cj["dissipated_J"] = f.cohesive->dissipated_J();
    cj["work_J"] = sol.energies().cohesive_J;
    cj["returned_J"] = f.cohesive->returned_J();
    cj["branch_potential_J"] = f.cohesive->branch_potential_J();
    std::size_t sources = 0;
    double source_work = 0;
    for (const auto& t : f.cohesive->ties())
      if (t.source_reported) ++sources, source_work += t.work_J;
    cj["source_ties"] = sources;
    cj["source_ties_work_J"] = source_work;
  }
  auto& cl = fj["cracks"];
  cl = nlohmann::ordered_json::array();
  for (const auto& c : br.cracks()) {
    nlohmann::ordered_json o;
    o["links"] = c.links;
    o["z_min_m"] = c.z_min_m;
    o["z_max_m"] = c.z_max_m;
    o["theta_min_deg"] = c.theta_min_deg;
    o["theta_max_deg"] = c.theta_max_deg;
    o["theta_extent_deg"] = c.theta_extent_deg;
    o["first_time_s"] = c.first_time_s;
    o["last_time_s"] = c.last_time_s;
    o["tip_low_m"] = {c.tip_low_m.x(), c.tip_low_m.y(), c.tip_low_m.z()};
    o["tip_high_m"] = {c.tip_high_m.x(), c.tip_high_m.y(), c.tip_high_m.z()};
    o["tip_speed_max_m_s"] = c.tip_speed_max_m_s;
    o["tip_speed_mean_low_m_s"] = c.tip_speed_mean_low_m_s;
    o["tip_speed_mean_high_m_s"] = c.tip_speed_mean_high_m_s;
    auto& h = o["tip_history"];
    h = nlohmann::ordered_json::array();
    for (const auto& row : c.tip_history) h.push_back({row[0], row[1], row[2]});
    cl.push_back(std::move(o));
  }
}

// SIGINT/SIGTERM during a run: the time loop stops at the end of the current step, writes a checkpoint and
// every output, and returns kExitOther.
volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void on_stop_signal(int sig) {
  g_stop_signal = sig;
}

// A resolved-deck line without its annotation ("  # 0.00059 s", "  # default"): a key set to its default
// value must compare equal to the key left at it. A '#' inside a quoted string is not a comment.
std::string without_comment(const std::string& line) {
  bool quoted = false;
  for (std::size_t k = 0; k < line.size(); ++k) {
    if (line[k] == '"' && (k == 0 || line[k - 1] != '\\')) quoted = !quoted;
    if (line[k] == '#' && !quoted) {
      const auto end = line.find_last_not_of(' ', k == 0 ? 0 : k - 1);
      return k == 0 || end == std::string::npos ? std::string() : line.substr(0, end + 1);
    }
  }
  return line;
}

// The resolved deck without what a restart may change: its comments (the header's version and git hash, each
// line's annotation), time.end and
// the [output] table (snapshot fields and interval, checkpoint interval: none of them changes the physics),
// and [provenance] (a rebuilt binary may continue a run; run_case warns when the git hash differs). One
// "[section] key = value" line each; the blocks of an array of tables are numbered ("[[probe]]#2"), so that
// each probe's keys are its own.
std::vector<std::string> restart_identity(const std::string& resolved_toml) {
  std::istringstream in(resolved_toml);
  std::string raw, section;
  std::map<std::string, int> blocks;
  std::vector<std::string> out;
  while (std::getline(in, raw)) {
    const std::string line = without_comment(raw);
    if (line.rfind("[[", 0) == 0) {
      section = fmt::format("{}#{}", line, ++blocks[line]);
      continue;
    }
    if (line.rfind('[', 0) == 0) {
      section = line;
      continue;
    }
    if (section == "[time]" && line.rfind("end =", 0) == 0) continue;
    if (section == "[output]" || section == "[provenance]" || line.empty()) continue;
    out.push_back(section + " " + line);
  }
  return out;
}

std::string line_key(const std::string& line) {
  return line.substr(0, line.find(" = "));
}

// The git_hash line of the resolved deck's [provenance].
std::string restart_provenance(const std::string& resolved_toml) {
  const auto k = resolved_toml.find("\ngit_hash = ");
  return k == std::string::npos ? std::string()
                                : resolved_toml.substr(k + 1, resolved_toml.find('\n', k + 1) - k - 1);
}

}  // namespace

std::optional<std::vector<std::string>> restart_new_keys(const std::string& saved, const std::string& now) {
  const auto a = restart_identity(saved), b = restart_identity(now);
  std::set<std::string> saved_keys;
  for (const auto& l : a) saved_keys.insert(line_key(l));
  std::vector<std::string> kept, added;
  for (const auto& l : b) (saved_keys.count(line_key(l)) ? kept : added).push_back(l);
  if (kept != a) return std::nullopt;
  return added;
}

namespace {

// Each key of `saved` that `now` changes or lacks: its "[section] key", its " = V" in saved, and its " = W"
// in now (nullopt: gone), in saved's order.
struct ChangedKey {
  std::string key, was;
  std::optional<std::string> now;
};
std::vector<ChangedKey> changed_keys(const std::string& saved, const std::string& now) {
  std::map<std::string, std::string> now_value;
  for (const auto& l : restart_identity(now)) now_value[line_key(l)] = l.substr(line_key(l).size());
  std::vector<ChangedKey> out;
  for (const auto& l : restart_identity(saved)) {
    const std::string key = line_key(l), was = l.substr(key.size());
    const auto it = now_value.find(key);
    if (it == now_value.end())
      out.push_back({key, was, std::nullopt});
    else if (it->second != was)
      out.push_back({key, was, it->second});
  }
  return out;
}

}  // namespace

std::vector<std::string> restart_changed_keys(const std::string& saved, const std::string& now) {
  std::vector<std::string> out;
  for (const auto& c : changed_keys(saved, now))
    out.push_back(c.now ? fmt::format("{}: was{}, now{}", c.key, c.was.substr(2), c.now->substr(2))
                        : fmt::format("{} (gone: this build has no such key)", c.key));
  // A deck may also differ only in the order of its lines (a build that moved a key).
  if (out.empty()) out.push_back("the same keys and values, in another order");
  return out;
}

std::vector<std::string> restart_continue_sets(const std::string& saved, const std::string& now) {
  std::vector<std::string> out;
  for (const auto& c : changed_keys(saved, now)) {
    if (!c.now || c.key.rfind("[[", 0) == 0) continue;
    const auto close = c.key.find("] ");        // "[section] key" -> "section.key"
    const std::string value = c.was.substr(3);  // " = V" -> "V"
    if (close == std::string::npos || value.find('\'') != std::string::npos) continue;
    out.push_back(
        fmt::format("--set {}.{}='{}'", c.key.substr(1, close - 1), c.key.substr(close + 2), value));
  }
  return out;
}

std::optional<std::string> restart_legacy_conflict(const std::vector<std::string>& added) {
  // Keys added with a default other than the behaviour before them: a checkpoint without one ran the old way,
  // and the stages recomputed on restart (the gas run) must too.
  // fracture.cohesive_unloading came with the old behaviour as its default (session 38) and changed it in
  // sessions 40 (bounded) and 43 (mixed), so only a checkpoint from before session 38 lacks it, and that one
  // ran "branch".
  static const std::map<std::string, std::string> legacy = {{"[gas] ignition", "\"hot_region\""},
                                                            {"[fracture] cohesive_unloading", "\"branch\""}};
  for (const auto& l : added) {
    const auto it = legacy.find(line_key(l));
    if (it == legacy.end()) continue;
    const std::string value = l.substr(l.find(" = ") + 3);
    if (value == it->second) continue;
    const auto close = it->first.find("] ");  // "[section] key" -> "section.key"
    const std::string key = it->first.substr(1, close - 1) + "." + it->first.substr(close + 2);
    return fmt::format(
        "{}, and the run it holds started with {} = {}, the behaviour before the key (this deck gives {}); "
        "add "
        "--set {}='{}' to continue it",
        key, key, it->second, value, key, it->second);
  }
  return std::nullopt;
}

int run_gas_only(const Case& c, const std::string& resolved_toml, const RunOptions& opt) {
  const auto wall_start = std::chrono::steady_clock::now();
  const gas::GasOutcome g = gas::run_gas(c);
  fs::create_directories(opt.out_dir);
  io::write_text_file(opt.out_dir / "resolved.toml", resolved_toml);
  gas::write_gas_outputs(g, opt.out_dir);
  nlohmann::ordered_json j;
  j["version"] = version();
  j["git_hash"] = git_hash();
  j["case"] = c.meta.name;
  // The DESIGN.md keys, for a gas-only run: the nodes are the gas cells or particles, the links their
  // interfaces, dt_s the mean step.
  const double t_end = g.result.history_t_s.empty() ? 0.0 : g.result.history_t_s.back();
  j["nodes"] = g.result.cells;
  j["links"] = std::max(0, g.result.cells - 1);
  j["steps"] = g.result.steps;
  j["dt_s"] = g.result.steps > 0 ? t_end / static_cast<double>(g.result.steps) : 0.0;
  j["t_end_s"] = t_end;
  j["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  j["threads"] = 1;  // the 1D gas solvers are serial
  j["node_steps_per_s"] =
      g.result.wall_s > 0 ? g.result.cells * static_cast<double>(g.result.steps) / g.result.wall_s : 0.0;
  gas::add_gas_summary(g, j);
  io::write_text_file(opt.out_dir / "summary.json", j.dump(2) + "\n");
  if (make_gas_pictures(opt.out_dir)) spdlog::info("pictures made in {}", opt.out_dir.string());
  spdlog::info("results in {}", fs::absolute(opt.out_dir).lexically_normal().string());
  return kExitOk;
}

int run_case(const Case& c, const std::string& resolved_toml, const RunOptions& opt) {
  if (c.gas.only) return run_gas_only(c, resolved_toml, opt);
  const auto wall_start = std::chrono::steady_clock::now();
  PhaseTimers timers;
  // load.source = "gas": the rigid-tube detonation runs first; its p(z, t) is the solid's load.
  std::optional<gas::GasOutcome> gas_run;
  if (c.load.source == LoadSource::gas) {
    auto t = timers.scope("gas");
    gas_run = gas::run_gas(c);
  }
  Setup s = build_setup(c, timers);
  const std::size_t n = s.tube.size();
  spdlog::info("{}: {} particles, {} links; {} particles on the linear basis", c.meta.name, n,
               s.neighbours.links(), s.shapes.linear_fallbacks);
  if (c.load.venting != Venting::none && !c.fracture.enabled)
    spdlog::warn(
        "load.venting = \"{}\" does nothing with fracture.enabled = false: the wall vents only through "
        "separated crack links",
        c.load.venting == Venting::coupled ? "coupled" : "exponential");
  const auto table_load = load::make_wall_pressure(c, gas_run ? &gas_run->table : nullptr);
  // load.venting = "coupled": the gas run goes on beside the solid (gas/coupled.hpp) and is the load.
  std::unique_ptr<gas::CoupledGas> coupled;
  if (c.load.venting == Venting::coupled) {
    auto t = timers.scope("gas");
    coupled = std::make_unique<gas::CoupledGas>(gas_run->setup, gas_run->result.arrival_t_s, c.tube.length_m,
                                                c.tube.inner_radius_m, c.load.discharge_coefficient);
  }
  const load::WallPressure* load = coupled ? coupled.get() : table_load.get();
  solid::Solid sol(c, s.tube, s.neighbours, s.shapes, *load);
  const FractureModel fracture = attach_fracture(c, s, sol);
  const solid::ProbeSet probes(c, s.tube.position_m, s.cyl, s.tube.volume_m3, s.support);
  const fs::path checkpoint_path = opt.out_dir / "checkpoint.h5";
  std::optional<StateArchive> restart;
  std::vector<std::string> restart_added_keys;  // keys the checkpoint's build did not have
  if (opt.restart) {
    try {
      restart = io::read_checkpoint(checkpoint_path);
    } catch (const std::exception& e) {
      throw InputError(fmt::format("--restart: {} (run the case without --restart first)", e.what()));
    }
    const auto new_keys = restart_new_keys(restart->get_text("run.resolved_toml"), resolved_toml);
    if (!new_keys) {
      // A changed default (not the deck's own change) is the common case: say how to keep the old value.
      const auto sets = restart_continue_sets(restart->get_text("run.resolved_toml"), resolved_toml);
      throw InputError(fmt::format(
          "--restart: the deck differs from the one {} was written with (only time.end and "
          "the [output] keys may change): {}; compare with {}{}",
          checkpoint_path.string(),
          fmt::join(restart_changed_keys(restart->get_text("run.resolved_toml"), resolved_toml), "; "),
          (opt.out_dir / "resolved.toml").string(),
          sets.empty() ? std::string()
                       : fmt::format(". To continue the run as it was written (a default may have changed "
                                     "since), add {}",
                                     fmt::join(sets, " "))));
    }
    if (restart_provenance(restart->get_text("run.resolved_toml")) != restart_provenance(resolved_toml))
      spdlog::warn("--restart: {} was written by another build ({}); this is {}", checkpoint_path.string(),
                   restart_provenance(restart->get_text("run.resolved_toml")),
                   restart_provenance(resolved_toml));
    restart_added_keys = *new_keys;
    if (const auto legacy = restart_legacy_conflict(*new_keys))
      throw InputError(fmt::format("--restart: {} predates {}", checkpoint_path.string(), *legacy));
    if (!new_keys->empty())
      spdlog::warn("--restart: {} predates {} key(s), taken at these values from the restart on: {}",
                   checkpoint_path.string(), new_keys->size(), fmt::join(*new_keys, "; "));
    const double t_restart = restart->get<double>("solid.times", 1, 5)[0];
    if (t_restart >= c.time.end_s - 1e-12)
      throw InputError(
          fmt::format("--restart: {} is at t = {:.6g} s, not before time.end = {:.6g} s; raise "
                      "time.end (--set time.end='\"...\"') to continue the run",
                      checkpoint_path.string(), t_restart, c.time.end_s));
  }
  double dt_crit = 0;
  if (restart) {
    dt_crit = restart->get_scalar("run.critical_dt_s");
  } else {
    auto t = timers.scope("time step");
    dt_crit = sol.critical_time_step();
  }
  const double dt = c.time.safety * dt_crit;
  sol.set_time_step(dt, dt_crit);
  if (restart) {
    if (coupled) coupled->restore_state(*restart);
    if (fracture.breaker) fracture.breaker->restore_state(*restart);
    sol.restore_state(*restart);
  }
  std::optional<fracture::WallOpenings> openings;
  if (coupled && fracture.breaker) openings.emplace(s.tube, c.tube.inner_radius_m);
  auto measure_openings = [&](std::vector<double>& area) {
    if (openings)
      openings->measure(*fracture.breaker, sol.position(), sol.time_s(), coupled->bin_m(), area);
    else
      std::fill(area.begin(), area.end(), 0.0);
  };
  const auto total_steps = static_cast<std::int64_t>(std::ceil(c.time.end_s / dt - 1e-9));
  spdlog::info("load: {}", load->describe());
  spdlog::info(
      "critical time step {:.4g} ns (power iteration on M^-1 K{}); dt = {:.4g} ns; {} steps to {:.4g} s",
      1e9 * dt_crit, restart ? ", from the checkpoint" : "", 1e9 * dt, total_steps, c.time.end_s);

  // Only now, with a valid deck and a working set-up, is anything written.
  fs::create_directories(opt.out_dir);
  io::write_text_file(opt.out_dir / "resolved.toml", resolved_toml);
  if (gas_run && !restart) gas::write_gas_outputs(*gas_run, opt.out_dir);

  io::PvdSeries pvd(opt.out_dir / "particles.pvd");
  io::CsvTable history({"time_s", "kinetic_J", "strain_energy_J", "internal_work_J", "stress_work_J",
                        "external_work_J", "damping_work_J", "fracture_J", "cohesive_J", "mass_scaling_J",
                        "broken_links", "added_mass_kg", "energy_error"});
  std::vector<std::string> cols{"time_s"};
  for (const auto& name : probes.names()) cols.push_back(name);
  io::CsvTable probe_table(cols);
  // venting = coupled: the open area, the gas vented and left, every step (gas_vent.csv).
  io::CsvTable vent_table({"time_s", "open_area_m2", "vented_mass_kg", "gas_mass_kg"});
  history.reserve(static_cast<std::size_t>(total_steps) + 2);
  probe_table.reserve(static_cast<std::size_t>(total_steps) + 2);
  if (coupled) vent_table.reserve(static_cast<std::size_t>(total_steps) + 2);
  // venting = coupled: the live gas's wall load p - p0 along the specimen every kLiveInterval_s
  // (gas_live_pressure.csv): the rigid run's gas_*.csv cannot show what venting did to the gas.
  constexpr double kLiveInterval_s = 2e-6;
  std::vector<std::string> live_cols{"time_s"};
  std::vector<double> live_z_m;
  if (coupled) {
    for (std::size_t k = 0; k < coupled->bins(); ++k) {
      live_z_m.push_back((static_cast<double>(k) + 0.5) * coupled->bin_m());
      live_cols.push_back(fmt::format("{:.6g}", live_z_m.back()));
    }
  }
  io::CsvTable live_table(live_cols);
  if (coupled) live_table.reserve(static_cast<std::size_t>(c.time.end_s / kLiveInterval_s) + 2);
  double next_live_s = 0;
  std::vector<double> live_row;
  std::vector<double> peak(probes.size(), -std::numeric_limits<double>::infinity());
  std::vector<double> peak_time(probes.size(), 0.0);
  double imbalance_max_J = 0;                   // energy_error_max = this / the largest energy of the run
  std::vector<double> hist_row(13), row, vals;  // reused every step
  auto record = [&]() {
    auto t = timers.scope("output");
    const auto& e = sol.energies();
    // The balance is meaningless while nothing has moved; count it once the work is non-trivial.
    const double err = e.scale_J > 0 ? e.balance_error() : 0.0;
    imbalance_max_J = std::max(imbalance_max_J, std::abs(e.imbalance_J()));
    const double broken = fracture.breaker ? static_cast<double>(fracture.breaker->separated_links()) : 0.0;
    hist_row = {sol.time_s(),
                e.kinetic_J,
                e.strain_energy_J,
                e.internal_work_J,
                e.stress_work_J,
                e.external_work_J,
                e.damping_work_J,
                e.fracture_J,
                e.cohesive_J,
                e.mass_scaling_J,
                broken,
                sol.added_mass_kg(),
                err};
    history.add_row(hist_row);
    probes.values(sol, *load, vals);
    row.assign(1, sol.time_s());
    for (std::size_t k = 0; k < vals.size(); ++k) {
      row.push_back(vals[k]);
      if (vals[k] > peak[k]) {
        peak[k] = vals[k];
        peak_time[k] = sol.time_s();
      }
    }
    probe_table.add_row(row);
    if (coupled) {
      vent_table.add_row(
          {sol.time_s(), coupled->open_area_m2(), coupled->vented_mass_kg(), coupled->gas_mass_kg()});
      if (sol.time_s() >= next_live_s - 1e-15) {
        live_row.assign(1, sol.time_s());
        for (double z : live_z_m) live_row.push_back(coupled->pressure_Pa(z, sol.time_s()));
        live_table.add_row(live_row);
        next_live_s += kLiveInterval_s;
      }
    }
  };
  int frame = 0;
  auto snapshot = [&]() {
    auto t = timers.scope("output");
    write_snapshot(c, s, sol, opt.out_dir, fmt::format("particles_{:05d}.vtu", frame++), pvd);
  };
  double next_output = c.output.interval_s;
  double wall_before_s = 0;  // of the runs this one continues
  SeveranceTimes severance;
  const bool ligament_history = fracture.breaker && c.notch.enabled;
  LigamentHistory ligaments;
  double next_ligament_s = 0;  // the next multiple of output.ligament_interval due a row
  // At a snapshot: a row when one is due, or always at a leg's end (`last`), which uses up no due row.
  auto record_ligaments = [&](bool last) {
    if (!ligament_history) return;
    const double every = c.output.ligament_interval_s;
    const bool due = every <= 0 || sol.time_s() >= next_ligament_s - 1e-3 * sol.time_step_s();
    if (!due && !last) return;
    auto t = timers.scope("output");
    ligaments.record(c, s, *fracture.breaker, sol.time_s());
    ligaments.table.write(opt.out_dir / "ligament_history.csv");
    if (due && every > 0)
      while (next_ligament_s <= sol.time_s() + 1e-3 * sol.time_step_s()) next_ligament_s += every;
  };
  if (restart) {
    const auto& a = *restart;
    const std::size_t hc = history.columns().size();
    if (a.has("run.history") && a.columns("run.history") == hc - 1) {
      // Written before history.csv had stress_work_J (index 4, after internal_work_J): the stress work
      // starts from the internal work.
      const auto& old = a.get<double>("run.history", hc - 1);
      std::vector<double> wide;
      wide.reserve(old.size() / (hc - 1) * hc);
      for (std::size_t r = 0; r < old.size() / (hc - 1); ++r) {
        const double* row_old = old.data() + r * (hc - 1);
        wide.insert(wide.end(), row_old, row_old + 4);
        wide.push_back(row_old[3]);
        wide.insert(wide.end(), row_old + 4, row_old + hc - 1);
      }
      history.set_data(wide);
    } else {
      history.set_data(a.get<double>("run.history", hc));
    }
    probe_table.set_data(a.get<double>("run.probes", probe_table.columns().size()));
    if (coupled) vent_table.set_data(a.get<double>("run.vent", vent_table.columns().size()));
    // Checkpoints before session 15 have no live table: it starts at the restart.
    if (coupled && a.has("run.gas_live") && a.columns("run.gas_live") == live_table.columns().size()) {
      live_table.set_data(a.get<double>("run.gas_live", live_table.columns().size()));
      next_live_s = a.get_scalar("run.gas_live_next_s");
    }
    peak = a.get<double>("run.peak", 1, probes.size());
    peak_time = a.get<double>("run.peak_time", 1, probes.size());
    const auto& sc = a.get<double>("run.scalars", 1, 3);
    imbalance_max_J = sc[0];
    next_output = sc[1];
    wall_before_s = sc[2];
    frame = static_cast<int>(a.get_int("run.frame"));
    // Checkpoints before session 25 have no ligament history: it starts at the restart.
    if (ligament_history && a.has("run.ligaments") &&
        a.columns("run.ligaments") == ligaments.table.columns().size())
      ligaments.table.set_data(a.get<double>("run.ligaments", ligaments.table.columns().size()));
    if (a.has("run.ligament_next_s")) next_ligament_s = a.get_scalar("run.ligament_next_s");
    // Checkpoints before session 12 lack the times: a side already severed then is found at the next frame.
    if (a.has("run.severed_s")) {
      const auto& sv = a.get<double>("run.severed_s", 1, severance.at_s.size());
      std::copy(sv.begin(), sv.end(), severance.at_s.begin());
    }
    const auto& pvd_t = a.get<double>("run.pvd_times");
    std::istringstream names(a.get_text("run.pvd_names"));
    std::vector<std::pair<double, std::string>> entries;
    for (double t : pvd_t) {
      std::string name;
      std::getline(names, name);
      entries.emplace_back(t, name);
    }
    pvd.restore(std::move(entries));
    std::istringstream tn(a.get_text("run.timer_names"));
    const auto& ts = a.get<double>("run.timer_seconds");
    std::string name;
    for (std::size_t k = 0; k < ts.size() && std::getline(tn, name); ++k) timers.add(name, ts[k]);
    spdlog::info("restart from {} at t = {:.6g} s, step {} (wall time so far {:.0f} s)",
                 checkpoint_path.string(), sol.time_s(), sol.steps(), wall_before_s);
  } else {
    record();
    snapshot();
    record_ligaments(false);
  }
  auto wall_now_s = [&]() {
    return wall_before_s +
           std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  };
  auto write_checkpoint = [&]() {
    auto t = timers.scope("checkpoint");
    StateArchive a;
    a.put_text("run.resolved_toml", resolved_toml);
    a.put_scalar("run.critical_dt_s", dt_crit);
    a.put("run.history", history.data(), history.columns().size());
    a.put("run.probes", probe_table.data(), probe_table.columns().size());
    if (coupled) {
      a.put("run.vent", vent_table.data(), vent_table.columns().size());
      a.put("run.gas_live", live_table.data(), live_table.columns().size());
      a.put_scalar("run.gas_live_next_s", next_live_s);
      coupled->save_state(a);
    }
    a.put("run.peak", peak);
    a.put("run.peak_time", peak_time);
    a.put("run.scalars", std::vector<double>{imbalance_max_J, next_output, wall_now_s()});
    a.put_int("run.frame", frame);
    a.put("run.severed_s", std::vector<double>(severance.at_s.begin(), severance.at_s.end()));
    if (ligament_history) {
      a.put("run.ligaments", ligaments.table.data(), ligaments.table.columns().size());
      a.put_scalar("run.ligament_next_s", next_ligament_s);
    }
    std::vector<double> pvd_t;
    std::string pvd_names, timer_names;
    for (const auto& [t, name] : pvd.entries()) {
      pvd_t.push_back(t);
      pvd_names += name + "\n";
    }
    a.put("run.pvd_times", std::move(pvd_t));
    a.put_text("run.pvd_names", pvd_names);
    std::vector<double> timer_s;
    for (const auto& name : timers.names()) {
      timer_names += name + "\n";
      timer_s.push_back(timers.seconds(name));
    }
    a.put_text("run.timer_names", timer_names);
    a.put("run.timer_seconds", std::move(timer_s));
    sol.save_state(a);
    if (fracture.breaker) fracture.breaker->save_state(a);
    if (fracture.cohesive) fracture.cohesive->save_state(a);
    io::write_checkpoint(checkpoint_path, a);
  };
  Progress progress(c.meta.name, c.time.end_s);
  std::string failure, stopped;
  g_stop_signal = 0;
  const auto old_int = std::signal(SIGINT, on_stop_signal);
  const auto old_term = std::signal(SIGTERM, on_stop_signal);
  auto last_checkpoint = std::chrono::steady_clock::now();
  int tie_warnings = 0;
  try {
    // By time, not by step count: fracture may shorten the step (LinkBreaker::gradient_growth).
    const double t_stop = c.time.end_s - 1e-3 * dt;
    while (sol.time_s() < t_stop) {
      if (coupled) {
        // The gas must cover the time at which this step evaluates the load (t + dt).
        auto t = timers.scope("gas");
        coupled->advance_to(sol.time_s() + sol.time_step_s(), measure_openings);
      }
      sol.step(timers);
      record();
      if (fracture.cohesive) warn_tie_sources(*fracture.cohesive, sol.time_s(), sol.steps(), tie_warnings);
      const bool due = sol.time_s() >= next_output - 1e-3 * sol.time_step_s();
      if (due || sol.time_s() >= t_stop) {
        snapshot();
        // A leg's last frame off the interval must not use up the next one: a run continued from it
        // (--restart) would skip that frame.
        if (due) next_output += c.output.interval_s;
        if (fracture.breaker) severance.check(c, s, *fracture.breaker, sol.time_s());
        record_ligaments(sol.time_s() >= t_stop);
      }
      progress.update(sol.time_s(), sol.steps());
      if (g_stop_signal != 0) {
        stopped = fmt::format("stopped by signal {} at t = {:.6g} s, step {}",
                              static_cast<int>(g_stop_signal), sol.time_s(), sol.steps());
        snapshot();
        record_ligaments(true);
        break;
      }
      const auto now = std::chrono::steady_clock::now();
      if (c.output.checkpoint_every_s > 0 &&
          std::chrono::duration<double>(now - last_checkpoint).count() >= c.output.checkpoint_every_s) {
        write_checkpoint();
        last_checkpoint = now;
        spdlog::info("checkpoint at t = {:.6g} s, step {}: {}", sol.time_s(), sol.steps(),
                     checkpoint_path.string());
      }
    }
  } catch (const NumericalError& e) {
    failure = e.what();
    sol.restore_last_good();
    write_snapshot(c, s, sol, opt.out_dir, fmt::format("particles_{:05d}.vtu", frame++), pvd);
  }
  std::signal(SIGINT, old_int);
  std::signal(SIGTERM, old_term);
  progress.finish();
  // A failed run keeps the checkpoint of its last good interval (restarting it would fail the same way);
  // a finished or stopped one writes its final state, from which a longer time.end continues.
  if (failure.empty()) write_checkpoint();
  history.write(opt.out_dir / "history.csv");
  probe_table.write(opt.out_dir / "probes.csv");
  if (coupled) {
    vent_table.write(opt.out_dir / "gas_vent.csv");
    live_table.write(opt.out_dir / "gas_live_pressure.csv");
  }
  if (fracture.breaker) write_crack_map(*fracture.breaker, opt.out_dir / "crack_map.csv");

  const double energy_error_max = sol.energies().scale_J > 0 ? imbalance_max_J / sol.energies().scale_J : 0.0;
  const double wall_s = wall_now_s();
  double step_s = 0;
  for (const char* ph : {"kinematics+material", "forces", "load", "update"}) step_s += timers.seconds(ph);
  const double node_steps_per_s =
      step_s > 0 ? static_cast<double>(n) * static_cast<double>(sol.steps()) / step_s : 0.0;
  nlohmann::ordered_json j;
  j["version"] = version();
  j["git_hash"] = git_hash();
  j["case"] = c.meta.name;
  j["nodes"] = n;
  j["links"] = s.neighbours.links();
  j["steps"] = sol.steps();
  j["dt_s"] = dt;
  j["t_end_s"] = sol.time_s();
  j["wall_s"] = wall_s;
  j["threads"] = opt.threads;
  j["node_steps_per_s"] = node_steps_per_s;
  if (!failure.empty()) j["failed"] = failure;
  if (!stopped.empty()) j["stopped"] = stopped;
  if (restart) j["restarted"] = true;
  if (!restart_added_keys.empty()) j["restart_added_keys"] = restart_added_keys;
  {
    double vsum = 0;
    for (double v : s.tube.volume_m3) vsum += v;
    auto& g = j["geometry"];
    g["n_theta"] = s.tube.lattice.n_theta;
    g["n_z"] = s.tube.lattice.n_z;
    g["layers"] = s.tube.lattice.layers;
    g["removed_sites"] = s.tube.removed;
    g["particle_volume_m3"] = vsum;
    g["wall_volume_m3"] = s.tube.wall_volume_m3;
    g["notch_volume_m3"] = s.tube.notch_volume_m3;
    g["inner_particles"] = s.tube.inner.size();
  }
  {
    auto& sj = j["solid"];
    sj["critical_dt_s"] = dt_crit;
    sj["mass_kg"] = sol.mass_kg();
    sj["added_mass_kg"] = sol.added_mass_kg();  // time.max_step_reduction
    if (c.time.through_wall_inertia != 1) sj["columns_released"] = sol.columns_released();
    sj["mass_scaled_particles"] = sol.mass_scaled_particles();
    sj["eroded_particles"] = sol.eroded_particles();  // fracture.erosion
    if (c.material.mean_stress_limit_Pa > 0 && c.material.model == MaterialModel::thermo_viscoplastic)
      sj["mean_stress_limited"] = {{"last_step", sol.mean_stress_limited()},
                                   {"most_in_a_step", sol.mean_stress_limited_max()}};
    if (c.meshfree.through_wall_filter)
      sj["through_wall_filter"] = {{"columns_last_step", sol.through_wall_filtered()},
                                   {"split_columns", sol.through_wall_split_columns()},
                                   {"largest_removed_Pa", sol.through_wall_removed_max_Pa()}};
    sj["linear_fallbacks"] = s.shapes.linear_fallbacks;
    sj["energy_error_max"] = energy_error_max;
    // The forces' work less the material's (docs/theory.md §6b, fracture.corrected_forces).
    sj["work_identity_error_J"] = sol.energies().internal_work_J - sol.energies().stress_work_J;
    sj["load"] = load->describe();
    auto& pj = sj["probes"];
    pj = nlohmann::ordered_json::object();
    const auto names = probes.names();
    for (std::size_t k = 0; k < names.size(); ++k) {
      const auto& p = c.probes[k];
      pj[names[k]] = {{"quantity", probe_quantity_name(p.quantity)},
                      {"z_m", p.z_m},
                      {"theta_rad", p.theta_rad},
                      {"r_m", p.r_m},
                      {"peak", peak[k]},
                      {"peak_time_s", peak_time[k]}};
    }
  }
  if (gas_run) gas::add_gas_summary(*gas_run, j);
  if (coupled) {
    auto& vj = j["venting"];
    vj["model"] = "coupled";
    vj["discharge_coefficient"] = c.load.discharge_coefficient;
    vj["vented_mass_kg"] = coupled->vented_mass_kg();
    vj["gas_mass_kg"] = coupled->gas_mass_kg();
    vj["open_area_m2"] = coupled->open_area_m2();
    vj["max_open_area_m2"] = coupled->max_open_area_m2();
    vj["gas_steps"] = coupled->gas_steps();
  }
  const OutwardMotion outward = outward_motion(sol, c.tube.inner_radius_m);
  if (fracture.breaker)
    add_fracture_summary(c, fracture, sol, s, severance, outward, j["fracture"],
                         opt.out_dir / "ligament.csv");
  auto& tj = j["timers_s"];
  for (const auto& name : timers.names()) tj[name] = timers.seconds(name);
  io::write_text_file(opt.out_dir / "summary.json", j.dump(2) + "\n");

  {
    auto t = timers.scope("pictures");
    if (make_pictures(opt.out_dir)) spdlog::info("pictures made in {}", opt.out_dir.string());
    if (gas_run && make_gas_pictures(opt.out_dir))
      spdlog::info("gas pictures made in {}", opt.out_dir.string());
  }
  for (const auto& name : timers.names()) spdlog::info("  {:<20} {:9.3f} s", name, timers.seconds(name));
  spdlog::info("{} steps, node-steps/s = {:.4g}, energy balance error max {:.2e}", sol.steps(),
               node_steps_per_s, energy_error_max);
  spdlog::info("results in {}", fs::absolute(opt.out_dir).lexically_normal().string());
  // Exponential venting lets go of the wall near a crack; the rigid and the coupled load press a thrown flap
  // with the bore's pressure (the coupled one lowers that pressure, not where it acts) unless released.
  if (fracture.breaker && c.load.source != LoadSource::none && c.load.venting != Venting::exponential &&
      !(c.load.flap_release_distance_m > 0) && outward.beyond_inner_radius > 0) {
    spdlog::warn(
        "{} particles moved outward farther than the tube's inner radius ({:.3g} mm), up to {:.3g} mm, "
        "still under the bore's pressure{}: after the cracks open the flaps are over-driven and the crack "
        "lengths are an upper bound (docs/validation.md, \"What shreds the flaps late\"); "
        "load.flap_release_distance lets go of wall thrown out of the bore{}",
        outward.beyond_inner_radius, 1e3 * c.tube.inner_radius_m, 1e3 * outward.max_m,
        c.load.venting == Venting::coupled ? " (load.venting = \"coupled\" lowers it as the gas escapes)"
                                           : " (load.venting = \"none\" never relieves it)",
        c.load.venting == Venting::coupled
            ? ""
            : ", and load.venting = \"coupled\" vents the gas through the cracks");
  }
  if (!failure.empty()) {
    spdlog::error("{}", failure);
    spdlog::error("the last good state was written as the last snapshot of particles.pvd");
    return kExitNumerical;
  }
  if (!stopped.empty()) {
    spdlog::warn("{}; continue with: detfrac run <case> --out {} --restart", stopped, opt.out_dir.string());
    return kExitOther;
  }
  return kExitOk;
}

int run_bench(std::int64_t nodes, int layers, int steps, int threads, std::ostream& os) {
  // Intact Chao tube; spacing from N ≈ 2π R̄ L layers / s².
  const double Rm = 0.01975 + 0.000445, L = 0.914;
  const double spacing = std::sqrt(2 * std::numbers::pi * Rm * L * layers / static_cast<double>(nodes));
  auto loaded = deck::load_text(
      "", "bench",
      {fmt::format("particles.spacing={}", spacing), fmt::format("particles.layers={}", layers),
       "notch.enabled=false", "initial.radial_velocity=\"1 m/s\"", "case.name=\"bench\""});
  const Case& c = loaded.value;
  PhaseTimers setup_timers, timers;
  Setup s = build_setup(c, setup_timers);
  const auto load = load::make_wall_pressure(c);
  solid::Solid sol(c, s.tube, s.neighbours, s.shapes, *load);
  // A fixed, safe step: the benchmark measures throughput, not the time-step estimate.
  sol.set_time_step(0.3 * s.tube.lattice.dr_m / 6132.0);
  for (int k = 0; k < steps; ++k) sol.step(timers);
  double step_s = 0;
  for (const auto& name : timers.names()) step_s += timers.seconds(name);
  const double rate = static_cast<double>(s.tube.size()) * steps / step_s;
  fmt::print(os, "bench: {} particles ({} x {} x {}), {} links, {} steps, {} threads\n", s.tube.size(),
             s.tube.lattice.n_theta, s.tube.lattice.n_z, layers, s.neighbours.links(), steps, threads);
  for (const auto& name : setup_timers.names())
    fmt::print(os, "  setup {:<22} {:9.3f} s\n", name, setup_timers.seconds(name));
  for (const auto& name : timers.names())
    fmt::print(os, "  step  {:<22} {:9.3f} s  {:5.1f} %\n", name, timers.seconds(name),
               100 * timers.seconds(name) / step_s);
  fmt::print(os, "node_steps_per_s={:.6g}\n", rate);
  return kExitOk;
}

}  // namespace detfrac::run

// pipeline.cpp — see pipeline.hpp.
#include "detfrac/run/pipeline.hpp"

#include <chrono>
#include <cmath>
#include <numbers>
#include <ostream>
#include <regex>

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "detfrac/core/errors.hpp"
#include "detfrac/core/version.hpp"
#include "detfrac/io/atomic_file.hpp"
#include "detfrac/io/csv.hpp"
#include "detfrac/io/vtu.hpp"
#include "detfrac/run/report.hpp"

namespace detfrac::run {
namespace {

double dilatational_speed(const Case& c) {
  const double E = c.material.youngs_modulus_Pa, nu = c.material.poisson_ratio, rho = c.material.density_kg_m3;
  return std::sqrt(E * (1 - nu) / (rho * (1 + nu) * (1 - 2 * nu)));
}

const char* probe_quantity_name(ProbeQuantity q) {
  switch (q) {
    case ProbeQuantity::hoop_strain: return "hoop_strain";
    case ProbeQuantity::axial_strain: return "axial_strain";
    case ProbeQuantity::radial_displacement: return "radial_displacement";
    case ProbeQuantity::pressure: return "pressure";
    case ProbeQuantity::temperature: return "temperature";
    case ProbeQuantity::plastic_strain: return "plastic_strain";
    case ProbeQuantity::effective_stress: return "effective_stress";
  }
  return "?";
}

}  // namespace

void require_supported(const Case& c) {
  auto missing = [](const std::string& key, const std::string& what) {
    throw InputError(fmt::format("{}: {} needs the solid solver (issue 3 onwards), which this build does not have yet; "
                                 "allowed now: the unloaded tube at rest",
                                 key, what));
  };
  if (c.load.source != LoadSource::none) missing("load.source", "a load other than \"none\"");
  if (c.initial.radial_velocity_m_s != 0.0) missing("initial.radial_velocity", "a non-zero initial velocity");
  if (c.boundary.downstream_velocity_m_s != 0.0) missing("boundary.downstream_velocity", "a prescribed end velocity");
  if (c.fracture.enabled) missing("fracture.enabled", "fracture");
  if (c.material.model != MaterialModel::elastic) missing("material.model", "the thermo-viscoplastic model");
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
        return geometry::segment_crosses_slot(c, cyl.r_m[i], cyl.theta_rad[i], cyl.z_m[i], cyl.r_m[j], cyl.theta_rad[j],
                                              cyl.z_m[j]);
      };
    s.neighbours = meshfree::find_neighbours(s.tube.position_m, s.cyl, s.support, blocked);
  }
  return s;
}

void print_derived(const Case& c, const Setup& s, std::ostream& os) {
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
  fmt::print(os, "lattice                {} around x {} along x {} layers ({} sites removed by the notch)\n", lat.n_theta,
             lat.n_z, lat.layers, t.removed);
  fmt::print(os, "spacing                circumferential {:.4g} mm (at mean radius), axial {:.4g} mm, radial {:.4g} mm\n",
             1e3 * c.tube.mean_radius_m() * lat.dtheta_rad, 1e3 * lat.dz_m, 1e3 * lat.dr_m);
  fmt::print(os, "wall volume            {:.9g} m^3 exact, notch {:.9g} m^3, particles {:.9g} m^3 (rel. diff {:.2e})\n",
             t.wall_volume_m3, t.notch_volume_m3, vsum, std::abs(vsum - vexact) / vexact);
  fmt::print(os, "inner surface          {} particles, area {:.9g} m^2 (exact {:.9g} m^2)\n", t.inner.size(), asum, aexact);
  fmt::print(os, "end sets               upstream {} particles, downstream {}\n", t.upstream_end.size(), t.downstream_end.size());
  fmt::print(os, "support semi-axes      radial {:.4g} mm, circumferential {:.4g} mm, axial {:.4g} mm\n",
             1e3 * s.support.a_r_m, 1e3 * s.support.a_theta_m, 1e3 * s.support.a_z_m);
  fmt::print(os, "links                  {} (neighbours per particle {} to {}, mean {:.1f}, self included)\n",
             s.neighbours.links(), s.neighbours.min_row(), s.neighbours.max_row(),
             t.size() ? static_cast<double>(s.neighbours.index.size()) / static_cast<double>(t.size()) : 0.0);
  fmt::print(os, "wave speed             dilatational c_d = {:.1f} m/s; layer transit dr/c_d = {:.3g} ns\n", cd,
             1e9 * lat.dr_m / cd);
  fmt::print(os, "mass                   {:.6g} kg\n", vsum * c.material.density_kg_m3);
}

int run_case(const Case& c, const std::string& resolved_toml, const RunOptions& opt) {
  namespace fs = std::filesystem;
  const auto wall_start = std::chrono::steady_clock::now();
  PhaseTimers timers;
  Setup s = build_setup(c, timers);
  const std::size_t n = s.tube.size();
  spdlog::info("{}: {} particles, {} links", c.meta.name, n, s.neighbours.links());

  // Only now, with a valid deck and a geometry, is anything written.
  fs::create_directories(opt.out_dir);
  io::write_text_file(opt.out_dir / "resolved.toml", resolved_toml);

  // The reference state: the tube at rest and unloaded (require_supported() refused anything else), which
  // is the exact state at every time until the solid solver lands.
  std::vector<double> points(3 * n), zeros3(3 * n, 0.0), zeros1(n, 0.0), zeros6(6 * n, 0.0), volume(n), layer(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) points[3 * i + k] = s.tube.position_m[i][k];
    volume[i] = s.tube.volume_m3[i];
    layer[i] = s.tube.layer[i];
  }
  {
    auto t = timers.scope("output");
    std::vector<io::PointField> fields;
    for (const auto& f : c.output.fields) {
      if (f == "displacement" || f == "velocity") fields.push_back({f, 3, zeros3});
      else if (f == "stress") fields.push_back({f, 6, zeros6});
      else if (f == "volume") fields.push_back({f, 1, volume});
      else if (f == "layer") fields.push_back({f, 1, layer});
      else if (f == "temperature") fields.push_back({f, 1, zeros1});  // no thermal model yet: temperature change
      else fields.push_back({f, 1, zeros1});
    }
    const std::string name = "particles_00000.vtu";
    io::write_vtu(opt.out_dir / name, points, fields, 0.0);
    io::PvdSeries pvd(opt.out_dir / "particles.pvd");
    pvd.add(0.0, name);

    io::CsvTable history({"time_s", "kinetic_J", "internal_J", "external_work_J", "energy_error"});
    history.add_row({0.0, 0.0, 0.0, 0.0, 0.0});
    history.write(opt.out_dir / "history.csv");

    std::vector<std::string> cols{"time_s"};
    std::vector<double> row{0.0};
    for (const auto& p : c.probes) {
      cols.push_back(p.name);
      // Reference state: every strain, displacement and stress is zero and no pressure acts.
      row.push_back(p.quantity == ProbeQuantity::temperature ? std::nan("") : 0.0);
    }
    io::CsvTable probes(cols);
    probes.add_row(row);
    probes.write(opt.out_dir / "probes.csv");
  }

  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  nlohmann::ordered_json j;
  j["version"] = version();
  j["git_hash"] = git_hash();
  j["case"] = c.meta.name;
  j["nodes"] = n;
  j["links"] = s.neighbours.links();
  j["steps"] = 0;
  j["dt_s"] = 0.0;
  j["t_end_s"] = 0.0;
  j["wall_s"] = wall_s;
  j["threads"] = opt.threads;
  j["node_steps_per_s"] = 0.0;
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
  j["probes"] = nlohmann::ordered_json::array();
  for (const auto& p : c.probes)
    j["probes"].push_back({{"name", p.name}, {"quantity", probe_quantity_name(p.quantity)}, {"z_m", p.z_m},
                           {"theta_rad", p.theta_rad}, {"r_m", p.r_m}});
  auto& tj = j["timers_s"];
  for (const auto& name : timers.names()) tj[name] = timers.seconds(name);
  io::write_text_file(opt.out_dir / "summary.json", j.dump(2) + "\n");

  {
    auto t = timers.scope("pictures");
    if (make_pictures(opt.out_dir)) spdlog::info("pictures: lattice_notch.png");
  }
  for (const auto& name : timers.names()) spdlog::info("  {:<12} {:8.3f} s", name, timers.seconds(name));
  spdlog::info("no time stepping: the solid solver has not landed (issue 3); wrote the reference state");
  spdlog::info("results in {}", fs::absolute(opt.out_dir).lexically_normal().string());
  return kExitOk;
}

}  // namespace detfrac::run

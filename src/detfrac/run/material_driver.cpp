// material_driver.cpp — see material_driver.hpp. Uniaxial stress: F = diag(λ_t, λ_t, λ), λ = exp(ε̇ t), with
// λ_t found each step by secant iterations on a copy of the state so that the lateral Cauchy stress vanishes.
#include "detfrac/run/material_driver.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <Eigen/LU>
#include <cmath>
#include <cstdlib>

#include "detfrac/core/errors.hpp"
#include "detfrac/io/atomic_file.hpp"
#include "detfrac/io/csv.hpp"
#include "detfrac/material/from_case.hpp"

namespace detfrac::run {

int run_material(const Case& c, const std::string& resolved_toml, const std::filesystem::path& out_dir) {
  const material::Viscoplastic law(material::viscoplastic_params(c));
  const double rate = c.path.strain_rate_1_s, t_end = c.path.end_strain / rate;
  const auto steps = c.path.steps;
  const double dt = t_end / static_cast<double>(steps);
  auto state = law.initial_state();
  Eigen::Matrix3d F_old = Eigen::Matrix3d::Identity(), P;
  double lat = 1.0, lat_prev = 1.0;  // lateral stretch (uniaxial stress)
  double last_stress = 0.0;
  io::CsvTable table({"time_s", "strain", "stress_Pa", "equivalent_plastic_strain", "temperature_K"});
  table.add_row({0.0, 0.0, 0.0, 0.0, state.T_K});
  auto deformation = [&](double t, double lateral) {
    Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
    if (c.path.mode == PathMode::simple_shear) {
      F(0, 1) = rate * t;
    } else {
      F(2, 2) = std::exp(rate * t);
      if (c.path.mode == PathMode::uniaxial_stress) F(0, 0) = F(1, 1) = lateral;
    }
    return F;
  };
  auto lateral_stress = [&](double t, double lateral) {
    auto trial = state;
    Eigen::Matrix3d Pt;
    const Eigen::Matrix3d F = deformation(t, lateral);
    if (law.update(F_old, F, dt, trial, Pt) != material::Viscoplastic::Status::ok) return std::nan("");
    return (Pt * F.transpose())(0, 0) / F.determinant();
  };
  for (std::int64_t k = 1; k <= steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    if (c.path.mode == PathMode::uniaxial_stress) {
      // Secant on σ_xx(λ_t) = 0 from the extrapolated guess; converges in a few iterations (the response is
      // smooth in λ_t over one step).
      double a = 2 * lat - lat_prev, b = a * (1 + 1e-7);
      double fa = lateral_stress(t, a), fb = lateral_stress(t, b);
      for (int it = 0; it < 30 && std::abs(fb) > 1e-9 * c.material.yield_stress_Pa && fb != fa; ++it) {
        const double next = b - fb * (b - a) / (fb - fa);
        a = b;
        fa = fb;
        b = next;
        fb = lateral_stress(t, b);
      }
      lat_prev = lat;
      lat = b;
    }
    const Eigen::Matrix3d F = deformation(t, lat);
    if (law.update(F_old, F, dt, state, P) != material::Viscoplastic::Status::ok)
      throw NumericalError(fmt::format(
          "material point: non-finite update at t = {:.6g} s, step {} (strain {:.4g})", t, k, rate * t));
    F_old = F;
    const Eigen::Matrix3d sigma = P * F.transpose() / F.determinant();
    const bool shear = c.path.mode == PathMode::simple_shear;
    last_stress = shear ? sigma(0, 1) : sigma(2, 2);
    table.add_row({t, rate * t, last_stress, state.eqps, state.T_K});
  }
  std::filesystem::create_directories(out_dir);
  io::write_text_file(out_dir / "resolved.toml", resolved_toml);
  table.write(out_dir / "material.csv");
  const std::string script = std::string(DETFRAC_SOURCE_DIR) + "/scripts/plots/material.py";
  if (std::filesystem::exists("/usr/bin/python3") && std::filesystem::exists(script)) {
    const std::string cmd =
        fmt::format("/usr/bin/python3 '{}' '{}' >/dev/null 2>&1", script, out_dir.string());
    if (std::system(cmd.c_str()) != 0) spdlog::warn("material.png not made (python3-matplotlib missing?)");
  }
  spdlog::info(
      "material point: {} steps to strain {:.3g}; final stress {:.4g} MPa, plastic strain {:.4g}, T {:.2f} K",
      steps, c.path.end_strain, 1e-6 * last_stress, state.eqps, state.T_K);
  spdlog::info("results in {}", std::filesystem::absolute(out_dir).lexically_normal().string());
  return kExitOk;
}

}  // namespace detfrac::run

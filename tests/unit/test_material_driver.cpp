// test_material_driver.cpp — `detfrac material` along uniaxial stress at 1e3 1/s: the last row of
// material.csv must sit on the steady rate branch σ = g(ε̄, T)(ε̄̇/ε̇0)^(1/m) with
// g = σ0(1 + ε̄/ε0)^N {1 − δ[exp((T − T0)/κ) − 1]} (methods.md §1.2, evaluated here), and the
// temperature rise must equal χ∫σ dε̄/(ρ c_p) integrated from the table itself.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "detfrac/core/deck.hpp"
#include "detfrac/run/material_driver.hpp"

using namespace detfrac;

TEST(MaterialDriver, UniaxialStressReachesTheRateBranchAndHeatsAdiabatically) {
  const auto loaded =
      deck::load_text("", "t.toml",
                      {"material.model=\"thermo_viscoplastic\"", "path.mode=\"uniaxial_stress\"",
                       "path.strain_rate=\"1e3 1/s\"", "path.end_strain=0.2", "path.steps=4000"});
  const auto dir = std::filesystem::temp_directory_path() / "detfrac_material_test";
  ASSERT_EQ(run::run_material(loaded.value, loaded.resolved_toml, dir), 0);
  std::ifstream in(dir / "material.csv");
  std::string line;
  std::getline(in, line);
  std::vector<std::array<double, 5>> rows;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::array<double, 5> r{};
    char comma;
    ss >> r[0] >> comma >> r[1] >> comma >> r[2] >> comma >> r[3] >> comma >> r[4];
    rows.push_back(r);
  }
  ASSERT_GT(rows.size(), 100u);
  const auto& last = rows.back();
  const double s0 = 275e6, e0 = 0.001, N = 0.07, m = 100, rate0 = 1e-3, delta = 0.21, kappa = 297, T0 = 295;
  const double eps = last[3], T = last[4];
  // ε̄̇ from the last two rows (steady flow: close to the applied rate).
  const auto& prev = rows[rows.size() - 2];
  const double eps_rate = (last[3] - prev[3]) / (last[0] - prev[0]);
  const double g = s0 * std::pow(1 + eps / e0, N) * (1 - delta * (std::exp((T - T0) / kappa) - 1));
  EXPECT_NEAR(last[2] / (g * std::pow(eps_rate / rate0, 1 / m)), 1.0, 0.01);
  double work = 0;
  for (std::size_t k = 1; k < rows.size(); ++k)
    work += 0.5 * (rows[k][2] + rows[k - 1][2]) * (rows[k][3] - rows[k - 1][3]);
  EXPECT_NEAR((T - T0) / (0.9 * work / (2719.0 * 896.0)), 1.0, 0.01);
  std::filesystem::remove_all(dir);
}

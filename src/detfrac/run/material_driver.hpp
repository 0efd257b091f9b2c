// material_driver.hpp — `detfrac material CASE --out DIR`: one thermo-viscoplastic material point driven
// along the deck's [path] (uniaxial stress, uniaxial strain or simple shear at a constant rate), for
// calibrating parameters. Writes material.csv (time_s, strain, stress_Pa, equivalent_plastic_strain,
// temperature_K) and material.png.
#pragma once
#include <filesystem>
#include <string>

#include "detfrac/core/case.hpp"

namespace detfrac::run {
int run_material(const Case& c, const std::string& resolved_toml, const std::filesystem::path& out_dir);
}  // namespace detfrac::run

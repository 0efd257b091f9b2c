// report.hpp — pictures of a finished run, drawn from its output files by scripts/plots/report.py
// with Debian's matplotlib (/usr/bin/python3). Missing tools give a warning, never a failed run.
#pragma once
#include <filesystem>

namespace detfrac::run {
// Returns true when the pictures were made.
bool make_pictures(const std::filesystem::path& out_dir);
// The gas run's pictures (scripts/plots/gas.py): notch pressure history with the CJ–Taylor curve, x–t.
bool make_gas_pictures(const std::filesystem::path& out_dir);
}  // namespace detfrac::run

// report.cpp — see report.hpp.
#include "detfrac/run/report.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cstdlib>

namespace detfrac::run {

bool make_pictures(const std::filesystem::path& out_dir) {
  namespace fs = std::filesystem;
  const fs::path python = "/usr/bin/python3";
  const fs::path script = fs::path(DETFRAC_SOURCE_DIR) / "scripts/plots/report.py";
  if (!fs::exists(python) || !fs::exists(script)) {
    spdlog::warn("pictures skipped: {} or {} not found", python.string(), script.string());
    return false;
  }
  const std::string cmd = fmt::format("'{}' '{}' '{}' >'{}' 2>&1", python.string(), script.string(),
                                      out_dir.string(), (out_dir / "report.log").string());
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    spdlog::warn(
        "pictures failed (exit {}); see {} (is python3-matplotlib installed? scripts/install_deps.sh)", rc,
        (out_dir / "report.log").string());
    return false;
  }
  return true;
}

}  // namespace detfrac::run

// report.cpp — see report.hpp.
#include "detfrac/run/report.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <string>

namespace detfrac::run {

namespace {

bool run_script(const char* script_name, const std::filesystem::path& out_dir, const char* log_name) {
  namespace fs = std::filesystem;
  // Parameter studies run many cases and draw only the ones they keep (detfrac report OUT, or report.py).
  if (const char* off = std::getenv("DETFRAC_NO_PICTURES"); off && *off && std::string(off) != "0") {
    spdlog::info("pictures skipped (DETFRAC_NO_PICTURES is set)");
    return false;
  }
  const fs::path python = "/usr/bin/python3";
  const fs::path script = fs::path(DETFRAC_SOURCE_DIR) / "scripts/plots" / script_name;
  if (!fs::exists(python) || !fs::exists(script)) {
    spdlog::warn("pictures skipped: {} or {} not found", python.string(), script.string());
    return false;
  }
  const std::string cmd = fmt::format("'{}' '{}' '{}' >'{}' 2>&1", python.string(), script.string(),
                                      out_dir.string(), (out_dir / log_name).string());
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    spdlog::warn(
        "pictures failed (exit {}); see {} (is python3-matplotlib installed? scripts/install_deps.sh)", rc,
        (out_dir / log_name).string());
    return false;
  }
  return true;
}

}  // namespace

bool make_pictures(const std::filesystem::path& out_dir) {
  return run_script("report.py", out_dir, "report.log");
}

bool make_gas_pictures(const std::filesystem::path& out_dir) {
  return run_script("gas.py", out_dir, "gas_report.log");
}

}  // namespace detfrac::run

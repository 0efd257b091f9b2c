// log.cpp — console logger set-up (see log.hpp).
#include "detfrac/core/log.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

namespace detfrac::log {
void init(bool verbose) {
  auto logger = spdlog::stderr_color_mt("detfrac");
  logger->set_pattern("[%H:%M:%S] %^%l%$ %v");
  logger->set_level(verbose ? spdlog::level::debug : spdlog::level::info);
  spdlog::set_default_logger(logger);
}
}  // namespace detfrac::log

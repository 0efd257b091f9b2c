// log.hpp — logging through spdlog: one console logger on stderr, so stdout stays for results
// (the resolved deck of `check`, the figure of merit of `bench`).
#pragma once
#include <spdlog/spdlog.h>

namespace detfrac::log {
void init(bool verbose = false);
}  // namespace detfrac::log

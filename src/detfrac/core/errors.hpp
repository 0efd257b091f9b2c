// errors.hpp — the error kinds that map to detfrac's exit codes (DESIGN.md, "Contracts"):
//   InputError     -> exit 2 (bad deck, bad command line; nothing written)
//   NumericalError -> exit 3 (blow-up; last good state kept, message says where and when)
//   anything else  -> exit 1
#pragma once
#include <stdexcept>
#include <string>

namespace detfrac {

enum ExitCode : int { kExitOk = 0, kExitOther = 1, kExitInput = 2, kExitNumerical = 3 };

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace detfrac

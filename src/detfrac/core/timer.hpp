// timer.hpp — per-phase wall-clock timers (DESIGN.md "Performance principles": every run prints them).
#pragma once
#include <chrono>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace detfrac {

class PhaseTimers {
 public:
  class Scope {
   public:
    // The name must outlive the scope (a string literal): no allocation inside the time loop.
    Scope(PhaseTimers& t, const char* name) : t_(t), name_(name), start_(clock::now()) {}
    ~Scope() { t_.add(name_, std::chrono::duration<double>(clock::now() - start_).count()); }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    PhaseTimers& t_;
    const char* name_;
    std::chrono::steady_clock::time_point start_;
  };
  using clock = std::chrono::steady_clock;

  Scope scope(const char* name) { return Scope(*this, name); }
  void add(std::string_view name, double seconds) {
    auto it = seconds_.find(name);
    if (it == seconds_.end()) {
      order_.emplace_back(name);
      seconds_.emplace(std::string(name), seconds);
    } else {
      it->second += seconds;
    }
  }
  const std::vector<std::string>& names() const { return order_; }
  double seconds(std::string_view name) const {
    auto it = seconds_.find(name);
    return it == seconds_.end() ? 0.0 : it->second;
  }
  double total() const {
    double s = 0;
    for (const auto& [k, v] : seconds_) s += v;
    return s;
  }

 private:
  std::vector<std::string> order_;
  std::map<std::string, double, std::less<>> seconds_;  // heterogeneous lookup: no temporary strings
};

}  // namespace detfrac

// timer.hpp — per-phase wall-clock timers (DESIGN.md "Performance principles": every run prints them).
#pragma once
#include <chrono>
#include <map>
#include <string>
#include <vector>

namespace detfrac {

class PhaseTimers {
 public:
  class Scope {
   public:
    Scope(PhaseTimers& t, std::string name) : t_(t), name_(std::move(name)), start_(clock::now()) {}
    ~Scope() { t_.add(name_, std::chrono::duration<double>(clock::now() - start_).count()); }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    PhaseTimers& t_;
    std::string name_;
    std::chrono::steady_clock::time_point start_;
  };
  using clock = std::chrono::steady_clock;

  Scope scope(std::string name) { return Scope(*this, std::move(name)); }
  void add(const std::string& name, double seconds) {
    auto it = seconds_.find(name);
    if (it == seconds_.end()) {
      order_.push_back(name);
      seconds_[name] = seconds;
    } else {
      it->second += seconds;
    }
  }
  const std::vector<std::string>& names() const { return order_; }
  double seconds(const std::string& name) const {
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
  std::map<std::string, double> seconds_;
};

}  // namespace detfrac

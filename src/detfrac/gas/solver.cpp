// solver.cpp — the parts of Solver shared by both schemes, and the factory.
#include "detfrac/gas/solver.hpp"

#include <algorithm>
#include <cmath>

#include "detfrac/gas/finite_volume.hpp"
#include "detfrac/gas/particles.hpp"

namespace detfrac::gas {

double Solver::pressure_at(double xq) const {
  const std::size_t n = size();
  if (xq <= x(0)) return w(0).p;
  if (xq >= x(n - 1)) return w(n - 1).p;
  std::size_t lo = 0, hi = n - 1;  // x(lo) ≤ xq < x(hi)
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    (x(mid) <= xq ? lo : hi) = mid;
  }
  const double f = (xq - x(lo)) / (x(hi) - x(lo));
  return (1 - f) * w(lo).p + f * w(hi).p;
}

double Solver::front_position(double pth) const {
  const std::size_t n = size();
  for (std::size_t k = n; k-- > 0;) {
    if (w(k).p >= pth) {
      if (k + 1 == n) return x(k);
      const double pa = w(k).p, pb = w(k + 1).p;
      return x(k) + (x(k + 1) - x(k)) * (pa - pth) / (pa - pb);
    }
  }
  return x(0);
}

double Vent::area_m2(double lo, double hi) const {
  if (area_m2_per_m.empty() || !(hi > lo)) return 0.0;
  const auto n = static_cast<long>(area_m2_per_m.size());
  const long k0 = std::max(0L, static_cast<long>(std::floor((lo - x0_m) / dx_m)));
  const long k1 = std::min(n - 1, static_cast<long>(std::floor((hi - x0_m) / dx_m)));
  double a = 0;
  for (long k = k0; k <= k1; ++k) {
    const double b_lo = x0_m + static_cast<double>(k) * dx_m, b_hi = b_lo + dx_m;
    const double overlap = std::min(hi, b_hi) - std::max(lo, b_lo);
    if (overlap > 0) a += overlap * area_m2_per_m[static_cast<std::size_t>(k)];
  }
  return a;
}

void Solver::save_common(StateArchive& a, const std::string& prefix) const {
  a.put(prefix + ".scalars", std::vector<double>{t_, vented_kg_m2_});
  a.put_int(prefix + ".steps", steps_);
}

void Solver::restore_common(const StateArchive& a, const std::string& prefix) {
  const auto& v = a.get<double>(prefix + ".scalars", 1, 2);
  t_ = v[0];
  vented_kg_m2_ = v[1];
  steps_ = static_cast<long>(a.get_int(prefix + ".steps"));
}

std::unique_ptr<Solver> make_solver(Scheme scheme, const Problem& problem) {
  if (scheme == Scheme::finite_volume) return std::make_unique<FiniteVolume>(problem);
  return std::make_unique<Particles>(problem);
}

}  // namespace detfrac::gas

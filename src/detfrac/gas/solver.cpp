// solver.cpp — the parts of Solver shared by both schemes, and the factory.
#include "detfrac/gas/solver.hpp"

#include <algorithm>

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

std::unique_ptr<Solver> make_solver(Scheme scheme, const Problem& problem) {
  if (scheme == Scheme::finite_volume) return std::make_unique<FiniteVolume>(problem);
  return std::make_unique<Particles>(problem);
}

}  // namespace detfrac::gas

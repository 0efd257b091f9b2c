// angles.hpp — the signed difference of two angles reduced to (−π, π], used wherever a circumferential
// distance on the tube is measured (lattice, supports, slot tests).
#pragma once
#include <cmath>
#include <numbers>

namespace detfrac {

inline double angle_difference(double a_rad, double b_rad) {
  constexpr double pi = std::numbers::pi;
  double d = std::fmod(a_rad - b_rad, 2 * pi);
  if (d <= -pi) d += 2 * pi;
  if (d > pi) d -= 2 * pi;
  return d;
}

}  // namespace detfrac

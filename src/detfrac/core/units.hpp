// units.hpp — physical quantities in the case deck: "19.75 mm", "275 MPa", "J/(kg K)".
// Parses a number followed by a unit expression (products, quotients, powers, parentheses, SI
// prefixes) into an SI value and a dimension vector, so a length key rejects "3 MPa" with a clear
// message. Angles carry their own dimension so "30 deg" cannot be given where a length is expected;
// temperatures are absolute (K) only, because an offset unit (degC) cannot be multiplied through.
#pragma once
#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace detfrac::units {

// Exponents of (length, mass, time, temperature, angle).
struct Dimension {
  std::array<int, 5> exponent{0, 0, 0, 0, 0};
  friend bool operator==(const Dimension&, const Dimension&) = default;
};

Dimension dimensionless();
Dimension length();
Dimension mass();
Dimension time();
Dimension temperature();
Dimension angle();
Dimension pressure();              // Pa
Dimension density();               // kg/m^3
Dimension speed();                 // m/s
Dimension rate();                  // 1/s
Dimension specific_heat();         // J/(kg K)
Dimension specific_energy();       // J/kg
Dimension inverse_temperature();   // 1/K
Dimension energy_per_area();       // J/m^2 (fracture energy)
Dimension rotational_stiffness();  // N m/rad (moment per angle of turn)

Dimension operator*(const Dimension& a, const Dimension& b);
Dimension power(const Dimension& a, int n);

struct Quantity {
  double value_si = 0.0;
  Dimension dim;
};

// Factor to SI and dimension of a unit expression such as "mm", "kg/m^3", "J/(kg K)", "1/s".
// Throws std::invalid_argument with a message naming the offending token.
Quantity parse_unit(std::string_view expression);

// "19.75 mm" -> 0.01975 m. A bare number ("0.01975") comes back dimensionless; the deck refuses it for a
// key with a dimension (a string carries a unit, so one without is a unit left out).
// Throws std::invalid_argument when the text is not a number with a unit.
Quantity parse_quantity(std::string_view text);

// Human-readable name of a dimension ("length", "pressure", ... or "m^-1 s^2" when unnamed).
std::string describe(const Dimension& d);
// The SI unit string of a dimension ("m", "Pa", "kg/m^3", "J/(kg K)", "1/s", "rad").
std::string si_unit(const Dimension& d);

}  // namespace detfrac::units

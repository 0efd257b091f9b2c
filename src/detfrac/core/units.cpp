// units.cpp — unit-expression parser for deck quantities (see units.hpp).
#include "detfrac/core/units.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>
#include <vector>

namespace detfrac::units {
namespace {

Dimension make(int L, int M, int T, int K, int A) {
  return Dimension{{L, M, T, K, A}};
}

struct UnitDef {
  std::string_view name;
  double factor;
  Dimension dim;
};

const std::vector<UnitDef>& base_units() {
  static const std::vector<UnitDef> table = {
      {"m", 1.0, make(1, 0, 0, 0, 0)},          {"g", 1e-3, make(0, 1, 0, 0, 0)},
      {"s", 1.0, make(0, 0, 1, 0, 0)},          {"K", 1.0, make(0, 0, 0, 1, 0)},
      {"rad", 1.0, make(0, 0, 0, 0, 1)},        {"deg", std::numbers::pi / 180.0, make(0, 0, 0, 0, 1)},
      {"Pa", 1.0, make(-1, 1, -2, 0, 0)},       {"N", 1.0, make(1, 1, -2, 0, 0)},
      {"J", 1.0, make(2, 1, -2, 0, 0)},         {"W", 1.0, make(2, 1, -3, 0, 0)},
      {"Hz", 1.0, make(0, 0, -1, 0, 0)},        {"in", 0.0254, make(1, 0, 0, 0, 0)},
      {"ft", 0.3048, make(1, 0, 0, 0, 0)},      {"bar", 1e5, make(-1, 1, -2, 0, 0)},
      {"atm", 101325.0, make(-1, 1, -2, 0, 0)}, {"psi", 6894.757293168361, make(-1, 1, -2, 0, 0)},
      {"min", 60.0, make(0, 0, 1, 0, 0)},
  };
  return table;
}

struct Prefix {
  std::string_view symbol;
  double factor;
};

const std::vector<Prefix>& prefixes() {
  static const std::vector<Prefix> table = {
      {"T", 1e12}, {"G", 1e9},   {"M", 1e6},  {"k", 1e3},
      {"c", 1e-2}, {"m", 1e-3},  {"u", 1e-6}, {"\xC2\xB5", 1e-6} /* µ */,
      {"n", 1e-9}, {"p", 1e-12},
  };
  return table;
}

std::optional<Quantity> lookup(std::string_view name) {
  for (const auto& u : base_units())
    if (u.name == name) return Quantity{u.factor, u.dim};
  for (const auto& p : prefixes()) {
    if (name.size() > p.symbol.size() && name.substr(0, p.symbol.size()) == p.symbol) {
      const auto rest = name.substr(p.symbol.size());
      for (const auto& u : base_units())
        // Prefixed inch/foot/atm/psi/min are not units anyone writes; refusing them avoids surprises.
        if (u.name == rest && rest != "in" && rest != "ft" && rest != "atm" && rest != "psi" &&
            rest != "min" && rest != "deg")
          return Quantity{p.factor * u.factor, u.dim};
    }
  }
  return std::nullopt;
}

class Parser {
 public:
  explicit Parser(std::string_view text) : s_(text) {}

  Quantity parse() {
    Quantity q = expr();
    skip_ws();
    if (pos_ != s_.size()) fail("unexpected '" + std::string(s_.substr(pos_, 1)) + "'");
    return q;
  }

 private:
  std::string_view s_;
  std::size_t pos_ = 0;

  [[noreturn]] void fail(const std::string& what) const {
    throw std::invalid_argument("unit '" + std::string(s_) + "': " + what);
  }
  void skip_ws() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  bool at_factor_start() const {
    if (pos_ >= s_.size()) return false;
    const unsigned char c = static_cast<unsigned char>(s_[pos_]);
    return std::isalpha(c) || c == '(' || c == '1' || c >= 0x80;
  }

  Quantity expr() {
    Quantity q = factor();
    for (;;) {
      skip_ws();
      if (pos_ >= s_.size() || s_[pos_] == ')') return q;
      bool divide = false;
      if (s_[pos_] == '*' || s_[pos_] == '.') {
        ++pos_;
      } else if (s_[pos_] == '/') {
        divide = true;
        ++pos_;
      } else if (!at_factor_start()) {
        fail("unexpected '" + std::string(s_.substr(pos_, 1)) + "'");
      }
      skip_ws();
      Quantity f = factor();
      if (divide) {
        q.value_si /= f.value_si;
        q.dim = q.dim * power(f.dim, -1);
      } else {
        q.value_si *= f.value_si;
        q.dim = q.dim * f.dim;
      }
    }
  }

  Quantity factor() {
    Quantity a = atom();
    skip_ws();
    if (pos_ < s_.size() && s_[pos_] == '^') {
      ++pos_;
      skip_ws();
      int sign = 1;
      if (pos_ < s_.size() && (s_[pos_] == '-' || s_[pos_] == '+')) {
        sign = s_[pos_] == '-' ? -1 : 1;
        ++pos_;
      }
      int n = 0;
      auto [ptr, ec] = std::from_chars(s_.data() + pos_, s_.data() + s_.size(), n);
      if (ec != std::errc() || n == 0) fail("exponent after '^' must be a non-zero integer");
      pos_ = static_cast<std::size_t>(ptr - s_.data());
      n *= sign;
      a.value_si = std::pow(a.value_si, n);
      a.dim = power(a.dim, n);
    }
    return a;
  }

  Quantity atom() {
    skip_ws();
    if (pos_ >= s_.size()) fail("missing unit");
    if (s_[pos_] == '(') {
      ++pos_;
      Quantity q = expr();
      skip_ws();
      if (pos_ >= s_.size() || s_[pos_] != ')') fail("missing ')'");
      ++pos_;
      return q;
    }
    if (s_[pos_] == '1') {
      ++pos_;
      return Quantity{1.0, dimensionless()};
    }
    const std::size_t start = pos_;
    while (pos_ < s_.size() && (std::isalpha(static_cast<unsigned char>(s_[pos_])) ||
                                static_cast<unsigned char>(s_[pos_]) >= 0x80))
      ++pos_;
    const auto name = s_.substr(start, pos_ - start);
    if (name.empty()) fail("unexpected '" + std::string(s_.substr(pos_, 1)) + "'");
    auto q = lookup(name);
    if (!q) {
      if (name == "C" || name == "degC" || name == "F" || name == "degF")
        fail("temperatures are absolute: use K (e.g. \"295 K\")");
      fail("unknown unit '" + std::string(name) +
           "' (known: m, g, s, K, rad, deg, Pa, N, J, W, Hz, in, ft, bar, atm, psi, min with prefixes "
           "T G M k c m u n p)");
    }
    return *q;
  }
};

}  // namespace

Dimension dimensionless() {
  return make(0, 0, 0, 0, 0);
}
Dimension length() {
  return make(1, 0, 0, 0, 0);
}
Dimension mass() {
  return make(0, 1, 0, 0, 0);
}
Dimension time() {
  return make(0, 0, 1, 0, 0);
}
Dimension temperature() {
  return make(0, 0, 0, 1, 0);
}
Dimension angle() {
  return make(0, 0, 0, 0, 1);
}
Dimension pressure() {
  return make(-1, 1, -2, 0, 0);
}
Dimension density() {
  return make(-3, 1, 0, 0, 0);
}
Dimension speed() {
  return make(1, 0, -1, 0, 0);
}
Dimension rate() {
  return make(0, 0, -1, 0, 0);
}
Dimension specific_heat() {
  return make(2, 0, -2, -1, 0);
}
Dimension specific_energy() {
  return make(2, 0, -2, 0, 0);
}
Dimension inverse_temperature() {
  return make(0, 0, 0, -1, 0);
}

Dimension energy_per_area() {
  return make(0, 1, -2, 0, 0);
}

Dimension rotational_stiffness() {
  return make(2, 1, -2, 0, -1);
}

Dimension operator*(const Dimension& a, const Dimension& b) {
  Dimension r;
  for (std::size_t i = 0; i < r.exponent.size(); ++i) r.exponent[i] = a.exponent[i] + b.exponent[i];
  return r;
}

Dimension power(const Dimension& a, int n) {
  Dimension r;
  for (std::size_t i = 0; i < r.exponent.size(); ++i) r.exponent[i] = a.exponent[i] * n;
  return r;
}

Quantity parse_unit(std::string_view expression) {
  return Parser(expression).parse();
}

Quantity parse_quantity(std::string_view text) {
  std::size_t b = 0;
  while (b < text.size() && std::isspace(static_cast<unsigned char>(text[b]))) ++b;
  text.remove_prefix(b);
  if (text.empty()) throw std::invalid_argument("empty quantity");
  double value = 0.0;
  // from_chars does not accept a leading '+'.
  std::size_t skip = text[0] == '+' ? 1 : 0;
  auto [ptr, ec] = std::from_chars(text.data() + skip, text.data() + text.size(), value);
  if (ec != std::errc())
    throw std::invalid_argument("'" + std::string(text) + "' does not start with a number");
  std::string_view rest(ptr, static_cast<std::size_t>(text.data() + text.size() - ptr));
  while (!rest.empty() && std::isspace(static_cast<unsigned char>(rest.front()))) rest.remove_prefix(1);
  while (!rest.empty() && std::isspace(static_cast<unsigned char>(rest.back()))) rest.remove_suffix(1);
  if (!std::isfinite(value)) throw std::invalid_argument("'" + std::string(text) + "' is not finite");
  if (rest.empty()) return Quantity{value, dimensionless()};
  Quantity u = parse_unit(rest);
  return Quantity{value * u.value_si, u.dim};
}

std::string describe(const Dimension& d) {
  static const std::vector<std::pair<Dimension, const char*>> named = {
      {dimensionless(), "dimensionless number"},
      {length(), "length"},
      {mass(), "mass"},
      {time(), "time"},
      {temperature(), "temperature"},
      {angle(), "angle"},
      {pressure(), "pressure"},
      {density(), "density"},
      {speed(), "speed"},
      {rate(), "rate (1/time)"},
      {specific_heat(), "specific heat"},
      {specific_energy(), "specific energy"},
      {inverse_temperature(), "inverse temperature"},
      {energy_per_area(), "energy per area"},
      {rotational_stiffness(), "rotational stiffness"},
  };
  for (const auto& [dim, name] : named)
    if (dim == d) return name;
  return si_unit(d);
}

std::string si_unit(const Dimension& d) {
  static const std::vector<std::pair<Dimension, const char*>> named = {
      {dimensionless(), "1"},
      {length(), "m"},
      {mass(), "kg"},
      {time(), "s"},
      {temperature(), "K"},
      {angle(), "rad"},
      {pressure(), "Pa"},
      {density(), "kg/m^3"},
      {speed(), "m/s"},
      {rate(), "1/s"},
      {specific_heat(), "J/(kg K)"},
      {specific_energy(), "J/kg"},
      {inverse_temperature(), "1/K"},
      {energy_per_area(), "J/m^2"},
      {rotational_stiffness(), "N m/rad"},
  };
  for (const auto& [dim, name] : named)
    if (dim == d) return name;
  static const char* base[] = {"m", "kg", "s", "K", "rad"};
  std::string out;
  for (std::size_t i = 0; i < d.exponent.size(); ++i) {
    if (d.exponent[i] == 0) continue;
    if (!out.empty()) out += ' ';
    out += base[i];
    if (d.exponent[i] != 1) {
      out += '^';
      out += std::to_string(d.exponent[i]);
    }
  }
  return out;
}

}  // namespace detfrac::units

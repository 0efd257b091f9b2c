// test_units.cpp — unit parsing and conversion against exact SI definitions (BIPM SI brochure;
// 1 in = 25.4 mm exactly, NIST SP 811).
#include <gtest/gtest.h>

#include <numbers>
#include <stdexcept>

#include "detfrac/core/units.hpp"

using namespace detfrac::units;

namespace {
void expect_q(const char* text, double si, Dimension dim) {
  Quantity q = parse_quantity(text);
  EXPECT_NEAR(q.value_si, si, 1e-12 * std::abs(si)) << text;
  EXPECT_TRUE(q.dim == dim) << text << " has dimension " << describe(q.dim);
}
}  // namespace

TEST(Units, LengthsAndInches) {
  expect_q("19.75 mm", 0.01975, length());
  expect_q("2 in", 0.0508, length());
  expect_q("1.52 m", 1.52, length());
  expect_q("0.3mm", 3e-4, length());
  expect_q("5 cm", 0.05, length());
}

TEST(Units, Pressures) {
  expect_q("100 kPa", 1e5, pressure());
  expect_q("3.378 MPa", 3.378e6, pressure());
  expect_q("69 GPa", 69e9, pressure());
  expect_q("1 bar", 1e5, pressure());
  expect_q("2 N/m^2", 2.0, pressure());
}

TEST(Units, TimesAnglesTemperatures) {
  expect_q("1 us", 1e-6, time());
  expect_q("0.4 ms", 4e-4, time());
  expect_q("10 ns", 1e-8, time());
  expect_q("180 deg", std::numbers::pi, angle());
  expect_q("0.5 rad", 0.5, angle());
  expect_q("295 K", 295.0, temperature());
}

TEST(Units, CompoundUnits) {
  expect_q("2719 kg/m^3", 2719.0, density());
  expect_q("1e-3 1/s", 1e-3, rate());
  expect_q("896 J/(kg K)", 896.0, specific_heat());
  expect_q("896 J/kg/K", 896.0, specific_heat());
  expect_q("896 J kg^-1 K^-1", 896.0, specific_heat());
  expect_q("2374 m/s", 2374.0, speed());
  expect_q("7.17 MJ/kg", 7.17e6, specific_energy());
  expect_q("2.2e-5 1/K", 2.2e-5, inverse_temperature());
  expect_q("1 g/cm^3", 1000.0, density());
}

TEST(Units, BareNumberIsDimensionless) {
  expect_q("0.33", 0.33, dimensionless());
}

TEST(Units, Errors) {
  EXPECT_THROW(parse_quantity("mm"), std::invalid_argument);
  EXPECT_THROW(parse_quantity("3 furlongs"), std::invalid_argument);
  EXPECT_THROW(parse_quantity("20 degC"), std::invalid_argument);
  EXPECT_THROW(parse_quantity("3 kg/(m"), std::invalid_argument);
  EXPECT_THROW(parse_quantity(""), std::invalid_argument);
  try {
    parse_quantity("3 furlongs");
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("furlongs"), std::string::npos);
  }
}

TEST(Units, SiUnitNames) {
  EXPECT_EQ(si_unit(pressure()), "Pa");
  EXPECT_EQ(si_unit(specific_heat()), "J/(kg K)");
  EXPECT_EQ(describe(length()), "length");
}

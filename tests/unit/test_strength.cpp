// test_strength.cpp — the randomised fracture threshold (fracture/strength.hpp; methods.md §5 (iii)):
// SplitMix64 against the reference implementation's published outputs, and the factors against the
// moments and the histogram of the uniform distribution on [1 − s, 1 + s].
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "detfrac/fracture/strength.hpp"

using namespace detfrac::fracture;

TEST(Strength, SplitMix64MatchesTheReferenceSequence) {
  // Vigna's splitmix64.c seeded with 0: its n-th output is the finaliser of n × 0x9E3779B97F4A7C15, which is
  // splitmix64((n − 1) × 0x9E3779B97F4A7C15) here.
  EXPECT_EQ(splitmix64(0), 0xE220A8397B1DCDAFull);
  EXPECT_EQ(splitmix64(0x9E3779B97F4A7C15ull), 0x6E789E6AA1B965F4ull);
  EXPECT_EQ(splitmix64(2 * 0x9E3779B97F4A7C15ull), 0x06C45D188009454Full);
}

TEST(Strength, NoScatterIsExactlyOne) {
  for (std::uint64_t k = 0; k < 1000; ++k) EXPECT_EQ(strength_factor(7, k, 0.0), 1.0);
}

TEST(Strength, FactorsAreUniformOnTheirInterval) {
  // N consecutive keys (wall columns are numbered consecutively): mean 1, variance s²/3, every factor in
  // [1 − s, 1 + s), a flat histogram, and no correlation between neighbouring keys. The sequence is fixed,
  // so these are deterministic; the limits are five standard errors of a truly uniform sample (the mean's
  // s/√(3N), the variance's s²·√(4/(45N)), the lag-one correlation's 1/√N) and the chi-square quantile
  // 1 − 1e-5 of 63 degrees of freedom (≈ 123, Wilson–Hilferty).
  constexpr double s = 0.2;
  constexpr int N = 1 << 17, bins = 64;
  std::vector<double> f(N);
  std::vector<int> hist(bins, 0);
  double mean = 0;
  for (int k = 0; k < N; ++k) {
    f[k] = strength_factor(42, static_cast<std::uint64_t>(k), s);
    ASSERT_GE(f[k], 1 - s);
    ASSERT_LT(f[k], 1 + s);
    mean += f[k] / N;
    ++hist[static_cast<int>((f[k] - (1 - s)) / (2 * s) * bins)];
  }
  double var = 0, lag = 0;
  for (int k = 0; k < N; ++k) var += (f[k] - mean) * (f[k] - mean) / N;
  for (int k = 1; k < N; ++k) lag += (f[k] - mean) * (f[k - 1] - mean) / ((N - 1) * var);
  EXPECT_NEAR(mean, 1.0, 5 * s / std::sqrt(3.0 * N));
  EXPECT_NEAR(var, s * s / 3, 5 * s * s * std::sqrt(4.0 / (45.0 * N)));
  EXPECT_NEAR(lag, 0.0, 5 / std::sqrt(double(N)));
  double chi2 = 0;
  const double expected = double(N) / bins;
  for (int b = 0; b < bins; ++b) chi2 += (hist[b] - expected) * (hist[b] - expected) / expected;
  EXPECT_LT(chi2, 123.0);
  std::printf(
      "uniform factors, s = %.1f, N = %d: mean - 1 = %.2e, var/(s^2/3) = %.5f, lag-1 corr = %.2e, "
      "chi2(63) = %.1f\n",
      s, N, mean - 1, var / (s * s / 3), lag, chi2);
}

TEST(Strength, SeedsGiveIndependentFieldsAndRepeat) {
  // The same (seed, key) always gives the same factor (a restarted run sees the same strengths); seeds 1 and
  // 2 give uncorrelated fields, not shifted copies of one sequence.
  constexpr int N = 1 << 16;
  double c = 0, v1 = 0, v2 = 0;
  for (int k = 0; k < N; ++k) {
    const double a = strength_factor(1, static_cast<std::uint64_t>(k), 0.1) - 1;
    const double b = strength_factor(2, static_cast<std::uint64_t>(k), 0.1) - 1;
    ASSERT_EQ(a, strength_factor(1, static_cast<std::uint64_t>(k), 0.1) - 1);
    c += a * b, v1 += a * a, v2 += b * b;
    if (k > 0) {
      ASSERT_NE(strength_factor(1, static_cast<std::uint64_t>(k), 0.1),
                strength_factor(2, static_cast<std::uint64_t>(k - 1), 0.1));
    }
  }
  EXPECT_NEAR(c / std::sqrt(v1 * v2), 0.0, 5 / std::sqrt(double(N)));
}

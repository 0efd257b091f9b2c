// test_neighbours.cpp — support lists against a brute-force O(n²) search with the same support
// definition, symmetry (each list is its own transpose) and the slot visibility cut.
#include <gtest/gtest.h>

#include <algorithm>

#include "detfrac/core/deck.hpp"
#include "detfrac/core/timer.hpp"
#include "detfrac/run/pipeline.hpp"

using namespace detfrac;

TEST(Neighbours, MatchBruteForceAndAreSymmetric) {
  const Case c =
      deck::load_text("", "t.toml",
                      {"tube.length=\"40 mm\"", "notch.z_center=\"20 mm\"", "notch.length=\"10 mm\"",
                       "particles.spacing=\"2 mm\"", "particles.jitter=0.2"})
          .value;
  PhaseTimers timers;
  const auto s = run::build_setup(c, timers);
  const auto& nb = s.neighbours;
  const std::size_t n = s.tube.size();
  // Rows are sorted, so membership is a binary search.
  auto listed = [&](std::size_t i, std::size_t j) {
    return std::binary_search(nb.index.begin() + nb.offset[i], nb.index.begin() + nb.offset[i + 1],
                              static_cast<std::int32_t>(j));
  };
  std::size_t blocked = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      const double s2 = meshfree::support_s2(s.support, s.cyl.r_m[i], s.cyl.theta_rad[i], s.cyl.z_m[i],
                                             s.cyl.r_m[j], s.cyl.theta_rad[j], s.cyl.z_m[j]);
      const bool cut =
          i != j && geometry::segment_crosses_slot(c, s.cyl.r_m[i], s.cyl.theta_rad[i], s.cyl.z_m[i],
                                                   s.cyl.r_m[j], s.cyl.theta_rad[j], s.cyl.z_m[j]);
      const bool expect = s2 < 1.0 && !cut;
      blocked += (s2 < 1.0 && cut);
      ASSERT_EQ(listed(i, j), expect) << i << " " << j;
      ASSERT_EQ(listed(i, j), listed(j, i)) << i << " " << j;
    }
  EXPECT_GT(blocked, 0u) << "no link crosses the slot: the visibility cut was not exercised";
  EXPECT_GE(nb.min_row(), 10) << "fewer than 10 neighbours cannot fix a quadratic basis";
}

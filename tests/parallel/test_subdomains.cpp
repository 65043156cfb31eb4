// The subdomain grid's geometry: owners, ghost reach across faces and
// periodic images, rank grids.
#include <gtest/gtest.h>

#include "parallel/subdomains.hpp"

using namespace granlift;
using parallel::SubdomainGrid;

namespace {
SubdomainGrid grid_2x1x3() {
  Box b;
  b.lo = {0, 0, -1};
  b.hi = {1, 1, 1};
  b.periodic = {true, true, false};
  Particles all;
  for (int k = 0; k < 300; ++k) all.add(Kind::Bed, 0, 0.01, 1000, {0.5, 0.5, -0.3 + 0.002 * k});
  return SubdomainGrid::make({2, 1, 3}, b, all);
}
}  // namespace

TEST(SubdomainGrid, CutsBoundedAxesAtQuantilesAndPeriodicOnesEvenly) {
  const auto g = grid_2x1x3();
  ASSERT_EQ(g.cuts[0].size(), 1u);
  EXPECT_DOUBLE_EQ(g.cuts[0][0], 0.5);
  ASSERT_EQ(g.cuts[2].size(), 2u);
  EXPECT_NEAR(g.cuts[2][0], -0.1, 1e-12);  // 100 of the 300 below
  EXPECT_NEAR(g.cuts[2][1], 0.1, 1e-12);
  EXPECT_EQ(g.owner(0.2, 0.5, -0.9), 0);
  EXPECT_EQ(g.owner(0.7, 0.5, -0.9), 1);
  EXPECT_EQ(g.owner(0.7, 0.5, 0.0), 3);
  EXPECT_EQ(g.owner(0.2, 0.5, 5.0), 4);  // the end slabs reach to infinity
}

TEST(SubdomainGrid, GhostReachCrossesFacesAndPeriodicImages) {
  const auto g = grid_2x1x3();
  // Rank 1 owns x in [0.5, 1), z < -0.1: a point at x = 0.02 is 0.02 from
  // it through the periodic image, one at x = 0.3 is not near.
  EXPECT_TRUE(g.near(1, 0.02, 0.5, -0.5, 0.05));
  EXPECT_FALSE(g.near(1, 0.3, 0.5, -0.5, 0.05));
  // Across the z cut at -0.1, within and beyond the reach.
  EXPECT_TRUE(g.near(1, 0.7, 0.5, -0.06, 0.05));
  EXPECT_FALSE(g.near(1, 0.7, 0.5, -0.04, 0.05));
  // Diagonal neighbour (x and z both across).
  EXPECT_TRUE(g.near(1, 0.48, 0.5, -0.08, 0.05));
}

TEST(RankGrid, DefaultsToZSlabsAndRefusesBadProducts) {
  EXPECT_EQ(parallel::rank_grid(4), (std::array<int, 3>{1, 1, 4}));
  EXPECT_EQ(parallel::rank_grid(8, {2, 2, 0}), (std::array<int, 3>{2, 2, 2}));
  EXPECT_THROW(parallel::rank_grid(6, {4, 1, 0}), std::invalid_argument);
  EXPECT_THROW(parallel::rank_grid(4, {2, 1, 3}), std::invalid_argument);
}

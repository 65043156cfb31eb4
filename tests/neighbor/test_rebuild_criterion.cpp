// The rebuild criterion alone: displacements relative to the streaming
// flow, their top two (skipping the intruders), and the bound on how far a
// pair can have closed.
#include <gtest/gtest.h>

#include <cmath>

#include "neighbor/rebuild_criterion.hpp"

using namespace granlift;
using namespace granlift::neighbor;

TEST(RebuildCriterion, TopTwoMergeExactly) {
  EXPECT_EQ(merge({3, 1}, {2, 0}).a1, 3);
  EXPECT_EQ(merge({3, 1}, {2, 0}).a2, 2);
  EXPECT_EQ(merge({1, 0}, {5, 4}).a2, 4);
  EXPECT_EQ(merge({2, 2}, {2, 1}).a2, 2);  // ties
}

TEST(RebuildCriterion, DisplacementsAreRelativeToTheStreamingFlow) {
  const NeighborSettings s{.affine_shear_rate = 4.0, .affine_offset_velocity = -0.1};
  const double dt = 0.01;
  Particles p;
  // 3000 particles (several threads' worth) streaming with u = g z + u0 exactly...
  for (int k = 0; k < 3000; ++k) p.add(Kind::Bed, 0, 0.001, 2500.0, {0.0, 0.0, 0.001 * k});
  const std::vector<double> x0 = p.x, y0 = p.y, z0 = p.z;
  for (std::size_t i = 0; i < p.size(); ++i) p.x[i] += (4.0 * p.z[i] - 0.1) * dt;
  EXPECT_NEAR(largest_displacements(p, x0, y0, z0, s, dt, {}).a1, 0.0, 1e-15);
  // ... but for three that moved off it by 3, 2 and 5 mm; the last is skipped.
  p.y[10] += 0.003;
  p.z[2000] += 0.002;
  p.x[2999] += 0.005;
  const Top2 m = largest_displacements(p, x0, y0, z0, s, dt, {2999});
  EXPECT_NEAR(m.a1, 0.003, 1e-12);
  EXPECT_NEAR(m.a2, 0.002, 1e-12);
  const Top2 only = displacements_of(p, {2999}, x0, y0, z0, s, dt);
  EXPECT_NEAR(only.a1, 0.005, 1e-12);
  EXPECT_EQ(only.a2, 0.0);
}

TEST(RebuildCriterion, ClosesWhenTheTopTwoAndTheShearCouldBridgeTheMargin) {
  const NeighborSettings still{}, sheared{.affine_shear_rate = 10.0};
  // Without shear: a1 + a2 against the margin.
  EXPECT_FALSE(closes({0.3e-3, 0.19e-3}, still, 0.01, 0.01, 0.5e-3));
  EXPECT_TRUE(closes({0.3e-3, 0.2e-3}, still, 0.01, 0.01, 0.5e-3));
  // With shear g, the streaming velocity difference across the cut-off adds
  // g dt (cutoff + M): here 10 * 0.001 * (0.01 + 0.3e-3) = 0.103e-3.
  EXPECT_FALSE(closes({0.2e-3, 0.1e-3}, sheared, 0.001, 0.01, 0.404e-3));
  EXPECT_TRUE(closes({0.2e-3, 0.1e-3}, sheared, 0.001, 0.01, 0.402e-3));
}

#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "core/box.hpp"

namespace granlift {
namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The hoisted, branch-free minimum image of the pair loops is bitwise the
// box's own, on periodic and on bounded axes, for separations up to the
// 1.5 L the box promises (signed zeros and half-box ties included).
TEST(MinimumImage, BitwiseEqualsBoxMinimumImage) {
  Box box;
  box.lo = {-0.0375, -0.0123, -0.3};
  box.hi = {0.0375, 0.0611, 0.3};
  box.periodic = {true, true, false};
  const MinimumImage image(box);
  std::mt19937_64 rng(7);
  for (int a = 0; a < 3; ++a) {
    const double L = box.length(a);
    std::uniform_real_distribution<double> d(-1.49 * L, 1.49 * L);
    std::vector<double> probes = {0.0, -0.0, 0.5 * L, -0.5 * L, L, -L, 1e-300, -1e-300};
    for (int k = 0; k < 100000; ++k) probes.push_back(d(rng));
    for (double v : probes)
      ASSERT_TRUE(same_bits(image(v, a), box.minimum_image(v, a)))
          << "axis " << a << " d = " << v << ": " << image(v, a) << " vs " << box.minimum_image(v, a);
  }
  // A bounded axis leaves the separation as it is.
  EXPECT_EQ(image(0.7, 2), 0.7);
  // A periodic axis folds it into [-L/2, L/2].
  EXPECT_NEAR(image(0.07, 0), 0.07 - 0.075, 1e-15);
}

}  // namespace
}  // namespace granlift

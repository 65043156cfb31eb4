#include <gtest/gtest.h>

#include "measure/velocity_profile.hpp"

using namespace granlift;

TEST(VelocityProfile, RecoversAnImposedLinearProfile) {
  Particles p;
  const double g = 5.0, u0 = -0.1;
  for (int k = 0; k < 400; ++k) {
    const double z = -0.1 + 0.0005 * k;
    p.add(Kind::Bed, 0, 0.0025, 2500, {0, 0, z}, {g * z + u0 + ((k % 3) - 1) * 1e-3, 0, 0});
  }
  p.add(Kind::Wall, 0, 0.0025, 2500, {0, 0, 0.05}, {100.0, 0, 0});  // walls are not bed
  measure::VelocityProfile prof(-0.1, 0.1, 0.005);
  prof.add(p);
  const auto l = prof.fit(0.01, 0.09);
  EXPECT_NEAR(l.slope, g, 0.01 * g);
  EXPECT_NEAR(l.zero, -u0 / g, 1e-3);
  EXPECT_GT(l.bins, 10u);
}

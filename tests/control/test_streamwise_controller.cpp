// The streamwise stabilising force (paper, Methods):
// F_x = K_s (gamma0 z + u0 - v_x) on bed particles farther than r_excl from
// the intruder centre (minimum image); nothing on walls, the intruder, or
// bed particles inside the exclusion sphere.
#include <gtest/gtest.h>

#include "control/streamwise_controller.hpp"

using namespace granlift;

TEST(StreamwiseController, DrivesBedParticlesOutsideTheExclusionSphereOnly) {
  Box box;
  box.lo = {-0.05, -0.05, -0.2};
  box.hi = {0.05, 0.05, 0.2};
  box.periodic = {true, true, false};
  Particles p;
  const double r = 0.0025;
  // 0: bed, far; 1: bed, inside r_excl; 2: bed, inside only through the
  // periodic image in x; 3: wall, far; 4: the intruder; 5..: many bed.
  p.add(Kind::Bed, 0, r, 2500, {0.0, 0.0, 0.05}, {0.1, 0, 0});
  p.add(Kind::Bed, 0, r, 2500, {-0.040, 0.0, 0.005}, {0.3, 0, 0});
  p.add(Kind::Bed, 0, r, 2500, {0.048, 0.0, 0.0}, {0.2, 0, 0});
  p.add(Kind::Wall, 0, r, 2500, {0.0, 0.0, 0.15}, {0.5, 0, 0}, {}, kDofNone);
  p.add(Kind::Intruder, 0, 3 * r, 2500, {-0.048, 0.0, 0.0}, {}, {}, kDofNone);
  for (int k = 0; k < 3000; ++k)  // enough to use the threaded loop
    p.add(Kind::Bed, 0, r, 2500, {-0.05 + 0.1 * (k % 97) / 97.0, 0.02, -0.15 + 0.3 * k / 3000.0},
          {0.01 * (k % 7), 0, 0});
  p.zero_forces();
  for (std::size_t i = 0; i < p.size(); ++i) p.fx[i] = 1e-3 * static_cast<double>(i % 5);
  const auto before = p.fx;
  control::StreamwiseController c;
  c.gain = 0.04;
  c.shear_rate = 5.0;
  c.offset_velocity = -0.1;
  c.exclusion_radius = 0.0225;
  c.centre = {-0.048, 0.0, 0.0};
  c.apply(p, box);
  auto expected = [&](std::size_t i) {
    return before[i] + c.gain * (c.shear_rate * p.z[i] + c.offset_velocity - p.vx[i]);
  };
  EXPECT_DOUBLE_EQ(p.fx[0], expected(0));  // 0.0 - (-0.048) = 0.048, z = 0.05: outside
  EXPECT_EQ(p.fx[1], before[1]);           // 9.4 mm from the centre: inside
  EXPECT_EQ(p.fx[2], before[2]);           // 0.096 in x, 0.004 by minimum image: inside
  EXPECT_EQ(p.fx[3], before[3]);           // wall
  EXPECT_EQ(p.fx[4], before[4]);           // intruder
  // The rest against a plain evaluation of the rule.
  const double r2 = c.exclusion_radius * c.exclusion_radius;
  for (std::size_t i = 5; i < p.size(); ++i) {
    const double dx = box.minimum_image(p.x[i] - c.centre.x, 0);
    const double dy = box.minimum_image(p.y[i] - c.centre.y, 1);
    const double dz = p.z[i] - c.centre.z;
    const bool driven = dx * dx + dy * dy + dz * dz > r2;
    ASSERT_EQ(p.fx[i], driven ? expected(i) : before[i]) << i;
    EXPECT_EQ(p.fy[i], 0.0);
  }
}

// Two-sphere impacts integrated by the whole engine, against Hertz theory
// and the restitution the damping is built from.
#include <gtest/gtest.h>

#include <cmath>

#include "integrate/binary_collision.hpp"

using granlift::integrate::CollisionSetup;
using granlift::integrate::simulate_collision;

TEST(Collision, HeadOnRestitutionEqualsInputEqualSizes) {
  for (double e : {0.6, 0.8, 0.99})
    for (double v : {0.01, 0.1, 1.0}) {
      CollisionSetup s;
      s.restitution = e;
      s.speed = v;
      const auto r = simulate_collision(s);
      EXPECT_NEAR(r.restitution, e, 0.005 * e) << "e=" << e << " v=" << v;
      EXPECT_FALSE(r.tangential_restitution.has_value());
    }
}

TEST(Collision, HeadOnRestitutionEqualsInputUnequalSizes) {
  for (double e : {0.6, 0.8, 0.99})
    for (double v : {0.01, 1.0}) {
      CollisionSetup s;
      s.d1 = 0.005;
      s.d2 = 0.015;  // R = 3, as intruder and bed particle
      s.restitution = e;
      s.speed = v;
      const auto r = simulate_collision(s);
      EXPECT_NEAR(r.restitution, e, 0.005 * e) << "e=" << e << " v=" << v;
    }
}

TEST(Collision, ElasticLimitMatchesHertzContactTimeAndOverlap) {
  for (double d2 : {0.005, 0.01})
    for (double v : {0.01, 0.1, 1.0}) {
      CollisionSetup s;
      s.d2 = d2;
      s.restitution = 0.99;
      s.speed = v;
      const auto r = simulate_collision(s);
      EXPECT_NEAR(r.contact_time, r.theory_contact_time, 0.02 * r.theory_contact_time);
      EXPECT_NEAR(r.max_overlap, r.theory_max_overlap, 0.02 * r.theory_max_overlap);
    }
}

TEST(Collision, PaperMaterialContactTime) {
  // Hand-computed: 421 us at 0.1 m/s for e = 0.8, d = 5 mm.
  CollisionSetup s;
  const auto r = simulate_collision(s);
  EXPECT_NEAR(r.contact_time, 421e-6, 2e-6);
}

TEST(Collision, ObliqueSlidingMatchesCoulombImpulse) {
  // Gross sliding throughout: tangential impulse = mu * normal impulse, so
  // the contact-point slip changes by (7/2) mu (1 + e) v_n for equal solid
  // spheres (1/m* + r^2/I_1 + r^2/I_2 = 7/m).
  const double mu = 0.1, e = 0.8;
  for (double angle : {60.0, 75.0}) {
    CollisionSetup s;
    s.friction = mu;
    s.restitution = e;
    s.angle_deg = angle;
    const auto r = simulate_collision(s);
    ASSERT_TRUE(r.tangential_restitution.has_value());
    const double t = std::tan(angle * M_PI / 180.0);
    const double expected = -1.0 + 3.5 * mu * (1.0 + r.restitution) / t;
    EXPECT_NEAR(*r.tangential_restitution, expected, 0.01) << angle;
    EXPECT_LE(r.max_tangential_ratio, 1.0 + 1e-9);
  }
}

TEST(Collision, ObliqueStickingStaysBelowCoulomb) {
  // Small angle, high friction: the Mindlin spring sticks, so the slip
  // change is far below the gross-sliding value (which would exceed 2|v_t|
  // here, i.e. e_t > 1, impossible) and the slip is not reversed fully.
  for (double e : {0.8, 0.99}) {
    CollisionSetup s;
    s.friction = 1.0;
    s.restitution = e;
    s.angle_deg = 5.0;
    const auto r = simulate_collision(s);
    ASSERT_TRUE(r.tangential_restitution.has_value());
    const double sliding = -1.0 + 3.5 * 1.0 * (1.0 + e) / std::tan(5.0 * M_PI / 180.0);
    EXPECT_GT(sliding, 10.0);
    EXPECT_GT(*r.tangential_restitution, -1.0);
    EXPECT_LT(*r.tangential_restitution, 0.0);
    EXPECT_LE(r.max_tangential_ratio, 1.0 + 1e-9);
  }
}

TEST(Collision, SpinWithoutTranslationalSlip) {
  CollisionSetup s;
  s.spin = 20.0;
  const auto r = simulate_collision(s);
  ASSERT_TRUE(r.tangential_restitution.has_value());
  EXPECT_LT(std::abs(*r.tangential_restitution), 1.0);
}

TEST(Collision, BadParametersAreRejected) {
  CollisionSetup s;
  s.restitution = 1.5;
  EXPECT_THROW(simulate_collision(s), std::invalid_argument);
  s = {};
  s.d1 = 0;
  EXPECT_THROW(simulate_collision(s), std::invalid_argument);
  s = {};
  s.poisson_ratio = 0.5;
  EXPECT_THROW(simulate_collision(s), std::invalid_argument);
}

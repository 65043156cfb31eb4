// Fluid lift theories (paper Appendix C) against independently computed values.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "theory/fluid_lift.hpp"

namespace gt = granlift::theory;

namespace {
// The §4 base case: mu_f = 77.72 Pa s (nu = 0.0536 m2/s at rho_f = 1450),
// a = 7.5 mm, gamma = 5 1/s.
gt::FluidAnalogue base_fluid() {
  gt::FluidAnalogue f;
  f.density = 1450.0;
  f.viscosity = 77.72;
  f.radius = 0.0075;
  f.shear_rate = 5.0;
  f.pressure = 1000.0;
  return f;
}
}  // namespace

TEST(FluidAnalogue, FromGranularBaseCase) {
  const auto f = gt::granular_fluid_analogue(0.005, 0.015, 2500.0, 1000.0, 5.0);
  EXPECT_DOUBLE_EQ(f.density, 1450.0);           // 2500 * 0.58 (§8)
  EXPECT_NEAR(f.viscosity, 77.65, 5e-3);         // mu(0.0395) P0 / gamma0
  EXPECT_NEAR(f.kinematic_viscosity(), 0.05355, 5e-6);
  EXPECT_DOUBLE_EQ(f.radius, 0.0075);
  const auto g = gt::granular_fluid_analogue(0.005, 0.015, 2500.0, 1000.0, 5.0, 0.6);
  EXPECT_DOUBLE_EQ(g.density, 1500.0);
  EXPECT_THROW(gt::granular_fluid_analogue(0.005, 0.015, 2500.0, 1000.0, 5.0, 1.5),
               std::invalid_argument);
  EXPECT_THROW(gt::granular_fluid_analogue(0.005, 0.015, 2500.0, -1.0, 5.0),
               std::invalid_argument);
}

// §4: Re_s = 0.0700 at u_s = 0.5, Re_gamma = 0.005247, eps = 1.035.
TEST(FluidAnalogue, ReynoldsNumbersAndEpsilon) {
  const auto f = base_fluid();
  EXPECT_NEAR(gt::slip_reynolds(f, 0.5), 0.0700, 5e-5);
  EXPECT_NEAR(gt::shear_reynolds(f), 0.005247, 5e-7);
  EXPECT_NEAR(gt::saffman_epsilon(f, 0.5), 1.035, 5e-4);
  // eps = sqrt(gamma nu) / u_s, independent of the length used.
  EXPECT_NEAR(gt::saffman_epsilon(f, 0.5), std::sqrt(5.0 * f.kinematic_viscosity()) / 0.5, 1e-12);
  EXPECT_EQ(gt::saffman_epsilon(f, 0.0), std::numeric_limits<double>::infinity());
  EXPECT_NEAR(gt::slip_reynolds(f, -0.5), -gt::slip_reynolds(f, 0.5), 1e-15);
}

// §4: J(1) = 1.686, J(2) = 2.096; quartic root 0.2229; jump at eps = 0.23
// (0.0063 below vs 0.0223 above); J(inf) = 2.255. §4 also lists
// J(1.035) = 1.722, but eq. C.3 gives 2.255 (1 + 0.02304/1.035^2)^-12.77 =
// 1.7184 (1.722 would need eps = 1.039), and §4's own F_L(0.5 m/s) = -0.0978
// needs J = 1.718 (J = 1.722 gives -0.0980); so 1.7184 is checked here.
TEST(McLaughlinJ, ValuesRootAndLimit) {
  EXPECT_NEAR(gt::mclaughlin_j(1.0), 1.686, 5e-4);
  EXPECT_NEAR(gt::mclaughlin_j(1.035), 1.7184, 5e-5);
  EXPECT_NEAR(gt::mclaughlin_j(2.0), 2.096, 5e-4);
  EXPECT_LT(gt::mclaughlin_j(0.2225), 0.0);
  EXPECT_GT(gt::mclaughlin_j(0.2233), 0.0);
  EXPECT_NEAR(gt::mclaughlin_j(0.23), 0.0063, 5e-5);
  EXPECT_NEAR(gt::mclaughlin_j(0.2300001), 0.0223, 5e-5);
  EXPECT_NEAR(gt::mclaughlin_j(1e6), 2.255, 1e-9);
  EXPECT_DOUBLE_EQ(gt::mclaughlin_j(std::numeric_limits<double>::infinity()), 2.255);
  // Legendre & Magnaudet: 2.255 (1 + 0.2/eps^2)^-1.5 within 0.02% at eps = 2, 5, 10.
  for (double e : {2.0, 5.0, 10.0}) {
    EXPECT_NEAR(gt::mclaughlin_j(e) / (2.255 * std::pow(1 + 0.2 / (e * e), -1.5)), 1.0, 2e-4);
  }
}

// §4 table: Shi–Rzehak lift for the base case. Tolerance: half a unit of
// the 4th decimal plus 1e-5, since -0.0130 is -0.012945 rounded twice.
TEST(FluidLift, ShiRzehakTable) {
  const auto f = base_fluid();
  const double us[] = {0.05, 0.1, 0.2, 0.3, 0.5};
  const double FL[] = {-0.0130, -0.0257, -0.0496, -0.0704, -0.0978};
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(gt::shi_rzehak_lift(f, us[i]), FL[i], 6e-5) << "u_s " << us[i];
    // Antisymmetric in u_s (paper Sec. 3.1).
    EXPECT_DOUBLE_EQ(gt::shi_rzehak_lift(f, -us[i]), -gt::shi_rzehak_lift(f, us[i]));
  }
  EXPECT_EQ(gt::shi_rzehak_lift(f, 0.0), 0.0);
}

// Saffman C.1 vs a hand-evaluated value, and its relation to Shi–Rzehak:
// both share the second term; at large eps J -> J_inf so they coincide.
TEST(FluidLift, SaffmanClosedForm) {
  const auto f = base_fluid();
  const double us = 0.05;
  const double re_s = 1450.0 * us * 0.0075 / 77.72;
  const double re_g = 1450.0 * 5.0 * 0.0075 * 0.0075 / 77.72;
  const double expect = 77.72 * 77.72 / 1450.0 *
                        (-9.0 / std::numbers::pi * 2.255 * std::sqrt(re_g) * re_s +
                         11.0 * std::numbers::pi / 8.0 * re_g * re_s);
  EXPECT_NEAR(gt::saffman_lift(f, us), expect, 1e-15);
  EXPECT_LT(gt::saffman_lift(f, us), 0.0);  // sign convention
  // At tiny u_s, eps is huge, J = J_inf and exp(-Re_s) = 1.
  EXPECT_NEAR(gt::shi_rzehak_lift(f, 1e-6) / gt::saffman_lift(f, 1e-6), 1.0, 1e-6);
  // Leading-term lift-to-drag (§4): -F_L/F_D = -(3/(2 pi^2)) J sqrt(Re_gamma).
  const double drag = -6.0 * std::numbers::pi * 77.72 * 0.0075 * 0.5;
  const double lead = -9.0 / std::numbers::pi * gt::mclaughlin_j(gt::saffman_epsilon(f, 0.5)) *
                      std::sqrt(re_g) * gt::slip_reynolds(f, 0.5) * 77.72 * 77.72 / 1450.0;
  EXPECT_NEAR(-lead / drag,
              -3.0 / (2.0 * std::numbers::pi * std::numbers::pi) *
                  gt::mclaughlin_j(gt::saffman_epsilon(f, 0.5)) * std::sqrt(re_g),
              1e-12);
  EXPECT_NEAR(-lead / drag, -0.019, 1e-3);
}

// Rotation lift -pi rho_f omega u_s a^3 is ~0.24 sqrt(Re_gamma) ~ 2% of
// Saffman at omega = gamma/2 (§4).
TEST(FluidLift, RotationLift) {
  const auto f = base_fluid();
  const double us = 0.2;
  const double fr = gt::rotation_lift(f, 2.5, us);
  EXPECT_NEAR(fr, -std::numbers::pi * 1450.0 * 2.5 * us * std::pow(0.0075, 3), 1e-15);
  const double ratio = fr / (-9.0 / std::numbers::pi * 2.255 * std::sqrt(gt::shear_reynolds(f)) *
                             gt::slip_reynolds(f, us) * 77.72 * 77.72 / 1450.0);
  EXPECT_NEAR(ratio, 0.2435 * std::sqrt(gt::shear_reynolds(f)), 1e-3);
  EXPECT_NEAR(ratio, 0.018, 1e-3);
}

// Eq. C.5: coefficient -0.273 for R = 3, I = 0.0395 (§4), and equal to the
// dimensional leading Saffman term divided by the paper's scales.
TEST(FluidLift, ScaledSaffmanMatchesDimensional) {
  const double d = 0.005, R = 3.0, rho = 2500.0, P0 = 1000.0, gamma = 5.0, phi = 0.58;
  const double I = gt::inertial_number(gamma, d, P0, rho);
  const double mu = gt::mu_of_I(I);
  EXPECT_NEAR(gt::saffman_lift_scaled(mu, phi, I, R, 1.0), -0.273, 5e-4);
  const auto f = gt::granular_fluid_analogue(d, R * d, rho, P0, gamma, phi);
  for (double ustar : {0.3, 1.0, 4.0}) {
    const double us = ustar * gt::slip_velocity_scale(gamma, R * d, d);
    const double lead = -9.0 / std::numbers::pi * 2.255 * std::sqrt(gt::shear_reynolds(f)) *
                        gt::slip_reynolds(f, us) * f.viscosity * f.viscosity / f.density;
    EXPECT_NEAR(gt::saffman_lift_scaled(mu, phi, I, R, ustar),
                lead / gt::lift_force_scale(P0, R * d, d), 1e-12);
  }
}

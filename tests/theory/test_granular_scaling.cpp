// granular_scaling.hpp against independently computed values.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "theory/granular_scaling.hpp"

namespace gt = granlift::theory;

namespace {
constexpr double kRho = 2500.0, kD = 0.005;
}

// §8 "Inertial numbers" table (4 significant digits).
TEST(GranularScaling, InertialNumberTable) {
  struct Row {
    double P0, gamma, I;
  };
  const Row rows[] = {{1000, 2.5, 0.0198}, {1000, 5, 0.0395}, {1000, 10, 0.0791},
                      {250, 5, 0.0791},    {500, 5, 0.0559},  {2000, 5, 0.0280}};
  for (const auto& r : rows) {
    EXPECT_NEAR(gt::inertial_number(r.gamma, kD, r.P0, kRho), r.I, 5e-5)
        << "P0 " << r.P0 << " gamma " << r.gamma;
  }
  // Exact value of the base case: 5 * 0.005 / sqrt(0.4).
  EXPECT_DOUBLE_EQ(gt::inertial_number(5.0, kD, 1000.0, kRho), 0.025 / std::sqrt(0.4));
}

// §8 "Viscosity": mu = 0.3883, eta = 77.65 Pa s at I = 0.0395 (the base
// case), nu = eta/(rho phi) = 0.05355; at exactly I = 0.04, nu = 0.05360.
TEST(GranularScaling, MuOfIAndViscosity) {
  const double I = gt::inertial_number(5.0, kD, 1000.0, kRho);
  const double mu = gt::mu_of_I(I);
  EXPECT_NEAR(mu, 0.3883, 5e-5);
  const double eta = gt::granular_viscosity(mu, 1000.0, 5.0);
  EXPECT_NEAR(eta, 77.65, 5e-3);
  EXPECT_NEAR(eta / (kRho * 0.58), 0.05355, 5e-6);
  EXPECT_NEAR(gt::granular_viscosity(gt::mu_of_I(0.04), 1000.0, 5.0) / (kRho * 0.58), 0.05360,
              5e-6);
  // Limits of the mu(I) law: mu_s as I -> 0, mu_2 as I -> infinity, and
  // the midpoint at I = I_c.
  EXPECT_NEAR(gt::mu_of_I(1e-12), 0.36, 1e-9);
  EXPECT_NEAR(gt::mu_of_I(1e12), 0.91, 1e-9);
  EXPECT_DOUBLE_EQ(gt::mu_of_I(0.73), 0.5 * (0.36 + 0.91));
}

// §2: K_s (kg/s) and the bed-particle relaxation time m/K_s.
TEST(GranularScaling, ControllerGainTable) {
  struct Row {
    double P0, gamma, Ks, tau_ms;
  };
  const Row rows[] = {{1000, 5, 0.0446, 3.7},  {1000, 2.5, 0.0750, 2.2}, {1000, 10, 0.0265, 6.2},
                      {250, 5, 0.0133, 12.3},  {2000, 5, 0.0818, 2.0}};
  const double m = kRho * std::numbers::pi * kD * kD * kD / 6.0;
  for (const auto& r : rows) {
    const double I = gt::inertial_number(r.gamma, kD, r.P0, kRho);
    const double Ks = gt::controller_gain(0.1, r.P0, kD, I, r.gamma);
    EXPECT_NEAR(Ks, r.Ks, 5e-5) << "P0 " << r.P0 << " gamma " << r.gamma;
    EXPECT_NEAR(1e3 * m / Ks, r.tau_ms, 0.05) << "P0 " << r.P0 << " gamma " << r.gamma;
  }
}

// §8 "Scales": P0 (d_i+d)^2/4 = 0.1 N and gamma (d_i+d) = 0.1 m/s for R=3.
TEST(GranularScaling, ForceAndVelocityScales) {
  EXPECT_NEAR(gt::lift_force_scale(1000.0, 3 * kD, kD), 0.1, 1e-15);
  EXPECT_NEAR(gt::slip_velocity_scale(5.0, 3 * kD, kD), 0.1, 1e-15);
}

// C_D Re = 8|F_D| / (pi eta d_i u_s): Stokes drag 3 pi eta d_i u_s gives
// 24 (§2); the particle density cancels.
TEST(GranularScaling, DragCoefficientTimesReynolds) {
  const double eta = 77.65, di = 0.015, us = 0.2;
  const double drag = -3.0 * std::numbers::pi * eta * di * us;
  const double cd = gt::drag_coefficient(drag, kRho, di, us);
  const double re = gt::intruder_reynolds(kRho, di, us, eta);
  EXPECT_NEAR(cd * re, 24.0, 1e-12);
  EXPECT_NEAR(re, kRho * di * us / eta, 1e-15);
  EXPECT_NEAR(gt::intruder_reynolds(kRho, di, -us, eta), re, 1e-15);
}

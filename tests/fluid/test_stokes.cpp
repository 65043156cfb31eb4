// Exact-Stokes checks (rho_f = 0) of the spherical-grid solver against
// physics-methods Sec. 5 (independent closed forms: 6 pi eta a u_s,
// 4 pi eta a^3 gamma0, pi eta gamma0 a^2, 4 pi eta a u_s for free slip).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fluid/fluid.hpp"

namespace gf = granlift::fluid;
constexpr double kPi = std::numbers::pi;

namespace {
// Base case of the paper (Sec. 3.4): a = 7.5 mm, eta = 77.72 Pa s, gamma0 = 5.
gf::Problem stokes_case(int nt, double us = 0.2) {
  gf::Problem p;
  p.radius = 0.0075;
  p.viscosity = 77.72;
  p.density = 0.0;
  p.shear_rate = 5.0;
  p.slip_velocity = us;
  p.pressure = 1000.0;
  p.outer_radius = 8.0;  // exact Stokes disturbance imposed there
  p.outer = gf::OuterBoundary::Stokes;
  const double dth = 0.5 * kPi / nt;
  p.grid_size = gf::GridSize{static_cast<int>(std::lround(std::log(p.outer_radius) / dth)), nt, 4 * nt};
  p.field_points = 11;
  return p;
}
double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }
}  // namespace

TEST(FluidStokes, DragTorqueLiftOnSmallGrid) {
  const gf::Problem p = stokes_case(10);
  const gf::Result r = gf::solve(p);
  const double a = p.radius, mu = p.viscosity, g = p.shear_rate, us = p.slip_velocity;
  const double drag = -6.0 * kPi * mu * a * us;
  const double torque = 4.0 * kPi * mu * a * a * a * g;
  const double flh = kPi * mu * g * a * a;
  std::printf("drag %.6g (exact %.6g, err %.3g)  torque %.6g (exact %.6g, err %.3g)\n", r.drag, drag,
              rel(r.drag, drag), r.torque_y, torque, rel(r.torque_y, torque));
  std::printf("lift %.3g  F_LH %.6g (exact %.6g err %.3g)  F_P>0 %.6g  time %.2fs mem %.3g GB\n", r.lift,
              r.lift_leading_hemisphere, flh, rel(r.lift_leading_hemisphere, flh), r.lift_positive_pressure,
              r.seconds, r.estimate.memory_bytes / 1e9);
  EXPECT_LT(rel(r.drag, drag), 0.01);
  EXPECT_LT(rel(r.torque_y, torque), 0.02);
  EXPECT_LT(std::abs(r.lift) / std::abs(r.drag), 1e-10);
  EXPECT_LT(rel(r.lift_leading_hemisphere, flh), 0.01);
}

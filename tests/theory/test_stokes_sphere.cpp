// Stokes sphere in shear (docs/theory.md, "theory/stokes_sphere.hpp"): the
// closed-form field is checked against the Stokes equations by finite
// differences, the surface traction against sigma.n computed from that
// field, and the integrals by quadrature against the closed forms and the
// tabulated values of docs/theory.md.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "theory/stokes_sphere.hpp"

namespace gt = granlift::theory;
using gt::Vec3;

namespace {
constexpr double kPi = std::numbers::pi;

// Base case: mu = 77.72 Pa s, a = 7.5 mm, gamma = 5 1/s, P0 = 1000 Pa.
gt::StokesShearFlow base(double us) {
  gt::StokesShearFlow f;
  f.viscosity = 77.72;
  f.radius = 0.0075;
  f.shear_rate = 5.0;
  f.slip_velocity = us;
  f.pressure = 1000.0;
  return f;
}

// Velocity gradient G[i][j] = d u_i / d x_j of the field u(x) by 4th-order
// central differences.
template <class Field>
std::array<Vec3, 3> gradient(Field&& u, const Vec3& x, double h) {
  std::array<Vec3, 3> G{};
  for (int j = 0; j < 3; ++j) {
    auto at = [&](double s) {
      Vec3 y = x;
      y[j] += s;
      return u(y);
    };
    const Vec3 p1 = at(h), m1 = at(-h), p2 = at(2 * h), m2 = at(-2 * h);
    for (int i = 0; i < 3; ++i) G[i][j] = (8 * (p1[i] - m1[i]) - (p2[i] - m2[i])) / (12 * h);
  }
  return G;
}
std::array<Vec3, 3> grad_u(const gt::StokesShearFlow& f, const Vec3& x, double h) {
  return gradient([&](const Vec3& y) { return gt::stokes_velocity(f, y); }, x, h);
}

Vec3 normal(double theta, double phi) {
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}
}  // namespace

TEST(StokesField, BoundaryConditions) {
  const auto f = base(0.3);
  for (double th : {0.3, 1.1, 2.0, 2.9})
    for (double ph : {0.0, 1.0, 2.5, 4.0, 5.5}) {
      const Vec3 n = normal(th, ph);
      const Vec3 x = {f.radius * n[0], f.radius * n[1], f.radius * n[2]};
      const Vec3 u = gt::stokes_velocity(f, x);
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(u[i], 0.0, 1e-15);  // no slip
      // Far away the disturbance decays: u -> (gamma z - u_s, 0, 0).
      const double R = 1e4 * f.radius;
      const Vec3 X = {R * n[0], R * n[1], R * n[2]};
      const Vec3 U = gt::stokes_velocity(f, X);
      // The Stokeslet part decays slowest, as (3a/4r)(1 + cos^2) u_s.
      const double tol = 1.5 * f.radius / R * f.slip_velocity + 1e-12;
      EXPECT_NEAR(U[0], f.shear_rate * X[2] - f.slip_velocity, tol);
      EXPECT_NEAR(U[1], 0.0, tol);
      EXPECT_NEAR(U[2], 0.0, tol);
      EXPECT_NEAR(gt::stokes_pressure(f, X), f.pressure, 1e-4);  // decays as r^-2
    }
}

// The disturbance alone: u' = -u_inf on r = a (what the fluid solver
// imposes as outer boundary data), u = u_inf + u', and far away the
// Stokeslet whose strength is the drag, u'_x = -F_x / (4 pi eta r) on the x
// axis.
TEST(StokesField, DisturbanceCancelsTheFarFieldOnTheWall) {
  const auto f = base(0.2);
  for (double th : {0.3, 1.1, 2.0})
    for (double ph : {0.2, 1.9, 4.0}) {
      const Vec3 n = normal(th, ph);
      const Vec3 x = {f.radius * n[0], f.radius * n[1], f.radius * n[2]};
      const Vec3 d = gt::stokes_disturbance_velocity(f, x);
      const Vec3 far = gt::shear_flow_velocity(f, x);
      EXPECT_NEAR(far[0], f.shear_rate * x[2] - f.slip_velocity, 1e-15);
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(d[i], -far[i], 1e-14) << i;
      const Vec3 y = {1.7 * x[0], 1.7 * x[1], 1.7 * x[2]};
      const Vec3 u = gt::stokes_velocity(f, y), dy = gt::stokes_disturbance_velocity(f, y),
                 fy = gt::shear_flow_velocity(f, y);
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(u[i], fy[i] + dy[i], 1e-15) << i;
    }
  const double R = 1e4 * f.radius;
  const Vec3 far = gt::stokes_disturbance_velocity(f, {R, 0.0, 0.0});
  EXPECT_NEAR(far[0] / (-gt::stokes_drag(f) / (4.0 * kPi * f.viscosity * R)), 1.0, 1e-6);
}

// Free-slip sphere in uniform flow (gamma0 = 0): no flux through r = a, no
// tangential stress on it, div u = 0, and far away the Stokeslet of the
// drag -4 pi eta a u_s.
TEST(StokesField, FreeSlipDisturbance) {
  auto f = base(0.2);
  f.shear_rate = 0.0;
  const double a = f.radius, us = f.slip_velocity;
  auto u = [&](const Vec3& x) {
    const Vec3 d = gt::free_slip_disturbance_velocity(f, x);
    return Vec3{-us + d[0], d[1], d[2]};
  };
  for (double th : {0.3, 1.1, 2.0, 2.9})
    for (double ph : {0.2, 1.9, 4.0}) {
      const Vec3 n = normal(th, ph);
      const Vec3 x = {a * n[0], a * n[1], a * n[2]};
      const Vec3 uw = u(x);
      EXPECT_NEAR(uw[0] * n[0] + uw[1] * n[1] + uw[2] * n[2], 0.0, 1e-15);
      const auto G = gradient(u, x, 1e-4 * a);
      EXPECT_NEAR(G[0][0] + G[1][1] + G[2][2], 0.0, 1e-8 * us / a);
      // Viscous traction 2 eta E.n, tangential part.
      Vec3 t{};
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) t[i] += f.viscosity * (G[i][j] + G[j][i]) * n[j];
      const double tn = t[0] * n[0] + t[1] * n[1] + t[2] * n[2];
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(t[i] - tn * n[i], 0.0, 1e-6 * f.viscosity * us / a) << i;
    }
  EXPECT_NEAR(gt::free_slip_drag(f), 2.0 / 3.0 * gt::stokes_drag(f), 1e-15);
  const double R = 1e4 * a;
  const Vec3 far = gt::free_slip_disturbance_velocity(f, {R, 0.0, 0.0});
  EXPECT_NEAR(far[0] / (-gt::free_slip_drag(f) / (4.0 * kPi * f.viscosity * R)), 1.0, 1e-12);
}

// div u = 0 and mu lap u = grad p at points in the fluid.
TEST(StokesField, SatisfiesStokesEquations) {
  const auto f = base(0.2);
  const double a = f.radius, h = 1e-4 * a;
  for (const Vec3 x : {Vec3{1.3 * a, 0.2 * a, 0.4 * a}, Vec3{-0.5 * a, 1.1 * a, -1.0 * a},
                       Vec3{0.1 * a, -0.3 * a, 2.2 * a}}) {
    const auto G = grad_u(f, x, h);
    EXPECT_NEAR(G[0][0] + G[1][1] + G[2][2], 0.0, 1e-8 * f.shear_rate);
    for (int i = 0; i < 3; ++i) {
      double lap = 0.0;
      for (int j = 0; j < 3; ++j) {
        Vec3 p = x, m = x;
        p[j] += h;
        m[j] -= h;
        lap += (gt::stokes_velocity(f, p)[i] - 2 * gt::stokes_velocity(f, x)[i] +
                gt::stokes_velocity(f, m)[i]) / (h * h);
      }
      Vec3 p = x, m = x;
      p[i] += h;
      m[i] -= h;
      const double dp = (gt::stokes_pressure(f, p) - gt::stokes_pressure(f, m)) / (2 * h);
      EXPECT_NEAR(f.viscosity * lap, dp, 1e-4 * std::abs(f.viscosity * f.shear_rate / a) + 1e-3)
          << "component " << i;
    }
  }
}

// The surface formulas agree with sigma.n = (-p I + mu (G + G^T)).n
// evaluated from the field, and the split normal/shear is consistent.
TEST(StokesSurface, TractionMatchesFieldStress) {
  for (double us : {0.0, 0.1, 0.5}) {
    const auto f = base(us);
    const double a = f.radius;
    for (double th : {0.2, 0.9, 1.6, 2.4})
      for (double ph : {0.1, 1.7, 3.3, 4.9}) {
        const Vec3 n = normal(th, ph);
        const Vec3 x = {a * n[0], a * n[1], a * n[2]};
        const auto G = grad_u(f, x, 1e-4 * a);
        const double p = gt::stokes_pressure(f, x);
        Vec3 t{};
        for (int i = 0; i < 3; ++i) {
          t[i] = -p * n[i];
          for (int j = 0; j < 3; ++j) t[i] += f.viscosity * (G[i][j] + G[j][i]) * n[j];
        }
        const auto s = gt::surface_stress(f, n);
        EXPECT_NEAR(s.pressure, p, 1e-9);
        for (int i = 0; i < 3; ++i) EXPECT_NEAR(s.traction[i], t[i], 1e-5) << i;
        EXPECT_NEAR(s.normal_stress, -s.pressure, 1e-9);  // no viscous normal stress
        EXPECT_NEAR(s.shear[0] * n[0] + s.shear[1] * n[1] + s.shear[2] * n[2], 0.0, 1e-9);
        const auto c = gt::lift_components(f, n);
        EXPECT_NEAR(c.sigma_z, -f.pressure * n[2] + f.viscosity * f.shear_rate * n[0], 1e-9);
        EXPECT_NEAR(c.pressure_z, -s.pressure * n[2], 1e-12);
        EXPECT_NEAR(c.shear_z,
                    f.viscosity * f.shear_rate * n[0] +
                        1.5 * f.viscosity * us / a * n[0] * n[2] -
                        5.0 * f.viscosity * f.shear_rate * n[0] * n[2] * n[2],
                    1e-9);
      }
  }
}

// Drag, lift, torque by quadrature vs the closed forms.
TEST(StokesIntegrals, ForceAndTorque) {
  const auto f = base(0.3);
  const auto ft = gt::integrate_traction(f);
  const double mu = f.viscosity, a = f.radius;
  EXPECT_NEAR(ft.force[0], -6.0 * kPi * mu * a * 0.3, 1e-10);
  EXPECT_NEAR(gt::stokes_drag(f), -6.0 * kPi * mu * a * 0.3, 1e-14);
  EXPECT_NEAR(ft.force[1], 0.0, 1e-10);
  EXPECT_NEAR(ft.force[2], 0.0, 1e-10);  // no Stokes lift
  EXPECT_NEAR(ft.torque[1], gt::stokes_torque(f), 1e-12);
  EXPECT_NEAR(gt::stokes_torque(f), 2.060e-3, 5e-7);  // base case
  EXPECT_NEAR(ft.torque[0], 0.0, 1e-12);
  EXPECT_NEAR(ft.torque[2], 0.0, 1e-12);
  // Pressure share of the drag: one third.
  const double px = gt::integrate_surface(
      a, [&](const Vec3& n) { return -gt::surface_stress(f, n).pressure * n[0]; });
  EXPECT_NEAR(px, -2.0 * kPi * mu * a * 0.3, 1e-10);
  EXPECT_DOUBLE_EQ(gt::free_rotation_rate(5.0), 2.5);
}

// Camassa's blocking slip: wall shear at the top point changes sign at
// u_s = 4 gamma d_i / 3, i.e. u*_s = 4R/(3(R+1)) = 1 for R = 3.
TEST(StokesIntegrals, BlockingTransition) {
  const double di = 0.015;
  const double ub = gt::blocking_slip_velocity(5.0, di);
  EXPECT_NEAR(ub, 0.1, 1e-15);
  EXPECT_NEAR(ub / (5.0 * (di + 0.005)), 1.0, 1e-14);
  const Vec3 top = {0, 0, 1};
  EXPECT_GT(gt::surface_stress(base(0.999 * ub), top).shear[0], 0.0);
  EXPECT_NEAR(gt::surface_stress(base(ub), top).shear[0], 0.0, 1e-10);
  EXPECT_LT(gt::surface_stress(base(1.001 * ub), top).shear[0], 0.0);
  for (double R : {1.0, 2.0, 4.0}) {
    const double d = 0.005;
    EXPECT_NEAR(gt::blocking_slip_velocity(1.0, R * d) / (R * d + d), 4 * R / (3 * (R + 1)),
                1e-14);
  }
}

// Leading hemisphere: pi mu gamma a^2 = 0.0687 N at every u_s, split into
// pressure +5/4 and shear -1/4.
TEST(StokesIntegrals, LeadingHemisphereLift) {
  for (double us : {0.0, 0.1, 0.5, 2.0}) {
    const auto f = base(us);
    const double expect = kPi * f.viscosity * f.shear_rate * f.radius * f.radius;
    const auto ft = gt::integrate_traction(f, gt::SurfaceRegion::LeadingHemisphere);
    EXPECT_NEAR(ft.force[2], expect, 1e-10) << us;
    EXPECT_NEAR(gt::leading_hemisphere_lift(f), expect, 1e-15);
    const double pz = gt::integrate_surface(
        f.radius, [&](const Vec3& n) { return gt::lift_components(f, n).pressure_z; },
        gt::SurfaceRegion::LeadingHemisphere);
    const double tz = gt::integrate_surface(
        f.radius, [&](const Vec3& n) { return gt::lift_components(f, n).shear_z; },
        gt::SurfaceRegion::LeadingHemisphere);
    EXPECT_NEAR(pz, 1.25 * expect, 1e-10);
    EXPECT_NEAR(tz, -0.25 * expect, 1e-10);
  }
  EXPECT_NEAR(gt::leading_hemisphere_lift(base(0)), 0.0687, 5e-5);
  // u_s < 0: the flow comes from -x, the leading half is n_x < 0, whose
  // lift is (whole sphere) - (n_x > 0).
  const auto f = base(-0.2);
  const double whole = gt::integrate_traction(f).force[2];
  const double pos = gt::integrate_traction(f, gt::SurfaceRegion::LeadingHemisphere).force[2];
  EXPECT_NEAR(gt::leading_hemisphere_lift(f), whole - pos, 1e-10);
  EXPECT_LT(gt::leading_hemisphere_lift(f), 0.0);
}

// F_(P>0, tau=0) is antisymmetric in u_s like F_L.
TEST(StokesIntegrals, PositivePressureLiftAntisymmetric) {
  for (double us : {0.05, 0.2, 0.7}) {
    EXPECT_NEAR(gt::positive_pressure_lift(base(-us)), -gt::positive_pressure_lift(base(us)),
                1e-10);
  }
}

// Table of F_(P>0, tau=0) for the base case (docs/theory.md); u*_s = u_s / 0.1 m/s.
TEST(StokesIntegrals, PositivePressureLiftTable) {
  const double ustar[] = {0.0, 0.5, 1.0, 2.0, 3.0, 5.0};
  const double F[] = {0.0, 0.0098, 0.0313, 0.0654, 0.0772, 0.0829};
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(gt::positive_pressure_lift(base(0.1 * ustar[i])), F[i], 5e-5) << ustar[i];
  }
  // Asymptote 5 pi mu gamma a^2 / 4 = 0.0858 N.
  EXPECT_NEAR(gt::positive_pressure_lift_limit(base(0)), 0.0858, 5e-5);
  EXPECT_NEAR(gt::positive_pressure_lift(base(1e3)) / gt::positive_pressure_lift_limit(base(0)),
              1.0, 1e-3);
  // Converged quadrature: doubling the panels changes nothing visible.
  const auto f = base(0.2);
  EXPECT_NEAR(gt::positive_pressure_lift(f, 400), gt::positive_pressure_lift(f, 1600), 1e-9);
}

// With P0 so large that P > 0 everywhere, the modification is the plain
// pressure lift, which is zero (F_z = 0).
TEST(StokesIntegrals, PositivePressureLiftHighP0) {
  auto f = base(0.3);
  f.pressure = 1e6;
  EXPECT_NEAR(gt::positive_pressure_lift(f), 0.0, 1e-10);
}

// Minimum surface pressure: 28.5 Pa at u_s = 0, -1192 Pa at u*_s = 1,
// -6999 Pa at u*_s = 5 (docs/theory.md, rounded outwards by up to 0.53 Pa).
// An independent grid scan + pattern search of P0 + A n_x - B n_x n_z over
// (theta, phi) gives 28.500, -1191.46606 and -6998.68192 Pa: tolerance
// 0.6 Pa against the rounded values, 1e-4 Pa against the search.
TEST(StokesSurface, MinimumPressure) {
  EXPECT_NEAR(gt::min_surface_pressure(base(0.0)), 28.5, 1e-9);
  EXPECT_NEAR(gt::min_surface_pressure(base(0.1)), -1192.0, 0.6);
  EXPECT_NEAR(gt::min_surface_pressure(base(0.1)), -1191.46606, 1e-4);
  EXPECT_NEAR(gt::min_surface_pressure(base(0.5)), -6999.0, 0.6);
  EXPECT_NEAR(gt::min_surface_pressure(base(0.5)), -6998.68192, 1e-4);
}

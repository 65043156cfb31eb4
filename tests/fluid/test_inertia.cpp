// Finite-Reynolds-number checks (rho_f > 0, u' = 0 on the outer boundary):
// symmetries of the lift, the Oseen drag increase, and the Saffman-type lift
// of the base case against the Shi & Rzehak correlation (paper eq. C.2,
// theory::shi_rzehak_lift).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>

#include "fluid/fluid.hpp"
#include "theory/fluid_lift.hpp"
#include "theory/stokes_sphere.hpp"

namespace gf = granlift::fluid;

namespace {
constexpr double kPi = std::numbers::pi;

// Base case (paper Sec. 3.4, with the paper's rounded eta): d_i = 1.5 cm,
// rho_f = 1450, eta = 77.72, gamma0 = 5, P0 = 1000, domain 200 a; a small
// test grid (40 x 6 x 24, ~10 s per solve) unless a level is given.
granlift::theory::FluidAnalogue base_fluid() {
  granlift::theory::FluidAnalogue f;
  f.radius = 0.0075;
  f.density = 1450.0;
  f.viscosity = 77.72;
  f.shear_rate = 5.0;
  f.pressure = 1000.0;
  return f;
}
gf::Problem base_case(double us, int n_theta = 6, double outer = 200.0) {
  gf::Problem p(base_fluid(), us);
  p.outer_radius = outer;
  if (n_theta > 0) {
    const double dth = 0.5 * kPi / n_theta;
    // Two radial cells per d(theta) in ln r, as the grid levels.
    p.grid_size = gf::GridSize{static_cast<int>(std::lround(2.0 * std::log(outer) / dth)), n_theta, 4 * n_theta};
  }
  p.field_points = 21;
  return p;
}
bool long_tests() {
  const char* e = std::getenv("GRANLIFT_LONG_TESTS");
  return e && std::string(e) == "1";
}
}  // namespace

TEST(FluidInertia, LiftIsOddInSlipAndMatchesShiRzehak) {
  const gf::Result rp = gf::solve(base_case(0.2));
  const gf::Result rm = gf::solve(base_case(-0.2));
  std::printf("F_L(+0.2) = %.6g N, F_L(-0.2) = %.6g N, drag %.6g N, %d iterations, %.1f s\n", rp.lift,
              rm.lift, rp.drag, rp.iterations, rp.seconds);
  // Rotation by pi about y maps the grid and the problem onto itself with
  // u_s -> -u_s, so the antisymmetry holds to round-off.
  EXPECT_NEAR(rp.lift, -rm.lift, 1e-9 * std::abs(rp.lift));
  EXPECT_NEAR(rp.drag, -rm.drag, 1e-9 * std::abs(rp.drag));
  // Shi & Rzehak (paper eq. C.2/C.3): -0.0496 N.
  const double shi = granlift::theory::shi_rzehak_lift(base_fluid(), 0.2);
  EXPECT_LT(std::abs(rp.lift - shi) / std::abs(shi), 0.10);
  EXPECT_LT(rp.lift, 0.0);  // towards the streamlines moving against the slip
}

TEST(FluidInertia, NoLiftWithoutShear) {
  gf::Problem p = base_case(0.2);
  p.shear_rate = 0.0;
  const gf::Result r = gf::solve(p);
  std::printf("gamma0 = 0: F_z/F_x = %.2e\n", r.lift / r.drag);
  EXPECT_LT(std::abs(r.lift) / std::abs(r.drag), 1e-10);
}

TEST(FluidInertia, OseenDragIncrease) {
  // Uniform flow (gamma0 = 0) at Re_p = rho u d / eta = 0.1: Oseen's
  // F = 6 pi eta a u (1 + 3 Re_p / 16). At this Re the standard correlation
  // (Clift, Grace & Weber: 0.1315 Re^(0.82-0.05 log10 Re)) is 5% below
  // Oseen. The increase is measured against a Stokes solve on the same grid
  // with the exact Stokes disturbance on the outer boundary (so that the
  // container effect of the zero-velocity boundary, +9a/4R, drops out), and
  // the domain is 1000 a = 50 Oseen lengths 2a/Re_p.
  const granlift::theory::FluidAnalogue f = base_fluid();
  const double Re = 0.1, d = 2.0 * f.radius, eta = f.viscosity, rho = f.density;
  const double u = Re * eta / (rho * d);
  gf::Problem pr = base_case(u, 6, 1000.0);
  pr.shear_rate = 0.0;
  gf::Problem p0 = pr;
  p0.density = 0.0;
  p0.outer = gf::OuterBoundary::Stokes;
  const gf::Result r = gf::solve(pr), r0 = gf::solve(p0);
  const double inc = r.drag / r0.drag - 1.0, oseen = 3.0 * Re / 16.0;
  const granlift::theory::StokesShearFlow stokes{eta, f.radius, 0.0, u, f.pressure};
  std::printf("Re_p = %.2f: drag %.6g vs Stokes %.6g (exact %.6g), increase %.4f, Oseen %.4f\n", Re, r.drag,
              r0.drag, granlift::theory::stokes_drag(stokes), inc, oseen);
  EXPECT_LT(std::abs(inc - oseen) / oseen, 0.10);
}

TEST(FluidInertia, FieldIsSampledOnTheSymmetryPlane) {
  gf::Problem p = base_case(0.1);
  p.nonlinear = false;
  const gf::Result r = gf::solve(p);
  ASSERT_FALSE(r.field.empty());
  for (const auto& f : r.field) {
    ASSERT_GE(std::hypot(f.x, f.z), p.radius);
    // Far from the intruder the flow is the imposed shear.
    if (std::hypot(f.x, f.z) > 9.0 * p.radius) {
      EXPECT_NEAR(f.u, p.shear_rate * f.z - p.slip_velocity, 0.1 * std::abs(p.slip_velocity) + 0.02);
    }
  }
}

TEST(FluidInertia, LiftDoesNotGrowWithOuterRadius) {
  // Guards the limit on the far-field artificial viscosity (docs/fluid.md,
  // "Far field"): unlimited, it grows like r^2, the far field loses its
  // inertial screening and the lift grows like ln R_out (+18 % from 800a to
  // 1600a at u_s = 0.5 on this grid). Limited to 2 eta the lift is
  // domain-independent there (-0.2 %).
  const gf::Result r8 = gf::solve(base_case(0.5, 6, 800.0));
  const gf::Result r16 = gf::solve(base_case(0.5, 6, 1600.0));
  std::printf("u_s = 0.5: F_L(800a) = %.6g N, F_L(1600a) = %.6g N (%+.2f %%), %.1f + %.1f s\n", r8.lift,
              r16.lift, 100.0 * (r16.lift / r8.lift - 1.0), r8.seconds, r16.seconds);
  EXPECT_LT(std::abs(r16.lift / r8.lift - 1.0), 0.03);
  EXPECT_LT(std::abs(r16.drag / r8.drag - 1.0), 0.01);
  // Shi & Rzehak at u_s = 0.5: -0.0978 N; the large-domain value of this
  // grid is 8.5 % above it.
  EXPECT_LT(std::abs(r16.lift / granlift::theory::shi_rzehak_lift(base_fluid(), 0.5) - 1.0), 0.15);
}

TEST(FluidInertia, OutflowConditionIsOddAndCloseToZeroCondition) {
  // With u' = 0 only on the inflow part of r = R_out and n x omega' = 0,
  // Pi = 0 on the outflow part the lift at 200a moves by +2.0 % (40 x 6 x 24,
  // u_s = 0.05; docs/fluid.md, "Outer condition"). The inflow/outflow
  // pattern follows u_inf, so the rotation by pi about y still maps u_s onto
  // -u_s.
  gf::Problem p = base_case(0.05);
  gf::Problem q = p;
  q.outer = gf::OuterBoundary::Outflow;
  gf::Problem qm = q;
  qm.slip_velocity = -0.05;
  const gf::Result r0 = gf::solve(p), r = gf::solve(q), rm = gf::solve(qm);
  std::printf("F_L at 200a: u' = 0 %.6g N, outflow %.6g N (%+.2f %%), outflow at -u_s %.6g N\n", r0.lift,
              r.lift, 100.0 * (r.lift / r0.lift - 1.0), rm.lift);
  EXPECT_NEAR(r.lift, -rm.lift, 1e-9 * std::abs(r.lift));
  EXPECT_LT(std::abs(r.lift / r0.lift - 1.0), 0.04);
  EXPECT_LT(std::abs(r.drag / r0.drag - 1.0), 0.01);
}

// ---- opt-in long validations (GRANLIFT_LONG_TESTS=1): production grids.
TEST(FluidLong, CoarseLevelMatchesShiRzehak) {
  if (!long_tests()) GTEST_SKIP() << "set GRANLIFT_LONG_TESTS=1";
  for (const double us : {0.05, 0.1, 0.2, 0.3, 0.5}) {
    gf::Problem p = base_case(us, 0);
    p.grid = gf::GridLevel::Coarse;
    const gf::Result r = gf::solve(p);
    const double shi = granlift::theory::shi_rzehak_lift(base_fluid(), us);
    std::printf("u_s %.2f: F_L %.5g (Shi %.4g, %+.1f%%) %.0f s\n", us, r.lift, shi,
                100.0 * (r.lift / shi - 1.0), r.seconds);
    EXPECT_LT(std::abs(r.lift / shi - 1.0), 0.05);
  }
}

// Exact-Stokes checks (rho_f = 0) of the spherical-grid solver against the
// closed forms of theory/stokes_sphere.hpp, which the solver uses only as
// outer boundary data: drag, torque, zero lift, surface pressure and wall
// shear, leading-hemisphere and (P>0, tau=0) lifts, free-slip drag. The
// exact disturbance is imposed at R_out = 3a so that only the
// discretisation error is measured (the domain is tested in test_inertia).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "fluid/fluid.hpp"
#include "theory/stokes_sphere.hpp"

namespace gf = granlift::fluid;
namespace gt = granlift::theory;

namespace {
constexpr double kPi = std::numbers::pi;

// Base case of the paper (Sec. 3.4, with the paper's rounded eta):
// a = 7.5 mm, eta = 77.72 Pa s, gamma0 = 5, P0 = 1000 Pa; rho_f = 0.
gf::Problem stokes_case(int n_theta, double us = 0.2) {
  gt::FluidAnalogue f;
  f.radius = 0.0075;
  f.viscosity = 77.72;
  f.density = 1450.0;
  f.shear_rate = 5.0;
  f.pressure = 1000.0;
  gf::Problem p(f, us);
  p.density = 0.0;
  p.outer_radius = 3.0;
  p.outer = gf::OuterBoundary::Stokes;
  // 1.5 n_theta radial cells over [a, 3a] (two per d(theta) in ln r, as the
  // grid levels): every spacing scales exactly with 1/n_theta, so the
  // observed orders below are measured at a known refinement ratio.
  p.grid_size = gf::GridSize{3 * n_theta / 2, n_theta, 4 * n_theta};
  p.field_points = 11;
  return p;
}
double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }
gt::StokesShearFlow theory_flow(const gf::Problem& p) {
  return {p.viscosity, p.radius, p.shear_rate, p.slip_velocity, p.pressure};
}

// Surface-pressure error: max |P - P_exact| over the surface cells relative
// to max |P_exact - P0|, and the area-weighted RMS error relative to the RMS
// of P_exact - P0. P_exact is taken at the cell's reported normal (the
// direction of its area centroid, where a cell-average pressure lives).
struct Errors {
  double p_max = 0, p_rms = 0, shear_rms = 0;
};
Errors surface_errors(const gf::Problem& p, const gf::Result& r) {
  const gt::StokesShearFlow flow = theory_flow(p);
  double emax = 0, pmax = 0, e2 = 0, p2 = 0, s2 = 0, t2 = 0;
  for (const auto& c : r.surface) {
    const double dP = gt::surface_stress(flow, {c.nx, c.ny, c.nz}).pressure - p.pressure;
    const double e = c.pressure - (p.pressure + dP);
    emax = std::max(emax, std::abs(e));
    pmax = std::max(pmax, std::abs(dP));
    e2 += e * e * c.area;
    p2 += dP * dP * c.area;
    // Exact viscous traction t + P n (the wall shear of surface_stress) at
    // the cell centre (theta, phi), where the solver evaluates the wall shear.
    const gt::Vec3 n{std::sin(c.theta) * std::sin(c.phi), std::cos(c.theta), std::sin(c.theta) * std::cos(c.phi)};
    const gt::Vec3 tau = gt::surface_stress(flow, n).shear;
    const double tx = tau[0], ty = tau[1], tz = tau[2];
    const double ex = c.shear_x - tx, ey = c.shear_y - ty, ez = c.shear_z - tz;
    s2 += (ex * ex + ey * ey + ez * ez) * c.area;
    t2 += (tx * tx + ty * ty + tz * tz) * c.area;
  }
  return {emax / pmax, std::sqrt(e2 / p2), std::sqrt(s2 / t2)};
}
double order(double e_coarse, double e_fine) { return std::log(e_coarse / e_fine) / std::log(12.0 / 8.0); }

// ctest runs every TEST in its own process, so the checks that share the two
// solves (12 x 8 x 32 and 18 x 12 x 48 cells; ~3 s + ~60 s) are one TEST
// with one block each.
struct Shared {
  gf::Problem coarse = stokes_case(8), fine = stokes_case(12);
  gf::Result rc, rf;
};
}  // namespace

TEST(FluidStokes, ExactStokesChecksOnTwoGrids) {
  Shared sh;
  sh.rc = gf::solve(sh.coarse);
  sh.rf = gf::solve(sh.fine);
  const gf::Problem& p = sh.fine;
  const gf::Result& rf = sh.rf;
  const gt::StokesShearFlow flow = theory_flow(p);
  const double kDrag = gt::stokes_drag(flow);
  const double kTorque = gt::stokes_torque(flow);
  const double kLead = gt::leading_hemisphere_lift(flow);  // 0.0687 N
  {
    SCOPED_TRACE("drag within 1% of -6 pi eta a u_s, converging at second order");
    std::printf("drag %.6g -> %.6g N, exact %.6g N, rel. error %.2e -> %.2e (%.1f s, %.3f GB est.)\n",
                sh.rc.drag, rf.drag, kDrag, rel(sh.rc.drag, kDrag), rel(rf.drag, kDrag), rf.seconds,
                rf.estimate.memory_bytes / 1e9);
    EXPECT_LT(rel(rf.drag, kDrag), 0.01);
    // Measured order 1.96 (docs/fluid.md, "Verification").
    EXPECT_GT(order(rel(sh.rc.drag, kDrag), rel(rf.drag, kDrag)), 1.8);
  }
  {
    SCOPED_TRACE("torque within 2% of 4 pi eta a^3 gamma0");
    std::printf("torque %.6g N m, exact %.6g, rel. error %.2e\n", rf.torque_y, kTorque, rel(rf.torque_y, kTorque));
    EXPECT_LT(rel(rf.torque_y, kTorque), 0.02);
  }
  {
    // The grid maps onto itself under x -> -x and z -> -z; Stokes flow then
    // has F_z = 0 to round-off, whatever the resolution.
    SCOPED_TRACE("lift vanishes by symmetry");
    for (const gf::Result* r : {&sh.rc, &sh.rf}) {
      std::printf("|F_z/F_x| = %.2e\n", std::abs(r->lift / r->drag));
      EXPECT_LT(std::abs(r->lift) / std::abs(r->drag), 1e-10);
    }
  }
  {
    SCOPED_TRACE("surface pressure and wall shear within 3% and converging at second order");
    const Errors e1 = surface_errors(sh.coarse, sh.rc), e2 = surface_errors(sh.fine, sh.rf);
    // Grids 12x8x32 -> 18x12x48 (every spacing / 1.5): P rms 1.17 % ->
    // 0.53 % (order 1.97), P max 2.05 % -> 1.49 % (0.79: the maximum sits in
    // the pole ring, where the wedge-shaped cells are first order;
    // docs/fluid.md), shear rms 1.91 % -> 0.88 % (1.91).
    std::printf("surface P error: max %.4f -> %.4f (order %.2f), rms %.4f -> %.4f (order %.2f); "
                "wall shear rms %.4f -> %.4f (order %.2f)\n",
                e1.p_max, e2.p_max, order(e1.p_max, e2.p_max), e1.p_rms, e2.p_rms, order(e1.p_rms, e2.p_rms),
                e1.shear_rms, e2.shear_rms, order(e1.shear_rms, e2.shear_rms));
    EXPECT_LT(e2.p_max, 0.03);
    EXPECT_LT(e2.p_rms, 0.01);
    EXPECT_GT(order(e1.p_rms, e2.p_rms), 1.8);
    EXPECT_LT(e2.shear_rms, 0.02);
    EXPECT_GT(order(e1.shear_rms, e2.shear_rms), 1.8);
  }
  {
    SCOPED_TRACE("leading-hemisphere lift within 1% of pi eta gamma0 a^2");
    // F_LH is the small remainder (3 % of the drag) of cancelling tractions;
    // measured -5.0 % -> -2.2 % (order 2.0) on the two grids. The check is on
    // the Richardson extrapolation of the two (second order, shown above),
    // and the finer grid alone within 3 %.
    const double f1 = sh.rc.lift_leading_hemisphere, f2 = rf.lift_leading_hemisphere;
    const double fx = (2.25 * f2 - f1) / 1.25;
    std::printf("F_LH %.6g -> %.6g N, extrapolated %.6g, exact %.6g, rel. errors %.2e %.2e %.2e; F_(P>0) %.6g N\n",
                f1, f2, fx, kLead, rel(f1, kLead), rel(f2, kLead), rel(fx, kLead), rf.lift_positive_pressure);
    EXPECT_LT(rel(fx, kLead), 0.01);
    EXPECT_LT(rel(f2, kLead), 0.03);
    EXPECT_GT(order(rel(f1, kLead), rel(f2, kLead)), 1.5);
    // (P>0, tau=0) lift at u*_s = 2, P0 = 1000 Pa: 0.0654 N. The P > 0
    // region is resolved cell by cell: 5%.
    EXPECT_LT(rel(rf.lift_positive_pressure, gt::positive_pressure_lift(flow)), 0.05);
  }
  {
    // Full sphere (mirrored half), areas sum to 4 pi a^2, sigma_z = P_z +
    // tau_z, and the map integrates to the reported lift.
    SCOPED_TRACE("surface map consistent");
    const auto& s = rf.surface;
    const auto& g = *p.grid_size;
    ASSERT_EQ(s.size(), static_cast<size_t>(2 * g.n_theta * g.n_phi));
    double area = 0, fz = 0;
    for (const auto& c : s) {
      area += c.area;
      fz += c.sigma_z * c.area;
      EXPECT_NEAR(c.sigma_z, c.P_z + c.tau_z, 1e-9 * (std::abs(c.P_z) + 1.0));
      EXPECT_NEAR(c.nx * c.nx + c.ny * c.ny + c.nz * c.nz, 1.0, 1e-12);
    }
    EXPECT_NEAR(area, 4.0 * kPi * p.radius * p.radius, 1e-12);
    EXPECT_NEAR(fz, rf.lift, 1e-9);
    EXPECT_FALSE(rf.field.empty());
  }
}

TEST(FluidStokesFreeSlip, DragWithinOnePercent) {
  // Free-slip (bubble) sphere in uniform flow: F_x = -4 pi eta a u_s
  // (Hadamard-Rybczynski with zero inner viscosity); its Stokeslet is imposed
  // at R_out.
  // The free-slip wall pressure and normal stress need twice the radial
  // resolution of the no-slip case: 10 radial cells over [a, 2.2a]
  // (measured: n_theta = 10 with the default 7 cells over [a, 3a] is 1.5% low).
  gf::Problem p = stokes_case(10);
  p.outer_radius = 2.2;
  p.grid_size = gf::GridSize{10, 10, 40};
  p.shear_rate = 0.0;
  p.wall = gf::Wall::FreeSlip;
  const gf::Result r = gf::solve(p);
  const double exact = gt::free_slip_drag(theory_flow(p));
  std::printf("free-slip drag %.6g N, exact %.6g, rel. error %.2e\n", r.drag, exact, rel(r.drag, exact));
  EXPECT_LT(rel(r.drag, exact), 0.01);
}

TEST(FluidEstimate, RefusesGridsOverTheMemoryLimit) {
  gf::Problem p = stokes_case(6);
  p.memory_limit = 1e6;  // 1 MB
  try {
    gf::solve(p);
    FAIL() << "expected FluidError";
  } catch (const gf::FluidError& e) {
    EXPECT_NE(std::string(e.what()).find("memory limit"), std::string::npos) << e.what();
  }
  const gf::Estimate est = gf::estimate(stokes_case(6));
  EXPECT_GT(est.memory_bytes, 1e6);
  EXPECT_GT(est.unknowns, 0);
}

TEST(FluidEstimate, RejectsBadGrids) {
  gf::Problem p = stokes_case(6);
  p.grid_size = gf::GridSize{10, 6, 26};  // n_phi not a multiple of 4
  EXPECT_THROW(gf::grid_size(p), gf::FluidError);
  p = stokes_case(6);
  p.outer_radius = 1.5;
  EXPECT_THROW(gf::grid_size(p), gf::FluidError);
}

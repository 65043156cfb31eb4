#pragma once
// Stokes flow past a fixed, non-rotating sphere in the linear shear
// u_inf = (gamma0 z - u_s) e_x (docs/theory.md, "theory/stokes_sphere.hpp"):
// the exact field, the surface pressure and traction, and the lift/drag/
// torque integrals the paper's fluid comparison uses (Sec. 3.3-3.4:
// leading-hemisphere and (P>0, tau=0) modifications, Camassa's blocking
// transition, free rotation omega = gamma0/2). The field is the classical
// superposition of a uniform stream (Stokes 1851), a pure strain and a
// rotation past a rigid sphere (e.g. Happel & Brenner 1965, ch. 4).
//
// The fluid solver (src/fluid) takes its outer boundary data for its exact
// Stokes checks from here, and its tests compare with these closed forms.
//
// Frame: sphere centre at the origin, x streamwise, z lift (gradient)
// direction, y spanwise; n is the outward unit normal.
#include <array>
#include <cstddef>
#include <functional>

namespace granlift::theory {

using Vec3 = std::array<double, 3>;

struct StokesShearFlow {
  double viscosity = 0.0;      // eta, Pa s
  double radius = 0.0;         // a, m
  double shear_rate = 0.0;     // gamma0, 1/s
  double slip_velocity = 0.0;  // u_s, m/s: far-field fluid velocity at z=0 is -u_s
  double pressure = 0.0;       // P0, background pressure, Pa
};
// Throws std::invalid_argument naming the field (eta, a must be positive;
// all finite).
void validate(const StokesShearFlow& f);

// Exact Stokes field for any x with |x| >= a (x relative to the sphere
// centre), with U = -u_s e_x, E = (gamma0/2)(e_x e_z + e_z e_x) and
// Omega = (0, gamma0/2, 0):
//   u - u_inf = -U (3a/4r + a^3/4r^3) - x (U.x)(3a/4r^3 - 3a^3/4r^5)
//               - E.x a^5/r^5 - (5/2) x (x.E.x) r^-2 (a^3/r^3 - a^5/r^5)
//               - Omega x x a^3/r^3,
//   p = P0 - (3/2) eta a U.x / r^3 - 5 eta a^3 x.E.x / r^5.
// stokes_disturbance_velocity is u - u_inf; stokes_velocity is u.
Vec3 stokes_disturbance_velocity(const StokesShearFlow& f, const Vec3& x);
Vec3 stokes_velocity(const StokesShearFlow& f, const Vec3& x);
double stokes_pressure(const StokesShearFlow& f, const Vec3& x);
// The far field u_inf = (gamma0 z - u_s, 0, 0).
Vec3 shear_flow_velocity(const StokesShearFlow& f, const Vec3& x);

// Free-slip (zero-viscosity bubble) sphere in the uniform part of the flow
// only, U = -u_s e_x (Hadamard 1911, Rybczynski 1911, inner viscosity zero):
// a Stokeslet, u - U = -(a/2)(U/r + x (U.x)/r^3), with drag
// F_x = -4 pi eta a u_s. The shear (strain) part is not included; the
// rotation part needs no disturbance on a free-slip sphere.
Vec3 free_slip_disturbance_velocity(const StokesShearFlow& f, const Vec3& x);
double free_slip_drag(const StokesShearFlow& f);

// Stress state on the no-slip surface at outward normal n (normalised inside).
struct SurfaceStress {
  double pressure = 0.0;       // P = P0 + (3 eta u_s / 2a) n_x - 5 eta gamma n_x n_z
  Vec3 traction{};             // t = sigma . n
  double normal_stress = 0.0;  // t . n  (= -P: no viscous normal stress on a rigid wall)
  Vec3 shear{};                // wall shear tau = t + P n  (tangential part of t)
};
SurfaceStress surface_stress(const StokesShearFlow& f, const Vec3& n);

// The lift-direction (z) parts of the traction at n:
//   sigma_z = t_z = -P0 n_z + eta gamma n_x,  P_z = -P n_z,  tau_z = sigma_z - P_z.
struct LiftComponents {
  double sigma_z = 0.0, pressure_z = 0.0, shear_z = 0.0;
};
LiftComponents lift_components(const StokesShearFlow& f, const Vec3& n);

// ---- Closed-form integrals ----
// Drag F_x = -6 pi eta a u_s (the pressure share is one third of it).
double stokes_drag(const StokesShearFlow& f);
// Torque T_y = 4 pi eta a^3 gamma0 on the non-rotating sphere.
double stokes_torque(const StokesShearFlow& f);
// Torque-free rotation rate about +y, omega = gamma0/2 (from
// T = 8 pi eta a^3 (Omega - omega), Omega = gamma0/2).
double free_rotation_rate(double shear_rate);
// Slip at which the wall shear at the top point, eta (4 gamma - 3 u_s / 2a),
// changes sign: u_s = 8 gamma a / 3 = 4 gamma d_i / 3 (Camassa et al. 2011,
// the blocking -> no-blocking transition; paper Sec. 3.3).
double blocking_slip_velocity(double shear_rate, double intruder_diameter);
// Leading-hemisphere lift (paper Sec. 3.3 modification): the traction
// integrated over the half facing the incoming flow only. For u_s >= 0
// that is n_x > 0 and F_LH = int_{n_x>0} t_z dS = pi eta gamma a^2,
// independent of u_s and P0; for u_s < 0 it is n_x < 0 and F_LH = -pi eta
// gamma a^2 (antisymmetric like F_L, paper Sec. 3.1).
double leading_hemisphere_lift(const StokesShearFlow& f);
// The u_s -> infinity limit of the (P>0, tau=0) lift, 5 pi eta gamma a^2 / 4.
double positive_pressure_lift_limit(const StokesShearFlow& f);

// ---- Surface quadrature ----
// Integral of g(n) over the sphere surface (area element a^2 dS_unit),
// or over the hemisphere n_x > 0 (`LeadingHemisphere`: the leading side
// for u_s >= 0). Parametrised about the x axis as
// n = (c, rho cos phi, rho sin phi), rho = sqrt(1-c^2), dS = a^2 dc dphi
// (Archimedes), with composite Gauss–Legendre (8 points x `panels`) in c and
// in phi; exact to round-off for polynomials in n of low degree.
enum class SurfaceRegion { Whole, LeadingHemisphere };
double integrate_surface(double radius, const std::function<double(const Vec3&)>& g,
                         SurfaceRegion region = SurfaceRegion::Whole, std::size_t panels = 16);
// Total force and torque (about the centre) of the traction field.
struct ForceTorque {
  Vec3 force{}, torque{};
};
ForceTorque integrate_traction(const StokesShearFlow& f,
                               SurfaceRegion region = SurfaceRegion::Whole,
                               std::size_t panels = 16);

// The (P>0, tau=0) modification (paper Sec. 3.3, fig. 11c): only the
// positive part of the pressure acts, and no shear,
//   F = -int_{P>0} P n_z dS.
// For each s the set {psi : P > 0} is found exactly (bracketed roots of the
// trigonometric polynomial P, refined by bisection) and the psi integral is
// done in closed form; the s integral is composite Gauss–Legendre with
// `panels` panels. 0 at u_s = 0 when P0 > 2.5 eta gamma.
double positive_pressure_lift(const StokesShearFlow& f, std::size_t panels = 400);
// Minimum surface pressure (28.5 Pa at u_s = 0 for the paper's base case).
double min_surface_pressure(const StokesShearFlow& f);

}  // namespace granlift::theory

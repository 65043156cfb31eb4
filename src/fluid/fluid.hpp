#pragma once
// Steady incompressible Navier-Stokes flow past a fixed, non-rotating sphere
// in the linear shear flow u_inf = (gamma0 z - u_s, 0, 0): the fluid analogue
// of the granular intruder (He et al., JFM, Sec. 3.4 and Appendix C).
//
// Method (docs/fluid.md): staggered (MAC) finite volumes on a body-fitted
// spherical grid whose polar axis is the vorticity axis y, solved on the
// half y >= 0 with symmetry on y = 0. The viscous term is the mimetic
// curl-curl form mu curl curl u' (exact for div u' = 0), inertia the
// rotational form rho (omega x u) with the Bernoulli head in the pressure.
// The linear Oseen-type operator is factorised once (UMFPACK); the small
// term rho omega' x u' is iterated by defect correction.
//
// Files: grid (grid.*), stencils and assembly (discretisation.*), sparse LU
// (sparse_lu.*), the solve loop (solve.cpp), forces, surface map, plane
// field and their CSV files (post_processing.*), Problem checks (problem.cpp).
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "theory/fluid_lift.hpp"

namespace granlift::fluid {

enum class Wall { NoSlip, FreeSlip };
enum class GridLevel { Coarse, Medium, Fine };
// Outer boundary at r = R_out: u' = 0; or the exact Stokes disturbance
// (theory/stokes_sphere.hpp; only meaningful for rho_f = 0 checks, where it
// removes the domain-size error so that only discretisation error remains);
// or Outflow: u' = 0 only where u_inf flows in (u_inf . e_r <= 0) and the
// natural condition of the curl-curl form, n x omega' = 0 and head Pi = 0,
// where it flows out (docs/fluid.md, "Outer condition").
enum class OuterBoundary { Zero, Stokes, Outflow };

// Cells of the half-domain grid: n_r radial (logarithmic), n_theta polar over
// [0, pi/2] (uniform), n_phi azimuthal over [0, 2 pi) (uniform, multiple of 4).
struct GridSize {
  int n_r = 0;
  int n_theta = 0;
  int n_phi = 0;
};

struct Problem {
  // The flow of a fluid analogue (theory::granular_fluid_analogue for a
  // case: rho_f = rho phi, eta = mu(I) P0/gamma0, a = d_i/2) at slip u_s.
  Problem(const theory::FluidAnalogue& fluid, double slip_velocity);

  double radius;         // a, m
  double density;        // rho_f, kg/m3 (0 = Stokes flow)
  double viscosity;      // eta, Pa s
  double shear_rate;     // gamma0, 1/s
  double slip_velocity;  // u_s, m/s (far field is gamma0 z - u_s)
  double pressure;       // P0, Pa: far-field mean pressure

  Wall wall = Wall::NoSlip;
  GridLevel grid = GridLevel::Coarse;
  std::optional<GridSize> grid_size;  // overrides `grid` when set
  double outer_radius = 200.0;        // R_out / a
  // Radial stretching: first cells wall_stretch times the mean d(ln r),
  // ln(r/a) = ln(R_out/a) (c xi + (1-c) xi^2); 1 = purely logarithmic.
  double wall_stretch = 0.5;
  OuterBoundary outer = OuterBoundary::Zero;
  // Hybrid upwinding: where the cell Peclet number rho |u_inf| h / eta
  // exceeds 2 the viscosity is raised to rho |u_inf| h / 2 (far field only),
  // but to at most upwind_limit * eta (>= 1). Without the limit the added
  // viscosity would grow like r^2 and add a spurious lift growing like
  // ln R_out (docs/fluid.md, "Far field"). upwind = false: central.
  bool upwind = true;
  double upwind_limit = 2.0;
  bool nonlinear = true;        // iterate rho omega' x u' (else Oseen-linear)
  int max_iterations = 60;
  double tolerance = 1e-10;     // relative change of the solution, max norm
  double memory_limit = 12e9;   // bytes; solve() refuses larger estimates
  double field_half_width = 10.0;  // y = 0 sampling window |x|,|z| <= this * a
  int field_points = 81;           // per direction
};

// Memory and time the solve is expected to take (from UMFPACK's symbolic
// analysis of the assembled matrix, before any factorisation).
struct Estimate {
  GridSize grid;
  long unknowns = 0;
  long nonzeros = 0;
  double memory_bytes = 0.0;  // peak, factorisation included
  double flops = 0.0;         // LU factorisation
  double seconds = 0.0;       // rough wall-time estimate
};

// One surface cell of the full sphere. Angles on the solver's grid: theta is
// the polar angle from +y (the spin axis), phi the azimuth from +z towards +x,
// so n = (sin th sin ph, cos th, sin th cos ph). Stresses in Pa, area in m2.
struct SurfaceCell {
  double theta = 0, phi = 0;
  double nx = 0, ny = 0, nz = 0;
  double area = 0;
  double pressure = 0;                    // P (absolute, includes P0)
  double shear_x = 0, shear_y = 0, shear_z = 0;  // viscous traction t + P n
  double P_z = 0;      // -P n_z
  double tau_z = 0;    // shear_z
  double sigma_z = 0;  // P_z + tau_z = t_z
};

// y = 0 plane sample (total velocity in the intruder frame, absolute P).
struct FieldPoint {
  double x = 0, z = 0, u = 0, w = 0, p = 0;
};

struct Result {
  double lift = 0;      // F_z, N
  double drag = 0;      // F_x, N (negative: along -x, the incoming flow)
  double torque_y = 0;  // T_y, N m
  double lift_leading_hemisphere = 0;  // int_{n_x>0} t_z dS
  double lift_positive_pressure = 0;   // -int_{P>0} P n_z dS
  std::vector<SurfaceCell> surface;
  std::vector<FieldPoint> field;
  Estimate estimate;
  int iterations = 0;
  double last_change = 0;   // relative change at the last iteration
  double seconds = 0;       // wall time of solve()
};

struct FluidError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Progress: stage name, fraction done in [0,1], estimated seconds left.
using Progress = std::function<void(std::string_view stage, double fraction, double eta_s)>;

// Grid of a problem (level scaled to the outer radius). Throws FluidError.
GridSize grid_size(const Problem& p);
// Checks the problem and runs the symbolic analysis only. Throws FluidError.
Estimate estimate(const Problem& p);
// Full solve. Throws FluidError (bad problem, memory estimate over limit,
// singular matrix, no convergence).
Result solve(const Problem& p, const Progress& progress = {});

// CSV writers used by `granlift fluid` (columns documented in docs/fluid.md).
void write_surface_csv(const std::string& path, const std::vector<SurfaceCell>& s);
void write_field_csv(const std::string& path, const std::vector<FieldPoint>& f);

}  // namespace granlift::fluid

// A Problem from the case's fluid analogue, and its checks.
#include <cmath>
#include <string>

#include "fluid/problem_check.hpp"

namespace granlift::fluid {

Problem::Problem(const theory::FluidAnalogue& fluid, double slip)
    : radius(fluid.radius),
      density(fluid.density),
      viscosity(fluid.viscosity),
      shear_rate(fluid.shear_rate),
      slip_velocity(slip),
      pressure(fluid.pressure) {}

void check_problem(const Problem& p) {
  auto require = [](bool ok, const char* field, double value, const char* allowed) {
    if (!ok) throw FluidError(std::string("fluid: ") + field + " = " + std::to_string(value) + " must be " + allowed);
  };
  require(p.radius > 0, "radius a", p.radius, "> 0 (m)");
  require(p.viscosity > 0, "viscosity eta", p.viscosity, "> 0 (Pa s)");
  require(p.density >= 0, "density rho_f", p.density, ">= 0 (kg/m3; 0 is Stokes flow)");
  require(std::isfinite(p.shear_rate), "shear rate gamma0", p.shear_rate, "finite (1/s)");
  require(std::isfinite(p.slip_velocity), "slip velocity u_s", p.slip_velocity, "finite (m/s)");
  require(std::isfinite(p.pressure), "pressure P0", p.pressure, "finite (Pa)");
  require(p.outer_radius > 2.0, "outer radius", p.outer_radius, "> 2 (in units of a)");
  require(p.memory_limit > 0, "memory limit", p.memory_limit, "> 0 (bytes)");
  require(p.wall_stretch > 0.0 && p.wall_stretch <= 1.0, "wall_stretch", p.wall_stretch, "in (0, 1]");
  require(p.upwind_limit >= 1.0, "upwind_limit", p.upwind_limit, ">= 1 (in units of eta)");
}

}  // namespace granlift::fluid

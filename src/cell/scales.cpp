#include "cell/scales.hpp"

#include <cmath>
#include <numbers>

#include "theory/granular_scaling.hpp"

namespace granlift::cell {

CellScales cell_scales(const io::CaseSpec& c) {
  CellScales s;
  s.d = c.bed.diameter;
  s.d_i = c.intruder_diameter();
  s.inertial_number = theory::inertial_number(c.flow.shear_rate, s.d, c.flow.pressure, c.bed.density);
  s.mu_I = theory::mu_of_I(s.inertial_number);
  s.viscosity = theory::granular_viscosity(s.mu_I, c.flow.pressure, c.flow.shear_rate);
  s.controller_gain = theory::controller_gain(c.controller.gain, c.flow.pressure, s.d,
                                              s.inertial_number, c.flow.shear_rate);
  // Rayleigh time pi r sqrt(rho/G) / (0.1631 nu + 0.8766), smallest particle.
  const double nu = c.material.poisson_ratio;
  const double G = c.material.youngs_modulus / (2.0 * (1.0 + nu));
  const double rmin = 0.5 * s.d * (1.0 - c.bed.polydispersity);
  s.rayleigh_time = std::numbers::pi * rmin * std::sqrt(c.bed.density / G) / (0.1631 * nu + 0.8766);
  s.lift_scale = theory::lift_force_scale(c.flow.pressure, s.d_i, s.d);
  s.slip_scale = theory::slip_velocity_scale(c.flow.shear_rate, s.d_i, s.d);
  s.length = c.domain.length * s.d_i;
  s.width = c.domain.width * s.d_i;
  s.height = c.domain.height * s.d_i;
  return s;
}

}  // namespace granlift::cell

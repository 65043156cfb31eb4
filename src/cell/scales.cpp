#include "cell/scales.hpp"

#include "contact/material.hpp"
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
  // Rayleigh time of the smallest bed particle (the shortest).
  s.rayleigh_time = contact::rayleigh_time(0.5 * s.d * (1.0 - c.bed.polydispersity), c.bed.density,
                                           c.material.youngs_modulus, c.material.poisson_ratio);
  s.lift_scale = theory::lift_force_scale(c.flow.pressure, s.d_i, s.d);
  s.slip_scale = theory::slip_velocity_scale(c.flow.shear_rate, s.d_i, s.d);
  s.length = c.domain.length * s.d_i;
  s.width = c.domain.width * s.d_i;
  s.height = c.domain.height * s.d_i;
  return s;
}

}  // namespace granlift::cell

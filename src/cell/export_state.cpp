#include "cell/export_state.hpp"

namespace granlift::cell {

io::LammpsState lammps_state(const ShearCell& cell, double skin) {
  const auto& sim = cell.sim();
  const auto& c = cell.spec();
  const auto now = cell.sample();
  io::LammpsState s;
  s.particles = &sim.particles;
  s.box = sim.box;
  s.time = sim.time;
  s.time_step = sim.dt;
  // The walls' shear velocity at their planes, +-gamma0 z_top + u0.
  s.top_wall_velocity = c.flow.shear_rate * now.z_top + c.u0();
  s.bottom_wall_velocity = -c.flow.shear_rate * now.z_top + c.u0();
  s.material = c.material;
  s.controller_gain = cell.scales().controller_gain;
  s.shear_rate = c.flow.shear_rate;
  s.u0 = c.u0();
  s.exclusion_radius = c.controller.exclusion_radius * cell.scales().d_i;
  s.skin = skin;
  return s;
}

}  // namespace granlift::cell

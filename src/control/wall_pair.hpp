#pragma once
// The two rough walls as one symmetric rigid pair: the half-gap h obeys
// M dw/dt = (F_top - F_bottom)/2 - P0 A under pressure control, so that
// z_t = -z_b = h stays centred on the intruder (paper, Methods).
namespace granlift::control {

struct WallPair {
  double half_gap = 0.0;      // h = z_t = -z_b, m
  double velocity = 0.0;      // dh/dt, m/s
  double mass = 0.0;          // of one wall, kg
  double area = 0.0;          // l_x l_y, m2
  double pressure = 0.0;      // P0, Pa
  // Viscous damping of the wall motion, -M w / damping_time: it removes the
  // fast bouncing of the light walls on the bed, so that the gap's time
  // average is clean, without changing the mean pressure (the term vanishes
  // when the walls are at rest).
  double damping_time = 0.005;  // s

  // One step of pressure control given the contact forces on the walls
  // (z components, N). Semi-implicit Euler: the new velocity moves the
  // walls in the next drift.
  void pressure_step(double force_top_z, double force_bottom_z, double dt) {
    const double f = 0.5 * (force_top_z - force_bottom_z) - pressure * area -
                     mass * velocity / damping_time;
    velocity += dt * f / mass;
  }
  // The mean wall pressure (F_top - F_bottom) / 2A, Pa.
  double wall_pressure(double force_top_z, double force_bottom_z) const {
    return 0.5 * (force_top_z - force_bottom_z) / area;
  }
};

}  // namespace granlift::control

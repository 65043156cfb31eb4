#pragma once
// Velocity Verlet for translation and rotation of spheres, as LIGGGHTS
// `fix nve/sphere`: half kick, drift, forces, half kick. Only the DOFs in a
// particle's mask are kicked; prescribed velocities are left alone but
// still move the particle.
#include "core/particles.hpp"

namespace granlift::integrate {

// v += dt/2 F/m, omega += dt/2 T/I (free DOFs); x += dt v (all particles);
// then F = T = 0, ready for the next force evaluation (fused: one pass).
void initial_integrate(Particles& p, double dt);
// v += dt/2 F/m, omega += dt/2 T/I (free DOFs).
void final_integrate(Particles& p, double dt);

}  // namespace granlift::integrate

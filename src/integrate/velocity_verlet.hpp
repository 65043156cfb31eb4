#pragma once
// Velocity Verlet for translation and rotation of spheres, as LIGGGHTS
// `fix nve/sphere`: half kick, drift, forces, half kick. Only the DOFs in a
// particle's mask are kicked; prescribed velocities are left alone but
// still move the particle.
//
// The step can also be fused across steps: once a particle's force of step
// n is complete, its final half kick of step n, the first half kick and
// drift of step n + 1 and the clearing of its force sums are done at once,
// while its state is still in cache (the pair sweep calls finish_free on the
// particles it is done with). The arithmetic is that of the separate
// passes, in the same order: results are bitwise the same.
#include <cstddef>

#include "core/particles.hpp"

namespace granlift::integrate {

// v += dt/2 F/m, omega += dt/2 T/I (free DOFs); x += dt v (all particles);
// then F = T = 0, ready for the next force evaluation (fused: one pass).
void initial_integrate(Particles& p, double dt);
// v += dt/2 F/m, omega += dt/2 T/I (free DOFs).
void final_integrate(Particles& p, double dt);

// Fully free particles (dof == kDofAll) in [lo, hi): final half kick, then
// initial half kick, drift and cleared sums of the next step. Others are
// left untouched (they are finished by finish_prescribed). Serial: called
// by the thread that owns the range.
void finish_free(Particles& p, double dt, std::size_t lo, std::size_t hi);
// The same for the particles of [lo, hi) with a prescribed DOF (walls,
// intruders), after the step's external forces are in (ranges of
// different threads concurrently).
void finish_prescribed(Particles& p, double dt, std::size_t lo, std::size_t hi);

}  // namespace granlift::integrate

#pragma once
// Particle state in structure-of-arrays layout: one contiguous array per
// component, so the force and integration loops stream through memory.
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <vector>

#include "core/vec3.hpp"

namespace granlift {

enum class Kind : std::uint8_t { Bed = 0, Wall = 1, Intruder = 2 };

// Degrees of freedom that velocity Verlet integrates. A DOF not in the mask
// has a prescribed velocity (set by its owner: a moving wall, an imposed
// rotation, a fixed intruder); its position still advances with it.
enum Dof : std::uint8_t {
  kDofNone = 0,
  kDofTx = 1, kDofTy = 2, kDofTz = 4,
  kDofRx = 8, kDofRy = 16, kDofRz = 32,
  kDofTranslation = 7, kDofRotation = 56, kDofAll = 63,
};

struct Particles {
  // Kinematics (SI): position, velocity, angular velocity.
  std::vector<double> x, y, z, vx, vy, vz, wx, wy, wz;
  // Accumulated force and torque of the current step.
  std::vector<double> fx, fy, fz, tx, ty, tz;
  // Properties.
  std::vector<double> radius, mass, inertia;
  // 1/m as the contact law sees it: 0 for bodies whose translation is
  // prescribed, so that m* = m_other, as LIGGGHTS does for frozen particles
  // (LIGGGHTS pair_gran_base.h).
  std::vector<double> inv_mass_contact;
  std::vector<std::uint8_t> kind, material, dof;
  std::vector<std::uint32_t> tag;  // stable identity across reordering

  std::size_t size() const { return x.size(); }

  // Adds a solid sphere of the given density; returns its index.
  std::size_t add(Kind k, std::uint8_t mat, double r, double density, const Vec3& pos,
                  const Vec3& vel = {}, const Vec3& omega = {}, std::uint8_t dofs = kDofAll);

  void set_dof(std::size_t i, std::uint8_t dofs);
  void zero_forces();

  Vec3 position(std::size_t i) const { return {x[i], y[i], z[i]}; }
  Vec3 velocity(std::size_t i) const { return {vx[i], vy[i], vz[i]}; }
  Vec3 angular_velocity(std::size_t i) const { return {wx[i], wy[i], wz[i]}; }
  Vec3 force(std::size_t i) const { return {fx[i], fy[i], fz[i]}; }
  Vec3 torque(std::size_t i) const { return {tx[i], ty[i], tz[i]}; }

  // Reorders all arrays: new index k holds old particle new_to_old[k].
  void permute(const std::vector<std::uint32_t>& new_to_old);

  // Index of the particle with a given tag (linear time; use sparingly or
  // keep an index map that is refreshed after a permutation).
  std::size_t find_tag(std::uint32_t t) const;

  double kinetic_energy() const;  // translational + rotational, J
};

// Moment of inertia of a solid sphere, I = (2/5) m r^2.
inline double sphere_inertia(double m, double r) { return 0.4 * m * r * r; }
inline double sphere_mass(double r, double density) {
  return density * (4.0 / 3.0) * std::numbers::pi * r * r * r;
}

}  // namespace granlift

#pragma once
// One DEM system and its time loop: particles, box, materials, neighbour
// list, contact forces, velocity Verlet. Boundary conditions and
// controllers act through the external-force hook (after contact forces,
// before the second half kick), as LIGGGHTS fixes do at post_force.
#include <cstdint>
#include <functional>
#include <vector>

#include "contact/material.hpp"
#include "contact/pair_forces.hpp"
#include "core/box.hpp"
#include "core/particles.hpp"
#include "neighbor/verlet_list.hpp"

namespace granlift::integrate {

class Simulation {
 public:
  Particles particles;
  Box box;
  contact::MaterialTable materials;
  neighbor::VerletList neighbors;
  contact::ContactForces contact_forces;
  double dt = 1e-5;
  double time = 0.0;
  std::uint64_t step_count = 0;

  // Called after contact forces each step; may add forces/torques and
  // constrain velocities.
  std::function<void(Simulation&)> post_force;
  // Called after a rebuild that permuted particles (indices changed).
  std::function<void(Simulation&)> on_reorder;
  // Filled each step with the contacts on intruders when enabled.
  bool record_intruder_contacts = false;
  std::vector<contact::IntruderContact> intruder_contacts;

  // Builds the neighbour list and (unless resuming with stored forces)
  // computes the initial forces: the "setup" of a LIGGGHTS run.
  void setup(bool compute_initial_forces = true);
  // Rebuild the list in the next step whatever the criterion says. A
  // checkpoint written right after such a step resumes bitwise: the resumed
  // run rebuilds from the same positions in the same order.
  bool rebuild_next_step = false;
  void step();
  void run(std::uint64_t steps) {
    for (std::uint64_t s = 0; s < steps; ++s) step();
  }

 private:
  void compute_forces();
  bool ready_ = false;
};

}  // namespace granlift::integrate

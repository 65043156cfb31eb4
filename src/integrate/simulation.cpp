#include "integrate/simulation.hpp"

#include "integrate/velocity_verlet.hpp"

namespace granlift::integrate {

void Simulation::compute_forces() {
  // The force sums were cleared by initial_integrate.
  intruder_contacts.clear();
  contact_forces.compute(particles, box, neighbors, materials, dt,
                         record_intruder_contacts ? &intruder_contacts : nullptr);
  if (post_force) post_force(*this);
}

void Simulation::setup(bool compute_initial_forces) {
  if (neighbors.build(particles, box, time) && on_reorder) on_reorder(*this);
  if (compute_initial_forces) {
    // Forces at t, leaving the contact history exactly as it was (LIGGGHTS'
    // setup does not update shear history either).
    const auto h = neighbors.history;
    const auto th = neighbors.tracked_history;
    particles.zero_forces();
    intruder_contacts.clear();
    contact_forces.compute(particles, box, neighbors, materials, 0.0,
                           record_intruder_contacts ? &intruder_contacts : nullptr);
    neighbors.history = h;
    neighbors.tracked_history = th;
    if (post_force) post_force(*this);
  }
  ready_ = true;
}

void Simulation::step() {
  if (!ready_) setup();
  initial_integrate(particles, dt);
  time += dt;
  if (rebuild_next_step || neighbors.needs_rebuild(particles, time)) {
    rebuild_next_step = false;
    if (neighbors.build(particles, box, time) && on_reorder) on_reorder(*this);
  }
  compute_forces();
  final_integrate(particles, dt);
  ++step_count;
}

}  // namespace granlift::integrate

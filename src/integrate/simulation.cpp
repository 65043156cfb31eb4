#include "integrate/simulation.hpp"

#include <omp.h>

#include "integrate/velocity_verlet.hpp"

namespace granlift::integrate {

void Simulation::setup(bool compute_initial_forces) {
  if (decomposition) {
    decomposition->distribute(*this);
    if (on_reorder) on_reorder(*this);
  } else if (neighbors.build(particles, box, time) && on_reorder) {
    on_reorder(*this);
  }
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
    if (local_force) local_force(*this, 0, static_cast<std::uint32_t>(particles.size()));
    if (post_force) post_force(*this);
  }
  ready_ = true;
  advanced_ = false;
}

void Simulation::step(bool sync) {
  if (!ready_) setup();
  if (decomposition) sync = true;
  // Phase clock: adds the time since the last mark to `slot`.
  double mark = time_phases ? omp_get_wtime() : 0.0;
  const auto lap = [&](double& slot) {
    if (!time_phases) return;
    const double now = omp_get_wtime();
    slot += now - mark;
    mark = now;
  };
  // After a fused step the first half kick and drift are already done.
  if (!advanced_) initial_integrate(particles, dt);
  lap(phase_times.integrate);
  time += dt;
  if (decomposition) decomposition->forward(*this);
  const bool rebuild = rebuild_next_step || neighbors.needs_rebuild(particles, time);
  lap(phase_times.rebuild_check);
  if (decomposition) {
    // A cell search on any rank is one on all (particles migrate); a
    // selection of the contact list is a rank's own.
    const bool search = rebuild && (rebuild_next_step || !neighbors.candidates_hold(particles, time));
    if (decomposition->agree(search ? 1 : 0) > 0) {
      decomposition->distribute(*this);
      if (on_reorder) on_reorder(*this);
    } else if (rebuild) {
      neighbors.refresh(particles, box, time);
    }
    rebuild_next_step = false;
    lap(phase_times.build);
  } else if (rebuild) {
    // A forced rebuild is a full one (the cell search too): a checkpoint
    // written after it resumes bitwise, since the resumed run starts with one.
    const bool permuted = rebuild_next_step ? neighbors.build(particles, box, time)
                                            : neighbors.refresh(particles, box, time);
    rebuild_next_step = false;
    if (permuted && on_reorder) on_reorder(*this);
    lap(phase_times.build);
  }
  intruder_contacts.clear();
  // What happens to a particle once its contact forces are complete: the
  // local forces; in a fused step also its kicks and drift (free
  // particles; the prescribed ones wait for post_force).
  const contact::RangeFn finish = [this, sync](std::uint32_t lo, std::uint32_t hi) {
    if (local_force) local_force(*this, lo, hi);
    // finish_free, as the contact kernel builds it for its instruction set
    if (!sync) contact_forces.kernel().finish_free(particles, dt, lo, hi);
  };
  // A fused step ends inside the sweep's parallel region: post_force on one
  // thread, then each thread finishes the prescribed bodies of its own
  // blocks (so that their state stays in the caches of the core that swept
  // them, rather than crossing to one thread and back every step).
  const std::function<void()> tail = [this] {
    if (post_force) post_force(*this);
  };
  const contact::RangeFn tail_range = [this](std::uint32_t lo, std::uint32_t hi) {
    finish_prescribed(particles, dt, lo, hi);
  };
  contact_forces.compute(particles, box, neighbors, materials, dt,
                         record_intruder_contacts ? &intruder_contacts : nullptr,
                         (local_force || !sync) ? &finish : nullptr, sync ? nullptr : &tail,
                         sync ? nullptr : &tail_range);
  lap(phase_times.forces);
  if (sync) {
    if (post_force) post_force(*this);
    final_integrate(particles, dt);
  }
  lap(phase_times.finish);
  phase_times.steps += time_phases;
  advanced_ = !sync;
  ++step_count;
}

}  // namespace granlift::integrate

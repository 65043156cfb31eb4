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
#include "integrate/decomposition.hpp"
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

  // Called with particle ranges [lo, hi) whose contact forces of the step
  // are complete (from the force sweep's threads, concurrently for disjoint
  // ranges): adds per-particle external forces that depend only on that
  // particle's state and on prescribed bodies (the streamwise controller).
  std::function<void(Simulation&, std::uint32_t lo, std::uint32_t hi)> local_force;
  // Called after contact and local forces each step, before the second half
  // kick; may add forces/torques and constrain velocities of particles with
  // a prescribed DOF (walls, intruders). After a step(false) sweep the fully
  // free particles have already moved on: post_force must not use them. In
  // a fused step it runs inside the force sweep's parallel region, on one
  // thread: it must not throw, nor start parallel work of its own.
  std::function<void(Simulation&)> post_force;
  // Called after a rebuild that permuted particles (indices changed).
  std::function<void(Simulation&)> on_reorder;
  // Under MPI, the domain decomposition this rank takes part in (not
  // owned; null: one process). Its steps are all synchronised (no fused
  // steps), the ghosts are refreshed after each drift, and the ranks agree
  // on every list rebuild.
  Decomposition* decomposition = nullptr;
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
  // One step. With sync = false the step is fused with the start of the
  // next: each free particle gets its final half kick, the next step's
  // first half kick and its drift as soon as its forces are complete, while
  // its state is still in cache. The state is then between steps (positions
  // of the next step, half-step velocities, cleared forces) until a step
  // with sync = true; nothing may observe particles meanwhile. Bitwise the
  // same trajectory either way.
  void step(bool sync = true);
  // `steps` steps, each observable (synchronised).
  void run(std::uint64_t steps) {
    for (std::uint64_t s = 0; s < steps; ++s) step();
  }
  // `steps` steps, fused but for the last: the fast way through a stretch
  // nobody observes.
  void advance(std::uint64_t steps) {
    for (std::uint64_t s = 0; s < steps; ++s) step(s + 1 == steps);
  }
  // False between a step(false) and the next step(true).
  bool synchronised() const { return !advanced_; }

  // Wall-clock seconds spent in each part of step(), summed over the steps
  // taken while `time_phases` is on (granlift bench reports them): where a
  // step goes, without a profiler. Off by default; on, it costs five clock
  // reads per step.
  struct PhaseTimes {
    double integrate = 0;      // first half kick and drift (unfused steps)
    double rebuild_check = 0;  // the neighbour-list displacement criterion
    double build = 0;          // neighbour-list builds (with re-sorting)
    double forces = 0;         // contact sweep, incl. local forces and the fused kicks/drift
                               // (fused steps: post_force and the prescribed finish too)
    double finish = 0;         // post_force and the final kick (synchronised steps)
    std::uint64_t steps = 0;
  };
  bool time_phases = false;
  PhaseTimes phase_times;

 private:
  bool ready_ = false;
  bool advanced_ = false;  // a fused step ended: the next step's drift is done
};

}  // namespace granlift::integrate

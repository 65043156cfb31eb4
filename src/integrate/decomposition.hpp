#pragma once
// What the step loop asks of a spatial domain decomposition (MPI: the
// parallel library implements it; a single process has none). Each rank
// holds the particles of its subdomain ("owned") and copies of the
// particles near it ("ghosts"), as LAMMPS does (Plimpton, J. Comp. Phys.
// 117:1, 1995). Forces are complete for owned particles only; the ghosts'
// state is overwritten by their owners' every step.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "contact/pair_forces.hpp"
#include "core/particles.hpp"
#include "neighbor/verlet_list.hpp"

namespace granlift::integrate {

class Simulation;

class Decomposition {
 public:
  virtual ~Decomposition() = default;
  virtual int rank() const = 0;
  virtual int ranks() const = 0;

  // Migration of owned particles to their subdomains with their contact
  // history, new ghosts, and the neighbour-list build (Simulation::setup,
  // and each step on which some rank needs a cell search). Before the
  // first call every rank holds all the particles.
  virtual void distribute(Simulation& s) = 0;
  // Ghosts take their owners' positions, velocities and spins (after the drift).
  virtual void forward(Simulation& s) = 0;
  // The largest of the ranks' values, the same on every rank.
  virtual int agree(int level) const = 0;
  // Whether local particle i is owned here (valid since the last distribute).
  virtual bool owns(std::size_t i) const = 0;
  // v[0..n) summed over the ranks in rank order: the same bits on every rank.
  virtual void sum(double* v, std::size_t n) const = 0;

  // Rank 0: the owned particles of all ranks in tag order (elsewhere empty).
  virtual Particles gather_particles(const Particles& local) const = 0;
  // Rank 0: every contact's history once, as (tag_i < tag_j, xi seen from
  // i), sorted by tag pair (elsewhere empty).
  virtual std::vector<neighbor::VerletList::HistoryEntry> gather_history(const Simulation& s) const = 0;
  // Rank 0: the contacts of the intruders recorded where they are owned.
  virtual std::vector<contact::IntruderContact> gather_intruder_contacts(
      const std::vector<contact::IntruderContact>& local) const = 0;
  // After distribute: the history of the local pairs from entries of all
  // pairs (a checkpoint's), keeping those of pairs with an owned particle.
  virtual void import_history(Simulation& s,
                              const std::vector<neighbor::VerletList::HistoryEntry>& h) = 0;

  // This rank's share now: owned and ghost particles, bytes it sends per
  // ghost refresh, cell searches and migrations so far (summary.json).
  virtual nlohmann::json statistics() const = 0;

  // The subdomain grid and its cuts (checkpointed: a resumed run with the
  // same ranks cuts the cell as the interrupted one did), and restoring it.
  virtual nlohmann::json layout() const = 0;
  // False (and nothing changed) if `l` is a layout of another rank grid.
  virtual bool set_layout(const nlohmann::json& l) = 0;
};

}  // namespace granlift::integrate

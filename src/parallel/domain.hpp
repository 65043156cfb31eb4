#pragma once
// Spatial domain decomposition over MPI, in the manner of LAMMPS and
// LIGGGHTS (Plimpton, J. Comp. Phys. 117:1, 1995): each rank owns the
// particles of one subdomain of a grid (subdomains.hpp) and holds ghost
// copies of every particle within one pair cut-off of it (the list's
// largest, intruders included), so that every pair with an owned particle
// is listed and computed on its owner's rank. A pair across a subdomain
// face is computed on both ranks from the same bits (LAMMPS' `newton
// off`): the law is exactly antisymmetric, so both copies of its contact
// history stay equal and no forces go back. The intruders are ghosts on
// every rank (the streamwise controller needs their position).
//
// At each cell search (agreed by all ranks) particles migrate to the
// subdomain of their position, the histories of their contacts with them
// (by tag), and the ghosts are made again; between searches the ghosts
// take their owners' positions, velocities and spins after each drift.
// A rank's particles are put in tag order before its list build sorts them
// by cell, so the result depends on the particles and the rank grid only:
// a resumed run continues bitwise. Messages go by MPI_Alltoallv (subdomains
// thinner than the ghost layer need no special case).
#include <mpi.h>

#include <array>
#include <cstdint>
#include <vector>

#include "integrate/decomposition.hpp"
#include "integrate/simulation.hpp"
#include "parallel/subdomains.hpp"

namespace granlift::parallel {

class Domain final : public integrate::Decomposition {
 public:
  // `grid`: subdomains per axis, their product the size of `comm`.
  Domain(MPI_Comm comm, const std::array<int, 3>& grid);

  int rank() const override { return rank_; }
  int ranks() const override { return size_; }
  void distribute(integrate::Simulation& s) override;
  void forward(integrate::Simulation& s) override;
  int agree(int level) const override;
  bool owns(std::size_t i) const override { return owned_[i] != 0; }
  void sum(double* v, std::size_t n) const override;
  Particles gather_particles(const Particles& local) const override;
  std::vector<neighbor::VerletList::HistoryEntry> gather_history(
      const integrate::Simulation& s) const override;
  std::vector<contact::IntruderContact> gather_intruder_contacts(
      const std::vector<contact::IntruderContact>& local) const override;
  void import_history(integrate::Simulation& s,
                      const std::vector<neighbor::VerletList::HistoryEntry>& h) override;
  nlohmann::json statistics() const override;
  nlohmann::json layout() const override;
  bool set_layout(const nlohmann::json& l) override;

  // What the last distribute moved, and how often (tests, docs/parallel.md).
  struct Traffic {
    std::size_t distributes = 0;
    std::size_t migrated = 0;       // particles that changed rank, all distributes
    std::size_t owned = 0, ghosts = 0;  // on this rank now
    std::size_t forward_bytes = 0;  // sent by this rank per ghost refresh
  };
  const Traffic& traffic() const { return traffic_; }
  const SubdomainGrid& grid() const { return grid_; }
  double ghost_reach() const { return reach_; }

 private:
  // Sends out[r] to rank r; returns what each rank sent here, by rank.
  std::vector<std::vector<double>> exchange(const std::vector<std::vector<double>>& out) const;
  std::vector<double> gather_to_root(const std::vector<double>& mine) const;

  MPI_Comm comm_;
  int rank_ = 0, size_ = 1;
  std::array<int, 3> dims_;
  SubdomainGrid grid_;
  bool have_grid_ = false, distributed_ = false;
  double reach_ = 0.0;  // ghost layer thickness, m
  std::uint32_t tag_count_ = 0;
  std::vector<std::uint8_t> owned_;       // by local index
  std::vector<std::uint8_t> owned_tag_;   // by tag
  std::vector<std::uint32_t> index_of_;   // local index by tag (kNone: not here)
  std::vector<std::vector<std::uint32_t>> send_idx_, recv_idx_;  // ghost refresh, by rank
  std::vector<int> fwd_send_counts_, fwd_recv_counts_, fwd_send_displ_, fwd_recv_displ_;
  std::vector<double> fwd_send_, fwd_recv_;
  Traffic traffic_;
};

}  // namespace granlift::parallel

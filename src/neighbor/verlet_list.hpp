#pragma once
// Neighbour search: a cell grid plus a Verlet list with skin, periodic in
// the box's periodic axes (minimum image), bounded elsewhere. The list holds
// each pair once ("half list") together with its tangential contact history,
// which survives rebuilds, spatial re-sorting and periodic wrapping.
//
// Pairs that involve an intruder go to a separate, explicit list: the
// intruder is large (it would force a coarse cell grid on everybody) and its
// contacts are measured individually.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/box.hpp"
#include "core/particles.hpp"

namespace granlift::neighbor {

struct NeighborSettings {
  double skin = 5e-4;  // m: pairs closer than r_i + r_j + skin are listed
  // The list is rebuilt when displacements since the last build could have
  // brought an unlisted pair into contact. Displacements are measured
  // relative to the streaming flow u = affine_shear_rate * z e_x, so that a
  // steady shear does not by itself force rebuilds (the bound accounts for
  // the streaming velocity difference across a pair; see needs_rebuild). A
  // uniform offset velocity cancels in pair separations, so subtracting it
  // is always allowed; it helps when one body (a fixed intruder) does not
  // stream.
  double affine_shear_rate = 0.0;  // 1/s
  double affine_offset_velocity = 0.0;  // m/s: u = affine_shear_rate * z + this
  bool spatial_sort = true;        // reorder particles by cell at each build
};

class VerletList {
 public:
  VerletList() = default;
  explicit VerletList(NeighborSettings s) : settings_(s) {}

  const NeighborSettings& settings() const { return settings_; }
  void set_streaming(double shear_rate, double offset_velocity) {
    settings_.affine_shear_rate = shear_rate;
    settings_.affine_offset_velocity = offset_velocity;
  }

  // Wraps positions into the box, re-sorts particles by cell (if enabled)
  // and rebuilds both lists, carrying contact history over. Returns true if
  // the particles were permuted (indices held elsewhere are then stale; tags
  // are not).
  bool build(Particles& p, const Box& box, double time);

  // True if some unlisted pair may have come into contact since the build.
  bool needs_rebuild(const Particles& p, double time) const;

  std::size_t pair_count() const { return partner.size(); }
  std::size_t tracked_pair_count() const { return tracked_i.size(); }
  std::size_t builds() const { return builds_; }
  double last_build_time() const { return build_time_; }

  // Contacts with non-zero history, as (tag_i, tag_j, xi seen from i), by
  // the tags the particles had at the last build.
  struct HistoryEntry {
    std::uint32_t tag_i, tag_j;
    double xi[3];
  };
  std::vector<HistoryEntry> export_history() const;
  // Restores history into the current lists (after a build), e.g. from a
  // checkpoint. Entries whose pair is not listed are dropped.
  void import_history(const Particles& p, const std::vector<HistoryEntry>& h);

  // Bulk half list (CSR): partners of i are partner[first[i] .. first[i+1]).
  std::vector<std::uint32_t> first;
  std::vector<std::uint32_t> partner;
  std::vector<std::uint32_t> owner;  // i of bulk pair k (first[] inverted): flat pair loops
  std::vector<double> history;  // 3 per bulk pair: xi seen from i
  // One past the largest partner of owners 0..i (0 if none): how far the
  // pairs of particles up to i reach (threads split the pair loop by it).
  std::vector<std::uint32_t> reach;
  // Pairs involving an intruder: (tracked_i[k], tracked_j[k]), i is the intruder.
  std::vector<std::uint32_t> tracked_i, tracked_j;
  std::vector<double> tracked_history;

 private:
  NeighborSettings settings_;
  std::vector<double> x0_, y0_, z0_;
  std::vector<std::uint32_t> tags_;  // p.tag at the last build: history is carried by index if unchanged
  double build_time_ = 0.0;
  double max_pair_cutoff_ = 0.0;
  std::size_t builds_ = 0;
};

}  // namespace granlift::neighbor

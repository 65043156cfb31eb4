#pragma once
// Neighbour search: a cell grid plus a Verlet list with skin, periodic in
// the box's periodic axes (minimum image), bounded elsewhere. The list holds
// each pair once ("half list") together with its tangential contact history,
// which survives rebuilds, spatial re-sorting and periodic wrapping.
//
// Pairs that involve an intruder go to a separate, explicit list: the
// intruder is large (it would force a coarse cell grid on everybody) and its
// contacts are measured individually.
//
// Parts: the cell grid (cell_grid.hpp), the history carried across
// rebuilds (contact_history.hpp), the rebuild criterion
// (rebuild_criterion.hpp); the build's steps in verlet_list.cpp.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/box.hpp"
#include "core/particles.hpp"

namespace granlift::neighbor {

struct CellGrid;      // cell_grid.hpp
struct CellBins;
struct HistoryCarry;  // contact_history.hpp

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
  // Two-level list (if 0 < contact_skin < skin): the cell search lists the
  // candidate pairs, closer than r_i + r_j + skin, and from them the contact
  // list, closer than r_i + r_j + contact_skin, is selected again whenever
  // displacements since the last selection could have brought an unlisted
  // pair into contact; the cell search is redone only once they could have
  // brought an unlisted candidate within contact_skin. The force sweep
  // goes over the contact list only: in a dense bed many of the pairs
  // within a skin wide enough for infrequent cell searches do not touch
  // (docs/performance.md). 0: one level, the cell search's list is the
  // contact list.
  double contact_skin = 0.0;  // m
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

  // True if some unlisted pair may have come into contact since the build
  // (two-level: since the contact list was last selected).
  bool needs_rebuild(const Particles& p, double time) const;
  // What a step does when needs_rebuild says so: two-level, the contact
  // list is selected again from the candidates if they are still good
  // enough, else (and one-level) build(). Returns build()'s value.
  bool refresh(Particles& p, const Box& box, double time);
  // Whether refresh() would only select the contact list again (the
  // candidates still hold every pair that could be within contact_skin);
  // false if it would search the cells. Under MPI a cell search moves
  // particles between ranks, so the ranks agree on it first.
  bool candidates_hold(const Particles& p, double time) const;
  bool two_level() const {
    return settings_.contact_skin > 0.0 && settings_.contact_skin < settings_.skin;
  }

  std::size_t pair_count() const { return partner.size(); }  // bulk pairs of the contact list
  std::size_t candidate_pair_count() const {
    return two_level() ? cand_partner_.size() : partner.size();
  }
  std::size_t tracked_pair_count() const { return tracked_i.size(); }
  std::size_t builds() const { return builds_; }          // cell searches
  std::size_t selections() const { return selections_; }  // contact lists selected (builds too)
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

  // Bulk half list (CSR), the contact list: partners of i are
  // partner[first[i] .. first[i+1]).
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
  // The steps of build(): the last build's history set aside (its lists
  // swapped out, or exported by tag; contact_history.cpp), the cell search
  // for the bulk candidates, and the intruders' pairs.
  HistoryCarry carry_history(const Particles& p);
  void search_candidates(const Particles& p, const Box& box, const CellGrid& grid,
                         const CellBins& bins, bool cell_ordered);
  void search_intruder_pairs(const Particles& p, const Box& box, const CellGrid& grid,
                             const CellBins& bins, double rmax_all);
  // Selects the contact list from the candidates (or takes them all, one
  // level); `carry(i, j, k, xi)` gives the history of new pair (i, j),
  // candidate k.
  template <class Carry>
  void select_contacts(const Particles& p, const Box& box, bool take_all, const Carry& carry);
  std::vector<std::uint32_t> cand_first_, cand_partner_;  // the candidates (CSR), two-level
  std::vector<std::uint32_t> cand_of_;  // candidate index of each contact-list pair, two-level
  // Scratch of the selection, kept between calls (no allocation per step).
  std::vector<std::uint32_t> select_count_, select_total_, slot_, old_cand_, old_first_,
      old_partner_;
  std::vector<std::vector<std::uint32_t>> select_part_;
  std::vector<double> old_history_;
  std::vector<double> x0_, y0_, z0_;  // positions at the cell search
  std::vector<double> x1_, y1_, z1_;  // positions at the selection, two-level
  double select_time_ = 0.0;
  std::size_t selections_ = 0;
  // p.tag at the last build: the history is carried by index if unchanged.
  std::vector<std::uint32_t> tags_;
  double build_time_ = 0.0;
  double max_pair_cutoff_ = 0.0;   // m: largest listed pair separation (intruders included)
  double bulk_pair_cutoff_ = 0.0;  // m: the same for bulk pairs
  std::vector<std::uint32_t> intruders_;  // their indices at the last build
  double select_outer_max_ = 0.0;  // m: largest bulk displacement, build to last selection
  std::size_t builds_ = 0;
};

}  // namespace granlift::neighbor

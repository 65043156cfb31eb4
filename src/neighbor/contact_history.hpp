#pragma once
// The tangential contact history of the Verlet list across rebuilds: a new
// pair takes the xi its particles had in the last build's lists. When the
// particles are the ones of the last build (the same tags at the same
// indices: only moved, and permuted by the list itself) xi is found by the
// old indices; otherwise among the exported entries, by tag. Seen from the
// other particle, xi_ji = -xi_ij exactly: the law is antisymmetric under
// i <-> j.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/particles.hpp"
#include "neighbor/verlet_list.hpp"

namespace granlift::neighbor {

// Index of each tag (uint32 max for tags not present).
std::vector<std::uint32_t> index_of_tag(const Particles& p);

// History entries by particle: per particle (its index), its partners' tags
// and xi seen from it.
struct HistoryBuckets {
  std::vector<std::uint32_t> start, partner_tag;
  std::vector<double> xi;
  void fill(std::size_t n, const std::vector<VerletList::HistoryEntry>& h,
            const std::vector<std::uint32_t>& index_of_tag);
  // Writes xi of (i, tag_j) to out if listed; false (out untouched) if not.
  bool find(std::uint32_t i, std::uint32_t tag_j, double* out) const {
    for (std::uint32_t k = start[i]; k < start[i + 1]; ++k)
      if (partner_tag[k] == tag_j) {
        out[0] = xi[3 * k]; out[1] = xi[3 * k + 1]; out[2] = xi[3 * k + 2];
        return true;
      }
    return false;
  }
};

// The lists of the last build, by the particles' indices then: a pair's
// history is looked up among the old partners of whichever of its
// particles was the owner. A lookup that finds nothing leaves `out` as it is.
struct OldLists {
  // The bulk lists are the VerletList's own spare buffers (swapped, not
  // freed: reallocated, a list of 10 MB costs its page faults every build).
  const std::vector<std::uint32_t>& first;
  const std::vector<std::uint32_t>& partner;
  const std::vector<double>& history;
  std::vector<std::uint32_t> tracked_i, tracked_j;
  std::vector<double> tracked_history;
  static void put(const double* from, bool flip, double* to) {
    for (int c = 0; c < 3; ++c) to[c] = flip ? -from[c] : from[c];
  }
  // Bulk pair of old indices a, b: listed under min(a, b).
  void bulk(std::uint32_t a, std::uint32_t b, double* out) const {
    const bool flip = b < a;
    const std::uint32_t o = flip ? b : a, q = flip ? a : b;
    for (std::uint32_t k = first[o]; k < first[o + 1]; ++k)
      if (partner[k] == q) return put(&history[3 * k], flip, out);
  }
  // Intruder pair (a, b), a an intruder; b < a if it was listed as (b, a).
  void tracked(std::uint32_t a, std::uint32_t b, double* out) const {
    for (std::size_t k = 0; k < tracked_i.size(); ++k) {
      if (tracked_i[k] == a && tracked_j[k] == b) return put(&tracked_history[3 * k], false, out);
      if (tracked_i[k] == b && tracked_j[k] == a) return put(&tracked_history[3 * k], true, out);
    }
  }
};

// What a build carries over: made before the particles are wrapped and
// sorted (VerletList::carry_history), told the sort's permutation, then
// asked for the history of each new pair.
struct HistoryCarry {
  bool by_index;
  OldLists old;                                 // by index
  std::vector<std::uint32_t> old_of;            // by index: old index of each new one (empty: same)
  std::vector<VerletList::HistoryEntry> saved;  // by tag
  HistoryBuckets buckets;                       // by tag, in the new order (index_tags)

  // The particles were permuted: new index k is old index order[k].
  void permuted(const std::vector<std::uint32_t>& order) {
    if (by_index) old_of = order;
  }
  // The particles are in their final order: the entries by tag are sorted
  // into buckets by the new indices.
  void index_tags(const Particles& p) {
    if (!by_index) buckets.fill(p.size(), saved, index_of_tag(p));
  }
  // xi of new bulk pair (i, j), i the owner; 0 if it had none.
  void bulk(const Particles& p, std::uint32_t i, std::uint32_t j, double* xi) const {
    xi[0] = xi[1] = xi[2] = 0.0;
    if (by_index) old.bulk(old_index(i), old_index(j), xi);
    else buckets.find(i, p.tag[j], xi);
  }
  // The same for new intruder pair (i, j), i the intruder.
  void tracked(const Particles& p, std::uint32_t i, std::uint32_t j, double* xi) const {
    xi[0] = xi[1] = xi[2] = 0.0;
    if (by_index) old.tracked(old_index(i), old_index(j), xi);
    else buckets.find(i, p.tag[j], xi);
  }

 private:
  std::uint32_t old_index(std::uint32_t i) const { return old_of.empty() ? i : old_of[i]; }
};

}  // namespace granlift::neighbor

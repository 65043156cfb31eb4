// The list build, step by step (build), and the contact list's selection
// from the candidates (select_contacts, refresh). The cell grid, the
// contact history and the rebuild criterion have files of their own.
#include "neighbor/verlet_list.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/threads.hpp"
#include "neighbor/cell_grid.hpp"
#include "neighbor/contact_history.hpp"
#include "neighbor/rebuild_criterion.hpp"

namespace granlift::neighbor {

namespace {

bool is_tracked(const Particles& p, std::size_t i) {
  return p.kind[i] == static_cast<std::uint8_t>(Kind::Intruder);
}

void wrap_into_box(Particles& p, const Box& box) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.x[i] = box.wrap(p.x[i], 0);
    p.y[i] = box.wrap(p.y[i], 1);
    p.z[i] = box.wrap(p.z[i], 2);
  }
}

// The largest radii, of the bulk (non-intruder) particles and of all.
struct LargestRadii {
  double bulk = 0.0, all = 0.0;
  std::size_t intruders = 0;
};
LargestRadii largest_radii(const Particles& p) {
  LargestRadii r;
  for (std::size_t i = 0; i < p.size(); ++i) {
    r.all = std::max(r.all, p.radius[i]);
    if (!is_tracked(p, i)) r.bulk = std::max(r.bulk, p.radius[i]);
    r.intruders += is_tracked(p, i);
  }
  return r;
}

}  // namespace

bool VerletList::build(Particles& p, const Box& box, double time) {
  const std::size_t n = p.size();
  HistoryCarry carry = carry_history(p);
  wrap_into_box(p, box);

  // Pair cut-offs; the cell grid is sized by the largest bulk pair.
  const LargestRadii rmax = largest_radii(p);
  const double skin = settings_.skin;
  bulk_pair_cutoff_ = 2.0 * rmax.bulk + skin;
  max_pair_cutoff_ = (rmax.intruders > 1 ? 2.0 * rmax.all : rmax.all + rmax.bulk) + skin;
  for (int a = 0; a < 2; ++a)
    if (box.periodic[a] && box.length(a) < 2.0 * (rmax.all + rmax.bulk + skin))
      throw std::invalid_argument(
          "neighbour list: periodic box length must exceed twice the largest pair cut-off "
          "(minimum image would be ambiguous)");
  CellGrid grid;
  grid.setup(p, box, std::max(bulk_pair_cutoff_, 1e-12));
  CellBins bins;
  bins.fill(p, grid);

  // Spatial sort: the particles of a cell become contiguous in memory.
  const bool in_cell_order = bins.in_index_order();
  const bool permuted = settings_.spatial_sort && !in_cell_order;
  if (permuted) {
    p.permute(bins.order);
    carry.permuted(bins.order);
    for (std::size_t k = 0; k < n; ++k) bins.order[k] = static_cast<std::uint32_t>(k);
  }
  carry.index_tags(p);

  search_candidates(p, box, grid, bins, settings_.spatial_sort || in_cell_order);
  select_contacts(p, box, !two_level(),
                  [&](std::uint32_t i, std::uint32_t j, std::uint32_t, double* xi) {
                    carry.bulk(p, i, j, xi);
                  });
  if (!two_level()) {
    // One level: the candidates are the contact list.
    cand_first_ = {};
    cand_partner_ = {};
  }
  slot_.assign(cand_partner_.size(), 0);

  search_intruder_pairs(p, box, grid, bins, rmax.all);
  tracked_history.resize(3 * tracked_i.size());
  for (std::size_t k = 0; k < tracked_i.size(); ++k)
    carry.tracked(p, tracked_i[k], tracked_j[k], &tracked_history[3 * k]);

  // Reference positions of the rebuild criterion.
  x0_ = p.x;
  y0_ = p.y;
  z0_ = p.z;
  if (two_level()) {
    x1_ = x0_;
    y1_ = y0_;
    z1_ = z0_;
  }
  tags_ = p.tag;
  intruders_.clear();
  for (std::size_t i = 0; i < n; ++i)
    if (is_tracked(p, i)) intruders_.push_back(static_cast<std::uint32_t>(i));
  select_outer_max_ = 0.0;
  build_time_ = select_time_ = time;
  ++builds_;
  ++selections_;
  return permuted;
}

void VerletList::search_candidates(const Particles& p, const Box& box, const CellGrid& grid,
                                   const CellBins& bins, bool cell_ordered) {
  // The bulk half list, i < j, neither an intruder, not both prescribed,
  // closer than r_i + r_j + skin.
  const std::size_t n = p.size();
  const double skin = settings_.skin;
  const MinimumImage image(box);
  const std::vector<std::uint32_t>& cell_start = bins.cell_start;
  const std::vector<std::uint32_t>& order = bins.order;
  const int nthreads = threads_for(n);
  std::vector<std::vector<std::uint32_t>> part_partner(nthreads);
  std::vector<std::uint32_t> count(n, 0);
#pragma omp parallel num_threads(nthreads)
  {
    const int t = omp_get_thread_num();
    const int T = omp_get_num_threads();
    const std::size_t lo = n * t / T, hi = n * (t + 1) / T;
    auto& out = part_partner[t];
    out.clear();
    std::vector<std::size_t> cells;
    // The stencil's candidates as ranges of order[] (consecutive cells
    // merged: in cell order a row of three cells is one range), and a
    // scratch list as long as all of them.
    std::vector<std::uint32_t> range_lo, range_hi, hits;
    std::size_t stencil_of = std::numeric_limits<std::size_t>::max();
    const double* px = p.x.data(); const double* py = p.y.data(); const double* pz = p.z.data();
    const double* pr = p.radius.data(); const double* pim = p.inv_mass_contact.data();
    const std::uint8_t* pkind = p.kind.data();
    const auto intruder = static_cast<std::uint8_t>(Kind::Intruder);
    for (std::size_t i = lo; i < hi; ++i) {
      if (is_tracked(p, i)) continue;
      const double xi = px[i], yi = py[i], zi = pz[i], ri = pr[i];
      const bool frozen_i = pim[i] == 0.0;
      // Particles come in cell order after the spatial sort: the stencil
      // changes only when the cell does.
      const int cx = grid.coord(xi, 0), cy = grid.coord(yi, 1), cz = grid.coord(zi, 2);
      const std::size_t ci = grid.index(cx, cy, cz);
      if (ci != stencil_of) {
        grid.stencil(cx, cy, cz, 1, cells);
        stencil_of = ci;
        range_lo.clear();
        range_hi.clear();
        std::size_t total = 0;
        for (std::size_t c : cells) {
          // Sorted by cell, a later particle lies in this cell or a later
          // one: the earlier cells of the stencil hold no partner (half stencil).
          if (cell_ordered && c < ci) continue;
          if (!range_hi.empty() && range_hi.back() == cell_start[c]) {
            range_hi.back() = cell_start[c + 1];
          } else {
            range_lo.push_back(cell_start[c]);
            range_hi.push_back(cell_start[c + 1]);
          }
          total += cell_start[c + 1] - cell_start[c];
        }
        if (hits.size() < total) hits.resize(total);
      }
      // Branch-free test of each candidate (the taken/not-taken pattern is
      // random): a hit is written and the count advanced by one or zero.
      std::uint32_t nh = 0;
      std::uint32_t* hp = hits.data();
      for (std::size_t r = 0; r < range_lo.size(); ++r)
        for (std::uint32_t k = range_lo[r]; k < range_hi[r]; ++k) {
          const std::uint32_t j = cell_ordered ? k : order[k];
          const double dx = image(xi - px[j], 0);
          const double dy = image(yi - py[j], 1);
          const double dz = image(zi - pz[j], 2);
          const double cut = ri + pr[j] + skin;
          const bool hit = (dx * dx + dy * dy + dz * dz < cut * cut) & (j > i) &
                           (pkind[j] != intruder) & !(frozen_i & (pim[j] == 0.0));
          hp[nh] = j;
          nh += hit;
        }
      // Ascending partner order: deterministic and cache-friendly (in cell
      // order the ranges ascend already).
      if (!cell_ordered) std::sort(hits.begin(), hits.begin() + nh);
      out.insert(out.end(), hits.begin(), hits.begin() + nh);
      count[i] = nh;
    }
  }
  cand_first_.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) cand_first_[i + 1] = cand_first_[i] + count[i];
  cand_partner_.clear();
  cand_partner_.reserve(cand_first_[n]);
  for (auto& v : part_partner) cand_partner_.insert(cand_partner_.end(), v.begin(), v.end());
}

void VerletList::search_intruder_pairs(const Particles& p, const Box& box, const CellGrid& grid,
                                       const CellBins& bins, double rmax_all) {
  // Pairs with an intruder, over a stencil wide enough for its radius;
  // partners in ascending index.
  const double skin = settings_.skin;
  tracked_i.clear();
  tracked_j.clear();
  std::vector<std::size_t> cells;
  for (std::size_t t = 0; t < p.size(); ++t) {
    if (!is_tracked(p, t)) continue;
    const double rt = p.radius[t];
    const double reach_len = rt + rmax_all + skin;
    int reach = 1;
    for (int a = 0; a < 3; ++a)
      reach = std::max(reach, static_cast<int>(std::ceil(reach_len / grid.width[a])));
    grid.stencil(grid.coord(p.x[t], 0), grid.coord(p.y[t], 1), grid.coord(p.z[t], 2), reach, cells);
    std::vector<std::uint32_t> found;
    for (std::size_t c : cells)
      for (std::uint32_t k = bins.cell_start[c]; k < bins.cell_start[c + 1]; ++k) {
        const std::uint32_t j = bins.order[k];
        if (j == t || (is_tracked(p, j) && j < t)) continue;
        if (p.inv_mass_contact[t] == 0.0 && p.inv_mass_contact[j] == 0.0) continue;
        const double dx = box.minimum_image(p.x[t] - p.x[j], 0);
        const double dy = box.minimum_image(p.y[t] - p.y[j], 1);
        const double dz = box.minimum_image(p.z[t] - p.z[j], 2);
        const double cut = rt + p.radius[j] + skin;
        if (dx * dx + dy * dy + dz * dz < cut * cut) found.push_back(j);
      }
    std::sort(found.begin(), found.end());
    for (auto j : found) {
      tracked_i.push_back(static_cast<std::uint32_t>(t));
      tracked_j.push_back(j);
    }
  }
}

template <class Carry>
void VerletList::select_contacts(const Particles& p, const Box& box, bool take_all,
                                 const Carry& carry) {
  const std::size_t n = p.size();
  const MinimumImage image(box);
  const double skin = settings_.contact_skin;
  const int nthreads = threads_for(n);
  select_count_.resize(n);
  select_part_.resize(nthreads);
  select_total_.assign(nthreads + 1, 0);
  first.resize(n + 1);
  // In one parallel region: each thread tests its owners' candidates, then
  // (once all counts are in) writes its part of the list and its history.
#pragma omp parallel num_threads(nthreads)
  {
    const int t = omp_get_thread_num();
    const int T = omp_get_num_threads();
    const std::size_t lo = n * t / T, hi = n * (t + 1) / T;
    auto& kept = select_part_[t];  // candidates kept
    kept.resize(cand_first_[hi] - cand_first_[lo]);
    const double* px = p.x.data(); const double* py = p.y.data(); const double* pz = p.z.data();
    const double* pr = p.radius.data();
    std::uint32_t m = 0;
    for (std::size_t i = lo; i < hi; ++i) {
      const std::uint32_t m0 = m;
      const double xi = px[i], yi = py[i], zi = pz[i], ri = pr[i];
      // Branch-free, as the cell search: kept or not is random.
      for (std::uint32_t k = cand_first_[i]; k < cand_first_[i + 1]; ++k) {
        const std::uint32_t j = cand_partner_[k];
        const double dx = image(xi - px[j], 0);
        const double dy = image(yi - py[j], 1);
        const double dz = image(zi - pz[j], 2);
        const double cut = ri + pr[j] + skin;
        kept[m] = k;
        m += take_all | (dx * dx + dy * dy + dz * dz < cut * cut);
      }
      select_count_[i] = m - m0;
    }
    select_total_[t + 1] = m;
#pragma omp barrier
#pragma omp single
    {
      for (int q = 0; q < T; ++q) select_total_[q + 1] += select_total_[q];
      const std::size_t total = select_total_[T];
      partner.resize(total);
      cand_of_.resize(total);
      owner.resize(total);
      history.resize(3 * total);  // every entry is written by `carry`
      first[n] = static_cast<std::uint32_t>(total);
    }
    std::uint32_t at = select_total_[t], e = 0;
    for (std::size_t i = lo; i < hi; ++i) {
      first[i] = at;
      const auto owner_i = static_cast<std::uint32_t>(i);
      for (std::uint32_t c = 0; c < select_count_[i]; ++c, ++at) {
        const std::uint32_t k = kept[e++];
        partner[at] = cand_partner_[k];
        cand_of_[at] = k;
        owner[at] = owner_i;
        carry(owner_i, partner[at], k, &history[3 * static_cast<std::size_t>(at)]);
      }
    }
  }
  if (!two_level()) cand_of_ = {};
  // Partners of an owner are sorted: its last is its largest.
  reach.resize(n);
  for (std::uint32_t i = 0, r = 0; i < n; ++i) {
    if (first[i + 1] > first[i]) r = std::max(r, partner[first[i + 1] - 1] + 1);
    reach[i] = r;
  }
}

bool VerletList::candidates_hold(const Particles& p, double time) const {
  // refresh()'s test, without its side effects.
  if (!two_level() || x0_.size() != p.size() || tags_ != p.tag) return false;
  const double since_build = time - build_time_;
  const Top2 bulk = largest_displacements(p, x0_, y0_, z0_, settings_, since_build, intruders_);
  const Top2 all = merge(bulk, displacements_of(p, intruders_, x0_, y0_, z0_, settings_, since_build));
  return !closes(all, settings_, since_build, max_pair_cutoff_, settings_.skin - settings_.contact_skin);
}

bool VerletList::refresh(Particles& p, const Box& box, double time) {
  // The candidates still hold every pair that could be within contact_skin
  // now (closed by less than skin - contact_skin since the cell search)?
  if (!two_level() || x0_.size() != p.size() || tags_ != p.tag) return build(p, box, time);
  const double since_build = time - build_time_;
  // One pass over the bulk; the intruders' displacements merged in give
  // the top two of all exactly.
  const Top2 bulk = largest_displacements(p, x0_, y0_, z0_, settings_, since_build, intruders_);
  const Top2 all = merge(bulk, displacements_of(p, intruders_, x0_, y0_, z0_, settings_, since_build));
  if (closes(all, settings_, since_build, max_pair_cutoff_, settings_.skin - settings_.contact_skin))
    return build(p, box, time);
  // Anchor of needs_rebuild's bound on the intruders' pairs: no bulk
  // particle has moved further than this between the cell search and now.
  select_outer_max_ = intruders_.empty() ? 0.0 : bulk.a1;
  // Then only the contact list is selected again. The history of a kept
  // pair is found through its candidate index: slot_[k] is 1 + its place in
  // the old list, 0 if it was not listed (a pair not listed is not
  // touching: history 0), so that the carry has no branch; slot_ is all
  // zero again afterwards. A pair that leaves the list is not touching.
  old_history_.swap(history);  // slot_ has the candidates' size since build()
  for (std::size_t q = 0; q < cand_of_.size(); ++q) slot_[cand_of_[q]] = static_cast<std::uint32_t>(q + 1);
  old_cand_.swap(cand_of_);
  static constexpr double kNone[3] = {0.0, 0.0, 0.0};
  const double* oh = old_history_.data();
  const std::uint32_t* slot = slot_.data();
  select_contacts(p, box, false, [=](std::uint32_t, std::uint32_t, std::uint32_t k, double* xi) {
    const std::size_t s = slot[k];
    const double* from = (s ? oh : kNone) + 3 * (s ? s - 1 : 0);  // selects, no branch
    xi[0] = from[0]; xi[1] = from[1]; xi[2] = from[2];
  });
  for (std::uint32_t k : old_cand_) slot_[k] = 0;
  std::copy(p.x.begin(), p.x.end(), x1_.begin());
  std::copy(p.y.begin(), p.y.end(), y1_.begin());
  std::copy(p.z.begin(), p.z.end(), z1_.begin());
  select_time_ = time;
  ++selections_;
  return false;
}

}  // namespace granlift::neighbor

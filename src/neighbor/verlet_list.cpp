#include "neighbor/verlet_list.hpp"

#include <omp.h>

#include "core/threads.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace granlift::neighbor {

namespace {

bool is_tracked(const Particles& p, std::size_t i) {
  return p.kind[i] == static_cast<std::uint8_t>(Kind::Intruder);
}

// Uniform cell grid over the box (periodic axes) or the particles' extent
// (bounded axes), with cells at least `min_cell` wide.
struct CellGrid {
  int n[3] = {1, 1, 1};
  double lo[3] = {0, 0, 0};
  double width[3] = {1, 1, 1};
  bool periodic[3] = {false, false, false};

  void setup(const Particles& p, const Box& box, double min_cell) {
    for (int a = 0; a < 3; ++a) {
      periodic[a] = box.periodic[a];
      double lo_a, span;
      if (periodic[a]) {
        lo_a = box.lo[a];
        span = box.length(a);
      } else {
        const auto& c = a == 0 ? p.x : a == 1 ? p.y : p.z;
        double mn = std::numeric_limits<double>::max(), mx = -mn;
        for (double v : c) { mn = std::min(mn, v); mx = std::max(mx, v); }
        if (c.empty()) { mn = 0.0; mx = 1.0; }
        span = (mx - mn) * (1.0 + 1e-9) + 1e-12;
        lo_a = mn - 1e-12;
      }
      n[a] = std::max(1, static_cast<int>(std::floor(span / min_cell)));
      // Keep the grid modest for very dilute bounded systems.
      n[a] = std::min(n[a], 1 << 10);
      lo[a] = lo_a;
      width[a] = span / n[a];
    }
  }
  std::size_t count() const { return static_cast<std::size_t>(n[0]) * n[1] * n[2]; }
  int coord(double v, int a) const {
    int c = static_cast<int>(std::floor((v - lo[a]) / width[a]));
    return std::clamp(c, 0, n[a] - 1);
  }
  std::size_t index(int cx, int cy, int cz) const {
    return (static_cast<std::size_t>(cz) * n[1] + cy) * n[0] + cx;
  }
  // Cells within `reach` cells of (cx, cy, cz), each once (periodic images
  // of small grids would otherwise repeat cells), in ascending order.
  void stencil(int cx, int cy, int cz, int reach, std::vector<std::size_t>& out) const {
    out.clear();
    const int c0[3] = {cx, cy, cz};
    bool interior = true;  // no wrap, no clipping, no repeats: plain offsets
    for (int a = 0; a < 3; ++a) interior = interior && c0[a] >= reach && c0[a] + reach < n[a];
    if (interior) {
      // The neighbour-list build asks for this one per cell, 27 cells each:
      // the general path below (wrap, sort, unique) was 2 % of a step.
      for (int dz = -reach; dz <= reach; ++dz)
        for (int dy = -reach; dy <= reach; ++dy)
          for (int dx = -reach; dx <= reach; ++dx) out.push_back(index(cx + dx, cy + dy, cz + dz));
      return;
    }
    int r[3] = {reach, reach, reach};
    for (int a = 0; a < 3; ++a)
      if (periodic[a] && 2 * r[a] + 1 > n[a]) r[a] = (n[a] - 1) / 2 + ((n[a] - 1) % 2);
    const int c[3] = {cx, cy, cz};
    for (int dz = -r[2]; dz <= r[2]; ++dz)
      for (int dy = -r[1]; dy <= r[1]; ++dy)
        for (int dx = -r[0]; dx <= r[0]; ++dx) {
          int q[3] = {c[0] + dx, c[1] + dy, c[2] + dz};
          bool ok = true;
          for (int a = 0; a < 3; ++a) {
            if (periodic[a]) q[a] = ((q[a] % n[a]) + n[a]) % n[a];
            else if (q[a] < 0 || q[a] >= n[a]) ok = false;
          }
          if (ok) out.push_back(index(q[0], q[1], q[2]));
        }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }
};

struct HistoryBuckets {
  // Per particle (new index): partner tags and xi seen from that particle.
  std::vector<std::uint32_t> start, partner_tag;
  std::vector<double> xi;
  void fill(std::size_t n, const std::vector<VerletList::HistoryEntry>& h,
            const std::vector<std::uint32_t>& index_of_tag) {
    start.assign(n + 1, 0);
    for (const auto& e : h) {
      ++start[index_of_tag[e.tag_i] + 1];
      ++start[index_of_tag[e.tag_j] + 1];
    }
    for (std::size_t i = 0; i < n; ++i) start[i + 1] += start[i];
    partner_tag.resize(start[n]);
    xi.resize(3 * start[n]);
    std::vector<std::uint32_t> fillp(start.begin(), start.end() - 1);
    for (const auto& e : h) {
      // xi_ji = -xi_ij exactly: the law is antisymmetric under i <-> j.
      std::uint32_t a = fillp[index_of_tag[e.tag_i]]++;
      partner_tag[a] = e.tag_j;
      for (int k = 0; k < 3; ++k) xi[3 * a + k] = e.xi[k];
      std::uint32_t b = fillp[index_of_tag[e.tag_j]]++;
      partner_tag[b] = e.tag_i;
      for (int k = 0; k < 3; ++k) xi[3 * b + k] = -e.xi[k];
    }
  }
  bool find(std::uint32_t i, std::uint32_t tag_j, double* out) const {
    for (std::uint32_t k = start[i]; k < start[i + 1]; ++k)
      if (partner_tag[k] == tag_j) {
        out[0] = xi[3 * k]; out[1] = xi[3 * k + 1]; out[2] = xi[3 * k + 2];
        return true;
      }
    return false;
  }
};

// The lists of the previous build, indexed by the particles' indices then:
// the history of a pair is looked up among the old partners of whichever
// of its particles was the owner (xi_ji = -xi_ij exactly, as in HistoryBuckets).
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

// Squared displacement from (x0, y0, z0), taken dt seconds ago, relative to
// the streaming flow u = g z + u0 (at the reference height): the one
// formula of the rebuild criterion.
inline double streaming_displacement2(double x, double y, double z, double x0, double y0,
                                      double z0, double g, double u0, double dt) {
  const double dx = x - x0 - (g * z0 + u0) * dt;
  const double dy = y - y0, dz = z - z0;
  return dx * dx + dy * dy + dz * dz;
}

// True unless order[k] == k for all k.
bool permuted_order(const std::vector<std::uint32_t>& order) {
  for (std::size_t k = 0; k < order.size(); ++k)
    if (order[k] != k) return true;
  return false;
}

std::vector<std::uint32_t> make_index_of_tag(const Particles& p) {
  std::uint32_t mx = 0;
  for (auto t : p.tag) mx = std::max(mx, t);
  std::vector<std::uint32_t> idx(p.size() ? mx + 1 : 0, std::numeric_limits<std::uint32_t>::max());
  for (std::size_t i = 0; i < p.size(); ++i) idx[p.tag[i]] = static_cast<std::uint32_t>(i);
  return idx;
}

}  // namespace

std::vector<VerletList::HistoryEntry> VerletList::export_history() const {
  // By the tags the particles had at the build: the lists' indices are
  // those of that build, whatever happened to the particles since.
  std::vector<HistoryEntry> h;
  h.reserve(partner.size() / 2 + tracked_i.size());
  if (first.size() == tags_.size() + 1) {
    for (std::size_t i = 0; i < tags_.size(); ++i)
      for (std::uint32_t k = first[i]; k < first[i + 1]; ++k) {
        const double* s = &history[3 * k];
        if (s[0] != 0.0 || s[1] != 0.0 || s[2] != 0.0)
          h.push_back({tags_[i], tags_[partner[k]], {s[0], s[1], s[2]}});
      }
  }
  for (std::size_t k = 0; k < tracked_i.size(); ++k) {
    const double* s = &tracked_history[3 * k];
    if (s[0] != 0.0 || s[1] != 0.0 || s[2] != 0.0)
      h.push_back({tags_[tracked_i[k]], tags_[tracked_j[k]], {s[0], s[1], s[2]}});
  }
  return h;
}

void VerletList::import_history(const Particles& p, const std::vector<HistoryEntry>& h) {
  const auto index_of_tag = make_index_of_tag(p);
  HistoryBuckets buckets;
  buckets.fill(p.size(), h, index_of_tag);
  for (std::size_t i = 0; i + 1 < first.size(); ++i)
    for (std::uint32_t k = first[i]; k < first[i + 1]; ++k)
      buckets.find(static_cast<std::uint32_t>(i), p.tag[partner[k]], &history[3 * k]);
  for (std::size_t k = 0; k < tracked_i.size(); ++k)
    buckets.find(tracked_i[k], p.tag[tracked_j[k]], &tracked_history[3 * k]);
}

bool VerletList::build(Particles& p, const Box& box, double time) {
  const std::size_t n = p.size();
  // 1. Keep the contact history. Carried by index when the particles are
  // the ones of the last build (same tags at the same indices: only moved,
  // and permuted by this list), else by tag (export, then buckets).
  const bool by_index = first.size() == n + 1 && tags_ == p.tag;
  OldLists old{old_first_, old_partner_, old_history_, {}, {}, {}};
  std::vector<HistoryEntry> saved;
  if (by_index) {
    old_first_.swap(first);
    old_partner_.swap(partner);
    old_history_.swap(history);
    old.tracked_i.swap(tracked_i);
    old.tracked_j.swap(tracked_j);
    old.tracked_history.swap(tracked_history);
  } else {
    saved = export_history();
  }

  // 2. Wrap into the periodic box.
  for (std::size_t i = 0; i < n; ++i) {
    p.x[i] = box.wrap(p.x[i], 0);
    p.y[i] = box.wrap(p.y[i], 1);
    p.z[i] = box.wrap(p.z[i], 2);
  }

  // 3. Cell grid sized by the largest bulk (non-intruder) particle.
  double rmax_bulk = 0.0, rmax_all = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    rmax_all = std::max(rmax_all, p.radius[i]);
    if (!is_tracked(p, i)) rmax_bulk = std::max(rmax_bulk, p.radius[i]);
  }
  const double skin = settings_.skin;
  const double bulk_cut = 2.0 * rmax_bulk + skin;
  std::size_t ntracked = 0;
  for (std::size_t i = 0; i < n; ++i) ntracked += is_tracked(p, i);
  max_pair_cutoff_ = (ntracked > 1 ? 2.0 * rmax_all : rmax_all + rmax_bulk) + skin;
  bulk_pair_cutoff_ = bulk_cut;
  for (int a = 0; a < 2; ++a)
    if (box.periodic[a] && box.length(a) < 2.0 * (rmax_all + rmax_bulk + skin))
      throw std::invalid_argument(
          "neighbour list: periodic box length must exceed twice the largest pair cut-off "
          "(minimum image would be ambiguous)");
  CellGrid grid;
  grid.setup(p, box, std::max(bulk_cut, 1e-12));
  const MinimumImage image(box);

  std::vector<std::uint32_t> cell_of(n);
  for (std::size_t i = 0; i < n; ++i)
    cell_of[i] = static_cast<std::uint32_t>(
        grid.index(grid.coord(p.x[i], 0), grid.coord(p.y[i], 1), grid.coord(p.z[i], 2)));
  const std::size_t ncell = grid.count();
  std::vector<std::uint32_t> cell_start(ncell + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++cell_start[cell_of[i] + 1];
  for (std::size_t c = 0; c < ncell; ++c) cell_start[c + 1] += cell_start[c];
  std::vector<std::uint32_t> order(n);
  {
    std::vector<std::uint32_t> fillp(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) order[fillp[cell_of[i]]++] = static_cast<std::uint32_t>(i);
  }
  // Particle index order is cell order already (or becomes it by the sort).
  const bool in_cell_order = !permuted_order(order);
  const bool permuted = settings_.spatial_sort && !in_cell_order;
  // Old index of each new one (identity unless permuted).
  std::vector<std::uint32_t> old_of;
  if (permuted) {
    // 4. Spatial sort: particles of a cell become contiguous in memory.
    p.permute(order);
    if (by_index) old_of = order;
    for (std::size_t k = 0; k < n; ++k) order[k] = static_cast<std::uint32_t>(k);
  }
  const auto old_index = [&](std::uint32_t i) { return old_of.empty() ? i : old_of[i]; };
  const bool cell_ordered = settings_.spatial_sort || in_cell_order;
  // cell contents: order[cell_start[c] .. cell_start[c+1])

  HistoryBuckets buckets;
  if (!by_index) buckets.fill(n, saved, make_index_of_tag(p));

  // 5. Bulk half list, i < j, neither an intruder, not both prescribed.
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
  // 5b. The contact list, with the history of the last build's.
  select_contacts(p, box, !two_level(),
                  [&](std::uint32_t i, std::uint32_t j, std::uint32_t, double* xi) {
                    xi[0] = xi[1] = xi[2] = 0.0;
                    if (by_index) old.bulk(old_index(i), old_index(j), xi);
                    else buckets.find(i, p.tag[j], xi);
                  });
  if (!two_level()) {
    // One level: the candidates are the contact list.
    cand_first_ = {};
    cand_partner_ = {};
  }
  slot_.assign(cand_partner_.size(), 0);

  // 6. Intruder pairs, searched over a stencil wide enough for its radius.
  tracked_i.clear();
  tracked_j.clear();
  std::vector<std::size_t> cells;
  for (std::size_t t = 0; t < n; ++t) {
    if (!is_tracked(p, t)) continue;
    const double rt = p.radius[t];
    const double reach_len = rt + rmax_all + skin;
    int reach = 1;
    for (int a = 0; a < 3; ++a)
      reach = std::max(reach, static_cast<int>(std::ceil(reach_len / grid.width[a])));
    grid.stencil(grid.coord(p.x[t], 0), grid.coord(p.y[t], 1), grid.coord(p.z[t], 2), reach, cells);
    std::vector<std::uint32_t> found;
    for (std::size_t c : cells)
      for (std::uint32_t k = cell_start[c]; k < cell_start[c + 1]; ++k) {
        const std::uint32_t j = order[k];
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
  tracked_history.assign(3 * tracked_i.size(), 0.0);
  for (std::size_t k = 0; k < tracked_i.size(); ++k)
    if (by_index)
      old.tracked(old_index(tracked_i[k]), old_index(tracked_j[k]), &tracked_history[3 * k]);
    else
      buckets.find(tracked_i[k], p.tag[tracked_j[k]], &tracked_history[3 * k]);

  // 7. Reference positions for the rebuild criterion.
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

bool VerletList::refresh(Particles& p, const Box& box, double time) {
  // The candidates still hold every pair that could be within contact_skin
  // now (closed by less than skin - contact_skin since the cell search)?
  if (!two_level() || x0_.size() != p.size() || tags_ != p.tag) return build(p, box, time);
  const double since_build = time - build_time_;
  // One pass over the bulk; the intruders' displacements merged in give
  // the top two of all exactly (a second pass over all cost 0.2 ms per
  // selection at R = 3).
  const Top2 bulk = displacements(p, x0_, y0_, z0_, since_build, true);
  const Top2 all = merge(bulk, intruder_displacements(p, since_build));
  if (closes(all, since_build, max_pair_cutoff_, settings_.skin - settings_.contact_skin))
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

bool VerletList::needs_rebuild(const Particles& p, double time) const {
  if (x0_.size() != p.size()) return true;
  if (!two_level()) {
    const double since_build = time - build_time_;
    return closes(displacements(p, x0_, y0_, z0_, since_build, false), since_build,
                  max_pair_cutoff_, settings_.skin);
  }
  // The contact list holds bulk pairs only: its criterion leaves the
  // intruders out. An intruder's motion relative to the streaming flow (the
  // slip u_s) is often the largest of all, and would otherwise set how
  // often the list is selected.
  const double since_select = time - select_time_;
  const Top2 bulk = displacements(p, x1_, y1_, z1_, since_select, true);
  if (closes(bulk, since_select, bulk_pair_cutoff_, settings_.contact_skin)) return true;
  if (intruders_.empty()) return false;
  // The intruders' pairs come from the cell search (full skin). Since then
  // no bulk particle has moved further than select_outer_max_ (to the last
  // selection; a little more relative to the streaming flow it has since
  // crossed) plus bulk.a1 (since the selection): a bound on their pairs
  // without another pass. The intruders' own displacements are exact.
  const double since_build = time - build_time_;
  const double g = settings_.affine_shear_rate;
  const Top2 in = intruder_displacements(p, since_build);
  const double bulk_max =
      select_outer_max_ * (1.0 + std::abs(g) * since_select) + bulk.a1;
  const double partner = std::max(bulk_max, in.a2);
  return closes({in.a1, partner}, since_build, max_pair_cutoff_, settings_.skin);
}

VerletList::Top2 VerletList::intruder_displacements(const Particles& p, double dt) const {
  const double g = settings_.affine_shear_rate, u0 = settings_.affine_offset_velocity;
  Top2 m{0.0, 0.0};
  for (const std::uint32_t t : intruders_)
    m = merge(m, {std::sqrt(streaming_displacement2(p.x[t], p.y[t], p.z[t], x0_[t], y0_[t],
                                                    z0_[t], g, u0, dt)),
                  0.0});
  return m;
}

VerletList::Top2 VerletList::merge(Top2 a, Top2 b) {
  // The two largest of {a1, a2, b1, b2}, given a1 >= a2 and b1 >= b2.
  if (a.a1 >= b.a1) return {a.a1, std::max(a.a2, b.a1)};
  return {b.a1, std::max(b.a2, a.a1)};
}

bool VerletList::closes(Top2 m, double dt, double cutoff, double margin) const {
  // Any pair's relative displacement is at most M = a1 + a2; the streaming
  // velocity difference across a pair that can reach contact adds
  // g*dt*(r_cut + M).
  const double M = m.a1 + m.a2;
  return M + std::abs(settings_.affine_shear_rate) * dt * (cutoff + M) >= margin;
}

VerletList::Top2 VerletList::displacements(const Particles& p, const std::vector<double>& x0v,
                                           const std::vector<double>& y0v,
                                           const std::vector<double>& z0v, double dt,
                                           bool bulk_only) const {
  const std::size_t n = p.size();
  const double g = settings_.affine_shear_rate;
  const double u0 = settings_.affine_offset_velocity;
  Top2 m{0.0, 0.0};  // squared
  const double* x = p.x.data(); const double* y = p.y.data(); const double* z = p.z.data();
  const double* x0 = x0v.data(); const double* y0 = y0v.data(); const double* z0 = z0v.data();
  const auto disp2 = [=](std::size_t k) {
    return streaming_displacement2(x[k], y[k], z[k], x0[k], y0[k], z0[k], g, u0, dt);
  };
  // bulk_only: the stretches between the intruders (a test per particle
  // cost the vectorised loop 80 %).
  static const std::vector<std::uint32_t> kNone;
  const std::vector<std::uint32_t>& skip = bulk_only ? intruders_ : kNone;
#pragma omp parallel num_threads(threads_for(n))
  {
    // The top two, kept per vector lane without branches (a2 = max(a2,
    // min(a1, d)), a1 = max(a1, d) is exact, ties included), so that the
    // loop vectorises; the lanes and threads are then merged exactly.
    constexpr int kLanes = 8;
    double a1[kLanes] = {}, a2[kLanes] = {};
    const auto fold = [&](int l, double d2) {
      a2[l] = std::max(a2[l], std::min(a1[l], d2));
      a1[l] = std::max(a1[l], d2);
    };
    const int T = omp_get_num_threads(), t = omp_get_thread_num();
    const std::size_t lo = n * t / T, hi = n * (t + 1) / T;
    const auto stretch = [&](std::size_t a, std::size_t b) {
      std::size_t i = a;
      for (; i + kLanes <= b; i += kLanes)
#pragma omp simd
        for (int l = 0; l < kLanes; ++l) fold(l, disp2(i + l));
      for (; i < b; ++i) fold(0, disp2(i));
    };
    std::size_t from = lo;
    for (const std::uint32_t k : skip)  // ascending
      if (k >= from && k < hi) {
        stretch(from, k);
        from = k + 1;
      }
    stretch(from, hi);
#pragma omp critical
    for (int l = 0; l < kLanes; ++l) m = merge(m, {a1[l], a2[l]});
  }
  return {std::sqrt(m.a1), std::sqrt(m.a2)};
}

}  // namespace granlift::neighbor

#include "contact/pair_forces.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cmath>

#include "core/threads.hpp"

namespace granlift::contact {

namespace {

// How the pair work is cut into blocks for T > 1 threads. Each thread has
// a region of 1/T of the pairs: one large block, then kSmallPerThread small
// ones holding kSmallShare of it. A thread sweeps its own region forward,
// then takes the small blocks still left in the others' from their ends
// backward: when one core is slower (or shared with the host) the faster
// one takes over its last blocks instead of waiting. When the cores are
// equal each thread sweeps just its own region, in order, so that its
// particles stay in its caches (one shared queue of blocks mixes the last
// blocks' particles between the cores: docs/performance.md). Blocks are
// cut by the list alone and each block's sums are self-contained (its own
// particles direct, later ones to its buffer, buffers added in block
// order), so the result does not depend on which thread sweeps which
// block: bitwise reproducible for a thread count.
constexpr int kSmallPerThread = 3;
constexpr double kSmallShare = 0.2;
constexpr int kBlocksPerThread = 1 + kSmallPerThread;

// Fraction of the pairs before block q (region q / kBlocksPerThread).
double block_start(int q, int T) {
  const int region = q / kBlocksPerThread, r = q % kBlocksPerThread;
  const double in = r == 0 ? 0.0 : (1.0 - kSmallShare) + kSmallShare * (r - 1) / kSmallPerThread;
  return (region + in) / T;
}

}  // namespace

void ContactForces::compute(Particles& p, const Box& box, neighbor::VerletList& list,
                            const MaterialTable& materials, double dt,
                            std::vector<IntruderContact>* contacts, const RangeFn* finish,
                            const std::function<void()>* tail, const RangeFn* tail_range) {
  const std::size_t n = p.size();
  const int nthreads = threads_for(n);

  // Intruder pairs first: few, serial, recorded one by one. Their forces
  // on bed particles are then in before the sweep finishes any particle.
  PairForce f;
  for (std::size_t k = 0; k < list.tracked_i.size(); ++k) {
    const std::uint32_t i = list.tracked_i[k], j = list.tracked_j[k];
    const PairState s = pair_state(p, box, i, j);
    if (!hertz_mindlin(s, materials.pair(p.material[i], p.material[j]), dt,
                       &list.tracked_history[3 * k], f))
      continue;
    p.fx[i] += f.fx; p.fy[i] += f.fy; p.fz[i] += f.fz;
    p.tx[i] += f.tix; p.ty[i] += f.tiy; p.tz[i] += f.tiz;
    p.fx[j] -= f.fx; p.fy[j] -= f.fy; p.fz[j] -= f.fz;
    p.tx[j] += f.tjx; p.ty[j] += f.tjy; p.tz[j] += f.tjz;
    if (contacts) {
      const double r = std::sqrt(s.dx * s.dx + s.dy * s.dy + s.dz * s.dz);
      contacts->push_back({p.tag[i], p.tag[j], s.dx / r, s.dy / r, s.dz / r, f.fx, f.fy, f.fz,
                           f.fn, f.overlap, f.ft_spring});
    }
  }

  const BulkSweep whole{&p, &box, &list, &materials, dt, 0, list.first[n],
                        {p.fx.data(), p.fy.data(), p.fz.data(), p.tx.data(), p.ty.data(), p.tz.data()},
                        static_cast<std::uint32_t>(n), nullptr, 0, finish};
  if (nthreads == 1) {
    // One thread: accumulate straight into the particle arrays.
    kernel_->sweep(whole);
    if (tail) (*tail)();
    if (tail_range) (*tail_range)(0, static_cast<std::uint32_t>(n));
    return;
  }
  // Block q holds particles [lo, hi) and its pairs add to them directly.
  // Partners are always later (j > i), so only partners beyond hi belong to
  // later blocks: those go to the block's buffer over the band [hi, reach),
  // which the spatial sort keeps to about one layer of cells. The buffers
  // are then added in block order: bitwise reproducible for a thread count.
  // Blocks are cut by pair counts, not particle counts: the pair work is
  // what is split (equal particle blocks do not hold equal pair work). They
  // depend on the list and the thread count only: reproducible. Set before
  // the parallel region (no extra barrier per step). Threads take blocks as
  // they become free (block_start), so the result stands whoever sweeps
  // which, and if the runtime grants fewer threads (their regions are taken
  // by the others).
  const int blocks = kBlocksPerThread * nthreads;
  if (static_cast<int>(buffers_.size()) != blocks) buffers_.assign(blocks, {});
  band_.assign(blocks, 0);
  split_.assign(blocks + 1, 0);
  reach_.assign(blocks, 0);
  swept_by_.assign(blocks, 0);
  claimed_.assign(blocks, 0);
  const std::uint64_t npairs = list.first[n];
  for (int q = 1; q < blocks; ++q) {
    const auto target = static_cast<std::uint32_t>(npairs * block_start(q, nthreads));
    const auto at = std::lower_bound(list.first.begin(),
                                     list.first.begin() + static_cast<std::ptrdiff_t>(n), target);
    split_[q] = std::max(split_[q - 1], static_cast<std::uint32_t>(at - list.first.begin()));
  }
  split_[blocks] = static_cast<std::uint32_t>(n);
  for (int q = 0; q < blocks; ++q) {
    const std::uint32_t lo = split_[q], hi = split_[q + 1];
    if (hi > lo && list.reach[hi - 1] > hi) band_[q] = list.reach[hi - 1] - hi;
    // Particles of block q below reach_[q] are partners of earlier blocks:
    // read by those and given their buffered sums, they are finished only
    // once all blocks are done.
    reach_[q] = lo > 0 ? std::min(hi, std::max(lo, list.reach[lo - 1])) : lo;
  }
#pragma omp parallel num_threads(nthreads)
  {
    const int me = omp_get_thread_num();
    const auto claim = [&](int q) {
      std::atomic_ref<std::uint8_t> c(claimed_[q]);
      return c.load(std::memory_order_relaxed) == 0 && c.exchange(1, std::memory_order_relaxed) == 0;
    };
    // Own region forward (thieves go backward, so a block taken from it
    // means the rest was taken too), then the other regions backward.
    int mine = me * kBlocksPerThread;
    const int mine_end = mine + kBlocksPerThread;
    int region = 1, back = -1;
    const auto next = [&]() -> int {
      while (mine < mine_end) {
        if (claim(mine)) return mine++;
        mine = mine_end;  // taken by a thief, and so are the rest
      }
      for (; region < nthreads; ++region, back = -1) {
        const int t = (me + region) % nthreads;
        if (back < 0) back = (t + 1) * kBlocksPerThread - 1;
        while (back >= t * kBlocksPerThread)
          if (claim(back--)) return back + 1;
      }
      return -1;
    };
    for (int q; (q = next()) >= 0;) {
      swept_by_[q] = me;
      const std::uint32_t lo = split_[q], hi = split_[q + 1];
      const std::uint32_t k0 = list.first[lo], k1 = list.first[hi];
      auto& buf = buffers_[q];
      buf.assign(6 * band_[q], 0.0);
      BulkSweep block = whole;
      block.k0 = k0; block.k1 = k1; block.hi = hi;
      block.far = buf.data();
      block.from = reach_[q];
      kernel_->sweep(block);
    }
#pragma omp barrier
    // Each block then completes its own head, on the thread that swept it
    // (so that its particles' state stays in that core's caches): the sums
    // that earlier blocks buffered for its particles, in block order, then
    // the particles it deferred.
    // Bands end at or below reach_ of every later block (reach is a prefix
    // max), so a block's adds and finishes touch only its own particles.
    for (int q = 0; q < blocks; ++q) {
      if (swept_by_[q] != me) continue;
      const std::uint32_t lo = split_[q], hi = split_[q + 1];
      for (int e = 0; e < q; ++e) {
        const std::uint32_t from = split_[e + 1];
        const std::uint32_t a = std::max(lo, from);
        const std::uint32_t b = std::min<std::uint32_t>(hi, from + band_[e]);
        const double* be = buffers_[e].data();
        for (std::uint32_t i = a; i < b; ++i) {
          const std::size_t m = i - from;
          p.fx[i] += be[6 * m]; p.fy[i] += be[6 * m + 1]; p.fz[i] += be[6 * m + 2];
          p.tx[i] += be[6 * m + 3]; p.ty[i] += be[6 * m + 4]; p.tz[i] += be[6 * m + 5];
        }
      }
      if (finish && reach_[q] > lo) (*finish)(lo, reach_[q]);
    }
    if (tail || tail_range) {
#pragma omp barrier
#pragma omp single
      if (tail) (*tail)();
      // (the end of `single` is a barrier)
      if (tail_range)
        for (int q = 0; q < blocks; ++q)
          if (swept_by_[q] == me) (*tail_range)(split_[q], split_[q + 1]);
    }
  }
}

}  // namespace granlift::contact

#include "contact/pair_forces.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cmath>

#include "core/threads.hpp"

namespace granlift::contact {

namespace {

// Bulk pairs are computed in chunks: first the contact law for every pair of
// the chunk into per-pair arrays (no cross-iteration dependences, so the
// compiler vectorises the law), then a scalar pass that adds them to the
// particles. The sums are taken in the same order as a plain pair loop.
constexpr std::uint32_t kChunk = 128;

struct ChunkForces {
  alignas(64) double fx[kChunk], fy[kChunk], fz[kChunk];
  alignas(64) double tix[kChunk], tiy[kChunk], tiz[kChunk];
  alignas(64) double tjx[kChunk], tjy[kChunk], tjz[kChunk];
};

// The law's inputs for a chunk's pairs, one array per field, so that the
// vectorised law reads them with plain vector loads instead of gathering
// them by index (element loads, inserts and index bookkeeping).
struct ChunkState {
  alignas(64) double dx[kChunk], dy[kChunk], dz[kChunk], ri[kChunk], rj[kChunk];
  alignas(64) double vx[kChunk], vy[kChunk], vz[kChunk];
  alignas(64) double wix[kChunk], wiy[kChunk], wiz[kChunk], wjx[kChunk], wjy[kChunk], wjz[kChunk];
  alignas(64) double ims[kChunk];
  void set(std::uint32_t q, const PairState& s) {
    dx[q] = s.dx; dy[q] = s.dy; dz[q] = s.dz; ri[q] = s.ri; rj[q] = s.rj;
    vx[q] = s.vx; vy[q] = s.vy; vz[q] = s.vz;
    wix[q] = s.wix; wiy[q] = s.wiy; wiz[q] = s.wiz;
    wjx[q] = s.wjx; wjy[q] = s.wjy; wjz[q] = s.wjz;
    ims[q] = s.inv_mass_sum;
  }
  PairState get(std::uint32_t q) const {
    return {dx[q],  dy[q],  dz[q],  ri[q],  rj[q],  vx[q],  vy[q], vz[q],
            wix[q], wiy[q], wiz[q], wjx[q], wjy[q], wjz[q], ims[q]};
  }
};

// Pair by pair, the owner's state read again for each (L1 hits): a loop
// over each owner's run of pairs mispredicts its exit once per owner, which
// serialises the partners' cache misses in large systems. Scalar:
// vectorised, this loop is the element-load gather again.
__attribute__((optimize("no-tree-vectorize"))) void pack_chunk(
    const Particles& p, const MinimumImage& image, const std::uint32_t* own,
    const std::uint32_t* par, std::uint32_t m, ChunkState& cs) {
  PairState s;
  for (std::uint32_t q = 0; q < m; ++q) {
    fill_pair_state(p, image, own[q], par[q], s);
    cs.set(q, s);
  }
}

// The law for a packed chunk. All pairs share one coefficient set (one
// material: the usual case).
void chunk_uniform(neighbor::VerletList& list, const PairCoefficients& c, double dt,
                   std::uint32_t k0, std::uint32_t m, const ChunkState& cs, ChunkForces& out) {
  double* h = list.history.data() + 3 * static_cast<std::size_t>(k0);
  const PairCoefficients cc = c;  // a local copy: loop-invariant for the vectoriser
#pragma GCC ivdep
  for (std::uint32_t q = 0; q < m; ++q) {
    const PairState s = cs.get(q);
    PairForce f;
    // The history through a local: the stores back are then unconditional.
    double xi[3] = {h[3 * q], h[3 * q + 1], h[3 * q + 2]};
    hertz_mindlin(s, cc, dt, xi, f);  // f stays zero when not touching
    h[3 * q] = xi[0]; h[3 * q + 1] = xi[1]; h[3 * q + 2] = xi[2];
    out.fx[q] = f.fx; out.fy[q] = f.fy; out.fz[q] = f.fz;
    out.tix[q] = f.tix; out.tiy[q] = f.tiy; out.tiz[q] = f.tiz;
    out.tjx[q] = f.tjx; out.tjy[q] = f.tjy; out.tjz[q] = f.tjz;
  }
}

// Several materials: the coefficients are looked up per pair.
void chunk_general(const Particles& p, neighbor::VerletList& list, const MaterialTable& materials,
                   double dt, std::uint32_t k0, std::uint32_t m, const ChunkState& cs,
                   ChunkForces& out) {
  for (std::uint32_t q = 0; q < m; ++q) {
    const std::uint32_t k = k0 + q, i = list.owner[k], j = list.partner[k];
    PairForce f;
    hertz_mindlin(cs.get(q), materials.pair(p.material[i], p.material[j]), dt,
                  &list.history[3 * k], f);
    out.fx[q] = f.fx; out.fy[q] = f.fy; out.fz[q] = f.fz;
    out.tix[q] = f.tix; out.tiy[q] = f.tiy; out.tiz[q] = f.tiz;
    out.tjx[q] = f.tjx; out.tjy[q] = f.tjy; out.tjz[q] = f.tjz;
  }
}

// The pair streams (history, read and written; owner and partner indices)
// are a large share of a step's memory traffic and, once the list outgrows
// the caches, the law stalls on them: they are prefetched a few chunks
// ahead, one request per cache line.
constexpr std::uint32_t kPrefetchChunks = 2;
void prefetch_pairs(const neighbor::VerletList& list, std::uint32_t k, std::uint32_t k1) {
  if (k >= k1) return;
  const std::uint32_t m = std::min(kChunk, k1 - k);
  const char* h = reinterpret_cast<const char*>(list.history.data() + 3 * static_cast<std::size_t>(k));
  for (std::size_t b = 0; b < 3 * sizeof(double) * m; b += 64) __builtin_prefetch(h + b, 1);
  const char* o = reinterpret_cast<const char*>(list.owner.data() + k);
  const char* q = reinterpret_cast<const char*>(list.partner.data() + k);
  for (std::size_t b = 0; b < sizeof(std::uint32_t) * m; b += 64) {
    __builtin_prefetch(o + b);
    __builtin_prefetch(q + b);
  }
}

// The leading edge of the partner stream: a particle's data is first read
// (and its force sums first written) as the partner of an owner about one
// layer of cells earlier. In large systems these first touches miss the
// caches; they are prefetched a little ahead of the furthest partner so far
// (`reach`: one past it, VerletList::reach).
constexpr std::uint32_t kFrontLead = 64;  // particles
struct FrontPrefetch {
  std::uint32_t next = 0;
  void advance(const Particles& p, std::uint32_t reach, std::uint32_t n) {
    const std::uint32_t to = std::min(n, reach + kFrontLead);
    const double* rd[11] = {p.x.data(), p.y.data(), p.z.data(), p.vx.data(), p.vy.data(),
                            p.vz.data(), p.wx.data(), p.wy.data(), p.wz.data(),
                            p.radius.data(), p.inv_mass_contact.data()};
    const double* wr[6] = {p.fx.data(), p.fy.data(), p.fz.data(),
                           p.tx.data(), p.ty.data(), p.tz.data()};
    for (; next < to; next += 8) {
      for (const double* a : rd) __builtin_prefetch(a + next);
      for (const double* a : wr) __builtin_prefetch(a + next, 1);
    }
  }
};

// Where pair forces are added: six arrays (f, t), element i at a[c][i * Stride]
// (the particles' own arrays: 1; a thread's band buffer: 6, interleaved).
template <std::size_t Stride>
struct Sink {
  double* a[6];
  double& at(int c, std::uint32_t i) const { return a[c][static_cast<std::size_t>(i) * Stride]; }
};

// Pair forces of bulk pairs [k0, k1), added to `sink`, except that partners
// j >= `hi` go to `far` (element j - hi): a thread owns the particles below
// hi; every sum is taken in pair order. With kFar false every partner is
// below hi (one thread owns all).
// Particles [from, hi) are handed to `finish` (if set) as soon as their sums
// are complete: all their pairs lie in [k0, k1) and every pair of an owner
// at or below a particle is done once the sweep has passed that owner.
template <bool kFar>
void bulk_pairs(const Particles& p, const Box& box, neighbor::VerletList& list,
                const MaterialTable& materials, double dt, std::uint32_t k0, std::uint32_t k1,
                ChunkState& state, ChunkForces& chunk, const Sink<1>& sink, std::uint32_t hi,
                const Sink<6>& far, std::uint32_t from, const RangeFn* finish) {
  // Particles below `done` are finished (or not ours to finish). They are
  // handed over in batches of at least kFinishBatch: few calls, and a
  // batch's state is still in the first caches.
  constexpr std::uint32_t kFinishBatch = 128;
  std::uint32_t done = from;
  const auto finish_below = [&](std::uint32_t upto, bool last) {
    // Batches end on multiples of 8 (but the last): the finish's vector
    // loop then runs without a scalar remainder.
    if (!last) upto &= ~7u;
    if (finish && upto > done && (last || upto - done >= kFinishBatch)) {
      (*finish)(done, upto);
      done = upto;
    }
  };
  const bool uniform = materials.size() == 1;
  const auto n = static_cast<std::uint32_t>(p.size());
  FrontPrefetch front;
  front.next = k0 < k1 ? list.owner[k0] : n;
  const MinimumImage image(box);
  for (std::uint32_t c0 = k0; c0 < k1; c0 += kChunk) {
    const std::uint32_t m = std::min(kChunk, k1 - c0);
    prefetch_pairs(list, c0 + kPrefetchChunks * kChunk, k1);
    front.advance(p, list.reach[list.owner[c0 + m - 1]], n);
    pack_chunk(p, image, list.owner.data() + c0, list.partner.data() + c0, m, state);
    if (uniform) chunk_uniform(list, materials.pair(0, 0), dt, c0, m, state, chunk);
    else chunk_general(p, list, materials, dt, c0, m, state, chunk);
    const std::uint32_t* own = list.owner.data() + c0;
    const std::uint32_t* par = list.partner.data() + c0;
    // Both particles' sums are read, added to and stored back pair by pair:
    // holding the owner's sums in registers over its run of pairs (2-3
    // pairs long) costs a mispredicted loop exit per owner, more than the
    // stores it saves.
    for (std::uint32_t q = 0; q < m; ++q) {
      const std::uint32_t i = own[q], j = par[q];
      const double fx = chunk.fx[q], fy = chunk.fy[q], fz = chunk.fz[q];
      const double tix = chunk.tix[q], tiy = chunk.tiy[q], tiz = chunk.tiz[q];
      const double tjx = chunk.tjx[q], tjy = chunk.tjy[q], tjz = chunk.tjz[q];
      sink.at(0, i) += fx; sink.at(1, i) += fy; sink.at(2, i) += fz;
      sink.at(3, i) += tix; sink.at(4, i) += tiy; sink.at(5, i) += tiz;
      if (!kFar || j < hi) {
        sink.at(0, j) -= fx; sink.at(1, j) -= fy; sink.at(2, j) -= fz;
        sink.at(3, j) += tjx; sink.at(4, j) += tjy; sink.at(5, j) += tjz;
      } else {
        const std::uint32_t jj = j - hi;
        far.at(0, jj) -= fx; far.at(1, jj) -= fy; far.at(2, jj) -= fz;
        far.at(3, jj) += tjx; far.at(4, jj) += tjy; far.at(5, jj) += tjz;
      }
    }
    if (c0 + m < k1) finish_below(list.owner[c0 + m], false);
  }
  finish_below(hi, true);
}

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

  const Sink<1> own{{p.fx.data(), p.fy.data(), p.fz.data(), p.tx.data(), p.ty.data(), p.tz.data()}};
  if (nthreads == 1) {
    // One thread: accumulate straight into the particle arrays.
    ChunkState state;
    ChunkForces chunk;
    bulk_pairs<false>(p, box, list, materials, dt, 0, list.first[n], state, chunk, own,
                      static_cast<std::uint32_t>(n), Sink<6>{}, 0, finish);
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
    ChunkState state;
    ChunkForces chunk;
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
      double* b = buf.data();
      const Sink<6> far{{b, b + 1, b + 2, b + 3, b + 4, b + 5}};
      bulk_pairs<true>(p, box, list, materials, dt, k0, k1, state, chunk, own, hi, far, reach_[q],
                       finish);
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

// The bulk pair sweep and the fused finish of free particles
// (contact/pair_sweep.hpp), compiled once per instruction set: GRANLIFT_KERNEL_NS names this build of it (generic,
// avx2, avx512) and the build system gives each its -march. Everything
// here is internal to this file or inlined into `sweep` and `finish_free`
// (flatten; integrate/advance.hpp has internal linkage), so no
// function built for a wider instruction set is shared with the rest of
// the program (tests/contact/kernel_symbols.cmake checks the objects).
#include <algorithm>
#include <cstdint>

#include "contact/hertz_mindlin.hpp"
#include "contact/pair_state.hpp"
#include "contact/pair_sweep.hpp"
#include "integrate/advance.hpp"

#ifndef GRANLIFT_KERNEL_NS
#error "GRANLIFT_KERNEL_NS (generic, avx2 or avx512) is set by src/CMakeLists.txt"
#endif

namespace granlift::contact::GRANLIFT_KERNEL_NS {

namespace {

// Bulk pairs are computed in chunks. A chunk's pairs are first tested for
// contact; the touching ones (about three in four of a developed bed's
// list) are packed, one array per field, their law evaluated into per-pair
// arrays (no cross-iteration dependences, so the compiler vectorises it) and
// their forces added to the particles in pair order. A pair that does not
// touch has zero force (adding +0.0 leaves a sum unchanged: no sum is ever
// -0.0, they start at +0.0) and its history is zeroed: the same bits as
// the law on every pair, without its work for the quarter that is idle.
constexpr std::uint32_t kChunk = 128;

struct ChunkForces {
  alignas(64) double fx[kChunk], fy[kChunk], fz[kChunk];
  alignas(64) double tix[kChunk], tiy[kChunk], tiz[kChunk];
  alignas(64) double tjx[kChunk], tjy[kChunk], tjz[kChunk];
};

// The law's inputs for the chunk's touching pairs, one array per field, so
// that the vectorised law reads them with plain vector loads instead of
// gathering them by index (element loads, inserts and index bookkeeping);
// the history too (the list keeps it interleaved, xi_x xi_y xi_z per pair).
struct ChunkState {
  alignas(64) double dx[kChunk], dy[kChunk], dz[kChunk], ri[kChunk], rj[kChunk];
  alignas(64) double vx[kChunk], vy[kChunk], vz[kChunk];
  alignas(64) double wix[kChunk], wiy[kChunk], wiz[kChunk], wjx[kChunk], wjy[kChunk], wjz[kChunk];
  alignas(64) double ims[kChunk];
  alignas(64) double hx[kChunk], hy[kChunk], hz[kChunk];
  // Touching pair t is pair sel[t] of the chunk, between own[t] and par[t]
  // (64 bits wide like the doubles: the vectorised pack then takes four
  // pairs per iteration, and their eight indices stay in registers).
  alignas(64) std::uint32_t sel[kChunk];
  alignas(64) std::uint64_t own[kChunk], par[kChunk];
  // All ones if pair q touches, else zero (the test of the generic and
  // AVX2 kernels): 64 bits wide like the law's doubles, so that the contact
  // test vectorises at their width (a narrower flag widens the loop to many
  // pairs per iteration, whose indices spill).
  alignas(64) std::int64_t touch[kChunk];
  std::uint32_t n = 0;  // touching pairs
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
// serialises the partners' cache misses in large systems. With AVX-512
// scalar: vectorised, these loops are the element-load gather again,
// slower at 8 lanes (noinline: inlined into the flattened sweep they would
// lose their own optimisation setting). At 4 lanes (AVX2) the vectorised
// loops measured faster (docs/performance.md), so there GCC vectorises them.
#if defined(__AVX512F__) || !defined(__AVX2__)
#define GRANLIFT_PACK_ATTRIBUTES __attribute__((noinline, optimize("no-tree-vectorize")))
#else
#define GRANLIFT_PACK_ATTRIBUTES
#endif
#if defined(__AVX512F__)
// The contact test of every pair of the chunk (in_contact's arithmetic) and,
// in the same scalar pass, the touching pairs' geometry (relative position,
// radii), indices and history, in pair order (every pair's written, the
// count advanced by the touching ones: no branch); then the chunk's history
// zeroed (the sweep writes the touching pairs' back). The pack then reads
// only the motion: with the test's geometry computed again from the
// partners' positions and radii in the pack, this kernel measured slower at
// R = 3 than the all-pairs sweep it replaced (docs/performance.md, run E).
GRANLIFT_PACK_ATTRIBUTES void select_chunk(
    const Particles& p, const MinimumImage& image, const std::uint32_t* own,
    const std::uint32_t* par, double* __restrict h, std::uint32_t m, ChunkState& cs) {
  PairState s;
  std::uint32_t n = 0;
  for (std::uint32_t q = 0; q < m; ++q) {
    fill_pair_geometry(p, image, own[q], par[q], s);
    cs.dx[n] = s.dx; cs.dy[n] = s.dy; cs.dz[n] = s.dz; cs.ri[n] = s.ri; cs.rj[n] = s.rj;
    cs.sel[n] = q; cs.own[n] = own[q]; cs.par[n] = par[q];
    cs.hx[n] = h[3 * q]; cs.hy[n] = h[3 * q + 1]; cs.hz[n] = h[3 * q + 2];
    n += static_cast<std::uint32_t>(in_contact(s));
  }
  cs.n = n;
  std::fill(h, h + 3 * static_cast<std::size_t>(m), 0.0);
}
// The touching pairs' motion (their geometry is packed by the test).
GRANLIFT_PACK_ATTRIBUTES void pack_chunk(const Particles& p, const MinimumImage&,
                                         ChunkState& cs) {
  PairState s;
  const std::uint32_t n = cs.n;
  for (std::uint32_t t = 0; t < n; ++t) {
    fill_pair_motion(p, cs.own[t], cs.par[t], s);
    cs.vx[t] = s.vx; cs.vy[t] = s.vy; cs.vz[t] = s.vz;
    cs.wix[t] = s.wix; cs.wiy[t] = s.wiy; cs.wiz[t] = s.wiz;
    cs.wjx[t] = s.wjx; cs.wjy[t] = s.wjy; cs.wjz[t] = s.wjz;
    cs.ims[t] = s.inv_mass_sum;
  }
}
#else
// The contact test of every pair of the chunk (in_contact's arithmetic),
// then the touching pairs' indices and history, in pair order (every pair's
// written, the count advanced by the touching ones: no branch), and the
// chunk's history zeroed (the sweep writes the touching pairs' back).
GRANLIFT_PACK_ATTRIBUTES void select_chunk(
    const Particles& p, const MinimumImage& image, const std::uint32_t* own,
    const std::uint32_t* par, double* __restrict h, std::uint32_t m, ChunkState& cs) {
  PairState s;
  for (std::uint32_t q = 0; q < m; ++q) {
    fill_pair_geometry(p, image, own[q], par[q], s);
    cs.touch[q] = in_contact(s) ? -1 : 0;
  }
  std::uint32_t n = 0;
  for (std::uint32_t q = 0; q < m; ++q) {
    cs.sel[n] = q; cs.own[n] = own[q]; cs.par[n] = par[q];
    cs.hx[n] = h[3 * q]; cs.hy[n] = h[3 * q + 1]; cs.hz[n] = h[3 * q + 2];
    n += static_cast<std::uint32_t>(cs.touch[q] & 1);
  }
  cs.n = n;
  std::fill(h, h + 3 * static_cast<std::size_t>(m), 0.0);
}
// The touching pairs' state.
GRANLIFT_PACK_ATTRIBUTES void pack_chunk(const Particles& p, const MinimumImage& image,
                                         ChunkState& cs) {
  PairState s;
  const std::uint32_t n = cs.n;
  for (std::uint32_t t = 0; t < n; ++t) {
    fill_pair_state(p, image, cs.own[t], cs.par[t], s);
    cs.set(t, s);
  }
}
#endif

// The law for the packed touching pairs, with the coefficients `coef(t)`
// gives: one set for all (one material: the usual case, loop-invariant for
// the vectoriser) or looked up per pair.
template <class Coefficients>
inline void chunk_law(const Coefficients& coef, double dt, ChunkState& cs, ChunkForces& out) {
  const std::uint32_t n = cs.n;
#pragma GCC ivdep
  for (std::uint32_t t = 0; t < n; ++t) {
    const PairState s = cs.get(t);
    PairForce f;
    double xi[3] = {cs.hx[t], cs.hy[t], cs.hz[t]};
    hertz_mindlin_touching(s, coef(t), dt, xi, f);
    cs.hx[t] = xi[0]; cs.hy[t] = xi[1]; cs.hz[t] = xi[2];
    out.fx[t] = f.fx; out.fy[t] = f.fy; out.fz[t] = f.fz;
    out.tix[t] = f.tix; out.tiy[t] = f.tiy; out.tiz[t] = f.tiz;
    out.tjx[t] = f.tjx; out.tjy[t] = f.tjy; out.tjz[t] = f.tjz;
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
  double& at(int c, std::size_t i) const { return a[c][i * Stride]; }
};

// Pair forces of bulk pairs [k0, k1), added to `sink`, except that partners
// j >= `hi` go to `far` (element j - hi): a thread owns the particles below
// hi; every sum is taken in pair order. With kFar false every partner is
// below hi (one thread owns all).
// Particles [from, hi) are handed to `finish` (if set) as soon as their sums
// are complete: all their pairs lie in [k0, k1) and every pair of an owner
// at or below a particle is done once the sweep has passed that owner.
template <bool kFar>
void bulk_pairs(const BulkSweep& a, const Sink<1>& sink, const Sink<6>& far) {
  const Particles& p = *a.particles;
  neighbor::VerletList& list = *a.list;
  const MaterialTable& materials = *a.materials;
  const double dt = a.dt;
  const std::uint32_t k0 = a.k0, k1 = a.k1, hi = a.hi, from = a.from;
  const RangeFn* finish = a.finish;
  ChunkState state;
  ChunkForces chunk;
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
  const MinimumImage image(*a.box);
  for (std::uint32_t c0 = k0; c0 < k1; c0 += kChunk) {
    const std::uint32_t m = std::min(kChunk, k1 - c0);
    prefetch_pairs(list, c0 + kPrefetchChunks * kChunk, k1);
    front.advance(p, list.reach[list.owner[c0 + m - 1]], n);
    const std::uint32_t* own = list.owner.data() + c0;
    const std::uint32_t* par = list.partner.data() + c0;
    double* h = list.history.data() + 3 * static_cast<std::size_t>(c0);
    select_chunk(p, image, own, par, h, m, state);
    pack_chunk(p, image, state);
    if (uniform) {
      const PairCoefficients cc = materials.pair(0, 0);  // a local copy: loop-invariant
      chunk_law([&cc](std::uint32_t) -> const PairCoefficients& { return cc; }, dt, state, chunk);
    } else {
      chunk_law([&](std::uint32_t t) -> const PairCoefficients& {
        return materials.pair(p.material[state.own[t]], p.material[state.par[t]]);
      }, dt, state, chunk);
    }
    // The touching pairs' new history goes back, and both particles' sums
    // are read, added to and stored back, pair by pair: holding the owner's
    // sums in registers over its run of pairs (2-3 pairs long) costs a
    // mispredicted loop exit per owner, more than the stores it saves.
    for (std::uint32_t t = 0; t < state.n; ++t) {
      double* x = h + 3 * static_cast<std::size_t>(state.sel[t]);
      x[0] = state.hx[t]; x[1] = state.hy[t]; x[2] = state.hz[t];
      const std::size_t i = state.own[t], j = state.par[t];
      const double fx = chunk.fx[t], fy = chunk.fy[t], fz = chunk.fz[t];
      const double tix = chunk.tix[t], tiy = chunk.tiy[t], tiz = chunk.tiz[t];
      const double tjx = chunk.tjx[t], tjy = chunk.tjy[t], tjz = chunk.tjz[t];
      sink.at(0, i) += fx; sink.at(1, i) += fy; sink.at(2, i) += fz;
      sink.at(3, i) += tix; sink.at(4, i) += tiy; sink.at(5, i) += tiz;
      if (!kFar || j < hi) {
        sink.at(0, j) -= fx; sink.at(1, j) -= fy; sink.at(2, j) -= fz;
        sink.at(3, j) += tjx; sink.at(4, j) += tjy; sink.at(5, j) += tjz;
      } else {
        const std::size_t jj = j - hi;
        far.at(0, jj) -= fx; far.at(1, jj) -= fy; far.at(2, jj) -= fz;
        far.at(3, jj) += tjx; far.at(4, jj) += tjy; far.at(5, jj) += tjz;
      }
    }
    if (c0 + m < k1) finish_below(list.owner[c0 + m], false);
  }
  finish_below(hi, true);
}

}  // namespace

__attribute__((flatten)) void sweep(const BulkSweep& a) {
  const Sink<1> own{{a.own[0], a.own[1], a.own[2], a.own[3], a.own[4], a.own[5]}};
  if (a.far) {
    double* b = a.far;
    bulk_pairs<true>(a, own, Sink<6>{{b, b + 1, b + 2, b + 3, b + 4, b + 5}});
  } else {
    bulk_pairs<false>(a, own, Sink<6>{});
  }
}

__attribute__((flatten)) void finish_free(Particles& p, double dt, std::size_t lo,
                                          std::size_t hi) {
  integrate::finish_free_range(p, dt, lo, hi);
}

}  // namespace granlift::contact::GRANLIFT_KERNEL_NS

#pragma once
// One particle's kicks and drift (integrate/velocity_verlet.hpp), and the
// fused finish of a range of fully free particles: shared by the baseline
// passes (velocity_verlet.cpp) and each contact kernel, which builds the
// fused finish for its own instruction set (contact/kernels/pair_sweep.cpp;
// the sweep hands it each range it is done with). Internal linkage: every
// translation unit keeps its own copy, compiled for its own instruction set
// (one shared inline copy could be one built for a wider set). The same
// operations in the same order in each: the same bits.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "core/particles.hpp"

namespace granlift::integrate {
namespace {  // NOLINT(google-build-namespaces): per translation unit, see above

// The particle arrays the kicks touch, as raw restrict pointers: through the
// Particles vectors GCC 12 would not vectorise these loops.
struct State {
  const std::uint8_t* __restrict dof;
  const double* __restrict mass;
  const double* __restrict inertia;
  double* __restrict vx; double* __restrict vy; double* __restrict vz;
  double* __restrict wx; double* __restrict wy; double* __restrict wz;
  double* __restrict fx; double* __restrict fy; double* __restrict fz;
  double* __restrict tx; double* __restrict ty; double* __restrict tz;
  double* __restrict x; double* __restrict y; double* __restrict z;
};
inline State state(Particles& p) {
  return {p.dof.data(), p.mass.data(), p.inertia.data(), p.vx.data(), p.vy.data(),
          p.vz.data(),  p.wx.data(),   p.wy.data(),      p.wz.data(), p.fx.data(),
          p.fy.data(),  p.fz.data(),   p.tx.data(),      p.ty.data(), p.tz.data(),
          p.x.data(),   p.y.data(),    p.z.data()};
}

// One particle: `kicks` half kicks (1 or 2) of its free DOFs with the same
// force, then (if drift) x += dt v and F = T = 0. Selects instead of
// branches, so that the loops over it vectorise. Every path of the step
// goes through this one function: the fused and separate passes round
// alike. With fully_free the caller vouches that all six DOFs are free:
// the selects go, and with them most of the registers the vectorised loop
// spilled (the same expressions: the same rounding).
template <int kicks, bool drift, bool fully_free = false>
inline void advance_one(const State& s, std::size_t i, double half, double dt) {
  const unsigned d = fully_free ? unsigned{kDofAll} : s.dof[i];
  const double a = half / s.mass[i];
  const double b = half / s.inertia[i];
  double ux = s.vx[i], uy = s.vy[i], uz = s.vz[i];
  double ox = s.wx[i], oy = s.wy[i], oz = s.wz[i];
  for (int k = 0; k < kicks; ++k) {
    ux = (d & kDofTx) ? ux + a * s.fx[i] : ux;
    uy = (d & kDofTy) ? uy + a * s.fy[i] : uy;
    uz = (d & kDofTz) ? uz + a * s.fz[i] : uz;
    ox = (d & kDofRx) ? ox + b * s.tx[i] : ox;
    oy = (d & kDofRy) ? oy + b * s.ty[i] : oy;
    oz = (d & kDofRz) ? oz + b * s.tz[i] : oz;
  }
  s.vx[i] = ux; s.vy[i] = uy; s.vz[i] = uz;
  s.wx[i] = ox; s.wy[i] = oy; s.wz[i] = oz;
  if (drift) {
    s.x[i] += dt * ux; s.y[i] += dt * uy; s.z[i] += dt * uz;
    s.fx[i] = 0.0; s.fy[i] = 0.0; s.fz[i] = 0.0;
    s.tx[i] = 0.0; s.ty[i] = 0.0; s.tz[i] = 0.0;
  }
}

// True if the eight DOF bytes at d are all kDofAll.
inline bool all_free8(const std::uint8_t* d) {
  constexpr std::uint64_t kAllFree = 0x0101010101010101ull * kDofAll;
  std::uint64_t word;
  std::memcpy(&word, d, sizeof word);
  return word == kAllFree;
}

// integrate::finish_free (velocity_verlet.hpp).
inline void finish_free_range(Particles& p, double dt, std::size_t lo, std::size_t hi) {
  const State s = state(p);
  const double half = 0.5 * dt;
  // The final kick of this step and the first of the next use the same
  // force: two kicks, then the drift; the particles with a prescribed DOF
  // are left for finish_prescribed. The range goes in runs of free
  // particles, each a plain vector loop (one loop over all with a select
  // per particle compiles to masked loads and stores, spills and branches).
  std::size_t i = lo;
  while (i < hi) {
    while (i < hi && s.dof[i] != kDofAll) ++i;
    std::size_t j = i;
    while (j + 8 <= hi && all_free8(s.dof + j)) j += 8;
    while (j < hi && s.dof[j] == kDofAll) ++j;
#pragma omp simd
    for (std::size_t k = i; k < j; ++k) advance_one<2, true, true>(s, k, half, dt);
    i = j;
  }
}

}  // namespace
}  // namespace granlift::integrate

#pragma once
// The fast contact-force driver: loops over the Verlet list, calls the
// contact law for each pair, accumulates forces and torques. OpenMP threads
// sweep contiguous blocks of particles, each its own region first, then
// what is left of the others' (work stealing). Forces on particles beyond a
// block go to its private buffer, added in a fixed order, so a run is
// bitwise reproducible for a given thread count whichever thread sweeps
// which block.
#include <cstdint>
#include <functional>
#include <vector>

#include "contact/hertz_mindlin.hpp"
#include "contact/material.hpp"
#include "core/box.hpp"
#include "core/particles.hpp"
#include "neighbor/verlet_list.hpp"

namespace granlift::contact {

// The contact law's input for the pair (i, j) of a particle set: one place
// that turns SoA state into a PairState (minimum image included; hot loops
// pass the box's MinimumImage, hoisted). In two halves: the geometry (all
// a contact test needs) and the motion (read only for pairs that touch).
inline void fill_pair_geometry(const Particles& p, const MinimumImage& image, std::size_t i,
                               std::size_t j, PairState& s) {
  s.dx = image(p.x[i] - p.x[j], 0);
  s.dy = image(p.y[i] - p.y[j], 1);
  s.dz = image(p.z[i] - p.z[j], 2);
  s.ri = p.radius[i];
  s.rj = p.radius[j];
}
inline void fill_pair_motion(const Particles& p, std::size_t i, std::size_t j, PairState& s) {
  s.vx = p.vx[i] - p.vx[j];
  s.vy = p.vy[i] - p.vy[j];
  s.vz = p.vz[i] - p.vz[j];
  s.wix = p.wx[i]; s.wiy = p.wy[i]; s.wiz = p.wz[i];
  s.wjx = p.wx[j]; s.wjy = p.wy[j]; s.wjz = p.wz[j];
  s.inv_mass_sum = p.inv_mass_contact[i] + p.inv_mass_contact[j];
}
inline void fill_pair_state(const Particles& p, const MinimumImage& image, std::size_t i,
                            std::size_t j, PairState& s) {
  fill_pair_geometry(p, image, i, j, s);
  fill_pair_motion(p, i, j, s);
}
inline void fill_pair_state(const Particles& p, const Box& box, std::size_t i, std::size_t j,
                            PairState& s) {
  fill_pair_state(p, MinimumImage(box), i, j, s);
}
inline PairState pair_state(const Particles& p, const Box& box, std::size_t i, std::size_t j) {
  PairState s;
  fill_pair_state(p, box, i, j, s);
  return s;
}

// One contact on an intruder, for surface-stress maps and diagnostics.
struct IntruderContact {
  std::uint32_t intruder_tag, partner_tag;
  double nx, ny, nz;  // unit normal from the partner to the intruder centre (en)
  double fx, fy, fz;  // force on the intruder from this contact, N
  double fn;          // normal force magnitude (signed), N
  double overlap;     // m
  double ft_spring;   // tangential spring force magnitude after the Coulomb limit, N
};

// Called with particle ranges [lo, hi) whose contact sums are complete
// (each particle once per compute; ranges of different threads concurrently).
using RangeFn = std::function<void(std::uint32_t lo, std::uint32_t hi)>;

class ContactForces {
 public:
  // Adds contact forces and torques to p.f*, p.t*. Intruder contacts are
  // appended to `contacts` if it is not null. If `finish` is given, every
  // particle is handed to it once its sums are complete, while the sweep
  // goes on: it may change that particle's state (kick, drift) but no
  // other's. If `tail` is given, once every sum is complete it is called
  // once (on one thread) and then `tail_range` with each thread's own
  // particle ranges: the end of a step (post_force, then the prescribed
  // bodies' finish) without another parallel region, each particle on the
  // thread whose caches hold it.
  void compute(Particles& p, const Box& box, neighbor::VerletList& list,
               const MaterialTable& materials, double dt,
               std::vector<IntruderContact>* contacts = nullptr,
               const RangeFn* finish = nullptr, const std::function<void()>* tail = nullptr,
               const RangeFn* tail_range = nullptr);

  // The thread that swept each block in the last multi-threaded compute
  // (diagnostics and tests: each thread sweeps its own region, then takes
  // what is left of the others').
  const std::vector<int>& swept_by() const { return swept_by_; }

 private:
  // Per block (kBlocksPerThread per thread, in regions: see block_start):
  std::vector<std::uint32_t> split_;           // block q owns particles [split_[q], split_[q+1])
  std::vector<std::uint32_t> reach_;           // it finishes [reach_[q], split_[q+1]) itself
  std::vector<std::size_t> band_;              // particles beyond its range that its pairs reach
  std::vector<std::vector<double>> buffers_;  // 6 per particle of its band (f, t)
  std::vector<int> swept_by_;                  // the thread that claimed it
  std::vector<std::uint8_t> claimed_;          // taken this sweep (atomic_ref)
};

// The plain O(N^2) reference: every pair, by tag, with its own history map.
// Slow, obvious and trusted; the fast path is tested against it.
class ReferenceForces {
 public:
  void compute(Particles& p, const Box& box, const MaterialTable& materials, double dt);
  std::size_t contacts() const;

 private:
  struct Key {
    std::uint32_t a, b;
    bool operator<(const Key& o) const { return a != o.a ? a < o.a : b < o.b; }
  };
  std::vector<std::pair<Key, std::array<double, 3>>> history_;  // sorted by key
};

}  // namespace granlift::contact

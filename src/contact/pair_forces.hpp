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
#include "contact/pair_state.hpp"
#include "contact/pair_sweep.hpp"
#include "core/box.hpp"
#include "core/particles.hpp"
#include "neighbor/verlet_list.hpp"

namespace granlift::contact {

// One contact on an intruder, for surface-stress maps and diagnostics.
struct IntruderContact {
  std::uint32_t intruder_tag, partner_tag;
  double nx, ny, nz;  // unit normal from the partner to the intruder centre (en)
  double fx, fy, fz;  // force on the intruder from this contact, N
  double fn;          // normal force magnitude (signed), N
  double overlap;     // m
  double ft_spring;   // tangential spring force magnitude after the Coulomb limit, N
};

class ContactForces {
 public:
  // The bulk sweep runs `kernel` (contact/pair_sweep.hpp): by default the
  // widest one this CPU supports, or GRANLIFT_KERNEL's.
  ContactForces() : kernel_(&select_kernel()) {}
  explicit ContactForces(const PairKernel& kernel) : kernel_(&kernel) {}
  const PairKernel& kernel() const { return *kernel_; }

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
  const PairKernel* kernel_;
  // Per block (kBlocksPerThread per thread, in regions: see block_start):
  std::vector<std::uint32_t> split_;           // block q owns particles [split_[q], split_[q+1])
  std::vector<std::uint32_t> reach_;           // it finishes [reach_[q], split_[q+1]) itself
  std::vector<std::size_t> band_;              // particles beyond its range that its pairs reach
  std::vector<std::vector<double>> buffers_;  // 6 per particle of its band (f, t)
  std::vector<int> swept_by_;                  // the thread that claimed it
  std::vector<std::uint8_t> claimed_;          // taken this sweep (atomic_ref)
};

}  // namespace granlift::contact

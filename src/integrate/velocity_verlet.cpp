#include "integrate/velocity_verlet.hpp"

#include "core/threads.hpp"
#include "integrate/advance.hpp"

namespace granlift::integrate {

namespace {
template <int kicks, bool drift>
void advance_all(Particles& p, double dt) {
  const std::size_t n = p.size();
  const State s = state(p);
  const double half = 0.5 * dt;
#pragma omp parallel for simd schedule(static) num_threads(threads_for(n))
  for (std::size_t i = 0; i < n; ++i) advance_one<kicks, drift>(s, i, half, dt);
}
}  // namespace

void initial_integrate(Particles& p, double dt) { advance_all<1, true>(p, dt); }

void final_integrate(Particles& p, double dt) { advance_all<1, false>(p, dt); }

void finish_free(Particles& p, double dt, std::size_t lo, std::size_t hi) {
  finish_free_range(p, dt, lo, hi);
}

void finish_prescribed(Particles& p, double dt, std::size_t lo, std::size_t hi) {
  const State s = state(p);
  const double half = 0.5 * dt;
  // The prescribed particles are few (walls, intruders) and come in runs:
  // the DOF bytes are scanned eight at a time and runs of free ones
  // skipped (a test per particle is mispredicted where walls and bed
  // particles mix in a cell layer).
  std::size_t i = lo;
  for (; i + 8 <= hi; i += 8) {
    if (all_free8(s.dof + i)) continue;
    for (std::size_t k = i; k < i + 8; ++k)
      if (s.dof[k] != kDofAll) advance_one<2, true>(s, k, half, dt);
  }
  for (; i < hi; ++i)
    if (s.dof[i] != kDofAll) advance_one<2, true>(s, i, half, dt);
}

}  // namespace granlift::integrate

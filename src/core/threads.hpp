#pragma once
// How many OpenMP threads a loop over n particles should use. Small systems
// run on one thread: fork/join and barriers would cost more than the work.
#include <omp.h>

#include <cstddef>

namespace granlift {

inline constexpr std::size_t kMinParticlesPerThread = 1024;

inline int threads_for(std::size_t n) {
  const int max = omp_get_max_threads();
  const int useful = static_cast<int>(n / kMinParticlesPerThread);
  return useful < 1 ? 1 : (useful < max ? useful : max);
}

}  // namespace granlift

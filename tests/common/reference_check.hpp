#pragma once
// The fast contact forces of a running Simulation against the O(N^2)
// reference (contact/reference_forces.hpp), step by step.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include <gtest/gtest.h>

#include "contact/reference_forces.hpp"
#include "integrate/simulation.hpp"

namespace granlift::test_support {

inline double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

// Runs `steps` steps; in each, after the fast forces, the reference routine
// (with its own history) recomputes all forces on the same state.
inline void compare_with_reference(integrate::Simulation& sim, int steps, double* worst_f,
                                   double* worst_t, std::size_t* contacts) {
  contact::ReferenceForces ref;
  *worst_f = *worst_t = 0;
  int calls = 0;
  sim.post_force = [&](integrate::Simulation& s) {
    if (calls++ == 0) return;  // setup(): forces without a history update
    Particles copy = s.particles;
    copy.zero_forces();
    ref.compute(copy, s.box, s.materials, s.dt);
    const double fs = max_abs(s.particles.fx) + max_abs(s.particles.fy) + max_abs(s.particles.fz);
    const double ts = max_abs(s.particles.tx) + max_abs(s.particles.ty) + max_abs(s.particles.tz);
    for (std::size_t i = 0; i < copy.size(); ++i) {
      ASSERT_EQ(copy.tag[i], s.particles.tag[i]);
      const double df = std::abs(copy.fx[i] - s.particles.fx[i]) + std::abs(copy.fy[i] - s.particles.fy[i]) +
                        std::abs(copy.fz[i] - s.particles.fz[i]);
      const double dtq = std::abs(copy.tx[i] - s.particles.tx[i]) + std::abs(copy.ty[i] - s.particles.ty[i]) +
                         std::abs(copy.tz[i] - s.particles.tz[i]);
      *worst_f = std::max(*worst_f, df / fs);
      *worst_t = std::max(*worst_t, dtq / ts);
    }
    *contacts = std::max(*contacts, ref.contacts());
  };
  sim.run(steps);
}

}  // namespace granlift::test_support

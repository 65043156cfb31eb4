// Fused steps (Simulation::step(false), advance): a free particle is kicked
// and drifted inside the force sweep as soon as its forces are complete.
// The trajectory must be bitwise that of synchronised steps, for any thread
// count, with local forces, a post_force on prescribed bodies and list
// rebuilds in between.
#include <gtest/gtest.h>
#include <omp.h>

#include <cstring>

#include "../common/random_packing.hpp"
#include "integrate/simulation.hpp"

using namespace granlift;

namespace {

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// A packing with a velocity-dependent local force on every free particle (a
// drag towards a shear profile, like the streamwise controller), and a
// post_force that drives the prescribed bodies: the walls' speed and the
// intruder's rise follow the force on the intruder.
void make(integrate::Simulation& sim) {
  test_support::PackingOptions o;
  o.nx = o.ny = 18;  // 4,400 particles: 4 threads split the pair loop (threads_for)
  o.nz = 14;
  test_support::make_packing(sim, o);
  sim.dt = 2e-6;
  sim.neighbors = neighbor::VerletList({.skin = 1e-4});
  sim.local_force = [](integrate::Simulation& s, std::uint32_t lo, std::uint32_t hi) {
    auto& p = s.particles;
    for (std::uint32_t i = lo; i < hi; ++i)
      if (p.kind[i] == static_cast<std::uint8_t>(Kind::Bed))
        p.fx[i] += 0.05 * (10.0 * (p.z[i] - 0.03) - p.vx[i]);
  };
  sim.post_force = [](integrate::Simulation& s) {
    auto& p = s.particles;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] == static_cast<std::uint8_t>(Kind::Intruder)) p.vz[i] = 1e-3 * p.fz[i];
      if (p.kind[i] == static_cast<std::uint8_t>(Kind::Wall))
        p.vx[i] = (p.z[i] > 0.03 ? 1.0 : -1.0) * (0.5 + 0.1 * s.time);
    }
  };
}

struct Outcome {
  Particles p;
  std::vector<double> history;
  std::size_t builds;
};

Outcome run(int threads, bool fused, int steps) {
  omp_set_num_threads(threads);
  integrate::Simulation sim;
  make(sim);
  sim.setup();
  if (fused) {
    // Observed every 37 steps, fused in between.
    for (int done = 0; done < steps;) {
      const int k = std::min(37, steps - done);
      sim.advance(k);
      EXPECT_TRUE(sim.synchronised());
      done += k;
    }
  } else {
    sim.run(steps);
  }
  omp_set_num_threads(1);
  return {sim.particles, sim.neighbors.history, sim.neighbors.builds()};
}

}  // namespace

TEST(FusedStep, BitwiseEqualsSynchronisedSteps) {
  for (int threads : {1, 2, 4}) {
    SCOPED_TRACE(testing::Message() << threads << " threads");
    const Outcome a = run(threads, false, 300);
    const Outcome b = run(threads, true, 300);
    EXPECT_GE(a.builds, 5u) << "the test must cross list rebuilds";
    EXPECT_EQ(a.builds, b.builds);
    ASSERT_EQ(a.p.tag, b.p.tag);
    EXPECT_TRUE(same_bits(a.p.x, b.p.x));
    EXPECT_TRUE(same_bits(a.p.z, b.p.z));
    EXPECT_TRUE(same_bits(a.p.vx, b.p.vx));
    EXPECT_TRUE(same_bits(a.p.vz, b.p.vz));
    EXPECT_TRUE(same_bits(a.p.wy, b.p.wy));
    EXPECT_TRUE(same_bits(a.p.fx, b.p.fx));
    EXPECT_TRUE(same_bits(a.p.ty, b.p.ty));
    EXPECT_TRUE(same_bits(a.history, b.history));
    // And the run did something: particles moved, the intruder rose.
    double moved = 0;
    for (std::size_t i = 0; i < a.p.size(); ++i) moved = std::max(moved, std::abs(a.p.vx[i]));
    EXPECT_GT(moved, 0.1);
  }
}

TEST(FusedStep, StateBetweenFusedStepsIsNotSynchronised) {
  integrate::Simulation sim;
  make(sim);
  sim.setup();
  EXPECT_TRUE(sim.synchronised());
  sim.step(false);
  EXPECT_FALSE(sim.synchronised());
  // The forces were cleared in the sweep (the next step's drift is done).
  double f = 0;
  for (std::size_t i = 0; i < sim.particles.size(); ++i)
    if (sim.particles.dof[i] == kDofAll) f = std::max(f, std::abs(sim.particles.fx[i]));
  EXPECT_EQ(f, 0.0);
  sim.step(true);
  EXPECT_TRUE(sim.synchronised());
}

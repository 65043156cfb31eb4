// The fast path (Verlet list + threads) against the O(N^2) reference, and
// the engine's conservation laws, periodicity and determinism.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <random>
#include <thread>

#include "../common/random_packing.hpp"
#include "../common/reference_check.hpp"
#include "contact/pair_forces.hpp"
#include "contact/reference_forces.hpp"
#include "core/threads.hpp"
#include "integrate/simulation.hpp"

using namespace granlift;

using test_support::compare_with_reference;
using test_support::max_abs;

TEST(FastPath, EqualsReferenceOnDensePackingAcrossRebuilds) {
  for (int threads : {1, 2})
  for (bool two_materials : {true, false}) {
    SCOPED_TRACE(testing::Message() << threads << " threads, two materials " << two_materials);
    omp_set_num_threads(threads);
    integrate::Simulation sim;
    test_support::PackingOptions o;  // 14 x 14 x 12 lattice: ~2,300 spheres
    o.two_materials = two_materials;
    test_support::make_packing(sim, o);
    ASSERT_GE(sim.particles.size(), 2000u);
    sim.dt = 2e-6;
    sim.neighbors = neighbor::VerletList({.skin = 1e-4});
    double wf, wt;
    std::size_t contacts = 0;
    compare_with_reference(sim, 200, &wf, &wt, &contacts);
    EXPECT_GE(sim.neighbors.builds(), 8u) << "the test must cross many list rebuilds";
    EXPECT_GT(contacts, 500u);
    EXPECT_GT(sim.neighbors.tracked_pair_count(), 10u);
    EXPECT_LT(wf, 1e-12) << threads;
    EXPECT_LT(wt, 1e-12) << threads;
  }
  omp_set_num_threads(1);
}

TEST(FastPath, FourThreadsEqualReference) {
  // Four blocks of >= 1,024 particles: forces across three block borders.
  omp_set_num_threads(4);
  integrate::Simulation sim;
  test_support::PackingOptions o;
  o.nx = o.ny = 16; o.nz = 17;
  o.two_materials = false;
  test_support::make_packing(sim, o);
  ASSERT_GE(sim.particles.size(), 4096u);
  ASSERT_EQ(threads_for(sim.particles.size()), 4);
  sim.dt = 2e-6;
  sim.neighbors = neighbor::VerletList({.skin = 2e-5});  // a thin skin: rebuilds within the test
  double wf, wt;
  std::size_t contacts = 0;
  compare_with_reference(sim, 60, &wf, &wt, &contacts);
  omp_set_num_threads(1);
  EXPECT_GE(sim.neighbors.builds(), 2u);
  EXPECT_GT(contacts, 1000u);
  EXPECT_LT(wf, 1e-12);
  EXPECT_LT(wt, 1e-12);
}

TEST(FastPath, SumsDoNotDependOnWhichThreadSweepsWhichBlock) {
  // Each thread sweeps its own region of the sweep's blocks, then takes
  // what is left of the other's. Stall one thread in its first block and
  // the other must sweep the rest, and the
  // forces, torques and histories must be bitwise those of any other
  // assignment (the sums' order is fixed by the blocks alone).
  omp_set_num_threads(2);
  integrate::Simulation sim;
  test_support::PackingOptions o;
  o.two_materials = false;
  test_support::make_packing(sim, o);
  ASSERT_EQ(threads_for(sim.particles.size()), 2);
  sim.dt = 2e-6;
  sim.neighbors = neighbor::VerletList({.skin = 1e-4});
  sim.run(20);  // some tangential history
  struct Result {
    Particles p;
    std::vector<double> history;
    std::vector<int> swept_by;
  };
  const auto sweep = [&](int stalled) {
    Result r{sim.particles, {}, {}};
    r.p.zero_forces();
    neighbor::VerletList list = sim.neighbors;
    contact::ContactForces cf;
    std::atomic<bool> slept{false};
    const contact::RangeFn finish = [&](std::uint32_t, std::uint32_t) {
      if (omp_get_thread_num() == stalled && !slept.exchange(true))
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    };
    cf.compute(r.p, sim.box, list, sim.materials, sim.dt, nullptr, &finish);
    r.history = list.history;
    r.swept_by = cf.swept_by();
    return r;
  };
  const Result a = sweep(0), b = sweep(1), c = sweep(-1);
  const auto swept = [](const Result& r, int t) {
    return std::count(r.swept_by.begin(), r.swept_by.end(), t);
  };
  const auto blocks = static_cast<std::ptrdiff_t>(a.swept_by.size());
  ASSERT_GE(blocks, 4);
  // (all of them if the stalled thread started late: the other takes its
  // region too)
  EXPECT_GE(swept(a, 1), blocks - 1) << "thread 0 stalled in its first block";
  EXPECT_GE(swept(b, 0), blocks - 1) << "thread 1 stalled in its first block";
  for (const Result* r : {&b, &c}) {
    for (auto f : {&Particles::fx, &Particles::fy, &Particles::fz, &Particles::tx,
                   &Particles::ty, &Particles::tz})
      EXPECT_EQ(0, std::memcmp((a.p.*f).data(), (r->p.*f).data(), a.p.size() * sizeof(double)));
    ASSERT_EQ(a.history.size(), r->history.size());
    EXPECT_EQ(0, std::memcmp(a.history.data(), r->history.data(), a.history.size() * sizeof(double)));
  }
  EXPECT_GT(max_abs(a.p.fx), 0.0);
  omp_set_num_threads(1);
}

TEST(FastPath, EqualsReferenceUnderShearWithAffineRebuildCriterion) {
  // Affine-corrected displacements must not let a contact be missed.
  for (bool two_materials : {true, false}) {
  SCOPED_TRACE(testing::Message() << "two materials " << two_materials);
  integrate::Simulation sim;
  test_support::PackingOptions o;
  o.two_materials = two_materials;
  o.nx = o.ny = 10; o.nz = 14;
  o.speed = 0.05;
  o.wall_speed = 1.0;
  test_support::make_packing(sim, o);
  const double H = sim.box.hi[2];
  const double gamma = 2.0 * o.wall_speed / H;
  for (std::size_t i = 0; i < sim.particles.size(); ++i) {
    const double u = gamma * (sim.particles.z[i] - 0.5 * H);
    if (sim.particles.kind[i] == static_cast<std::uint8_t>(Kind::Bed)) sim.particles.vx[i] += u;
    if (sim.particles.kind[i] == static_cast<std::uint8_t>(Kind::Wall)) sim.particles.vx[i] = u;
  }
  sim.dt = 2e-6;
  sim.neighbors = neighbor::VerletList({.skin = 1e-4, .affine_shear_rate = gamma});
  double wf, wt;
  std::size_t contacts = 0;
  compare_with_reference(sim, 300, &wf, &wt, &contacts);
  EXPECT_GE(sim.neighbors.builds(), 3u);
  EXPECT_LT(wf, 1e-12);
  EXPECT_LT(wt, 1e-12);
  }
}

TEST(Periodic, ContactAcrossBoundaryEqualsInteriorContact) {
  for (int axis : {0, 1}) {
    std::array<double, 6> forces[2];
    for (int across : {0, 1}) {
      integrate::Simulation sim;
      const auto m = sim.materials.add({5e7, 0.4, 0.8, 0.5});
      sim.box.lo = {0, 0, 0};
      sim.box.hi = {0.05, 0.05, 0.05};
      sim.box.periodic = {true, true, false};
      Vec3 a{0.025, 0.025, 0.025}, b = a;
      const double sep = 0.0049;
      if (across) {
        (axis == 0 ? a.x : a.y) = 0.001;
        (axis == 0 ? b.x : b.y) = 0.001 - sep + 0.05;
      } else {
        (axis == 0 ? b.x : b.y) -= sep;
      }
      b.z += 0.0003;
      sim.particles.add(Kind::Bed, m, 0.0025, 2500, a, {-0.05, 0.02, 0.01}, {3, -2, 1});
      sim.particles.add(Kind::Bed, m, 0.0025, 2500, b, {0.04, -0.01, 0.0}, {0, 5, 2});
      sim.neighbors = neighbor::VerletList({.skin = 2e-4, .spatial_sort = false});
      sim.dt = 1e-6;
      sim.run(20);
      const auto& p = sim.particles;
      forces[across] = {p.fx[0], p.fy[0], p.fz[0], p.tx[0], p.ty[0], p.tz[0]};
      EXPECT_NE(p.fx[0], 0.0);
    }
    for (int k = 0; k < 6; ++k)
      EXPECT_NEAR(forces[0][k], forces[1][k], 1e-9 * (std::abs(forces[0][k]) + 1e-12)) << axis << k;
  }
}

TEST(Conservation, ElasticFrictionlessGasConservesEnergy) {
  integrate::Simulation sim;
  const auto m = sim.materials.add({5e7, 0.4, 1.0, 0.0});
  sim.box.lo = {0, 0, 0};
  sim.box.hi = {0.04, 0.04, 0.04};
  sim.box.periodic = {true, true, true};
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k)
        sim.particles.add(Kind::Bed, m, 0.0025 * (1 + 0.1 * u(rng)), 2500,
                          {0.01 * i + 0.005, 0.01 * j + 0.005, 0.01 * k + 0.005},
                          {u(rng), u(rng), u(rng)}, {50 * u(rng), 50 * u(rng), 50 * u(rng)});
  sim.dt = 1e-7;
  const auto& pc = sim.materials.pair(m, m);
  auto energy = [&]() {
    double e = sim.particles.kinetic_energy();
    // Hertz elastic energy (8/15) Y* sqrt(R*) delta^{5/2} of each contact.
    const auto& p = sim.particles;
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::size_t j = i + 1; j < p.size(); ++j) {
        const double dx = sim.box.minimum_image(p.x[i] - p.x[j], 0);
        const double dy = sim.box.minimum_image(p.y[i] - p.y[j], 1);
        const double dz = sim.box.minimum_image(p.z[i] - p.z[j], 2);
        const double d = p.radius[i] + p.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz);
        if (d > 0) {
          const double reff = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
          e += 8.0 / 15.0 * pc.youngs_eff * std::sqrt(reff) * std::pow(d, 2.5);
        }
      }
    return e;
  };
  sim.setup();
  const double e0 = energy();
  // Count contacts as they start (sampled every 20 steps, shorter than a
  // contact), to be sure the test crosses many collisions.
  std::size_t starts = 0;
  std::vector<char> touching;
  for (int s = 0; s < 200000; ++s) {
    sim.step();
    if (s % 20 == 0) {
      const auto& p = sim.particles;
      std::vector<char> now(p.size() * p.size(), 0);
      for (std::size_t i = 0; i < p.size(); ++i)
        for (std::uint32_t k = sim.neighbors.first[i]; k < sim.neighbors.first[i + 1]; ++k) {
          const std::size_t j = sim.neighbors.partner[k];
          const double dx = sim.box.minimum_image(p.x[i] - p.x[j], 0);
          const double dy = sim.box.minimum_image(p.y[i] - p.y[j], 1);
          const double dz = sim.box.minimum_image(p.z[i] - p.z[j], 2);
          const std::size_t a = std::min<std::size_t>(p.tag[i], p.tag[j]) * p.size() +
                                std::max<std::size_t>(p.tag[i], p.tag[j]);
          now[a] = dx * dx + dy * dy + dz * dz < std::pow(p.radius[i] + p.radius[j], 2);
          if (now[a] && (touching.empty() || !touching[a])) ++starts;
        }
      touching.swap(now);
    }
  }
  const double e1 = energy();
  EXPECT_GT(starts, 50u);
  EXPECT_LT(std::abs(e1 - e0) / e0, 1e-6);
}

TEST(Conservation, MomentumConservedInPeriodicBox) {
  integrate::Simulation sim;
  test_support::PackingOptions o;
  o.nx = o.ny = 8; o.nz = 8;
  o.intruder = false;
  o.walls = false;
  test_support::make_packing(sim, o);
  sim.box.periodic = {true, true, true};
  sim.dt = 2e-6;
  auto momentum = [&]() {
    Vec3 P;
    for (std::size_t i = 0; i < sim.particles.size(); ++i)
      P += sim.particles.velocity(i) * sim.particles.mass[i];
    return P;
  };
  const Vec3 p0 = momentum();
  double scale = 0;
  for (std::size_t i = 0; i < sim.particles.size(); ++i)
    scale += sim.particles.mass[i] * norm(sim.particles.velocity(i));
  sim.run(2000);
  const Vec3 p1 = momentum();
  EXPECT_LT(norm(p1 - p0) / scale, 1e-13);
}

TEST(Conservation, AngularMomentumConservedInFreeCluster) {
  // Angular momentum (orbital + spin) needs no periodic images: a free
  // cluster of frictional, inelastic spheres in an unbounded box.
  integrate::Simulation sim;
  test_support::PackingOptions o;
  o.nx = o.ny = o.nz = 6;
  o.intruder = false;
  o.walls = false;
  test_support::make_packing(sim, o);
  sim.box.periodic = {false, false, false};
  sim.dt = 2e-6;
  auto L = [&]() {
    Vec3 l;
    const auto& p = sim.particles;
    for (std::size_t i = 0; i < p.size(); ++i)
      l += cross(p.position(i), p.velocity(i) * p.mass[i]) + p.angular_velocity(i) * p.inertia[i];
    return l;
  };
  sim.setup();
  const Vec3 l0 = L();
  double scale = 0;
  for (std::size_t i = 0; i < sim.particles.size(); ++i)
    scale += norm(cross(sim.particles.position(i), sim.particles.velocity(i) * sim.particles.mass[i])) +
             norm(sim.particles.angular_velocity(i)) * sim.particles.inertia[i];
  sim.run(3000);
  // Velocity Verlet conserves L up to O(dt^2) per contact: compare with the
  // size of the exchanged angular momentum.
  EXPECT_LT(norm(L() - l0) / scale, 1e-6);
}

TEST(Determinism, SameInputSameBits) {
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    std::vector<double> runs[2];
    for (int r = 0; r < 2; ++r) {
      integrate::Simulation sim;
      test_support::PackingOptions o;
      o.nx = o.ny = 10; o.nz = 10;
      test_support::make_packing(sim, o);
      sim.dt = 2e-6;
      sim.neighbors = neighbor::VerletList({.skin = 1e-4});
      sim.run(400);
      const auto& p = sim.particles;
      runs[r] = p.x;
      runs[r].insert(runs[r].end(), p.vz.begin(), p.vz.end());
      runs[r].insert(runs[r].end(), p.wy.begin(), p.wy.end());
    }
    ASSERT_EQ(runs[0].size(), runs[1].size());
    EXPECT_EQ(0, std::memcmp(runs[0].data(), runs[1].data(), runs[0].size() * sizeof(double)))
        << threads << " threads";
  }
  omp_set_num_threads(1);
}

// Each contact-sweep kernel this CPU runs (contact/pair_sweep.hpp) against
// the O(N^2) reference, and the choice of kernel.
#include <gtest/gtest.h>
#include <omp.h>

#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "../common/random_packing.hpp"
#include "../common/reference_check.hpp"
#include "contact/pair_forces.hpp"
#include "contact/pair_sweep.hpp"
#include "integrate/simulation.hpp"

using namespace granlift;

TEST(Kernels, EverySupportedKernelEqualsReference) {
  const auto kernels = contact::supported_kernels();
  ASSERT_FALSE(kernels.empty());
  for (const auto& k : kernels)
    for (int threads : {1, 2}) {
      SCOPED_TRACE(testing::Message() << k.name << " (" << k.instruction_set << "), " << threads
                                      << " threads");
      omp_set_num_threads(threads);
      integrate::Simulation sim;
      sim.contact_forces = contact::ContactForces(k);
      test_support::PackingOptions o;  // ~2,300 spheres, one material: the vectorised law
      o.two_materials = false;
      test_support::make_packing(sim, o);
      sim.dt = 2e-6;
      sim.neighbors = neighbor::VerletList({.skin = 2e-5});  // a thin skin: rebuilds within the test
      double wf, wt;
      std::size_t contacts = 0;
      test_support::compare_with_reference(sim, 60, &wf, &wt, &contacts);
      EXPECT_EQ(std::string(sim.contact_forces.kernel().name), k.name);
      EXPECT_GE(sim.neighbors.builds(), 2u);
      EXPECT_GT(contacts, 500u);
      EXPECT_LT(wf, 1e-12);
      EXPECT_LT(wt, 1e-12);
    }
  omp_set_num_threads(1);
}

TEST(Kernels, WidestSupportedIsTheDefaultAndNamed) {
  unsetenv("GRANLIFT_KERNEL");
  const auto kernels = contact::supported_kernels();
  EXPECT_EQ(contact::kernel_name(), kernels.back().name);
  EXPECT_EQ(std::string(contact::ContactForces().kernel().name), kernels.back().name);
  EXPECT_EQ(std::string(contact::compiled_kernels().front().name), "generic");
}

TEST(Kernels, EnvironmentChoosesAndBadNamesAreRefused) {
  const auto kernels = contact::supported_kernels();
  setenv("GRANLIFT_KERNEL", kernels.front().name, 1);
  EXPECT_EQ(contact::kernel_name(), kernels.front().name);
  setenv("GRANLIFT_KERNEL", "sse9", 1);
  try {
    contact::ContactForces f;
    ADD_FAILURE() << "GRANLIFT_KERNEL=sse9 was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("GRANLIFT_KERNEL"), std::string::npos) << what;
    EXPECT_NE(what.find("'sse9'"), std::string::npos) << what;
    EXPECT_NE(what.find("generic"), std::string::npos) << what;
  }
  unsetenv("GRANLIFT_KERNEL");
  for (const auto& k : contact::compiled_kernels()) {
    bool runs = false;
    for (const auto& s : kernels) runs |= std::string(s.name) == k.name;
    if (runs) EXPECT_EQ(std::string(contact::kernel_named(k.name).name), k.name);
    else EXPECT_THROW(contact::kernel_named(k.name), std::invalid_argument) << k.name;
  }
}

// Every kernel does the same per-pair arithmetic, lane by lane, in the same
// order: no fused multiply-adds (-ffp-contract=off in the portable build),
// and division and square root correctly rounded at any width. So the
// generic, AVX2 and AVX-512 kernels give the same bits (a run can resume on
// another kind of node). A native build has one kernel only.
TEST(Kernels, EveryKernelGivesTheSameBits) {
  const auto kernels = contact::supported_kernels();
  if (kernels.size() < 2) GTEST_SKIP() << "this build or CPU has one kernel";
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    std::vector<std::vector<double>> runs;
    for (const auto& k : kernels) {
      integrate::Simulation sim;
      sim.contact_forces = contact::ContactForces(k);
      test_support::PackingOptions o;
      o.nx = o.ny = 10; o.nz = 10;
      o.two_materials = false;
      test_support::make_packing(sim, o);
      sim.dt = 2e-6;
      sim.neighbors = neighbor::VerletList({.skin = 1e-4});
      sim.run(300);
      const auto& p = sim.particles;
      std::vector<double> state;
      for (const auto* v : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz})
        state.insert(state.end(), v->begin(), v->end());
      state.insert(state.end(), sim.neighbors.history.begin(), sim.neighbors.history.end());
      runs.push_back(std::move(state));
    }
    for (std::size_t r = 1; r < runs.size(); ++r) {
      ASSERT_EQ(runs[0].size(), runs[r].size());
      EXPECT_EQ(0, std::memcmp(runs[0].data(), runs[r].data(), runs[0].size() * sizeof(double)))
          << kernels[r].name << " vs " << kernels[0].name << ", " << threads << " threads";
    }
  }
  omp_set_num_threads(1);
}

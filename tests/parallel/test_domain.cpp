// The decomposed engine against the single-process one: a sheared dense
// packing (moving walls, an intruder, periodic x and y) over 1,000 steps
// with several cell searches, particles migrating between subdomains and
// crossing the periodic faces. Positions, velocities, spins, forces,
// torques and contact histories equal the single process to round-off, and
// a given rank count repeats its own bits; on z slabs and on grids cut
// across the periodic x and y faces. Run with 1-4 ranks (ctest).
#include <gtest/gtest.h>
#include <mpi.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <numbers>
#include <utility>

#include "../common/random_packing.hpp"
#include "integrate/simulation.hpp"
#include "parallel/domain.hpp"

using namespace granlift;
using HistoryMap = std::map<std::pair<std::uint32_t, std::uint32_t>, std::array<double, 3>>;

namespace {

constexpr int kSteps = 1000, kEvery = 100;

int world_rank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}
int world_size() {
  int n = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}

void make_sheared_packing(integrate::Simulation& sim) {
  test_support::PackingOptions o;  // 14 x 14 x 12: ~2,300 spheres, walls at +-0.5 m/s
  o.two_materials = true;
  test_support::make_packing(sim, o);
  // The lattice shifted by half a spacing in x, so that whole rows sit at
  // the periodic face and the walls carry them across it; a convection
  // roll (v_z up in one half of x, down in the other) carries bed
  // particles across the subdomain faces in z.
  auto& p = sim.particles;
  const double L = sim.box.length(0), a = o.spacing * o.d;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.x[i] += 0.49 * a;
    if (p.kind[i] == static_cast<std::uint8_t>(Kind::Bed))
      p.vz[i] += 0.5 * std::sin(2.0 * std::numbers::pi * p.x[i] / L);
  }
  sim.dt = 2e-6;
  const double height = sim.box.hi[2] - sim.box.lo[2];
  // Two levels, as the shear cell: selections between cell searches.
  sim.neighbors = neighbor::VerletList({.skin = 2e-4,
                                        .affine_shear_rate = 2 * o.wall_speed / height,
                                        .affine_offset_velocity = -o.wall_speed,
                                        .contact_skin = 5e-5});
}

// Particles in tag order.
Particles by_tag(const Particles& p) {
  std::vector<std::uint32_t> order(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) order[i] = static_cast<std::uint32_t>(i);
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return p.tag[a] < p.tag[b]; });
  Particles q = p;
  q.permute(order);
  return q;
}

HistoryMap history_map(const std::vector<neighbor::VerletList::HistoryEntry>& h) {
  HistoryMap m;
  for (auto e : h) {
    if (e.tag_i > e.tag_j) {
      std::swap(e.tag_i, e.tag_j);
      for (double& c : e.xi) c = -c;
    }
    m[{e.tag_i, e.tag_j}] = {e.xi[0], e.xi[1], e.xi[2]};
  }
  return m;
}

struct Snapshot {
  Particles p;  // tag order
  HistoryMap history;
};

// Largest |a - b| over a field, relative to the largest |b|; periodic
// `period` > 0: by the nearest image (one run may have wrapped a particle
// into the box at a list build the other has not had yet).
double rel_diff(const std::vector<double>& a, const std::vector<double>& b, double period = 0) {
  double d = 0, s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    d = std::max(d, std::abs(Box::minimum_image(a[i] - b[i], period, period > 0)));
    s = std::max(s, std::abs(b[i]));
  }
  return s > 0 ? d / s : d;
}

struct DecomposedRun {
  std::vector<Snapshot> snaps;  // rank 0: every kEvery steps
  std::size_t distributes = 0, migrated = 0, selections = 0;
};

DecomposedRun run_decomposed(const std::array<int, 3>& grid) {
  integrate::Simulation sim;
  make_sheared_packing(sim);
  parallel::Domain domain(MPI_COMM_WORLD, grid);
  sim.decomposition = &domain;
  DecomposedRun out;
  sim.setup();
  for (int s = 1; s <= kSteps; ++s) {
    sim.step();
    if (s % kEvery == 0) {
      Snapshot snap{domain.gather_particles(sim.particles), history_map(domain.gather_history(sim))};
      if (world_rank() == 0) out.snaps.push_back(std::move(snap));
    }
  }
  double counts[3] = {static_cast<double>(domain.traffic().migrated), 0.0,
                      static_cast<double>(sim.neighbors.selections())};
  domain.sum(counts, 3);
  out.migrated = static_cast<std::size_t>(counts[0]);
  out.selections = static_cast<std::size_t>(counts[2]);
  out.distributes = domain.traffic().distributes;
  return out;
}

struct Reference {
  Box box;
  std::vector<Snapshot> snaps;
  std::size_t builds = 0, periodic_crossings = 0;
};

Reference run_single() {
  integrate::Simulation sim;
  make_sheared_packing(sim);
  Reference out;
  out.box = sim.box;
  sim.setup();
  Particles last = by_tag(sim.particles);
  const double L = sim.box.length(0);
  for (int s = 1; s <= kSteps; ++s) {
    sim.step();
    if (s % kEvery == 0) {
      Particles now = by_tag(sim.particles);
      for (std::size_t i = 0; i < now.size(); ++i)
        out.periodic_crossings += std::abs(now.x[i] - last.x[i]) > 0.5 * L;
      last = now;
      out.snaps.push_back({std::move(now), history_map(sim.neighbors.export_history())});
    }
  }
  out.builds = sim.neighbors.builds();
  return out;
}

const Reference& reference() {
  static const Reference r = run_single();
  return r;
}

}  // namespace

// The comparison of a decomposed run on `grid` with the single process.
static void expect_equal_to_single_process(const std::array<int, 3>& grid) {
  const int n = world_size();
  const DecomposedRun run = run_decomposed(grid);
  EXPECT_GE(run.distributes, 4u) << "several cell searches (migrations) within the test";
  if (world_rank() != 0) return;
  const Reference& ref = reference();
  EXPECT_GE(ref.builds, 4u);
  EXPECT_GT(ref.periodic_crossings, 0u) << "particles must cross the periodic x faces";
  if (n > 1) {
    EXPECT_GT(run.migrated, 0u) << "particles must cross subdomain faces";
  }
  ASSERT_EQ(run.snaps.size(), ref.snaps.size());
  double worst_x = 0, worst_v = 0, worst_w = 0, worst_f = 0, worst_t = 0, worst_h = 0;
  for (std::size_t k = 0; k < ref.snaps.size(); ++k) {
    const Particles& a = run.snaps[k].p;
    const Particles& b = ref.snaps[k].p;
    ASSERT_EQ(a.size(), b.size());
    ASSERT_EQ(a.tag, b.tag);
    worst_x = std::max({worst_x, rel_diff(a.x, b.x, ref.box.length(0)),
                        rel_diff(a.y, b.y, ref.box.length(1)), rel_diff(a.z, b.z)});
    for (auto f : {&Particles::vx, &Particles::vy, &Particles::vz})
      worst_v = std::max(worst_v, rel_diff(a.*f, b.*f));
    for (auto f : {&Particles::wx, &Particles::wy, &Particles::wz})
      worst_w = std::max(worst_w, rel_diff(a.*f, b.*f));
    for (auto f : {&Particles::fx, &Particles::fy, &Particles::fz})
      worst_f = std::max(worst_f, rel_diff(a.*f, b.*f));
    for (auto f : {&Particles::tx, &Particles::ty, &Particles::tz})
      worst_t = std::max(worst_t, rel_diff(a.*f, b.*f));
    const HistoryMap& ha = run.snaps[k].history;
    const HistoryMap& hb = ref.snaps[k].history;
    EXPECT_GT(hb.size(), 1000u);
    double hs = 0, hd = 0;
    for (const auto& [key, xi] : hb) {
      const auto it = ha.find(key);
      for (int c = 0; c < 3; ++c) {
        hs = std::max(hs, std::abs(xi[c]));
        hd = std::max(hd, std::abs((it == ha.end() ? 0.0 : it->second[c]) - xi[c]));
      }
    }
    for (const auto& [key, xi] : ha)
      if (!hb.count(key)) hd = std::max({hd, std::abs(xi[0]), std::abs(xi[1]), std::abs(xi[2])});
    worst_h = std::max(worst_h, hd / hs);
  }
  testing::Test::RecordProperty("ranks", n);
  std::printf("[ ranks %d, grid %dx%dx%d ] max relative difference: x %.3g v %.3g w %.3g f %.3g t %.3g history %.3g "
              "(%zu migrations, %zu cell searches, %zu selections on all ranks)\n",
              n, grid[0], grid[1], grid[2], worst_x, worst_v, worst_w, worst_f, worst_t, worst_h, run.migrated, run.distributes,
              run.selections);
  constexpr double kTol = 1e-9;
  EXPECT_LT(worst_x, kTol);
  EXPECT_LT(worst_v, kTol);
  EXPECT_LT(worst_w, kTol);
  EXPECT_LT(worst_f, kTol);
  EXPECT_LT(worst_t, kTol);
  EXPECT_LT(worst_h, kTol);
}

TEST(Domain, EqualsSingleProcessToRoundOff) {
  expect_equal_to_single_process(parallel::rank_grid(world_size()));
}

TEST(Domain, ThreeDimensionalGridEqualsSingleProcessToRoundOff) {
  // Cuts across the periodic x and y faces too (ghosts through the
  // periodic images): 2 ranks 2x1x1, 3 ranks 1x3x1, 4 ranks 2x1x2.
  const int n = world_size();
  const std::array<int, 3> grid = n == 2   ? std::array<int, 3>{2, 1, 1}
                                  : n == 3 ? std::array<int, 3>{1, 3, 1}
                                  : n == 4 ? std::array<int, 3>{2, 1, 2}
                                           : parallel::rank_grid(n);
  expect_equal_to_single_process(grid);
}

TEST(Domain, RepeatsItsOwnBits) {
  const auto grid = parallel::rank_grid(world_size());
  const DecomposedRun a = run_decomposed(grid), b = run_decomposed(grid);
  if (world_rank() != 0) return;
  ASSERT_EQ(a.snaps.size(), b.snaps.size());
  const Particles& pa = a.snaps.back().p;
  const Particles& pb = b.snaps.back().p;
  for (auto f : {&Particles::x, &Particles::y, &Particles::z, &Particles::vx, &Particles::vy,
                 &Particles::vz, &Particles::wx, &Particles::wy, &Particles::wz, &Particles::fx,
                 &Particles::fy, &Particles::fz, &Particles::tx, &Particles::ty, &Particles::tz}) {
    ASSERT_EQ((pa.*f).size(), (pb.*f).size());
    EXPECT_EQ(std::memcmp((pa.*f).data(), (pb.*f).data(), (pa.*f).size() * sizeof(double)), 0);
  }
  EXPECT_EQ(a.snaps.back().history, b.snaps.back().history);
}

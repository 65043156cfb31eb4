// Micro-benchmark of the engine on the dense sheared cell: particle-steps
// per second at 1 and 2 threads, for the paper's R = 1 (~6,000 spheres) and
// R = 3 (~160,000 spheres) cells. A benchmark, never a timed test.
//   ./build/bench/bench_engine --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>
#include <omp.h>

#include <map>
#include <memory>

#include "cell/shear_cell.hpp"

using namespace granlift;

namespace {

// One warmed-up cell per size, shared by the benchmarks of that size.
cell::ShearCell& warmed_cell(double R) {
  static std::map<double, std::unique_ptr<cell::ShearCell>> cells;
  auto& c = cells[R];
  if (!c) {
    io::CaseSpec spec;
    spec.intruder.size_ratio = R;
    spec.flow.slip_velocity = 0.1 * R / 3.0;
    spec.run.pressure_time = 0.01;
    spec.run.settle_time = 20 * spec.run.time_step;
    spec.run.measure_time = 100.0;
    c = std::make_unique<cell::ShearCell>(spec);
    c->sim().setup();
    for (int k = 0; k < 1040; ++k) c->step();  // dense, sheared, walls fixed
  }
  return *c;
}

void BM_ShearCellStep(benchmark::State& state) {
  const double R = static_cast<double>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  omp_set_num_threads(threads);
  auto& c = warmed_cell(R);
  for (auto _ : state) c.step();
  const double n = static_cast<double>(c.sim().particles.size());
  state.counters["particles"] = n;
  state.counters["threads"] = threads;
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(n * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK(BM_ShearCellStep)
    ->ArgsProduct({{1, 3}, {1, 2}})
    ->ArgNames({"R", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);

BENCHMARK_MAIN();

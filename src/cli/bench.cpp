// `granlift bench`: the speed of one steady shearing state, and the same
// state written for LIGGGHTS 3.8 (data file + input script with the same
// particles, contact model, material, time step, controller and neighbour
// settings, io/lammps_export.hpp), so that bench/run.sh can time both codes
// side by side.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <fmt/format.h>

#include "cell/export_state.hpp"
#include "cell/shear_cell.hpp"
#include "cli/commands.hpp"
#include "contact/touching.hpp"

namespace granlift::cli {

namespace {

// The same state for LIGGGHTS (io/lammps_export.hpp): `repeats` runs of
// `steps` steps after a `run 0`, as bench/run.sh times them.
void write_liggghts(const cell::ShearCell& cell, const std::string& dir, long steps, int repeats,
                    double skin) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  const auto state = cell::lammps_state(cell, skin);
  std::string runs;
  for (int r = 0; r < repeats; ++r) runs += "run " + std::to_string(steps) + "\n";
  io::write_lammps_data((fs::path(dir) / "data.lmp").string(), state);
  io::write_liggghts_input((fs::path(dir) / "in.shear").string(), state, "data.lmp", runs);
  // LAMMPS (pair_style granular) on the same state: bench/run.sh times both.
  io::write_lammps_input((fs::path(dir) / "in.lammps").string(), state, "data.lmp", runs);
}

}  // namespace

void add_bench_command(CLI::App& app, CommandContext& ctx) {
  struct Opts {
    std::string case_path, liggghts_dir, from;
    double liggghts_skin = 0.0;  // m; 0: 0.1 d
    std::vector<std::string> sets;
    long warmup = 2000, steps = 2000;
    int repeats = 3;
    std::vector<int> threads;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = app.add_subcommand(
      "bench", "Time the steady sheared cell of a case (one JSON line per thread count: rate, list, and step_phases_us, where a step goes); optionally write the same state for LIGGGHTS");
  cmd->add_option("CASE", o->case_path, "case file (TOML)")->required();
  cmd->add_option("--set", o->sets, "override a case key: section.key=value (repeatable)");
  cmd->add_option("--warmup", o->warmup, "pressure-controlled steps before timing")->check(CLI::Range(1L, 1000000000L));
  cmd->add_option("--steps", o->steps, "timed steps per repeat (fused steps, as a run takes between samples; synchronised at the end of each repeat)")->check(CLI::Range(1L, 1000000000L));
  cmd->add_option("--repeats", o->repeats, "timed repeats (median reported)")->check(CLI::Range(1, 1000));
  cmd->add_option("--threads", o->threads,
                  "thread counts to time one after the other after a single warm-up (default: "
                  "OMP_NUM_THREADS / all cores); one JSON line each")
      ->delimiter(',')
      ->check(CLI::Range(1, 1024));
  cmd->add_option("--from", o->from,
                  "start from the state in RUNDIR/checkpoint.bin (a `granlift run` of this very "
                  "case, e.g. RUNDIR/case.resolved.toml) instead of building the cell and warming "
                  "up: a fully developed shearing state; --warmup is then ignored");
  cmd->add_option("--liggghts-dir", o->liggghts_dir,
                  "write data.lmp and in.shear for LIGGGHTS (same state, same settings) here");
  cmd->add_option("--liggghts-skin", o->liggghts_skin,
                  "LIGGGHTS' neighbour skin in m (default 0.1 d, the usual DEM choice and "
                  "LIGGGHTS' faster one here; granlift's own is 0.1 d for its cell search and 0.012 d for its contact list, see docs/performance.md)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->callback([o, &ctx]() {
    io::CaseSpec c;
    try {
      c = io::load_case(o->case_path, o->sets);
      if (!o->from.empty()) {
        // The checkpoint belongs to the case as it was run: its phases stay
        // (stepping on past its end is fine: the gap stays fixed).
        if (!std::filesystem::exists(std::filesystem::path(o->from) / "checkpoint.bin"))
          throw io::CaseError("--from: no checkpoint.bin in '" + o->from +
                              "' (give the --out directory of a `granlift run` of this case)");
      } else {
        // Phase 1 for the warm-up, walls settle at once, then fixed volume.
        c.run.pressure_time = o->warmup * c.run.time_step;
        c.run.settle_time = 20 * c.run.time_step;
        c.run.measure_time =
            (o->steps * o->repeats * std::max<std::size_t>(1, o->threads.size()) + 40) * c.run.time_step;
        c.run.sample_interval = std::min(c.run.sample_interval, c.run.measure_time);  // not sampled here
        io::validate_case(c);
      }
    } catch (const io::CaseError& e) {
      std::cerr << "granlift bench: " << e.what() << "\n";
      ctx.exit_code = 2;
      return;
    }
    cell::ShearCell cell(c);
    auto& sim = cell.sim();
    if (o->from.empty()) {
      sim.setup();
      cell.advance(o->warmup + 40);
    } else {
      std::vector<measure::Sample> samples;
      try {
        cell.read_checkpoint((std::filesystem::path(o->from) / "checkpoint.bin").string(), samples,
                            nullptr, /*allow_other_threads=*/true);  // timing, not results
      } catch (const std::exception& e) {
        std::cerr << "granlift bench: --from " << o->from << ": " << e.what() << "\n";
        ctx.exit_code = 2;
        return;
      }
      std::cerr << fmt::format("granlift bench: from {} at t = {:.4f} s (phase {})\n", o->from,
                               sim.time, cell.phase());
    }
    const double liggghts_skin = o->liggghts_skin > 0 ? o->liggghts_skin : 0.1 * cell.scales().d;
    if (!o->liggghts_dir.empty())
      write_liggghts(cell, o->liggghts_dir, o->steps, o->repeats, liggghts_skin);
    const double start_time = sim.time;
    std::vector<int> counts = o->threads;
    if (counts.empty()) counts.push_back(omp_get_max_threads());
    for (int threads : counts) {
      omp_set_num_threads(threads);
      std::vector<double> rates, cpu_rates;
      const std::size_t builds0 = sim.neighbors.builds();
      const std::size_t selections0 = sim.neighbors.selections();
      // Where the steps of each repeat went (the median repeat's is reported).
      std::vector<integrate::Simulation::PhaseTimes> phase_times;
      sim.time_phases = true;
      for (int r = 0; r < o->repeats; ++r) {
        sim.phase_times = {};
        const auto t0 = std::chrono::steady_clock::now();
        const std::clock_t c0 = std::clock();
        cell.advance(o->steps);
        phase_times.push_back(sim.phase_times);
        const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        // Process CPU time (all threads): robust to other jobs on the machine.
        const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
        rates.push_back(static_cast<double>(o->steps) * sim.particles.size() / el);
        cpu_rates.push_back(static_cast<double>(o->steps) * sim.particles.size() / cpu);
      }
      sim.time_phases = false;
      // Listed bulk pairs that touch now: the share of the list the contact
      // law does real work for (the rest are within the skin only).
      const std::size_t touching = contact::touching_pairs(sim.particles, sim.box, sim.neighbors);
      std::vector<double> sorted = rates;
      std::sort(sorted.begin(), sorted.end());
      // Mean microseconds per step in each part of it, in the median repeat
      // (the first repeat on two threads is often twice as slow as the others).
      const auto median_repeat = static_cast<std::size_t>(
          std::find(rates.begin(), rates.end(), sorted[sorted.size() / 2]) - rates.begin());
      const auto& pt = phase_times[median_repeat];
      const auto us = [&](double s) { return pt.steps ? 1e6 * s / pt.steps : 0.0; };
      const nlohmann::json phases = {{"integrate", us(pt.integrate)},
                                     {"rebuild_check", us(pt.rebuild_check)},
                                     {"neighbor_build", us(pt.build)},
                                     {"forces", us(pt.forces)},
                                     {"finish", us(pt.finish)}};
      nlohmann::json j = {{"code", "granlift"},
                          {"version", GRANLIFT_VERSION},
                          {"particles", sim.particles.size()},
                          {"steps", o->steps},
                          {"start", o->from.empty() ? "warm-up" : "checkpoint " + o->from},
                          {"start_time", start_time},
                          {"repeats", o->repeats},
                          {"threads", threads},
                          {"kernel", sim.contact_forces.kernel().name},
                          {"particle_steps_per_second", sorted[sorted.size() / 2]},
                          {"wall_seconds_median", o->steps * sim.particles.size() / sorted[sorted.size() / 2]},
                          {"rates", rates},
                          {"particle_steps_per_cpu_second", [&] {
                             auto v = cpu_rates;
                             std::sort(v.begin(), v.end());
                             return v[v.size() / 2];
                           }()},
                          {"neighbor_builds", sim.neighbors.builds() - builds0},
                          {"contact_list_selections", sim.neighbors.selections() - selections0},
                          {"candidate_pairs", sim.neighbors.candidate_pair_count()},
                          {"pairs", sim.neighbors.pair_count()},
                          {"pairs_touching", touching},
                          {"skin", sim.neighbors.settings().skin},
                          {"liggghts_skin", liggghts_skin},
                          {"time_step", sim.dt},
                          {"step_phases_us", phases}};
      std::cout << j.dump() << std::endl;
    }
    ctx.exit_code = 0;
  });
}

}  // namespace granlift::cli

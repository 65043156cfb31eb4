// `granlift info CASE`: what a user wants to know before committing hours.
// The run-time estimate times a stretch of the cell once its bed is
// compacted and sheared (the state a run spends its time in): the fresh
// lattice has no contacts and steps several times faster.
#include <omp.h>

#include <chrono>
#include <iostream>

#include <fmt/format.h>

#include "cell/shear_cell.hpp"
#include "contact/touching.hpp"
#include "study/cost.hpp"
#include "cli/inputs.hpp"
#include "cli/commands.hpp"
#include "io/case_plausibility.hpp"

namespace granlift::cli {

void add_info_command(CLI::App& app, CommandContext& ctx) {
  struct Opts {
    std::string case_path;
    std::vector<std::string> sets;
    int timing_steps = 1000;
    int warmup_steps = 20000;
    double compacted_contacts = 3.0;  // a sheared frictional bed holds 3-3.5 (quick start: 3.5 at t = 0.2 s)
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = app.add_subcommand("info", "Particle counts, scales, memory and run-time estimate of a case");
  cmd->add_option("CASE", o->case_path, "case file (TOML)")->required();
  cmd->add_option("--set", o->sets, "override a case key: section.key=value (repeatable)");
  cmd->add_option("--timing-steps", o->timing_steps,
                  "steps to time for the run-time estimate (0 = no timing)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--warmup-steps", o->warmup_steps,
                  "at most this many untimed steps of phase 1 first, until the bed is compacted")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--compacted-contacts", o->compacted_contacts,
                  "the bed counts as compacted at this many touching contacts per particle")
      ->check(CLI::Range(0.0, 12.0))
      ->capture_default_str();
  cmd->callback([o, &ctx]() {
    const auto loaded = load_case_or_report("info", o->case_path, o->sets, ctx);
    if (!loaded) return;
    const io::CaseSpec& c = *loaded;
    cell::ShearCell cell(c);
    const auto& s = cell.scales();
    const auto& n = cell.counts();
    auto& sim = cell.sim();
    sim.setup();
    const double steps = static_cast<double>(cell.total_steps());
    const double mem = io::cell_memory_bytes(n.total, static_cast<double>(sim.neighbors.pair_count()),
                                             static_cast<double>(sim.neighbors.candidate_pair_count()),
                                             omp_get_max_threads());
    std::cout << fmt::format("case {}\n", o->case_path);
    std::cout << fmt::format("  particles          {} total: {} bed, {} wall, 1 intruder\n", n.total,
                             n.bed, n.wall);
    std::cout << fmt::format("  d, d_i             {:.4g} m, {:.4g} m (R = {:.3g})\n", s.d, s.d_i,
                             c.intruder.size_ratio);
    std::cout << fmt::format("  domain             {:.4g} x {:.4g} x {:.4g} m (l_x, l_y, l_z)\n",
                             s.length, s.width, s.height);
    std::cout << fmt::format("  inertial number I  {:.4g}\n", s.inertial_number);
    std::cout << fmt::format("  mu(I), eta         {:.4g}, {:.4g} Pa s\n", s.mu_I, s.viscosity);
    std::cout << fmt::format("  controller K_s     {:.4g} kg/s (K~_s = {:.3g})\n", s.controller_gain,
                             c.controller.gain);
    std::cout << fmt::format("  slip u_s, u*_s     {:.4g} m/s, {:.4g}\n", c.flow.slip_velocity,
                             c.flow.slip_velocity / s.slip_scale);
    std::cout << fmt::format("  Rayleigh time      {:.4g} s; time step {:.3g} s = {:.3f} t_R\n",
                             s.rayleigh_time, c.run.time_step, c.run.time_step / s.rayleigh_time);
    std::cout << fmt::format("  steps              {:.0f} ({:.3g} s simulated)\n", steps, cell.total_time());
    std::cout << fmt::format("  memory             ~{:.0f} MB\n", mem / 1e6);
    if (o->timing_steps > 0) {
      // Warm up (untimed) in phase 1, walls at P0 and shearing, until the
      // bed is compacted (touching contacts per particle), then time a
      // stretch stepped as a run steps (fused between samples).
      const auto contacts = [&] {
        return 2.0 * static_cast<double>(contact::touching_pairs(sim.particles, sim.box, sim.neighbors)) /
               static_cast<double>(n.total);
      };
      const std::uint64_t chunk = 250;
      std::uint64_t warm = 0;
      double z = contacts();
      while (z < o->compacted_contacts && warm < static_cast<std::uint64_t>(o->warmup_steps)) {
        cell.advance(chunk);
        warm += chunk;
        z = contacts();
      }
      const double t_from = sim.time;
      const int phase_from = cell.phase();
      const auto every = std::max<std::uint64_t>(1, std::llround(c.run.sample_interval / sim.dt));
      const auto t0 = std::chrono::steady_clock::now();
      for (int k = 1; k <= o->timing_steps; ++k) {
        const bool sample = sim.step_count % every == every - 1 || k == o->timing_steps;
        cell.step(sample);
        if (sample) (void)cell.sample();
      }
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double rate = o->timing_steps * n.total / el;
      const double z_end = contacts();
      std::cout << fmt::format(
          "  timed              {} steps, t = {:.4f} to {:.4f} s (phase {}: walls {}, shearing), "
          "after {} untimed warm-up steps; {:.2f} -> {:.2f} touching contacts per particle ({})\n",
          o->timing_steps, t_from, sim.time, phase_from, phase_from == 1 ? "at P0" : "fixed", warm,
          z, z_end,
          z >= o->compacted_contacts ? "compacted"
                                     : fmt::format("not yet compacted after --warmup-steps {}: the "
                                                   "estimate is likely low", o->warmup_steps));
      std::cout << fmt::format("  speed              {:.3g} particle-steps/s on {} threads ({} "
                               "neighbour cell searches, {} contact-list selections)\n",
                               rate, omp_get_max_threads(), sim.neighbors.builds(),
                               sim.neighbors.selections());
      std::cout << fmt::format("  estimated run time {} ({:.0f} steps x {} particles at that speed)\n",
                               study::format_duration(steps * n.total / rate), steps, n.total);
    }
    ctx.exit_code = 0;
  });
}

}  // namespace granlift::cli

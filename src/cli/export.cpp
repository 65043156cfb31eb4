// `granlift export RUNDIR [--at TIME] --format lammps-data|liggghts --out DIR`:
// a run's state from its checkpoint (optionally stepped on to TIME, along
// the run's own trajectory) as a LAMMPS read_data file with an input script
// for LAMMPS (`pair_style granular`) or LIGGGHTS 3.8, the same state and
// model `granlift bench` writes (io/lammps_export.hpp), for a second
// opinion from another code.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "cell/export_state.hpp"
#include "cell/shear_cell.hpp"
#include "cli/commands.hpp"

namespace granlift::cli {

namespace {

namespace fs = std::filesystem;

struct ExportOptions {
  std::string dir, out, format;
  double at = 0;
  bool has_at = false;
  long steps = 1000;
  double skin = 0;  // m; 0: 0.1 d
};

int run_export(const ExportOptions& o) {
  const fs::path dir(o.dir);
  const fs::path ckpt = dir / "checkpoint.bin", case_file = dir / "case.resolved.toml";
  for (const auto& f : {ckpt, case_file})
    if (!fs::is_regular_file(f)) {
      std::cerr << "granlift export: error: RUNDIR " << o.dir << ": no " << f.filename().string()
                << " (give the --out directory of a `granlift run` that wrote a checkpoint; "
                   "output.checkpoint_interval > 0)\n";
      return 2;
    }
  io::CaseSpec c;
  try {
    c = io::load_case(case_file.string(), {});
  } catch (const io::CaseError& e) {
    std::cerr << "granlift export: error: " << case_file.string() << ": " << e.what() << "\n";
    return 2;
  }
  if (c.intruder.motion != io::IntruderMotion::Fixed ||
      c.intruder.rotation != io::IntruderRotation::None) {
    std::cerr << "granlift export: error: the run's intruder is not fixed and non-rotating "
                 "(intruder.motion and intruder.rotation in " << case_file.string()
              << "); the exported scripts hold it frozen, so only intruder.motion = \"fixed\" "
                 "with intruder.rotation = \"none\" is exported\n";
    return 2;
  }
  cell::ShearCell cell(c);
  auto& sim = cell.sim();
  std::vector<measure::Sample> samples;
  try {
    cell.read_checkpoint(ckpt.string(), samples);
  } catch (const std::exception& e) {
    std::cerr << "granlift export: error: " << ckpt.string() << ": " << e.what() << "\n";
    return 2;
  }
  if (o.has_at) {
    const double from = sim.time;
    if (!(o.at >= from - 0.5 * sim.dt)) {
      std::cerr << fmt::format("granlift export: error: --at {:g}: the checkpoint holds t = {:.6g} s; "
                               "a state can be exported at that time or later (the run's "
                               "trajectory is stepped on from it), not before\n",
                               o.at, from);
      return 2;
    }
    const auto steps = static_cast<std::uint64_t>(std::llround((o.at - from) / sim.dt));
    std::cerr << fmt::format("granlift export: stepping {} steps from the checkpoint's t = {:.6g} s "
                             "to t = {:.6g} s\n",
                             steps, from, from + steps * sim.dt);
    cell.advance(steps);
  }
  if (cell.phase() == 1)
    std::cerr << fmt::format("granlift export: warning: t = {:.6g} s is in phase 1 (walls under "
                             "pressure); the scripts hold the gap fixed at its value now\n",
                             sim.time);
  const double skin = o.skin > 0 ? o.skin : 0.1 * cell.scales().d;
  const auto state = cell::lammps_state(cell, skin);
  fs::create_directories(o.out);
  const std::string runs = fmt::format("run {}\n", o.steps);
  io::write_lammps_data((fs::path(o.out) / "data.lmp").string(), state);
  const std::string script = o.format == "liggghts" ? "in.liggghts" : "in.lammps";
  if (o.format == "liggghts")
    io::write_liggghts_input((fs::path(o.out) / script).string(), state, "data.lmp", runs);
  else
    io::write_lammps_input((fs::path(o.out) / script).string(), state, "data.lmp", runs);
  std::cout << fmt::format("granlift export: t = {:.6g} s (phase {}), {} particles: {}/data.lmp, "
                           "{}/{} (run it there: {} -in {})\n",
                           sim.time, cell.phase(), sim.particles.size(), o.out, o.out, script,
                           o.format == "liggghts" ? "liggghts" : "lmp", script);
  return 0;
}

}  // namespace

void add_export_command(CLI::App& app, CommandContext& ctx) {
  auto o = std::make_shared<ExportOptions>();
  auto* cmd = app.add_subcommand(
      "export",
      "Write a run's state (from its checkpoint) for LAMMPS or LIGGGHTS: a read_data file and "
      "an input script with the same contact law, walls and controller");
  cmd->add_option("RUNDIR", o->dir, "run directory (the --out of granlift run)")->required();
  auto* at = cmd->add_option("--at", o->at,
                             "simulated time (s) of the state: the checkpoint's, or later (stepped "
                             "on from it); default the checkpoint's")
                 ->check(CLI::NonNegativeNumber);
  cmd->add_option("--format", o->format,
                  "lammps-data: data.lmp + in.lammps (LAMMPS, pair_style granular); liggghts: "
                  "data.lmp + in.liggghts (LIGGGHTS 3.8, pair_style gran)")
      ->required()
      ->check(CLI::IsMember({"lammps-data", "liggghts"}));
  cmd->add_option("--out", o->out, "output folder")->required();
  cmd->add_option("--steps", o->steps, "steps the script runs")->check(CLI::Range(0L, 1000000000L))
      ->capture_default_str();
  cmd->add_option("--skin", o->skin, "neighbour skin in m (default 0.1 d)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->callback([o, at, &ctx]() {
    o->has_at = at->count() > 0;
    ctx.exit_code = run_export(*o);
  });
}

}  // namespace granlift::cli

// `granlift plot RUNDIR`: the lab-notebook figure of one run (PNG/PDF):
// forces, wall pressure against P0, packing fraction, wall gap, intruder
// z and omega_y over time with the phases shaded, the measure-phase mean
// with its running correlated standard error and n_eff, and a one-line
// verdict on steadiness. Drawn by granlift_figures.run_figure, which takes every
// statistic from `granlift stats` (this executable) and the summary; works
// on finished, unfinished (no summary.json yet) and resumed runs.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "cli/python_script.hpp"
#include "io/provenance.hpp"
#include "study/process.hpp"

namespace granlift::cli {

namespace {

namespace fs = std::filesystem;

struct PlotOptions {
  std::string dir;
  std::string out;
  std::string formats = "png,pdf";
};

int run_plot(const PlotOptions& o) {
  const fs::path dir(o.dir);
  if (!fs::is_directory(dir)) {
    std::cerr << "granlift plot: error: RUNDIR " << o.dir << " is not a directory\n";
    return 2;
  }
  if (!fs::is_regular_file(dir / "timeseries.csv")) {
    std::cerr << "granlift plot: error: " << (dir / "timeseries.csv").string()
              << " does not exist (give the --out directory of a `granlift run`; a run writes it "
                 "at its first checkpoint)\n";
    return 2;
  }
  const auto self = study::self_executable();
  if (self.empty()) {
    std::cerr << "granlift plot: error: cannot find this granlift executable (needed for its "
                 "statistics)\n";
    return 1;
  }
  std::vector<std::string> args = {o.dir, "--format", o.formats, "--granlift", self.string(),
                                    "--provenance",
                                    io::provenance_json(io::collect_provenance()).dump()};
  if (!o.out.empty()) args.insert(args.end(), {"--out", o.out});
  return run_python_module("plot", "granlift_figures.run_figure", args);
}

}  // namespace

void add_plot_command(CLI::App& app, CommandContext& ctx) {
  auto o = std::make_shared<PlotOptions>();
  auto* cmd = app.add_subcommand(
      "plot",
      "Draw one run (PNG/PDF): lift, drag, wall pressure with P0, packing fraction, wall gap, "
      "intruder z and omega over time, phases shaded, the measure mean with its running "
      "correlated SE and n_eff, and a verdict on steadiness");
  cmd->add_option("RUNDIR", o->dir, "run directory (the --out of granlift run)")->required();
  cmd->add_option("--out", o->out, "folder for run.png / run.pdf (default RUNDIR)");
  cmd->add_option("--format", o->formats, "comma-separated formats: png, pdf, svg")
      ->check(figure_format_check())
      ->capture_default_str();
  cmd->footer(
      "Python: $GRANLIFT_PYTHON or /usr/bin/python3 (needs python3-matplotlib, python3-numpy).\n"
      "Script: $GRANLIFT_PYTHON_DIR or the source tree's python/. See docs/figures.md.");
  cmd->callback([o, &ctx]() { ctx.exit_code = run_plot(*o); });
}

}  // namespace granlift::cli

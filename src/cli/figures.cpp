// `granlift figures DIR`: the paper's figures (PNG/PDF) from a study
// directory, drawn by the python package granlift_figures (numpy + matplotlib).
// This command finds the package and a python3 that has matplotlib, passes
// its own executable (for `granlift theory` curves) and returns the script's
// exit status: 0 written/skipped, 1 a figure failed, 2 bad input.
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "cli/python_script.hpp"
#include "study/process.hpp"

namespace granlift::cli {
namespace {

namespace fs = std::filesystem;

struct FiguresOptions {
  std::string dir;
  std::string out;
  std::string formats = "png,pdf";
  std::string only;
};

int run_figures(const FiguresOptions& o) {
  const fs::path dir(o.dir);
  if (!fs::is_directory(dir)) {
    std::cerr << "granlift figures: error: DIR " << o.dir << " is not a directory\n";
    return 2;
  }
  if (!fs::is_regular_file(dir / "results.csv")) {
    std::cerr << "granlift figures: error: no results table: " << (dir / "results.csv").string()
              << " does not exist (run the study first, or give the study directory)\n";
    return 2;
  }
  std::vector<std::string> args = {o.dir, "--format", o.formats};
  if (!o.out.empty()) args.insert(args.end(), {"--out", o.out});
  if (!o.only.empty()) args.insert(args.end(), {"--only", o.only});
  if (const auto self = study::self_executable(); !self.empty()) {
    args.insert(args.end(), {"--granlift", self.string()});
  }
  return run_python_module("figures", "granlift_figures", args);
}

}  // namespace

void add_figures_command(CLI::App& app, CommandContext& ctx) {
  auto o = std::make_shared<FiguresOptions>();
  auto* cmd = app.add_subcommand(
      "figures",
      "Draw the paper's figures (PNG/PDF) from a study directory's results.csv, time series "
      "and fluid results; prints which figures it wrote and which it skipped, and why");
  cmd->add_option("DIR", o->dir, "study directory holding results.csv")->required();
  cmd->add_option("--out", o->out, "folder for the figure files (default DIR/figures)");
  cmd->add_option("--format", o->formats, "comma-separated formats: png, pdf, svg")
      ->check(figure_format_check())
      ->capture_default_str();
  cmd->add_option("--only", o->only,
                  "comma-separated figure names (fig2..fig7, fig9, fig10, fig11a, fig11b, fig11c, fig12a, fig12bg, fig13, fig14, fig15, figA1)");
  cmd->footer(
      "Python: $GRANLIFT_PYTHON or /usr/bin/python3 (needs python3-matplotlib, python3-numpy).\n"
      "Script: $GRANLIFT_PYTHON_DIR or the source tree's python/. See docs/figures.md.");
  cmd->callback([o, &ctx]() { ctx.exit_code = run_figures(*o); });
}

}  // namespace granlift::cli

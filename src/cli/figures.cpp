// `granlift figures DIR`: the paper's figures (PNG/PDF) from a study
// directory, drawn by the python package granlift_figures (numpy +
// matplotlib). This command finds the package (installed beside the binary,
// or in the source tree) and a python3 that has matplotlib, runs
// `python3 -m granlift_figures` with its own executable (for `granlift
// theory` curves) and returns its exit status: 0 written/skipped, 1 a figure
// failed, 2 bad input.
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "study/process.hpp"

#ifndef GRANLIFT_SOURCE_DIR
#define GRANLIFT_SOURCE_DIR "."
#endif
// The python package folder relative to the install prefix (CMake's
// GRANLIFT_INSTALL_PYTHONDIR): an installed binary PREFIX/bin/granlift finds
// PREFIX/GRANLIFT_INSTALL_PYTHONDIR/granlift_figures.
#ifndef GRANLIFT_INSTALL_PYTHONDIR
#define GRANLIFT_INSTALL_PYTHONDIR "lib/python3/dist-packages"
#endif

namespace granlift::cli {
namespace {

namespace fs = std::filesystem;

struct FiguresOptions {
  std::string dir;
  std::string out;
  std::string formats = "png,pdf";
  std::string only;
};

constexpr const char* kFormats[] = {"png", "pdf", "svg"};

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto b = item.find_first_not_of(" \t");
    const auto e = item.find_last_not_of(" \t");
    if (b != std::string::npos) out.push_back(item.substr(b, e - b + 1));
  }
  return out;
}

CLI::Validator format_list_check() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        const auto items = split_list(s);
        if (items.empty()) return "empty list: give one or more of png, pdf, svg";
        for (const auto& f : items) {
          bool ok = false;
          for (const char* k : kFormats) ok = ok || f == k;
          if (!ok) return "'" + f + "' is not a figure format: use png, pdf or svg (comma-separated)";
        }
        return {};
      },
      "LIST of png,pdf,svg");
}

// A python3 that imports matplotlib and numpy: $GRANLIFT_PYTHON if set,
// else /usr/bin/python3 (Debian's, with python3-matplotlib), else python3
// on PATH (which may be a pyenv shim without matplotlib).
std::string find_python(std::string& tried) {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("GRANLIFT_PYTHON"); env && *env) {
    candidates.push_back(env);
  } else {
    candidates = {"/usr/bin/python3", "python3"};
  }
  for (const auto& py : candidates) {
    tried += (tried.empty() ? "" : ", ") + py;
    study::ProcessSpec check;
    check.argv = {py, "-c", "import matplotlib, numpy"};
    check.discard_output = true;
    try {
      if (study::run_process(check).succeeded()) return py;
    } catch (const study::ProcessError&) {
      // Not installed there: try the next.
    }
  }
  return {};
}

// The folder holding granlift_figures/: $GRANLIFT_PYTHON_DIR if set, else
// the install prefix's python folder when this binary is installed there,
// else the source tree's python/.
fs::path python_dir() {
  if (const char* env = std::getenv("GRANLIFT_PYTHON_DIR"); env && *env) return fs::path(env);
  if (const auto self = study::self_executable(); !self.empty()) {
    const fs::path installed = self.parent_path().parent_path() / GRANLIFT_INSTALL_PYTHONDIR;
    std::error_code ec;
    if (fs::is_regular_file(installed / "granlift_figures" / "__main__.py", ec)) return installed;
  }
  return fs::path(GRANLIFT_SOURCE_DIR) / "python";
}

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
  const fs::path pydir = python_dir();
  const fs::path script = pydir / "granlift_figures" / "__main__.py";
  if (!fs::is_regular_file(script)) {
    std::cerr << "granlift figures: error: plotting package not found: " << script.string()
              << " (set GRANLIFT_PYTHON_DIR to the folder holding granlift_figures/)\n";
    return 1;
  }
  std::string tried;
  const std::string py = find_python(tried);
  if (py.empty()) {
    std::cerr << "granlift figures: error: no python3 with matplotlib and numpy (tried " << tried
              << "); install them: apt-get install python3-matplotlib python3-numpy"
              << " (or set GRANLIFT_PYTHON to such an interpreter)\n";
    return 1;
  }
  std::vector<std::string> args = {py, "-u", "-m", "granlift_figures", o.dir, "--format", o.formats};
  if (!o.out.empty()) args.insert(args.end(), {"--out", o.out});
  if (!o.only.empty()) args.insert(args.end(), {"--only", o.only});
  if (const auto self = study::self_executable(); !self.empty()) {
    args.insert(args.end(), {"--granlift", self.string()});
  }
  study::ProcessSpec script_run;
  script_run.argv = std::move(args);
  std::string pythonpath = pydir.string();
  if (const char* env = std::getenv("PYTHONPATH"); env && *env) pythonpath += std::string(":") + env;
  script_run.env = {{"MPLBACKEND", "Agg"}, {"PYTHONPATH", pythonpath}};  // no display needed
  std::cout.flush();
  try {
    const auto exit = study::run_process(script_run);
    if (exit.how == study::ProcessExit::How::Lost) {
      std::cerr << "granlift figures: error: lost track of " << py << "\n";
      return 1;
    }
    return exit.shell_status();
  } catch (const study::ProcessError& e) {
    std::cerr << "granlift figures: error: could not run " << py << ": " << e.what() << "\n";
    return 1;
  }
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
      ->check(format_list_check())
      ->capture_default_str();
  cmd->add_option("--only", o->only,
                  "comma-separated figure names (fig2..fig7, fig9, fig10, fig11a, fig11b, fig11c, fig12a, fig12bg, fig13, fig14, fig15, figA1)");
  cmd->footer(
      "Python: $GRANLIFT_PYTHON or /usr/bin/python3 (needs python3-matplotlib, python3-numpy).\n"
      "Script: $GRANLIFT_PYTHON_DIR or the source tree's python/. See docs/figures.md.");
  cmd->callback([o, &ctx]() { ctx.exit_code = run_figures(*o); });
}

}  // namespace granlift::cli

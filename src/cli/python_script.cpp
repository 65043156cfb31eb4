#include "cli/python_script.hpp"

#include <cstdlib>
#include <iostream>
#include <sstream>

#include "study/process.hpp"

#ifndef GRANLIFT_SOURCE_DIR
#define GRANLIFT_SOURCE_DIR "."
#endif
#ifndef GRANLIFT_INSTALL_PYTHONDIR
#define GRANLIFT_INSTALL_PYTHONDIR "lib/python3/dist-packages"
#endif

namespace granlift::cli {

namespace fs = std::filesystem;

namespace {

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

}  // namespace

CLI::Validator figure_format_check() {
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

fs::path python_dir() {
  if (const char* env = std::getenv("GRANLIFT_PYTHON_DIR"); env && *env) return fs::path(env);
  if (const auto self = study::self_executable(); !self.empty()) {
    const fs::path installed = self.parent_path().parent_path() / GRANLIFT_INSTALL_PYTHONDIR;
    std::error_code ec;
    if (fs::is_regular_file(installed / "granlift_figures" / "__main__.py", ec)) return installed;
  }
  return fs::path(GRANLIFT_SOURCE_DIR) / "python";
}

int run_python_module(const std::string& command, const std::string& module,
                      const std::vector<std::string>& args) {
  const fs::path pydir = python_dir();
  const fs::path package = pydir / "granlift_figures" / "__main__.py";
  if (!fs::is_regular_file(package)) {
    std::cerr << "granlift " << command << ": error: plotting package not found: " << package.string()
              << " (set GRANLIFT_PYTHON_DIR to the folder holding granlift_figures/)\n";
    return 1;
  }
  std::string tried;
  const std::string py = find_python(tried);
  if (py.empty()) {
    std::cerr << "granlift " << command << ": error: no python3 with matplotlib and numpy (tried "
              << tried << "); install them: apt-get install python3-matplotlib python3-numpy"
              << " (or set GRANLIFT_PYTHON to such an interpreter)\n";
    return 1;
  }
  study::ProcessSpec run;
  run.argv = {py, "-u", "-m", module};
  run.argv.insert(run.argv.end(), args.begin(), args.end());
  std::string pythonpath = pydir.string();
  if (const char* env = std::getenv("PYTHONPATH"); env && *env) pythonpath += std::string(":") + env;
  run.env = {{"MPLBACKEND", "Agg"}, {"PYTHONPATH", pythonpath}};  // no display needed
  std::cout.flush();
  try {
    const auto exit = study::run_process(run);
    if (exit.how == study::ProcessExit::How::Lost) {
      std::cerr << "granlift " << command << ": error: lost track of " << py << "\n";
      return 1;
    }
    return exit.shell_status();
  } catch (const study::ProcessError& e) {
    std::cerr << "granlift " << command << ": error: could not run " << py << ": " << e.what() << "\n";
    return 1;
  }
}

}  // namespace granlift::cli

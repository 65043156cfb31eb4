#pragma once
// Running one of the python/ scripts (numpy + matplotlib) from a granlift
// subcommand: `granlift figures` and `granlift plot` draw through them.
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace granlift::cli {

// A comma-separated list of figure formats, each png, pdf or svg.
CLI::Validator figure_format_check();

// A python3 that imports matplotlib and numpy: $GRANLIFT_PYTHON if set,
// else /usr/bin/python3 (Debian's, with python3-matplotlib), else python3
// on PATH (which may be a pyenv shim without matplotlib). Empty if none;
// `tried` lists the candidates.
std::string find_python(std::string& tried);

// The folder holding granlift_figures/: $GRANLIFT_PYTHON_DIR if set, else
// the install prefix's python folder when this binary is installed there
// (PREFIX/bin/granlift, PREFIX/GRANLIFT_INSTALL_PYTHONDIR), else the source
// tree's python/.
std::filesystem::path python_dir();

// Runs `python3 -m <module> args` with python_dir() first on PYTHONPATH
// (MPLBACKEND=Agg) and returns its exit status; 1 with a message on stderr
// (prefixed by `command`) when the package or a python with matplotlib is
// missing or cannot be started.
int run_python_module(const std::string& command, const std::string& module,
                      const std::vector<std::string>& args);

}  // namespace granlift::cli

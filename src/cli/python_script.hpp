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

// $GRANLIFT_PYTHON_DIR, else the source tree's python/.
std::filesystem::path python_dir();

// Runs python/<script> with `args` (MPLBACKEND=Agg) and returns its exit
// status; 1 with a message on stderr (prefixed by `command`) when the
// script or a python with matplotlib is missing or cannot be started.
int run_python_script(const std::string& command, const std::string& script,
                      const std::vector<std::string>& args);

}  // namespace granlift::cli

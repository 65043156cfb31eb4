#pragma once
// Which build made an output, where and how it was run: the version
// (CMake project(VERSION)), the git commit of the source tree and whether it
// had uncommitted changes (read at build time, cmake/build_info.cmake), the
// compiler and flags (configure time), and at run time the OpenMP threads,
// host, UTC date and command line. summary.json, the sweep's
// results.provenance.json, the VTK files (field data) and the figures
// (PNG text / PDF info) carry it, so a number can be traced to the code.
#include <string>

#include <nlohmann/json.hpp>

namespace granlift::io {

struct BuildInfo {
  std::string version;
  std::string git_commit;   // full hash, or "unknown" (no git at build time)
  bool git_known = false;
  bool git_dirty = false;   // tracked files differed from the commit at build time
  std::string compiler;     // e.g. "GNU 12.2.0"
  std::string flags;        // the C++ flags of the build
  std::string build_type;   // CMAKE_BUILD_TYPE
};

// The build this binary comes from (generated: build_info.cpp).
BuildInfo build_info();

struct Provenance {
  BuildInfo build;
  int threads = 0;           // OpenMP threads (omp_get_max_threads)
  std::string host;          // gethostname
  std::string date;          // UTC, ISO 8601
  std::string command_line;  // this process's argv, shell-quoted (/proc/self/cmdline)
};

// The provenance of this process now.
Provenance collect_provenance();

// {"version", "git_commit", "git_dirty", "compiler", "flags", "build_type",
//  "openmp_threads", "host", "date", "command_line"}; git_dirty is null when
// the commit is unknown.
nlohmann::json provenance_json(const Provenance& p);

// DIR/provenance.json of a run: {"sessions": [provenance, ...]}, one entry
// per process that ran it (the start and each --resume), oldest first; a
// fresh start replaces the file. Written atomically; throws
// std::runtime_error if it cannot be.
void record_run_session(const std::string& path, const Provenance& p, bool fresh);

// "0.1.0 (3f2a9c1d0e4b, dirty)": the version and the commit's first 12 digits.
std::string version_label(const BuildInfo& b);

// What `granlift --version` prints: version, commit, compiler, flags.
std::string version_text();

}  // namespace granlift::io

#pragma once
// A run's output directory: locked for the run's lifetime (an advisory
// flock(2) on DIR/.granlift.lock, released by the kernel when the process
// ends, however it ends), and owned by one case (DIR/case.resolved.toml).
// A sweep locks its study directory the same way (DIR/.sweep.lock).
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/case.hpp"

namespace granlift::io {

// A directory that is locked by another run, or holds another case's files.
struct OutDirError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The lock of a directory (DIR/`lock_name`), held by one `holder` ("granlift
// run", "granlift sweep") at a time. O_CLOEXEC: children do not inherit it,
// or an orphaned child would keep the directory locked.
class OutDirLock {
 public:
  // Creates `dir` if needed and locks it; throws OutDirError naming the
  // directory and the process that holds it.
  explicit OutDirLock(const std::string& dir, const std::string& lock_name = ".granlift.lock",
                      const std::string& holder = "granlift run");
  ~OutDirLock();
  OutDirLock(const OutDirLock&) = delete;
  OutDirLock& operator=(const OutDirLock&) = delete;

 private:
  int fd_ = -1;
};

// The files a run writes into its directory (by name; the snapshots/ folder,
// "<name>.units.json" sidecars and leftover "<name>.tmp" files included)
// that are present in `dir`.
std::vector<std::filesystem::path> run_outputs(const std::filesystem::path& dir);

// Before a new run of `c` (not a resume) into `dir`: a directory without
// run outputs, or with those of the same case (read from its
// case.resolved.toml; run.threads may differ), is cleared of them; one holding another case's (or
// an unknown run's) is refused with OutDirError unless `clean`, when its
// run outputs are removed. Other files are never touched.
void claim_for_new_run(const std::filesystem::path& dir, const CaseSpec& c, bool clean);

}  // namespace granlift::io

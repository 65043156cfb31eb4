#pragma once
// `granlift run`: a case's time loop with sampling, checkpoints, progress
// and the summary.
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "integrate/decomposition.hpp"
#include "io/case.hpp"

namespace granlift::cell {

struct RunOptions {
  bool resume = false;               // continue from out_dir/checkpoint.bin if it exists
  bool clean = false;                // a new run may remove another case's outputs (io/out_dir.hpp)
  bool allow_thread_change = false;  // resume from a checkpoint of another thread count
  // Plausibility findings the user chose to run with (--allow-implausible):
  // the summary's warnings list them.
  std::vector<std::string> implausible;
};

// Runs a case into `out_dir` (timeseries.csv, summary.json, checkpoint.bin,
// the microstructure outputs), resuming from the checkpoint if asked. The
// directory is locked while it runs and must not hold another case's files
// (io/out_dir.hpp). Every limits::kHealthCheckSteps steps and before each
// checkpoint the cell's health is checked (cell/health.hpp): a failure
// throws HealthError, leaving the last checkpoint (of a healthy state) and
// no summary. Progress goes to `progress` (one line, rewritten). Returns
// the summary. With a `domain` (MPI) every rank calls this: the ranks share
// the cell, rank 0 writes every file (the same files a single process writes).
nlohmann::json run_case(const io::CaseSpec& c, const std::string& out_dir, const RunOptions& options,
                        std::function<void(const std::string&)> progress,
                        integrate::Decomposition* domain = nullptr);
inline nlohmann::json run_case(const io::CaseSpec& c, const std::string& out_dir, bool resume,
                               std::function<void(const std::string&)> progress,
                               integrate::Decomposition* domain = nullptr) {
  RunOptions options;
  options.resume = resume;
  return run_case(c, out_dir, options, std::move(progress), domain);
}

}  // namespace granlift::cell

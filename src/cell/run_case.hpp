#pragma once
// `granlift run`: a case's time loop with sampling, checkpoints, progress
// and the summary.
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "integrate/decomposition.hpp"
#include "io/case.hpp"

namespace granlift::cell {

// Runs a case into `out_dir` (timeseries.csv, summary.json, checkpoint.bin,
// the microstructure outputs), resuming from the checkpoint if asked.
// Progress goes to `progress` (one line, rewritten). Returns the summary.
// With a `domain` (MPI) every rank calls this: the ranks share the cell,
// rank 0 writes every file (the same files a single process writes).
nlohmann::json run_case(const io::CaseSpec& c, const std::string& out_dir, bool resume,
                        std::function<void(const std::string&)> progress,
                        integrate::Decomposition* domain = nullptr);

}  // namespace granlift::cell

#pragma once
// Running a study: one `granlift run` process per case, at most `jobs` at a
// time, skipping finished cases and resuming checkpointed ones; then
// gathering every DIR/cases/*/summary.json into DIR/results.csv.
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/study.hpp"

namespace granlift::study {

struct SweepOptions {
  std::filesystem::path out;        // DIR
  int jobs = 1;                     // cases at once
  int total_cores = 0;              // 0 = the cores this process may use
  std::filesystem::path runner;     // the granlift binary (or a stand-in)
  double rate = kDefaultRate;       // particle-steps/s, for the ETA before any case ends
  double poll_seconds = 0.1;        // how often finished children are collected
};

struct SweepReport {
  int total = 0;
  int skipped = 0;    // already had summary.json
  int resumed = 0;    // started with --resume
  int started = 0;    // all started (fresh + resumed)
  int succeeded = 0;
  std::vector<std::string> failed;  // "name: exit 3 (log: DIR/cases/name/log.txt)"
};

// The runner: $GRANLIFT_RUNNER if set (tests use a stand-in script), else
// this executable (/proc/self/exe).
std::filesystem::path default_runner();
// Cores this process may run on (sched affinity), at least 1.
int available_cores();

// Threads for each run: the case's run.threads when it is set (> 0), else
// max(1, total_cores / jobs).
int threads_for(const io::CaseSpec& c, int total_cores, int jobs);

// Writes DIR/cases/X/case.toml for every case (and DIR/study.json), then
// runs what is not finished. Progress lines go to `progress`. Throws
// StudyError if DIR cannot be used (e.g. another sweep holds its lock).
SweepReport run_sweep(const Study& study, const SweepOptions& opt, std::ostream& progress);

// The dry-run table: name, overrides, particles, steps, particle-steps and
// estimated time per case, and the total. With `out_dir` (a sweep's DIR),
// also each case's status there and what is left to run.
void print_dry_run(const Study& study, double rate, std::ostream& out,
                   const std::filesystem::path& out_dir = {});

// Flattens nested objects to "a.b.c" -> scalar; arrays become their JSON
// text in one cell.
void flatten(const nlohmann::json& j, const std::string& prefix,
             std::vector<std::pair<std::string, nlohmann::json>>& out);

// Status of one case directory: "done" (summary.json), "failed" (the last
// run failed), "incomplete" (checkpoint, no summary), "pending".
std::string case_status(const std::filesystem::path& case_dir);

struct GatherReport {
  int rows = 0;
  int done = 0;
  std::vector<std::string> problems;  // unreadable summaries etc.
};
// Reads DIR/cases/*/summary.json (and case.toml where there is no summary)
// and writes DIR/results.csv: name, status, groups, case.* columns in
// case-file order, then every other summary quantity (sorted); union over
// all cases, missing values empty. `study` (may be null) supplies groups.
GatherReport gather(const std::filesystem::path& out_dir, const Study* study);

}  // namespace granlift::study

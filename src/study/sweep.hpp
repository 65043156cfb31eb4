#pragma once
// Running a study: one `granlift run` process per case, at most `jobs` at a
// time, skipping finished cases and resuming checkpointed ones. Each case
// lives in DIR/cases/<name>/ (case.toml, log.txt, checkpoint.bin,
// summary.json, failed.txt).
#include <filesystem>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/out_dir.hpp"
#include "study/cost.hpp"
#include "study/study.hpp"

namespace granlift::study {

// The files of a case directory DIR/cases/<name>/ that decide its status
// (case_status) and that the sweep and the cluster scripts (study/prepare.hpp)
// write.
inline constexpr const char* kCaseFile = "case.toml";            // the resolved case
inline constexpr const char* kLogFile = "log.txt";              // the runs' output, appended
inline constexpr const char* kSummaryFile = "summary.json";     // written last: finished
inline constexpr const char* kCheckpointFile = "checkpoint.bin";  // resumable
inline constexpr const char* kFailedFile = "failed.txt";        // the last run failed
inline constexpr const char* kRunLockFile = ".run.lock";        // flock'ed while a run of it is on

// Locks DIR/.sweep.lock while one sweep (or --prepare) uses DIR, so that two
// never write the same cases at once (io/out_dir.hpp). Throws StudyError
// when another holds it.
std::unique_ptr<io::OutDirLock> lock_study_dir(const std::filesystem::path& dir);

// DIR/cases/<name>/case.toml: the resolved case with run.threads = `threads`,
// headed by comments naming the study, groups, base case and overrides.
std::string case_file_text(const Study& study, const StudyCase& sc, int threads);
// DIR/study.json: every case's name, groups, case file and overrides.
void write_study_json(const Study& study, const std::filesystem::path& out);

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

// A checkpoint resumes only the case it was written with, run.threads
// included: the run.threads of the case.toml beside DIR's checkpoint.bin,
// which is kept rather than rewritten; nothing when DIR has no checkpoint or
// no readable case.toml.
std::optional<int> checkpointed_threads(const std::filesystem::path& case_dir);

// Writes DIR/cases/X/case.toml for every case (but a checkpointed one's) (and DIR/study.json), then
// runs what is not finished. Progress lines go to `progress`. Throws
// StudyError if DIR cannot be used (e.g. another sweep holds its lock).
SweepReport run_sweep(const Study& study, const SweepOptions& opt, std::ostream& progress);

// Status of one case directory: "done" (summary.json), "failed" (the last
// run failed), "incomplete" (checkpoint, no summary), "pending".
std::string case_status(const std::filesystem::path& case_dir);

}  // namespace granlift::study

// Scheduling a study's cases: the job queue, threads per run, resume and
// the directory lock.
#include "study/sweep.hpp"

#include <fcntl.h>
#include <sched.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <deque>
#include <memory>
#include <fstream>
#include <ostream>
#include <thread>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "io/atomic_file.hpp"
#include "io/out_dir.hpp"
#include "study/process.hpp"

namespace granlift::study {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string now_text() {
  const std::time_t t = std::time(nullptr);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&t));
  return buf;
}

// Starts `runner run DIR/case.toml --out DIR [--resume]`, its output
// appended to DIR/log.txt under a header line.
pid_t start_case(const fs::path& runner, const fs::path& dir, bool resume, int threads) {
  std::vector<std::string> argv{runner.string(), "run", (dir / kCaseFile).string(), "--out",
                                dir.string()};
  if (resume) argv.push_back("--resume");
  {
    std::ofstream log(dir / kLogFile, std::ios::app);
    log << fmt::format("=== granlift sweep {}: {}\n", now_text(), fmt::join(argv, " "));
  }
  ProcessSpec p;
  p.argv = std::move(argv);
  p.log = dir / kLogFile;
  p.stdin_from_null = true;
  p.env = {{"OMP_NUM_THREADS", std::to_string(threads)}};
  // A killed sweep takes its runs with it (they keep their checkpoints).
  p.die_with_parent = true;
  return start_process(p);
}

// flock()s DIR/.run.lock, the lock the cluster's case script (prepare.cpp)
// takes too, so that a sweep and a Slurm task never run one case at once.
// The descriptor to close when the run ends, -1 when another holds it.
// O_CLOEXEC: only the sweep holds it, and dies with its runs.
int lock_case(const fs::path& dir) {
  const auto p = (dir / kRunLockFile).string();
  const int fd = ::open(p.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw ProcessError(fmt::format("cannot create '{}': {}", p, std::strerror(errno)));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

}  // namespace

std::unique_ptr<io::OutDirLock> lock_study_dir(const fs::path& dir) {
  try {
    return std::make_unique<io::OutDirLock>(dir.string(), ".sweep.lock", "granlift sweep");
  } catch (const io::OutDirError& e) {
    throw StudyError(e.what());
  }
}

std::string case_file_text(const Study& study, const StudyCase& sc, int threads) {
  io::CaseSpec spec = sc.spec;
  spec.run.threads = threads;
  std::string head = fmt::format("# Written by granlift sweep from {}\n", study.source.string());
  head += fmt::format("# groups: {}\n", fmt::join(sc.groups, ", "));
  head += fmt::format("# base case: {}\n", sc.case_file.empty() ? "(paper defaults)" : sc.case_file.string());
  for (const auto& o : sc.overrides) head += fmt::format("# --set {}\n", o);
  return head + io::case_to_toml(spec);
}

void write_study_json(const Study& study, const fs::path& out) {
  nlohmann::json j;
  j["source"] = study.source.string();
  j["title"] = study.title;
  j["cases"] = nlohmann::json::array();
  for (const auto& c : study.cases)
    j["cases"].push_back({{"name", c.name},
                          {"groups", c.groups},
                          {"case_file", c.case_file.string()},
                          {"overrides", c.overrides},
                          {"varied", c.varied}});
  io::write_file_atomically((out / "study.json").string(), j.dump(2) + "\n");
}

fs::path default_runner() {
  if (const char* r = std::getenv("GRANLIFT_RUNNER"); r && *r) return fs::path(r);
  auto p = self_executable();
  if (p.empty()) throw StudyError("cannot find the granlift executable (/proc/self/exe); set GRANLIFT_RUNNER");
  return p;
}

int available_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1u, std::thread::hardware_concurrency());
}

int threads_for(const io::CaseSpec& c, int total_cores, int jobs) {
  if (c.run.threads > 0) return c.run.threads;
  return std::max(1, total_cores / std::max(1, jobs));
}

std::optional<int> checkpointed_threads(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir / kCheckpointFile, ec) || !fs::exists(dir / kCaseFile, ec)) return std::nullopt;
  try {
    return io::load_case((dir / kCaseFile).string()).run.threads;
  } catch (const io::CaseError&) {
    return std::nullopt;  // rewritten; the resume then says what differs
  }
}

std::string case_status(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir / kSummaryFile, ec)) return "done";
  if (fs::exists(dir / kFailedFile, ec)) return "failed";
  if (fs::exists(dir / kCheckpointFile, ec)) return "incomplete";
  return "pending";
}

SweepReport run_sweep(const Study& study, const SweepOptions& opt, std::ostream& progress) {
  if (opt.jobs < 1) throw StudyError(fmt::format("--jobs = {}: must be >= 1", opt.jobs));
  std::error_code ec;
  fs::create_directories(opt.out / "cases", ec);
  if (ec) throw StudyError(fmt::format("cannot create '{}': {}", (opt.out / "cases").string(), ec.message()));
  // DIR/.sweep.lock for the life of the sweep: two sweeps never run the
  // same cases at once.
  const auto lock = lock_study_dir(opt.out);
  const int cores = opt.total_cores > 0 ? opt.total_cores : available_cores();
  const fs::path runner = opt.runner.empty() ? default_runner() : opt.runner;
  // A missing runner would fail every case the same way; say it once.
  if (::access(runner.c_str(), X_OK) != 0)
    throw StudyError(fmt::format("the runner '{}' is not an executable file{}", runner.string(),
                                 std::getenv("GRANLIFT_RUNNER") ? " (from GRANLIFT_RUNNER)" : ""));
  write_study_json(study, opt.out);

  SweepReport rep;
  rep.total = static_cast<int>(study.cases.size());
  struct Job {
    const StudyCase* sc;
    bool resume;
    double cost;  // estimated particle-steps
    int threads;
  };
  std::deque<Job> queue;
  double remaining_cost = 0;
  for (const auto& sc : study.cases) {
    const fs::path dir = fs::absolute(opt.out / "cases" / sc.name);
    fs::create_directories(dir, ec);
    if (fs::exists(dir / kSummaryFile)) {
      ++rep.skipped;
      continue;
    }
    const bool resume = fs::exists(dir / kCheckpointFile);
    int threads = threads_for(sc.spec, cores, opt.jobs);
    if (const auto kept = resume ? checkpointed_threads(dir) : std::nullopt)
      threads = *kept > 0 ? *kept : threads;
    else
      io::write_file_atomically((dir / kCaseFile).string(), case_file_text(study, sc, threads));
    const double cost = estimate_cost(sc.spec).particle_steps;
    queue.push_back({&sc, resume, cost, threads});
    remaining_cost += cost;
  }
  const auto n_resume = std::count_if(queue.begin(), queue.end(), [](const Job& j) { return j.resume; });
  progress << fmt::format("[sweep] {} cases: {} finished already, {} to resume, {} to start; "
                          "{} at once, runner {}\n",
                          rep.total, rep.skipped, n_resume, queue.size() - n_resume, opt.jobs,
                          runner.string())
           << std::flush;

  struct Running {
    Job job;
    pid_t pid;
    Clock::time_point start;
    int lock_fd;  // DIR/cases/<name>/.run.lock, held while it runs
  };
  std::vector<Running> running;
  const auto t0 = Clock::now();
  double done_cost = 0;
  int finished = 0;
  auto eta = [&]() -> std::string {
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    // Observed throughput once a case has finished, the nominal rate before.
    const double throughput =
        done_cost > 0 && elapsed > 0 ? done_cost / elapsed : opt.rate * opt.jobs;
    return format_duration(remaining_cost / throughput);
  };
  // Records a failed case: failed.txt in its directory, the report, a line.
  auto fail = [&](const StudyCase& sc, const std::string& why) {
    const fs::path dir = fs::absolute(opt.out / "cases" / sc.name);
    const std::string line = fmt::format("{}: {} (log: {})", sc.name, why, (dir / kLogFile).string());
    rep.failed.push_back(line);
    io::write_file_atomically((dir / kFailedFile).string(), fmt::format("{}\n{}\n", now_text(), line));
    progress << "[sweep] FAILED " << line << "\n";
  };
  auto report_end = [&](const Job& job, double secs) {
    ++finished;
    remaining_cost = std::max(0.0, remaining_cost - job.cost);  // never negative by round-off
    progress << fmt::format("[sweep] {}/{} done ({} skipped, {} failed), {} running, {} queued; "
                            "{} took {}; ETA {}\n",
                            rep.skipped + finished, rep.total, rep.skipped, rep.failed.size(),
                            running.size(), queue.size(), job.sc->name, format_duration(secs), eta())
             << std::flush;
  };
  while (!queue.empty() || !running.empty()) {
    while (!queue.empty() && static_cast<int>(running.size()) < opt.jobs) {
      Job job = queue.front();
      queue.pop_front();
      const fs::path dir = fs::absolute(opt.out / "cases" / job.sc->name);
      const int threads = job.threads;
      pid_t pid = -1;
      int lock_fd = -1;
      try {
        lock_fd = lock_case(dir);
        if (lock_fd < 0) {
          // Running elsewhere (a Slurm task): not failed, so no failed.txt.
          const std::string line = fmt::format("{}: another run holds {}", job.sc->name,
                                               (dir / kRunLockFile).string());
          rep.failed.push_back(line);
          progress << "[sweep] BUSY " << line << "\n";
          report_end(job, 0.0);
          continue;
        }
        ++rep.started;
        if (job.resume) ++rep.resumed;
        fs::remove(dir / kFailedFile, ec);
        pid = start_case(runner, dir, job.resume, threads);
      } catch (const ProcessError& e) {
        if (lock_fd >= 0) ::close(lock_fd);
        fail(*job.sc, e.what());
        report_end(job, 0.0);
        continue;
      }
      progress << fmt::format("[sweep] {} {} ({} threads)\n", job.resume ? "resume" : "start",
                              job.sc->name, threads)
               << std::flush;
      running.push_back({job, pid, Clock::now(), lock_fd});
    }
    bool any = false;
    for (std::size_t i = 0; i < running.size();) {
      const auto exit = poll_process(running[i].pid);
      if (!exit) {
        ++i;
        continue;
      }
      any = true;
      const Running done = running[i];
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
      ::close(done.lock_fd);
      const fs::path dir = fs::absolute(opt.out / "cases" / done.job.sc->name);
      const double secs = std::chrono::duration<double>(Clock::now() - done.start).count();
      const bool wrote_summary = fs::exists(dir / kSummaryFile);
      if (exit->succeeded() && wrote_summary) {
        done_cost += done.job.cost;
        ++rep.succeeded;
      } else {
        fail(*done.job.sc, exit->text() + (exit->succeeded() ? " but wrote no summary.json" : ""));
      }
      report_end(done.job, secs);
    }
    if (!any && !running.empty())
      std::this_thread::sleep_for(std::chrono::duration<double>(opt.poll_seconds));
  }
  progress << fmt::format("[sweep] finished: {} ok, {} skipped, {} failed of {} cases\n",
                          rep.succeeded, rep.skipped, rep.failed.size(), rep.total);
  for (const auto& f : rep.failed) progress << "[sweep]   failed: " << f << "\n";
  progress << std::flush;
  return rep;
}

}  // namespace granlift::study

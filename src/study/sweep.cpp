// Running and gathering a study (POSIX processes; Linux for
// PR_SET_PDEATHSIG and /proc/self/exe).
#include "study/sweep.hpp"

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <deque>
#include <fstream>
#include <map>
#include <ostream>
#include <set>
#include <sstream>
#include <thread>

#include <fmt/format.h>
#include <fmt/ranges.h>

extern char** environ;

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

void write_text(const fs::path& p, const std::string& text) {
  // Write-then-rename so that a killed sweep never leaves half a file.
  const fs::path tmp = p.string() + ".tmp";
  {
    std::ofstream o(tmp, std::ios::binary | std::ios::trunc);
    o << text;
    if (!o) throw StudyError(fmt::format("cannot write '{}'", tmp.string()));
  }
  std::error_code ec;
  fs::rename(tmp, p, ec);
  if (ec) throw StudyError(fmt::format("cannot write '{}': {}", p.string(), ec.message()));
}

// Holds DIR/.sweep.lock for the life of one sweep so that two sweeps never
// run the same cases at once. O_CLOEXEC: the children must not inherit it,
// or an orphaned run would keep the directory locked.
class DirLock {
 public:
  explicit DirLock(const fs::path& dir) {
    const auto p = (dir / ".sweep.lock").string();
    fd_ = ::open(p.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw StudyError(fmt::format("cannot create '{}': {}", p, std::strerror(errno)));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      throw StudyError(fmt::format("another granlift sweep is running in '{}' (it holds {})",
                                   dir.string(), p));
    }
  }
  ~DirLock() { ::close(fd_); }
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;

 private:
  int fd_ = -1;
};

// Starts `runner args...` with stdout+stderr appended to `log`.
pid_t spawn(const fs::path& runner, const std::vector<std::string>& args, const fs::path& log,
            int threads) {
  // Everything the child needs is prepared before fork(): between fork and
  // exec only async-signal-safe calls are allowed.
  std::vector<std::string> argv_s{runner.string()};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& s : argv_s) argv.push_back(s.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_s;
  for (char** e = environ; e && *e; ++e)
    if (std::strncmp(*e, "OMP_NUM_THREADS=", 16) != 0) env_s.emplace_back(*e);
  env_s.push_back(fmt::format("OMP_NUM_THREADS={}", threads));
  std::vector<char*> envp;
  for (auto& s : env_s) envp.push_back(s.data());
  envp.push_back(nullptr);

  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw StudyError(fmt::format("cannot open log '{}': {}", log.string(), std::strerror(errno)));
  const int devnull = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fd);
    if (devnull >= 0) ::close(devnull);
    throw StudyError(fmt::format("cannot start '{}': {}", runner.string(), std::strerror(errno)));
  }
  if (pid == 0) {
    // A killed sweep takes its runs with it (they keep their checkpoints),
    // so a restarted sweep never races an orphan.
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    if (devnull >= 0) ::dup2(devnull, 0);
    ::execve(argv[0], argv.data(), envp.data());
    const char msg[] = "granlift sweep: cannot execute the runner\n";
    [[maybe_unused]] auto n = ::write(2, msg, sizeof msg - 1);
    ::_exit(127);
  }
  ::close(fd);
  if (devnull >= 0) ::close(devnull);
  return pid;
}

std::string exit_text(int status) {
  if (WIFEXITED(status)) return fmt::format("exit {}", WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return fmt::format("killed by signal {} ({})", WTERMSIG(status),
                                              strsignal(WTERMSIG(status)));
  return "stopped";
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

nlohmann::json study_json(const Study& study) {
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
  return j;
}

}  // namespace

fs::path default_runner() {
  if (const char* r = std::getenv("GRANLIFT_RUNNER"); r && *r) return fs::path(r);
  std::error_code ec;
  auto p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw StudyError("cannot find the granlift executable (/proc/self/exe); set GRANLIFT_RUNNER");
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

std::string case_status(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir / "summary.json", ec)) return "done";
  if (fs::exists(dir / "failed.txt", ec)) return "failed";
  if (fs::exists(dir / "checkpoint.bin", ec)) return "incomplete";
  return "pending";
}

SweepReport run_sweep(const Study& study, const SweepOptions& opt, std::ostream& progress) {
  if (opt.jobs < 1) throw StudyError(fmt::format("--jobs = {}: must be >= 1", opt.jobs));
  std::error_code ec;
  fs::create_directories(opt.out / "cases", ec);
  if (ec) throw StudyError(fmt::format("cannot create '{}': {}", (opt.out / "cases").string(), ec.message()));
  DirLock lock(opt.out);
  const int cores = opt.total_cores > 0 ? opt.total_cores : available_cores();
  const fs::path runner = opt.runner.empty() ? default_runner() : opt.runner;
  // A missing runner would fail every case the same way; say it once.
  if (::access(runner.c_str(), X_OK) != 0)
    throw StudyError(fmt::format("the runner '{}' is not an executable file{}", runner.string(),
                                 std::getenv("GRANLIFT_RUNNER") ? " (from GRANLIFT_RUNNER)" : ""));
  write_text(opt.out / "study.json", study_json(study).dump(2) + "\n");

  SweepReport rep;
  rep.total = static_cast<int>(study.cases.size());
  struct Job {
    const StudyCase* sc;
    bool resume;
    double cost;  // estimated particle-steps
  };
  std::deque<Job> queue;
  double remaining_cost = 0;
  for (const auto& sc : study.cases) {
    const fs::path dir = fs::absolute(opt.out / "cases" / sc.name);
    fs::create_directories(dir, ec);
    if (fs::exists(dir / "summary.json")) {
      ++rep.skipped;
      continue;
    }
    write_text(dir / "case.toml", case_file_text(study, sc, threads_for(sc.spec, cores, opt.jobs)));
    const double cost = estimate_cost(sc.spec).particle_steps;
    queue.push_back({&sc, fs::exists(dir / "checkpoint.bin"), cost});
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
  while (!queue.empty() || !running.empty()) {
    while (!queue.empty() && static_cast<int>(running.size()) < opt.jobs) {
      Job job = queue.front();
      queue.pop_front();
      const fs::path dir = fs::absolute(opt.out / "cases" / job.sc->name);
      fs::remove(dir / "failed.txt", ec);
      std::vector<std::string> args{"run", (dir / "case.toml").string(), "--out", dir.string()};
      if (job.resume) args.push_back("--resume");
      {
        std::ofstream log(dir / "log.txt", std::ios::app);
        log << fmt::format("=== granlift sweep {}: {} {}\n", now_text(), runner.string(),
                           fmt::join(args, " "));
      }
      const int threads = threads_for(job.sc->spec, cores, opt.jobs);
      const pid_t pid = spawn(runner, args, dir / "log.txt", threads);
      ++rep.started;
      if (job.resume) ++rep.resumed;
      progress << fmt::format("[sweep] {} {} ({} threads)\n", job.resume ? "resume" : "start",
                              job.sc->name, threads)
               << std::flush;
      running.push_back({job, pid, Clock::now()});
    }
    bool any = false;
    for (std::size_t i = 0; i < running.size();) {
      int status = 0;
      const pid_t r = ::waitpid(running[i].pid, &status, WNOHANG);
      if (r == 0 || (r < 0 && errno == EINTR)) {
        ++i;
        continue;
      }
      any = true;
      const Running done = running[i];
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
      const fs::path dir = fs::absolute(opt.out / "cases" / done.job.sc->name);
      const double secs = std::chrono::duration<double>(Clock::now() - done.start).count();
      ++finished;
      remaining_cost -= done.job.cost;
      const bool ok = r > 0 && WIFEXITED(status) && WEXITSTATUS(status) == 0 &&
                      fs::exists(dir / "summary.json");
      if (ok) {
        done_cost += done.job.cost;
        ++rep.succeeded;
      } else {
        std::string why = r < 0 ? std::string("lost track of the process") : exit_text(status);
        if (r > 0 && WIFEXITED(status) && WEXITSTATUS(status) == 0) why += " but wrote no summary.json";
        const std::string line = fmt::format("{}: {} (log: {})", done.job.sc->name, why,
                                             (dir / "log.txt").string());
        rep.failed.push_back(line);
        write_text(dir / "failed.txt", fmt::format("{}\n{}\n", now_text(), line));
        progress << "[sweep] FAILED " << line << "\n";
      }
      progress << fmt::format("[sweep] {}/{} done ({} skipped, {} failed), {} running, {} queued; "
                              "{} took {}; ETA {}\n",
                              rep.skipped + finished, rep.total, rep.skipped, rep.failed.size(),
                              running.size(), queue.size(), done.job.sc->name,
                              format_duration(secs), eta())
               << std::flush;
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

void print_dry_run(const Study& study, double rate, std::ostream& out, const fs::path& out_dir) {
  std::error_code ec;
  const bool with_status = !out_dir.empty() && fs::is_directory(out_dir / "cases", ec);
  out << fmt::format("# {} cases from {}{}\n", study.cases.size(), study.source.string(),
                     study.title.empty() ? "" : " (" + study.title + ")");
  out << fmt::format("# cost at {:.3g} particle-steps/s per run; N = phi (V_box - V_i) / "
                     "(pi <d^3>/6) + 2 l_x l_y / d^2 + 1 with phi = {}\n",
                     rate, kPackingFraction);
  // Overrides shared by every case (the study's [base]) are listed once.
  std::size_t common = study.cases.empty() ? 0 : study.cases.front().overrides.size();
  for (const auto& c : study.cases) {
    const auto& first = study.cases.front().overrides;
    std::size_t k = 0;
    while (k < std::min(common, c.overrides.size()) && c.overrides[k] == first[k]) ++k;
    common = k;
  }
  if (!study.cases.empty()) {
    const auto& f = study.cases.front();
    const std::vector<std::string> shared(f.overrides.begin(), f.overrides.begin() + static_cast<std::ptrdiff_t>(common));
    out << fmt::format("# every case: {}{}\n",
                       f.case_file.empty() ? std::string("paper defaults") : f.case_file.string(),
                       shared.empty() ? std::string() : fmt::format(" --set {}", fmt::join(shared, " --set ")));
  }
  std::size_t w = 4;  // the name column fits the longest name
  for (const auto& c : study.cases) w = std::max(w, c.name.size());
  out << fmt::format("{:<{}} {:>9} {:>9} {:>10} {:>12}  {}{}\n", "name", w, "particles", "steps",
                     "p-steps", "est. time", with_status ? "status      " : "", "groups: overrides");
  double total_ps = 0, total_s = 0, left_s = 0;
  int left = 0;
  for (const auto& c : study.cases) {
    const auto e = estimate_cost(c.spec, rate);
    total_ps += e.particle_steps;
    total_s += e.seconds;
    std::string status;
    if (with_status) {
      status = case_status(out_dir / "cases" / c.name);
      if (status != "done") ++left, left_s += e.seconds;
      status = fmt::format("{:<12}", status);
    }
    out << fmt::format("{:<{}} {:>9.0f} {:>9.0f} {:>10.3g} {:>12}  {}{}: {}\n", c.name, w,
                       e.particles, e.steps, e.particle_steps, format_duration(e.seconds), status,
                       fmt::join(c.groups, ","),
                       c.overrides.size() <= common
                           ? std::string("(base)")
                           : fmt::format("{}", fmt::join(c.overrides.begin() + static_cast<std::ptrdiff_t>(common),
                                                         c.overrides.end(), " ")));
  }
  out << fmt::format("total: {} cases, {:.3g} particle-steps, {} of run time at {:.3g} "
                     "particle-steps/s (divide by --jobs for wall time)\n",
                     study.cases.size(), total_ps, format_duration(total_s), rate);
  if (with_status)
    out << fmt::format("left to run in {}: {} cases, {} of run time\n", out_dir.string(), left,
                       format_duration(left_s));
}

void flatten(const nlohmann::json& j, const std::string& prefix,
             std::vector<std::pair<std::string, nlohmann::json>>& out) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      flatten(it.value(), prefix.empty() ? it.key() : prefix + "." + it.key(), out);
    return;
  }
  if (j.is_array()) {
    out.emplace_back(prefix, j.dump());
    return;
  }
  out.emplace_back(prefix, j);
}

namespace {

std::string csv_cell(const nlohmann::json& v) {
  std::string s;
  if (v.is_null()) return "";
  if (v.is_string()) s = v.get<std::string>();
  else if (v.is_boolean()) s = v.get<bool>() ? "true" : "false";
  else s = v.dump();
  if (s.find_first_of(",\"\n\r") != std::string::npos) {
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  }
  return s;
}

}  // namespace

GatherReport gather(const fs::path& out_dir, const Study* study) {
  GatherReport rep;
  std::map<std::string, std::string> groups;
  if (study) {
    for (const auto& c : study->cases) groups[c.name] = fmt::format("{}", fmt::join(c.groups, ";"));
  } else if (std::ifstream in(out_dir / "study.json"); in) {
    try {
      const auto j = nlohmann::json::parse(in);
      for (const auto& c : j.at("cases"))
        groups[c.at("name").get<std::string>()] =
            fmt::format("{}", fmt::join(c.at("groups").get<std::vector<std::string>>(), ";"));
    } catch (const std::exception& e) {
      rep.problems.push_back(fmt::format("{}: {}", (out_dir / "study.json").string(), e.what()));
    }
  }
  std::vector<fs::path> dirs;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(out_dir / "cases", ec))
    if (e.is_directory()) dirs.push_back(e.path());
  std::sort(dirs.begin(), dirs.end());

  struct Row {
    std::map<std::string, nlohmann::json> cells;
  };
  std::vector<Row> rows;
  std::set<std::string> columns;
  for (const auto& d : dirs) {
    Row row;
    const std::string name = d.filename().string();
    std::string status = case_status(d);
    nlohmann::json doc = nlohmann::json::object();
    if (status == "done") {
      try {
        std::ifstream in(d / "summary.json");
        doc = nlohmann::json::parse(in);
        if (!doc.is_object()) throw std::runtime_error("not a JSON object");
        ++rep.done;
      } catch (const std::exception& e) {
        rep.problems.push_back(fmt::format("{}: {}", (d / "summary.json").string(), e.what()));
        status = "invalid";
        doc = nlohmann::json::object();
      }
    }
    if (!doc.contains("case")) {
      // No (usable) summary: still list the case with its parameters.
      try {
        doc["case"] = io::case_to_json(io::load_case((d / "case.toml").string()));
      } catch (const std::exception& e) {
        if (fs::exists(d / "case.toml"))
          rep.problems.push_back(fmt::format("{}: {}", (d / "case.toml").string(), e.what()));
      }
    }
    std::vector<std::pair<std::string, nlohmann::json>> flat;
    flatten(doc, "", flat);
    for (auto& [k, v] : flat) {
      if (k.empty() || k == "name" || k == "status" || k == "groups") continue;  // reserved
      columns.insert(k);
      row.cells[k] = v;
    }
    row.cells["name"] = name;
    row.cells["status"] = status;
    row.cells["groups"] = groups.count(name) ? groups[name] : "";
    rows.push_back(std::move(row));
  }
  // Column order: fixed, then the case in case-file order, then the rest.
  std::vector<std::string> order{"name", "status", "groups"};
  for (const auto& k : io::case_keys())
    if (columns.erase("case." + k)) order.push_back("case." + k);
  std::vector<std::string> rest_case, rest;
  for (const auto& k : columns) (k.rfind("case.", 0) == 0 ? rest_case : rest).push_back(k);
  order.insert(order.end(), rest_case.begin(), rest_case.end());
  order.insert(order.end(), rest.begin(), rest.end());

  std::string csv;
  for (std::size_t i = 0; i < order.size(); ++i) csv += (i ? "," : "") + csv_cell(order[i]);
  csv += "\n";
  for (const auto& r : rows) {
    for (std::size_t i = 0; i < order.size(); ++i) {
      auto it = r.cells.find(order[i]);
      csv += (i ? "," : "") + (it == r.cells.end() ? std::string() : csv_cell(it->second));
    }
    csv += "\n";
  }
  write_text(out_dir / "results.csv", csv);
  rep.rows = static_cast<int>(rows.size());
  return rep;
}

}  // namespace granlift::study

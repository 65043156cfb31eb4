// Running a sweep with a stand-in runner (a shell script that plays
// `granlift run`): fresh runs, skip/resume/failure logic, the job limit,
// thread counts, a real kill-and-restart, and gathering results.csv.
#include <gtest/gtest.h>

#include "../common/cli_support.hpp"
#include "../common/csv.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "study/cost.hpp"
#include "study/dry_run.hpp"
#include "study/gather.hpp"
#include "study/sweep.hpp"
#include "stand_in_runner.hpp"

namespace fs = std::filesystem;
namespace st = granlift::study;
using namespace granlift::test_support;

namespace {

fs::path fresh_dir(const std::string& name) { return scratch("sweep-" + name); }

std::map<std::string, std::string> calls_by_case(const fs::path& dir) {
  std::map<std::string, std::string> m;  // case -> "fresh"/"resume" (last call)
  for (const auto& l : read_lines(dir / "calls.txt")) {
    std::istringstream is(l);
    std::string c, mode;
    is >> c >> mode;
    m[c] += (m[c].empty() ? "" : ",") + mode;
  }
  return m;
}

st::SweepOptions options(const fs::path& out, const fs::path& runner, int jobs = 1) {
  st::SweepOptions o;
  o.out = out;
  o.runner = runner;
  o.jobs = jobs;
  o.total_cores = 8;
  o.poll_seconds = 0.01;
  return o;
}

#define EXPECT_HAS(msg, part) EXPECT_NE((msg).find(part), std::string::npos) << "text: " << (msg)

}  // namespace

TEST(Sweep, RunsEveryCaseWritesCaseFilesAndLogs) {
  const auto dir = fresh_dir("fresh");
  const auto runner = write_runner(dir, std::string("echo hello from $case\n") + kWriteSummary);
  const auto s = study_of(3);
  std::ostringstream progress;
  const auto rep = st::run_sweep(s, options(dir / "out", runner, 2), progress);
  EXPECT_EQ(rep.total, 3);
  EXPECT_EQ(rep.succeeded, 3);
  EXPECT_EQ(rep.started, 3);
  EXPECT_TRUE(rep.failed.empty());
  const auto calls = calls_by_case(dir / "out");
  ASSERT_EQ(calls.size(), 3u);
  for (const auto& c : s.cases) {
    EXPECT_EQ(calls.at(c.name), "fresh");
    const auto cdir = dir / "out" / "cases" / c.name;
    // case.toml is the resolved case (readable by load_case) with the threads.
    const auto back = granlift::io::load_case((cdir / "case.toml").string());
    EXPECT_DOUBLE_EQ(back.flow.slip_velocity, c.spec.flow.slip_velocity);
    EXPECT_EQ(back.run.threads, 4);  // 8 cores / 2 jobs
    std::ifstream log(cdir / "log.txt");
    std::string all((std::istreambuf_iterator<char>(log)), {});
    EXPECT_HAS(all, "hello from " + c.name);
    EXPECT_HAS(all, "=== granlift sweep");
  }
  EXPECT_TRUE(fs::exists(dir / "out" / "study.json"));
  EXPECT_HAS(progress.str(), "3/3 done");
  EXPECT_HAS(progress.str(), "ETA");
}

TEST(Sweep, ThreadsAreCoresOverJobsUnlessTheCaseSetsThem) {
  EXPECT_EQ(st::threads_for(granlift::io::CaseSpec{}, 16, 4), 4);
  EXPECT_EQ(st::threads_for(granlift::io::CaseSpec{}, 2, 4), 1);
  granlift::io::CaseSpec c;
  c.run.threads = 3;
  EXPECT_EQ(st::threads_for(c, 16, 4), 3);
  const auto dir = fresh_dir("threads");
  const auto runner = write_runner(dir, kWriteSummary);
  auto s = st::parse_study("[base]\nrun.threads = 3\n", "s.toml", fs::temp_directory_path());
  std::ostringstream progress;
  st::run_sweep(s, options(dir / "out", runner, 1), progress);
  const auto l = read_lines(dir / "out" / "calls.txt");
  ASSERT_EQ(l.size(), 1u);
  EXPECT_EQ(l[0].substr(l[0].size() - 2), " 3");  // OMP_NUM_THREADS=3
}

TEST(Sweep, SkipsFinishedResumesCheckpointedRetriesFailed) {
  const auto dir = fresh_dir("skip");
  const auto runner = write_runner(dir, kWriteSummary);
  const auto s = study_of(4);
  const auto cases = dir / "out" / "cases";
  fs::create_directories(cases / s.cases[0].name);
  std::ofstream(cases / s.cases[0].name / "summary.json") << "{}";
  fs::create_directories(cases / s.cases[1].name);
  std::ofstream(cases / s.cases[1].name / "checkpoint.bin") << "x";
  fs::create_directories(cases / s.cases[2].name);
  std::ofstream(cases / s.cases[2].name / "failed.txt") << "earlier failure";
  std::ostringstream progress;
  const auto rep = st::run_sweep(s, options(dir / "out", runner), progress);
  EXPECT_EQ(rep.skipped, 1);
  EXPECT_EQ(rep.resumed, 1);
  EXPECT_EQ(rep.started, 3);
  const auto calls = calls_by_case(dir / "out");
  EXPECT_EQ(calls.count(s.cases[0].name), 0u);
  EXPECT_EQ(calls.at(s.cases[1].name), "resume");
  EXPECT_EQ(calls.at(s.cases[2].name), "fresh");
  EXPECT_EQ(calls.at(s.cases[3].name), "fresh");
  EXPECT_FALSE(fs::exists(cases / s.cases[2].name / "failed.txt"));
  EXPECT_EQ(st::case_status(cases / s.cases[2].name), "done");
}

TEST(Sweep, FailuresAreReportedWithTheLogAndTheSweepGoesOn) {
  const auto dir = fresh_dir("fail");
  const auto s = study_of(4);
  // case 0: exit 3; case 1: exit 0 but no summary; case 2: killed; case 3: fine.
  const auto runner = write_runner(
      dir, "case \"$case\" in\n"
           "  " + s.cases[0].name + ") echo boom; exit 3 ;;\n"
           "  " + s.cases[1].name + ") exit 0 ;;\n"
           "  " + s.cases[2].name + ") kill -9 $$ ;;\n"
           "esac\n" + kWriteSummary);
  std::ostringstream progress;
  const auto rep = st::run_sweep(s, options(dir / "out", runner, 2), progress);
  ASSERT_EQ(rep.failed.size(), 3u);
  EXPECT_EQ(rep.succeeded, 1);
  const auto all = progress.str();
  EXPECT_HAS(all, s.cases[0].name + ": exit 3 (log: ");
  EXPECT_HAS(all, s.cases[0].name + "/log.txt");
  EXPECT_HAS(all, s.cases[1].name + ": exit 0 but wrote no summary.json");
  EXPECT_HAS(all, s.cases[2].name + ": killed by signal 9");
  const auto cases = dir / "out" / "cases";
  EXPECT_EQ(st::case_status(cases / s.cases[0].name), "failed");
  EXPECT_EQ(st::case_status(cases / s.cases[3].name), "done");
  // A second sweep retries the failed cases only.
  const auto fixed = write_runner(dir, kWriteSummary);
  const auto rep2 = st::run_sweep(s, options(dir / "out", fixed, 2), progress);
  EXPECT_EQ(rep2.skipped, 1);
  EXPECT_EQ(rep2.started, 3);
  EXPECT_TRUE(rep2.failed.empty());
}

TEST(Sweep, NeverRunsMoreThanJobsAtOnce) {
  const auto dir = fresh_dir("jobs");
  // Each run marks itself running, records how many are running, sleeps.
  const auto runner = write_runner(
      dir, "mkdir -p \"$out/../../running\"; touch \"$out/../../running/$case\"\n"
           "ls \"$out/../../running\" | wc -l >> \"$out/../../concurrency.txt\"\n"
           "sleep 0.5\nrm \"$out/../../running/$case\"\n" + std::string(kWriteSummary));
  std::ostringstream progress;
  const auto rep = st::run_sweep(study_of(6), options(dir / "out", runner, 2), progress);
  EXPECT_EQ(rep.succeeded, 6);
  int peak = 0;
  for (const auto& l : read_lines(dir / "out" / "concurrency.txt")) peak = std::max(peak, std::stoi(l));
  EXPECT_EQ(peak, 2);
}

TEST(Sweep, KillMidwayThenRestartResumesAndSkips) {
  const auto dir = fresh_dir("kill");
  const auto s = study_of(4);
  // A run checkpoints at once, works 0.8 s, then writes its summary.
  const auto runner = write_runner(dir, "touch \"$out/checkpoint.bin\"\nsleep 0.8\n" + std::string(kWriteSummary));
  const auto out = dir / "out";
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    std::ostringstream sink;
    try {
      st::run_sweep(s, options(out, runner, 1), sink);
    } catch (...) {
    }
    ::_exit(0);
  }
  // Wait until case 0 is finished and case 1 is running (checkpointed).
  const auto c0 = out / "cases" / s.cases[0].name, c1 = out / "cases" / s.cases[1].name;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!(fs::exists(c0 / "summary.json") && fs::exists(c1 / "checkpoint.bin")) &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_TRUE(fs::exists(c1 / "checkpoint.bin"));
  // While it runs, a second sweep on the same directory is refused.
  std::ostringstream progress;
  try {
    st::run_sweep(s, options(out, runner, 1), progress);
    ADD_FAILURE() << "a second concurrent sweep was not refused";
  } catch (const st::StudyError& e) {
    EXPECT_HAS(std::string(e.what()), "another granlift sweep is running");
  }
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  EXPECT_TRUE(WIFSIGNALED(status));
  // The killed sweep's run dies with it (no late summary from an orphan).
  std::this_thread::sleep_for(std::chrono::milliseconds(1200));
  EXPECT_FALSE(fs::exists(c1 / "summary.json"));
  EXPECT_EQ(st::case_status(c1), "incomplete");

  const auto rep = st::run_sweep(s, options(out, runner, 1), progress);
  EXPECT_EQ(rep.skipped, 1);
  EXPECT_EQ(rep.resumed, 1);
  EXPECT_TRUE(rep.failed.empty());
  const auto calls = calls_by_case(out);
  EXPECT_EQ(calls.at(s.cases[0].name), "fresh");         // not re-run
  EXPECT_EQ(calls.at(s.cases[1].name), "fresh,resume");  // killed, then resumed
  EXPECT_EQ(calls.at(s.cases[2].name), "fresh");
  EXPECT_EQ(calls.at(s.cases[3].name), "fresh");
}

TEST(Sweep, MissingRunnerIsOneErrorBeforeAnyCase) {
  const auto dir = fresh_dir("norunner");
  std::ostringstream progress;
  try {
    st::run_sweep(study_of(2), options(dir / "out", dir / "nope.sh"), progress);
    ADD_FAILURE() << "no error for a missing runner";
  } catch (const st::StudyError& e) {
    EXPECT_HAS(std::string(e.what()), "nope.sh' is not an executable file");
  }
  EXPECT_FALSE(fs::exists(dir / "out" / "calls.txt"));
}

TEST(Gather, FlattensEverySummaryIntoOneTable) {
  const auto dir = fresh_dir("gather");
  const auto cases = dir / "cases";
  auto write = [&](const std::string& name, const std::string& file, const std::string& text) {
    fs::create_directories(cases / name);
    std::ofstream(cases / name / file) << text;
  };
  write("b_full", "summary.json", R"({"case": {"flow": {"pressure": 1000, "slip_velocity": 0.1},
      "intruder": {"motion": "fixed"}}, "version": "0.1.0", "particles": {"total": 161692},
      "measure": {"lift": {"mean": 0.0123, "sem": 0.001}, "drag": {"mean": -0.5}},
      "scaled": {"lift": 1.23, "slip": 1}, "note": "a, \"quoted\" text", "series": [1, 2]})");
  write("a_partial", "summary.json", R"({"case": {"flow": {"pressure": 500}},
      "measure": {"lift": {"mean": -2e-3}, "extra": {"x": true}}})");
  write("c_pending", "case.toml", "[flow]\npressure = 250\n");
  write("d_incomplete", "checkpoint.bin", "x");
  write("e_bad", "summary.json", "{not json");
  write("f_failed", "failed.txt", "exit 3");
  const auto rep = st::gather(dir, nullptr);
  EXPECT_EQ(rep.rows, 6);
  EXPECT_EQ(rep.done, 2);
  ASSERT_EQ(rep.problems.size(), 1u);
  EXPECT_HAS(rep.problems[0], "e_bad");
  const auto l = read_lines(dir / "results.csv");
  ASSERT_EQ(l.size(), 7u);
  const auto header = split_csv(l[0]);
  // Fixed columns, the case in case-file order, then the rest sorted.
  ASSERT_GE(header.size(), 4u);
  EXPECT_EQ(std::vector<std::string>(header.begin(), header.begin() + 4),
            (std::vector<std::string>{"name", "status", "groups", "case.bed.diameter"}));
  auto col = [&](const std::string& h) {
    return std::find(header.begin(), header.end(), h) - header.begin();
  };
  EXPECT_LT(col("case.intruder.motion"), col("case.flow.pressure"));
  EXPECT_LT(col("case.flow.pressure"), col("case.flow.slip_velocity"));
  EXPECT_LT(col("case.output.snapshot_interval"), col("measure.drag.mean"));
  EXPECT_HAS(l[0], "measure.drag.mean,measure.extra.x,measure.lift.mean,measure.lift.sem,note,"
                   "particles.total,scaled.lift,scaled.slip,series,version");
  for (const auto& h : header) EXPECT_FALSE(h.empty()) << l[0];
  // Every row has as many cells as the header; rows sorted by name.
  std::vector<std::map<std::string, std::string>> rows;
  for (std::size_t i = 1; i < l.size(); ++i) {
    const auto cells = split_csv(l[i]);
    ASSERT_EQ(cells.size(), header.size()) << l[i];
    std::map<std::string, std::string> r;
    for (std::size_t k = 0; k < cells.size(); ++k) r[header[k]] = cells[k];
    rows.push_back(r);
  }
  EXPECT_EQ(rows[0]["name"], "a_partial");
  EXPECT_EQ(rows[0]["status"], "done");
  EXPECT_EQ(rows[0]["case.flow.pressure"], "500");
  EXPECT_EQ(rows[0]["case.flow.slip_velocity"], "");  // missing: empty
  EXPECT_EQ(rows[0]["measure.lift.mean"], "-0.002");
  EXPECT_EQ(rows[0]["measure.extra.x"], "true");
  EXPECT_EQ(rows[1]["note"], "a, \"quoted\" text");
  EXPECT_EQ(rows[1]["series"], "[1,2]");
  EXPECT_EQ(rows[1]["measure.lift.sem"], "0.001");
  EXPECT_EQ(rows[1]["particles.total"], "161692");
  EXPECT_EQ(rows[1]["case.intruder.motion"], "fixed");
  EXPECT_EQ(rows[2]["status"], "pending");
  EXPECT_EQ(rows[2]["case.flow.pressure"], "250.0");  // from case.toml, resolved
  EXPECT_EQ(rows[2]["case.bed.diameter"], "0.005");
  EXPECT_EQ(rows[2]["measure.lift.mean"], "");
  EXPECT_EQ(rows[3]["status"], "incomplete");
  EXPECT_EQ(rows[4]["status"], "invalid");
  EXPECT_EQ(rows[5]["status"], "failed");
}

TEST(Gather, GroupsComeFromTheStudy) {
  const auto dir = fresh_dir("gather_groups");
  const auto runner = write_runner(dir, kWriteSummary);
  const auto s = st::parse_study(R"(
[[group]]
name = "a"
[[group.axis]]
key = "flow.slip_velocity_scaled"
values = [1]
[[group]]
name = "b"
[[group.axis]]
key = "flow.slip_velocity_scaled"
values = [1, 2]
)", "s.toml", fs::temp_directory_path());
  std::ostringstream progress;
  st::run_sweep(s, options(dir / "out", runner), progress);
  // Without the study, gather reads DIR/study.json.
  st::gather(dir / "out", nullptr);
  const auto l = read_lines(dir / "out" / "results.csv");
  ASSERT_EQ(l.size(), 3u);
  EXPECT_HAS(l[1] + l[2], ",done,a;b,");
  EXPECT_HAS(l[1] + l[2], ",done,b,");
}

TEST(DryRun, ListsCasesCostsAndTotal) {
  const auto s = study_of(2);
  std::ostringstream out;
  st::print_dry_run(s, 1e6, out);
  const auto text = out.str();
  EXPECT_HAS(text, s.cases[0].name);
  EXPECT_HAS(text, "flow.slip_velocity_scaled=1");
  const auto e = st::estimate_cost(s.cases[0].spec, 1e6);
  EXPECT_HAS(text, st::format_duration(e.seconds));
  EXPECT_HAS(text, "total: 2 cases");
  EXPECT_HAS(text, st::format_duration(2 * e.seconds));
  EXPECT_EQ(text.find("left to run"), std::string::npos);
  // With a sweep directory: each case's status and what is left.
  const auto dir = fresh_dir("dry_status");
  fs::create_directories(dir / "cases" / s.cases[0].name);
  std::ofstream(dir / "cases" / s.cases[0].name / "summary.json") << "{}";
  std::ostringstream out2;
  st::print_dry_run(s, 1e6, out2, dir);
  EXPECT_HAS(out2.str(), "done");
  EXPECT_HAS(out2.str(), "pending");
  EXPECT_HAS(out2.str(), "left to run in " + dir.string() + ": 1 cases, " + st::format_duration(e.seconds));
}

TEST(Sweep, ACheckpointedCaseKeepsItsCaseFileAndThreads) {
  // A checkpoint resumes only the case it was written with, run.threads
  // included: another --jobs (or machine) must not rewrite its case.toml.
  const auto dir = fresh_dir("keepthreads");
  const auto runner = write_runner(dir, kWriteSummary);
  const auto s = study_of(2);
  std::ostringstream progress;
  auto o = options(dir / "out", runner, 1);
  o.total_cores = 3;  // 3 threads per run
  const auto c0 = dir / "out" / "cases" / s.cases[0].name;
  fs::create_directories(c0);
  std::ofstream(c0 / "case.toml") << st::case_file_text(s, s.cases[0], 5);
  std::ofstream(c0 / "checkpoint.bin") << "x";
  const std::string before = granlift::test_support::slurp(c0 / "case.toml");
  st::run_sweep(s, o, progress);
  EXPECT_EQ(granlift::test_support::slurp(c0 / "case.toml"), before);
  const auto calls = read_lines(dir / "out" / "calls.txt");
  ASSERT_EQ(calls.size(), 2u);
  EXPECT_EQ(calls[0], s.cases[0].name + " resume 5");
  EXPECT_EQ(calls[1], s.cases[1].name + " fresh 3");
  EXPECT_EQ(st::checkpointed_threads(c0), 5);
  EXPECT_FALSE(st::checkpointed_threads(dir / "out" / "cases" / s.cases[1].name));
}

TEST(Sweep, ACaseRunningElsewhereIsLeftAloneAndReported) {
  // A Slurm task of the same DIR (study/prepare.hpp) holds the case's
  // .run.lock while it runs: the sweep must not start a second run of it.
  const auto dir = fresh_dir("busy");
  const auto runner = write_runner(dir, kWriteSummary);
  const auto s = study_of(2);
  const auto c0 = dir / "out" / "cases" / s.cases[0].name;
  fs::create_directories(c0);
  const int fd = ::open((c0 / st::kRunLockFile).c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX), 0);
  std::ostringstream progress;
  const auto rep = st::run_sweep(s, options(dir / "out", runner, 1), progress);
  ::close(fd);
  ASSERT_EQ(rep.failed.size(), 1u);
  EXPECT_HAS(rep.failed[0], s.cases[0].name + ": another run holds ");
  EXPECT_HAS(progress.str(), "[sweep] BUSY ");
  EXPECT_EQ(rep.started, 1);
  EXPECT_EQ(rep.succeeded, 1);
  EXPECT_FALSE(fs::exists(c0 / "failed.txt"));  // it is not failed: it runs elsewhere
  const auto calls = read_lines(dir / "out" / "calls.txt");
  ASSERT_EQ(calls.size(), 1u);
  EXPECT_EQ(calls[0].rfind(s.cases[1].name + " fresh", 0), 0u);
  // Released: the next sweep runs it.
  const auto again = st::run_sweep(s, options(dir / "out", runner, 1), progress);
  EXPECT_TRUE(again.failed.empty());
  EXPECT_EQ(read_lines(dir / "out" / "calls.txt").size(), 2u);
}

// `granlift sweep`: the real binary with a stand-in runner (GRANLIFT_RUNNER,
// a shell script playing `granlift run`): bad arguments (exit 2), dry run,
// a full sweep, failures (exit 1), --gather-only, the default runner being
// the binary itself, and a real kill-and-restart of the sweep process.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../common/cli_support.hpp"
#include "../common/tiny_case.hpp"

namespace {

namespace fs = std::filesystem;

struct SweepRun {
  int rc = -1;
  std::string out;  // stdout + stderr
};

SweepRun sh(const std::string& cmd) {
  const auto c = ::granlift::test_support::capture(cmd);
  return {c.rc, c.out};
}

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

SweepRun sweep(const std::string& args, const fs::path& runner = {}) {
  std::string env = runner.empty() ? "env -u GRANLIFT_RUNNER " : "GRANLIFT_RUNNER=" + q(runner) + " ";
  return sh(env + q(GRANLIFT_BINARY) + " sweep " + args);
}

fs::path sweep_dir(const std::string& name) {
  const auto d = fs::temp_directory_path() / ("granlift_sweep_cli_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Appends "<case> <fresh|resume>" to DIR/calls.txt, then runs `body`.
fs::path stand_in(const fs::path& dir, const std::string& body) {
  const fs::path p = dir / "runner.sh";
  std::ofstream(p) << "#!/bin/sh\nout=\"$4\"; case=$(basename \"$out\"); mode=fresh\n"
                      "[ \"$5\" = --resume ] && mode=resume\n"
                      "echo \"$case $mode\" >> \"$out/../../calls.txt\"\n"
                   << body << "\n";
  fs::permissions(p, fs::perms::owner_all);
  return p;
}

const char* kSummary =
    "printf '{\"case\": {\"flow\": {\"slip_velocity\": 0.1}}, \"measure\": {\"lift\": {\"mean\": 0.05, "
    "\"sem\": 0.01}}, \"scaled\": {\"lift\": 0.5}}' > \"$out/summary.json\"\n";

fs::path study_file(const fs::path& dir, int n) {
  std::string values;
  for (int i = 0; i < n; ++i) values += (i ? ", " : "") + std::to_string(i);
  const fs::path p = dir / "study.toml";
  std::ofstream(p) << "[base]\nintruder.size_ratio = 1\n[[axis]]\nkey = \"flow.slip_velocity_scaled\"\n"
                      "values = [" << values << "]\n";
  return p;
}

using ::granlift::test_support::read_lines;

// The tiny study of tests/data with a 0.002 s measure phase: 2 samples per
// case, too few for a standard error.
std::string tiny_study() { return ::granlift::test_support::tiny_study_toml(0.002); }

#define EXPECT_HAS(text, part) EXPECT_NE((text).find(part), std::string::npos) << "output: " << (text)

}  // namespace

TEST(SweepCli, BadArgumentsExitTwoNamingTheFlag) {
  const auto dir = sweep_dir("args");
  const auto study = study_file(dir, 2);
  auto r = sweep("");
  EXPECT_EQ(r.rc, 2);
  EXPECT_HAS(r.out, "study");
  r = sweep(q(study) + " --out " + q(dir / "o") + " --jobs 0");
  EXPECT_EQ(r.rc, 2);
  EXPECT_HAS(r.out, "--jobs");
  r = sweep(q(study) + " --out " + q(dir / "o") + " --jobs two");
  EXPECT_EQ(r.rc, 2);
  EXPECT_HAS(r.out, "--jobs");
  r = sweep(q(study));
  EXPECT_EQ(r.rc, 2);
  EXPECT_HAS(r.out, "--out");
  r = sweep(q(study) + " --dry-run --rate -1");
  EXPECT_EQ(r.rc, 2);
  EXPECT_HAS(r.out, "--rate");
  r = sweep(q(study) + " --out x --dry-run --gather-only");
  EXPECT_EQ(r.rc, 2);
  EXPECT_HAS(r.out, "--gather-only");
  r = sweep(q(dir / "missing.toml") + " --dry-run");
  EXPECT_EQ(r.rc, 2);
  EXPECT_HAS(r.out, "cannot read study file");
  std::ofstream(dir / "bad.toml") << "[[axis]]\nkey = \"flow.pressure\"\nvalues = [-5]\n";
  r = sweep(q(dir / "bad.toml") + " --dry-run");
  EXPECT_EQ(r.rc, 2);
  EXPECT_HAS(r.out, "flow.pressure = -5: must be > 0 (Pa)");
  EXPECT_FALSE(fs::exists(dir / "o"));
}

TEST(SweepCli, DryRunListsTheExampleStudyAndRunsNothing) {
  const auto dir = sweep_dir("dry");
  const auto r = sweep(q(fs::path(GRANLIFT_TEST_SOURCE_DIR) / "examples/small-study.toml") +
                       " --out " + q(dir / "o") + " --dry-run");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_HAS(r.out, "5 cases");
  EXPECT_HAS(r.out, "size_ratio=1__slip_velocity_scaled=0.5__length=8__width=8__height=12__");
  EXPECT_HAS(r.out, "total: 5 cases");
  EXPECT_FALSE(fs::exists(dir / "o"));
  // The full paper study expands too.
  const auto p = sweep(q(fs::path(GRANLIFT_TEST_SOURCE_DIR) / "examples/paper-study.toml") + " --dry-run");
  EXPECT_EQ(p.rc, 0) << p.out;
  EXPECT_HAS(p.out, "total: ");
}

TEST(SweepCli, RunsGathersAndGatherOnlyRewritesResults) {
  const auto dir = sweep_dir("run");
  const auto runner = stand_in(dir, kSummary);
  const auto out = dir / "o";
  auto r = sweep(q(study_file(dir, 3)) + " --out " + q(out) + " --jobs 2", runner);
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_HAS(r.out, "3/3 done");
  EXPECT_HAS(r.out, "results.csv: 3 rows, 3 with results");
  // The stand-in's summaries have no scaled lift: no data sets to fit.
  EXPECT_HAS(r.out, "fits.csv: 0 data sets (3 finished runs without scaled lift and slip left out)");
  auto rows = read_lines(out / "results.csv");
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0].rfind("name,status,groups,", 0), 0u);
  EXPECT_HAS(rows[0], "measure.lift.mean");
  EXPECT_HAS(rows[1], ",done,main,");
  fs::remove(out / "results.csv");
  r = sweep(q(dir / "study.toml") + " --out " + q(out) + " --gather-only", runner);
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_EQ(read_lines(out / "results.csv"), rows);
  EXPECT_EQ(read_lines(out / "calls.txt").size(), 3u);  // nothing re-run
  // A second full sweep skips everything.
  r = sweep(q(dir / "study.toml") + " --out " + q(out), runner);
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_HAS(r.out, "3 finished already");
  EXPECT_EQ(read_lines(out / "calls.txt").size(), 3u);
}

TEST(SweepCli, FailedCasesGiveExitOneAndTheLogPath) {
  const auto dir = sweep_dir("fail");
  const auto runner = stand_in(dir, "echo 'simulated crash' >&2; exit 3\n");
  const auto r = sweep(q(study_file(dir, 2)) + " --out " + q(dir / "o"), runner);
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_HAS(r.out, "FAILED");
  EXPECT_HAS(r.out, "exit 3 (log: ");
  EXPECT_HAS(r.out, "log.txt");
  EXPECT_HAS(r.out, "2 failed");
  const auto rows = read_lines(dir / "o" / "results.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_HAS(rows[1], ",failed,");
}

TEST(SweepCli, EndToEndWithTheRealRunner) {
  // No GRANLIFT_RUNNER: the sweep runs this binary's own `granlift run` on
  // tiny cases (128 particles, 400 steps: well under a second each).
  const auto dir = sweep_dir("self");
  std::ofstream(dir / "tiny.toml") << tiny_study();
  const auto r = sh("timeout 300 env -u GRANLIFT_RUNNER " + q(GRANLIFT_BINARY) + " sweep " +
                    q(dir / "tiny.toml") + " --out " + q(dir / "o") + " --jobs 2");
  std::vector<fs::path> logs;
  for (const auto& e : fs::directory_iterator(dir / "o" / "cases")) logs.push_back(e.path() / "log.txt");
  ASSERT_EQ(logs.size(), 2u);
  const auto lines = read_lines(logs[0]);
  ASSERT_FALSE(lines.empty());
  EXPECT_HAS(lines[0], fs::canonical(GRANLIFT_BINARY).string() + " run ");
  EXPECT_HAS(lines[0], "case.toml --out ");
  EXPECT_EQ(r.rc, 0) << r.out;
  const auto rows = read_lines(dir / "o" / "results.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_HAS(rows[0], "case.flow.slip_velocity_scaled");
  EXPECT_HAS(rows[0], "measure.lift.mean");
  EXPECT_HAS(rows[1], ",done,");
  EXPECT_HAS(rows[2], ",done,");
  // One data set (the two slips of the R = 1 curve); one positive slip (and
  // 2 samples, too few for a standard error) is too few for either fit.
  EXPECT_HAS(r.out, "fits.csv: 1 data sets");
  const auto fits = read_lines(dir / "o" / "fits.csv");
  ASSERT_EQ(fits.size(), 2u);
  EXPECT_EQ(fits[0].rfind("set,shear_rate,pressure,size_ratio,motion,rotation,", 0), 0u) << fits[0];
  EXPECT_EQ(fits[1].rfind("g5_P1000_R1_fixed_none_w0,5,1000,1,fixed,none,0,", 0), 0u) << fits[1];
  EXPECT_HAS(fits[1], ",2,,,,,,,,,,,");
  EXPECT_HAS(fits[1], "fewer than 3 points for the parabola; fewer than 2 points for the line");
  EXPECT_TRUE(fs::exists(dir / "o" / "fits.units.json"));
  // Provenance beside the table, not in its columns: the gathering build and
  // each case's summary.json provenance, by name.
  EXPECT_EQ(rows[0].find("provenance"), std::string::npos) << rows[0];
  std::ifstream pf(dir / "o" / "results.provenance.json");
  const auto prov = nlohmann::json::parse(pf);
  EXPECT_EQ(prov["gathered_by"]["version"], GRANLIFT_VERSION);
  EXPECT_HAS(prov["gathered_by"]["command_line"].get<std::string>(), " sweep ");
  ASSERT_EQ(prov["cases"].size(), 2u);
  for (const auto& [name, p] : prov["cases"].items()) {
    EXPECT_EQ(p["git_commit"], prov["gathered_by"]["git_commit"]) << name;
    EXPECT_HAS(p["command_line"].get<std::string>(), " run ");
  }
}

TEST(SweepCli, KillTheSweepThenRestartIt) {
  const auto dir = sweep_dir("kill");
  const auto runner = stand_in(dir, "touch \"$out/checkpoint.bin\"\nsleep 1\n" + std::string(kSummary));
  const auto study = study_file(dir, 4);
  const auto out = dir / "o";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    ::setenv("GRANLIFT_RUNNER", runner.c_str(), 1);
    ::execl(GRANLIFT_BINARY, GRANLIFT_BINARY, "sweep", study.c_str(), "--out", out.c_str(), "--jobs",
            "1", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Kill it once the first case is done and the second one is running.
  auto calls = [&] { return read_lines(out / "calls.txt"); };
  auto summaries = [&] {
    int n = 0;
    if (fs::exists(out / "cases"))
      for (const auto& e : fs::directory_iterator(out / "cases")) n += fs::exists(e.path() / "summary.json");
    return n;
  };
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!(summaries() == 1 && calls().size() == 2) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_EQ(calls().size(), 2u);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));  // let it checkpoint
  ::kill(pid, SIGKILL);
  int st = 0;
  ::waitpid(pid, &st, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // an orphan would finish by now
  EXPECT_EQ(summaries(), 1);
  const auto before = calls();

  const auto r = sweep(q(study) + " --out " + q(out) + " --jobs 1", runner);
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_HAS(r.out, "1 finished already, 1 to resume, 2 to start");
  const auto after = calls();
  ASSERT_EQ(after.size(), 5u);
  std::map<std::string, std::string> mode;
  for (const auto& l : after) {
    const auto sp = l.find(' ');
    mode[l.substr(0, sp)] += (mode[l.substr(0, sp)].empty() ? "" : ",") + l.substr(sp + 1);
  }
  const std::string first = before[0].substr(0, before[0].find(' '));
  const std::string killed = before[1].substr(0, before[1].find(' '));
  EXPECT_EQ(mode[first], "fresh");           // finished: not re-run
  EXPECT_EQ(mode[killed], "fresh,resume");   // killed: resumed
  EXPECT_EQ(mode.size(), 4u);
  EXPECT_EQ(read_lines(out / "results.csv").size(), 5u);
}

TEST(SweepCli, PrepareArgumentsAreCheckedAndNamed) {
  const auto dir = sweep_dir("prepargs");
  const auto study = study_file(dir, 2);
  const std::string s = q(study);
  for (const auto& [args, flag] : std::vector<std::pair<std::string, std::string>>{
           {" --prepare " + q(dir / "p") + " --out " + q(dir / "o"), "--out"},
           {" --prepare " + q(dir / "p") + " --jobs 2", "--jobs"},
           {" --prepare " + q(dir / "p") + " --dry-run", "--dry-run"},
           {" --prepare " + q(dir / "p") + " --gather-only", "--gather-only"},
           {" --out " + q(dir / "o") + " --ranks 2", "--ranks"},
           {" --out " + q(dir / "o") + " --threads 2", "--threads"},
           {" --prepare " + q(dir / "p") + " --ranks 0", "--ranks"},
           {" --prepare " + q(dir / "p") + " --threads x", "--threads"}}) {
    const auto r = sweep(s + args);
    EXPECT_EQ(r.rc, 2) << args << ": " << r.out;
    EXPECT_HAS(r.out, flag);
  }
  EXPECT_FALSE(fs::exists(dir / "p"));
  EXPECT_FALSE(fs::exists(dir / "o"));
  // A path that #SBATCH lines cannot hold: exit 1, naming it.
  const auto r = sweep(s + " --prepare " + q(dir / "a b"));
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_HAS(r.out, "--prepare " + (dir / "a b").string());
}

TEST(SweepCli, PreparedCommandListRunsTheRealBinaryAndGatherFindsTheResults) {
  // The GNU parallel path without GNU parallel: each line of commands.txt
  // run as a shell command, as parallel runs it; the case script calls this
  // binary's own `granlift run` on tiny cases.
  const auto dir = sweep_dir("prepself");
  std::ofstream(dir / "tiny.toml") << tiny_study();
  const auto p = dir / "p";
  auto r = sweep(q(dir / "tiny.toml") + " --prepare " + q(p) + " --threads 1");
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_HAS(r.out, "prepared 2 cases in " + p.string() + ": 0 finished already, 0 to resume, 2 to start");
  EXPECT_HAS(r.out, "sbatch " + p.string() + "/sweep.sbatch");
  EXPECT_HAS(r.out, "parallel --jobs N < " + p.string() + "/commands.txt");
  const auto script = ::granlift::test_support::slurp(p / "run_case.sh");
  EXPECT_HAS(script, "granlift=${GRANLIFT_RUNNER:-'" + fs::canonical(GRANLIFT_BINARY).string() + "'}");
  const auto cmds = read_lines(p / "commands.txt");
  ASSERT_EQ(cmds.size(), 2u);
  for (const auto& c : cmds) {
    const auto run = sh("timeout 300 env -u GRANLIFT_RUNNER sh -c " + q(c));
    EXPECT_EQ(run.rc, 0) << c << ": " << run.out;
    EXPECT_HAS(run.out, ": done");
  }
  r = sweep(q(dir / "tiny.toml") + " --out " + q(p) + " --gather-only");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_HAS(r.out, "results.csv: 2 rows, 2 with results");
  // Prepared again: both finished, and their tasks would skip them.
  r = sweep(q(dir / "tiny.toml") + " --prepare " + q(p));
  EXPECT_HAS(r.out, "2 finished already, 0 to resume, 0 to start");
  const auto again = sh("env -u GRANLIFT_RUNNER sh -c " + q(cmds[0]));
  EXPECT_EQ(again.rc, 0);
  EXPECT_HAS(again.out, "finished already");
}

// --groups runs the named groups' cases alone, in the order given; the
// gather reads every case of the study that DIR holds.
TEST(SweepCli, GroupsRunOnlyTheirCasesAndUnknownNamesAreRefused) {
  const auto dir = sweep_dir("groups");
  const auto runner = stand_in(dir, kSummary);
  const fs::path study = dir / "study.toml";
  std::ofstream(study) << "[base]\nintruder.size_ratio = 1\n"
                          "[[group]]\nname = \"low\"\n[[group.axis]]\n"
                          "key = \"flow.slip_velocity_scaled\"\nvalues = [0, 1]\n"
                          "[[group]]\nname = \"high\"\n[[group.axis]]\n"
                          "key = \"flow.slip_velocity_scaled\"\nvalues = [3]\n";
  const auto dry = sweep(q(study) + " --dry-run --groups high");
  EXPECT_EQ(dry.rc, 0) << dry.out;
  EXPECT_HAS(dry.out, "total: 1 cases");
  const auto out = dir / "o";
  const auto r = sweep(q(study) + " --out " + q(out) + " --groups high", runner);
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_HAS(r.out, "1/1 done");
  EXPECT_HAS(r.out, "results.csv: 1 rows, 1 with results");
  int done = 0;
  for (const auto& e : fs::directory_iterator(out / "cases"))
    if (fs::exists(e.path() / "summary.json")) {
      ++done;
      EXPECT_HAS(e.path().filename().string(), "slip_velocity_scaled=3__");
    }
  EXPECT_EQ(done, 1);
  const auto bad = sweep(q(study) + " --out " + q(out) + " --groups high,middle", runner);
  EXPECT_EQ(bad.rc, 2) << bad.out;
  EXPECT_HAS(bad.out, "no group \"middle\"");
  EXPECT_HAS(bad.out, "its groups are: low, high");
}

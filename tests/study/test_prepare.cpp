// `granlift sweep --prepare`: the files it writes, and its scripts run for
// real with a stand-in runner (a shell script playing `granlift run`): the
// case script's skip / resume / fresh / failure rules, the Slurm array
// script outside Slurm (SLURM_ARRAY_TASK_ID set by hand), the command list
// run line by line as GNU parallel runs it, and re-preparing a started study.
// tests/study/slurm_study_test.sh runs the same on a real Slurm.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../common/cli_support.hpp"
#include "io/case.hpp"
#include "study/gather.hpp"
#include "study/prepare.hpp"
#include "study/sweep.hpp"
#include "stand_in_runner.hpp"

namespace fs = std::filesystem;
namespace st = granlift::study;
using namespace granlift::test_support;

namespace {

fs::path fresh_dir(const std::string& name) { return scratch("prepare-" + name); }

st::PrepareOptions options(const fs::path& out, const fs::path& runner, int ranks = 1, int threads = 1) {
  st::PrepareOptions o;
  o.out = out;
  o.runner = runner;
  o.ranks = ranks;
  o.threads = threads;
  return o;
}

// Runs a shell command (no GRANLIFT_RUNNER from outside); stdout + stderr.
CommandResult sh(const std::string& cmd) {
  return capture("env -u GRANLIFT_RUNNER " + cmd);
}

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

#define EXPECT_HAS(text, part) EXPECT_NE((text).find(part), std::string::npos) << "text: " << (text)
#define EXPECT_HASNT(text, part) EXPECT_EQ((text).find(part), std::string::npos) << "text: " << (text)

}  // namespace

TEST(Prepare, WritesEveryCaseTheCaseListTheArrayScriptAndTheCommandList) {
  const auto dir = fresh_dir("files");
  const auto runner = write_runner(dir, kWriteSummary);
  const auto s = study_of(3);
  const auto rep = st::prepare_study(s, options(dir / "out", runner, 1, 2));
  EXPECT_EQ(rep.total, 3);
  EXPECT_EQ(rep.to_start, 3);
  EXPECT_EQ(rep.finished + rep.to_resume, 0);
  const auto out = dir / "out";
  std::vector<std::string> names;
  for (const auto& c : s.cases) {
    names.push_back(c.name);
    const auto back = granlift::io::load_case((out / "cases" / c.name / "case.toml").string());
    EXPECT_DOUBLE_EQ(back.flow.slip_velocity, c.spec.flow.slip_velocity);
    EXPECT_EQ(back.run.threads, 2);  // --threads
  }
  EXPECT_EQ(read_lines(out / "cases.txt"), names);  // array task i = line i + 1, in study order
  const auto cmds = read_lines(out / "commands.txt");
  ASSERT_EQ(cmds.size(), 3u);
  EXPECT_EQ(cmds[1], "bash " + q(out / "run_case.sh") + " " + q(names[1]));
  EXPECT_TRUE(fs::exists(out / "study.json"));
  EXPECT_TRUE(fs::is_directory(out / "slurm"));  // sbatch needs --output's folder to exist
  const std::string sb = slurp(out / "sweep.sbatch");
  EXPECT_EQ(sb.rfind("#!/bin/bash\n", 0), 0u);
  EXPECT_HAS(sb, "\n#SBATCH --array=0-2\n");
  EXPECT_HAS(sb, "\n#SBATCH --ntasks=1\n");
  EXPECT_HAS(sb, "\n#SBATCH --cpus-per-task=2\n");
  EXPECT_HAS(sb, "\n#SBATCH --output=" + out.string() + "/slurm/%A_%a.out\n");
  EXPECT_HAS(sb, "exec bash " + q(out / "run_case.sh") + " \"$name\"");
  const std::string rc = slurp(out / "run_case.sh");
  EXPECT_HAS(rc, "granlift=${GRANLIFT_RUNNER:-" + q(runner) + "}");
  EXPECT_HAS(rc, "cmd=(\"$granlift\" run ");  // one rank: no mpirun
  EXPECT_HAS(rc, "OMP_NUM_THREADS=2 ");
  EXPECT_HASNT(rc, "mpirun");
  EXPECT_NE(fs::status(out / "run_case.sh").permissions() & fs::perms::owner_exec, fs::perms::none);
}

TEST(Prepare, SeveralRanksRunUnderMpirunWithTheirThreadsBound) {
  const auto dir = fresh_dir("mpi");
  const auto runner = write_runner(dir, kWriteSummary);
  st::prepare_study(study_of(2), options(dir / "out", runner, 4, 2));
  const std::string sb = slurp(dir / "out" / "sweep.sbatch");
  EXPECT_HAS(sb, "\n#SBATCH --ntasks=4\n");
  EXPECT_HAS(sb, "\n#SBATCH --cpus-per-task=2\n");
  EXPECT_HAS(slurp(dir / "out" / "run_case.sh"),
             "cmd=(mpirun -np 4 -x OMP_NUM_THREADS --map-by slot:PE=2 \"$granlift\" run ");
  st::prepare_study(study_of(2), options(dir / "out2", runner, 3, 1));
  EXPECT_HAS(slurp(dir / "out2" / "run_case.sh"), "cmd=(mpirun -np 3 -x OMP_NUM_THREADS \"$granlift\" run ");
}

TEST(Prepare, TheCaseScriptSkipsFinishedResumesCheckpointedAndStartsTheRest) {
  const auto dir = fresh_dir("rules");
  const auto runner = write_runner(dir, kWriteSummary);
  const auto s = study_of(3);
  const auto out = dir / "out";
  st::prepare_study(s, options(out, runner, 1, 3));
  const auto c0 = out / "cases" / s.cases[0].name;
  const auto c1 = out / "cases" / s.cases[1].name;
  std::ofstream(c0 / "summary.json") << "{}";
  std::ofstream(c1 / "checkpoint.bin") << "x";
  std::ofstream(c1 / "failed.txt") << "an earlier failure";
  for (const auto& c : s.cases) {
    const auto r = sh("bash " + q(out / "run_case.sh") + " " + q(c.name));
    EXPECT_EQ(r.rc, 0) << r.out;
  }
  EXPECT_EQ(slurp(c0 / "summary.json"), "{}");  // not re-run
  const auto calls = read_lines(out / "calls.txt");
  ASSERT_EQ(calls.size(), 2u);
  EXPECT_EQ(calls[0], s.cases[1].name + " resume 3");
  EXPECT_EQ(calls[1], s.cases[2].name + " fresh 3");
  EXPECT_FALSE(fs::exists(c1 / "failed.txt"));
  EXPECT_HAS(slurp(c1 / "log.txt"), "=== granlift sweep task ");
  EXPECT_HAS(slurp(c1 / "log.txt"), "--resume");
  // Finished now: a second pass runs nothing and says so.
  const auto again = sh("bash " + q(out / "run_case.sh") + " " + q(s.cases[2].name));
  EXPECT_EQ(again.rc, 0);
  EXPECT_HAS(again.out, "finished already");
  EXPECT_EQ(read_lines(out / "calls.txt").size(), 2u);
  // An unknown name is bad input.
  const auto bad = sh("bash " + q(out / "run_case.sh") + " no_such_case");
  EXPECT_EQ(bad.rc, 2);
  EXPECT_HAS(bad.out, "no case 'no_such_case'");
}

TEST(Prepare, AFailedRunLeavesFailedTxtAndTheExitStatus) {
  const auto dir = fresh_dir("fail");
  const auto s = study_of(2);
  const auto out = dir / "out";
  st::prepare_study(s, options(out, write_runner(dir, "echo crash >&2; exit 3")));
  auto r = sh("bash " + q(out / "run_case.sh") + " " + q(s.cases[0].name));
  EXPECT_EQ(r.rc, 3);
  EXPECT_HAS(r.out, "FAILED: exit 3");
  const auto c0 = out / "cases" / s.cases[0].name;
  EXPECT_HAS(slurp(c0 / "failed.txt"), "exit 3 (log: ");
  EXPECT_HAS(slurp(c0 / "log.txt"), "crash");
  EXPECT_EQ(st::case_status(c0), "failed");
  // Exit 0 without a summary is a failure too.
  st::prepare_study(s, options(out, write_runner(dir, "exit 0")));
  r = sh("bash " + q(out / "run_case.sh") + " " + q(s.cases[1].name));
  EXPECT_EQ(r.rc, 1);
  EXPECT_HAS(slurp(out / "cases" / s.cases[1].name / "failed.txt"), "exit 0 but wrote no summary.json");
}

TEST(Prepare, ACaseRunsOnceAtATime) {
  // A second task of the same case, or a local sweep running it, holds its
  // .run.lock: the case script leaves it alone and says so.
  const auto dir = fresh_dir("lock");
  const auto s = study_of(1);
  const auto out = dir / "out";
  st::prepare_study(s, options(out, write_runner(dir, kWriteSummary)));
  const auto c0 = out / "cases" / s.cases[0].name;
  const int fd = ::open((c0 / st::kRunLockFile).c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX), 0);
  auto r = sh("bash " + q(out / "run_case.sh") + " " + q(s.cases[0].name));
  EXPECT_EQ(r.rc, 1);
  EXPECT_HAS(r.out, "another run holds " + (c0 / ".run.lock").string());
  EXPECT_FALSE(fs::exists(out / "calls.txt"));
  EXPECT_FALSE(fs::exists(c0 / "failed.txt"));
  ::close(fd);
  r = sh("bash " + q(out / "run_case.sh") + " " + q(s.cases[0].name));
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_EQ(read_lines(out / "calls.txt").size(), 1u);
}

TEST(Prepare, TheArrayScriptRunsLineIPlusOneOfTheCaseList) {
  const auto dir = fresh_dir("array");
  const auto s = study_of(3);
  const auto out = dir / "out";
  st::prepare_study(s, options(out, write_runner(dir, kWriteSummary)));
  auto r = sh("SLURM_ARRAY_JOB_ID=77 SLURM_ARRAY_TASK_ID=2 bash " + q(out / "sweep.sbatch"));
  EXPECT_EQ(r.rc, 0) << r.out;
  ASSERT_EQ(read_lines(out / "calls.txt").size(), 1u);
  EXPECT_EQ(read_lines(out / "calls.txt")[0], s.cases[2].name + " fresh 1");
  EXPECT_HAS(slurp(out / "cases" / s.cases[2].name / "log.txt"), "(slurm job 77_2)");
  r = sh("SLURM_ARRAY_TASK_ID=3 bash " + q(out / "sweep.sbatch"));
  EXPECT_EQ(r.rc, 2);
  EXPECT_HAS(r.out, "array task 3 has no line");
}

TEST(Prepare, TheCommandListRunLineByLineFinishesTheStudyForGather) {
  const auto dir = fresh_dir("parallel");
  const auto s = study_of(3);
  const auto out = dir / "out";
  st::prepare_study(s, options(out, write_runner(dir, kWriteSummary)));
  // GNU parallel runs each line as a shell command.
  for (const auto& l : read_lines(out / "commands.txt")) {
    const auto r = sh("sh -c " + q(l));
    EXPECT_EQ(r.rc, 0) << l << ": " << r.out;
  }
  const auto g = st::gather(out, &s);
  EXPECT_EQ(g.rows, 3);
  EXPECT_EQ(g.done, 3);
  const auto rows = read_lines(out / "results.csv");
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0].rfind("name,status,groups,", 0), 0u);
  for (int i = 1; i <= 3; ++i) EXPECT_HAS(rows[i], ",done,main,");
}

TEST(Prepare, PreparingAgainCountsWhatIsLeftAndKeepsACheckpointsThreads) {
  const auto dir = fresh_dir("again");
  const auto runner = write_runner(dir, kWriteSummary);
  const auto s = study_of(3);
  const auto out = dir / "out";
  st::prepare_study(s, options(out, runner, 1, 2));
  const auto c0 = out / "cases" / s.cases[0].name;
  const auto c1 = out / "cases" / s.cases[1].name;
  std::ofstream(c0 / "summary.json") << "{}";
  std::ofstream(c1 / "checkpoint.bin") << "x";
  const std::string c0_case = slurp(c0 / "case.toml");
  const auto rep = st::prepare_study(s, options(out, runner, 1, 4));
  EXPECT_EQ(rep.finished, 1);
  EXPECT_EQ(rep.to_resume, 1);
  EXPECT_EQ(rep.to_start, 1);
  // The checkpoint was written with 2 threads and resumes only that case.
  ASSERT_EQ(rep.kept_threads.size(), 1u);
  EXPECT_EQ(rep.kept_threads[0], s.cases[1].name + " (2 threads)");
  EXPECT_EQ(granlift::io::load_case((c1 / "case.toml").string()).run.threads, 2);
  EXPECT_EQ(granlift::io::load_case((out / "cases" / s.cases[2].name / "case.toml").string()).run.threads, 4);
  EXPECT_EQ(slurp(c0 / "case.toml"), c0_case);  // finished: untouched
  EXPECT_EQ(read_lines(out / "cases.txt").size(), 3u);   // every case keeps its array index
}

TEST(Prepare, RefusesWhatSlurmCannotTakeAndALockedDirectory) {
  const auto dir = fresh_dir("bad");
  const auto runner = write_runner(dir, kWriteSummary);
  try {
    st::prepare_study(study_of(1), options(dir / "with space", runner));
    FAIL() << "no error";
  } catch (const st::StudyError& e) {
    EXPECT_HAS(std::string(e.what()), "--prepare " + (dir / "with space").string());
    EXPECT_HAS(std::string(e.what()), "' '");
  }
  EXPECT_FALSE(fs::exists(dir / "with space"));
  EXPECT_THROW(st::prepare_study(study_of(1), options(dir / "o", runner, 0)), st::StudyError);
  EXPECT_THROW(st::prepare_study(study_of(1), options(dir / "o", dir / "missing-runner")), st::StudyError);
  fs::create_directories(dir / "held");
  const auto held = st::lock_study_dir(dir / "held");  // a sweep running there
  try {
    st::prepare_study(study_of(1), options(dir / "held", runner));
    FAIL() << "no error";
  } catch (const st::StudyError& e) {
    EXPECT_HAS(std::string(e.what()), "another granlift sweep is running");
  }
}

// `mpirun -np N granlift run` end to end on a tiny cell: rank 0 writes the
// outputs a single process writes, with lift, drag and wall pressure within
// two combined standard errors of the single process's; a run killed with
// SIGKILL and resumed with the same ranks ends bitwise as the uninterrupted
// one; another rank count resumes too (with a note). Built with MPI only.
#include <gtest/gtest.h>

#ifdef GRANLIFT_MPIEXEC
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "../common/cli_support.hpp"
#include "../common/tiny_case.hpp"

namespace fs = std::filesystem;
using namespace granlift;

namespace {

using test_support::tiny_case_toml;

// mpirun as root on a machine with fewer cores than ranks, shared with
// other jobs (waiting ranks yield their core).
std::string mpirun(int ranks) {
  return "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_mpi_yield_when_idle=1 "
         "OMP_WAIT_POLICY=passive " +
         std::string(GRANLIFT_MPIEXEC) + " --oversubscribe --bind-to none -np " +
         std::to_string(ranks) + " " + GRANLIFT_BINARY;
}

nlohmann::json summary(const fs::path& dir) {
  return nlohmann::json::parse(test_support::slurp(dir / "summary.json"));
}

}  // namespace

// From one compacted, sheared state (a single-process run's checkpoint, its
// measure phase then extended by 1,000 steps), the trajectories of 1 process
// and of 2 ranks have not yet parted (round-off grows to ~1e-11 in 1,000
// steps; tests/parallel), so every summary number of 2 ranks is the single
// process's to round-off: the walls' sums, the intruder's force and the
// phase-3 statistics are reduced right. Rank 0 writes every file a single
// process writes.
TEST(RunMpi, TwoRanksGiveTheSingleProcessSummaryToRoundOff) {
  const auto d = test_support::scratch("run-mpi");
  std::ofstream(d / "case.toml") << tiny_case_toml(0.1, 0.02, 0.002);
  const std::string c = (d / "case.toml").string();
  ASSERT_EQ(test_support::run_granlift("run " + c + " --quiet --out " + (d / "one").string()), 0);
  fs::copy(d / "one", d / "two", fs::copy_options::recursive);
  const std::string longer = " --resume --quiet --set run.measure_time=0.012 --out ";
  ASSERT_EQ(test_support::run_granlift("run " + c + longer + (d / "one").string()), 0);
  const auto r = test_support::capture(mpirun(2) + " run " + c + longer + (d / "two").string());
  ASSERT_EQ(r.rc, 0) << r.out;
  // One summary line set, from rank 0.
  EXPECT_EQ(r.out.find("measure phase (mean"), r.out.rfind("measure phase (mean")) << r.out;
  const auto a = summary(d / "one"), b = summary(d / "two");
  EXPECT_EQ(b["performance"]["ranks"], 2);
  EXPECT_EQ(a["particles"]["total"], b["particles"]["total"]);
  for (const auto& [q, v] : a["measure"].items()) {
    if (!v.is_object() || !v.contains("mean") || !v["mean"].is_number()) continue;
    const double ma = v["mean"], mb = b["measure"][q]["mean"];
    std::printf("%s: 1 process %.10g, 2 ranks %.10g\n", q.c_str(), ma, mb);
    EXPECT_NEAR(ma, mb, 1e-7 * std::abs(ma) + 1e-12) << q;
  }
  EXPECT_GT(b["measure"]["wall_pressure"]["mean"].get<double>(), 200.0);
  EXPECT_GT(std::abs(b["measure"]["lift"]["mean"].get<double>()), 0.0);
  for (fs::path f : {"timeseries.csv", "velocity_profile.csv", "surface.csv", "field_xz.csv",
                     "pathlines.csv", "case.resolved.toml", "checkpoint.bin"}) {
    ASSERT_TRUE(fs::exists(d / "two" / f)) << f;
    const auto one = test_support::slurp(d / "one" / f), two = test_support::slurp(d / "two" / f);
    if (f.extension() == ".csv") {
      EXPECT_EQ(one.substr(0, one.find('\n')), two.substr(0, two.find('\n'))) << f;
    }
  }
}

// Over a measure phase the two trajectories part at round-off and become
// independent samples of the flow. In this tiny cell (~300 particles, a
// 0.1 s pressure phase) the fixed-gap wall pressure differs by up to a factor
// of ~3 between seeds, far beyond one run's measure-phase SE, so the
// comparison is over four seeds: the mean of each quantity over the seeds,
// with the SE of that mean from the seeds' spread, agrees within two
// combined SE between 1 process and 2 ranks.
TEST(RunMpi, TwoRanksGiveTheSingleProcessResultsWithinErrors) {
  const auto d = test_support::scratch("run-mpi-seeds");
  const std::vector<std::string> q = {"lift", "drag", "wall_pressure"};
  std::vector<std::vector<double>> one(q.size()), two(q.size());
  for (int seed = 1; seed <= 4; ++seed) {
    const auto c = (d / ("case" + std::to_string(seed) + ".toml")).string();
    std::ofstream(c) << tiny_case_toml(0.1, 0.02, 0.2, seed);
    const auto o1 = d / ("one" + std::to_string(seed)), o2 = d / ("two" + std::to_string(seed));
    ASSERT_EQ(test_support::run_granlift("run " + c + " --quiet --out " + o1.string()), 0);
    const auto r = test_support::capture(mpirun(2) + " run " + c + " --quiet --out " + o2.string());
    ASSERT_EQ(r.rc, 0) << r.out;
    const auto a = summary(o1), b = summary(o2);
    for (std::size_t k = 0; k < q.size(); ++k) {
      one[k].push_back(a["measure"][q[k]]["mean"].get<double>());
      two[k].push_back(b["measure"][q[k]]["mean"].get<double>());
    }
  }
  const auto mean_sem = [](const std::vector<double>& v) {
    double m = 0, ss = 0;
    for (double x : v) m += x / v.size();
    for (double x : v) ss += (x - m) * (x - m);
    return std::pair{m, std::sqrt(ss / (v.size() - 1) / v.size())};
  };
  for (std::size_t k = 0; k < q.size(); ++k) {
    const auto [ma, sa] = mean_sem(one[k]);
    const auto [mb, sb] = mean_sem(two[k]);
    std::printf("%s over 4 seeds: 1 process %.5g +- %.2g, 2 ranks %.5g +- %.2g\n", q[k].c_str(),
                ma, sa, mb, sb);
    EXPECT_LT(std::abs(ma - mb), 2.0 * std::hypot(sa, sb)) << q[k];
    EXPECT_GT(sb, 0.0) << q[k];  // the seeds gave different runs
  }
}

TEST(RunMpi, KilledRunResumesBitwiseWithTheSameRanksAndContinuesWithOthers) {
  const auto d = test_support::scratch("run-mpi-resume");
  std::ofstream(d / "case.toml") << tiny_case_toml(0.05, 0.02, 0.06);
  const std::string c = (d / "case.toml").string();
  ASSERT_EQ(std::system((mpirun(2) + " run " + c + " --quiet --out " + (d / "a").string() +
                         " >/dev/null 2>&1").c_str()), 0);
  // B: SIGKILL to its ranks (mpirun's children) once it has checkpointed.
  const fs::path b = d / "b";
  const std::string kill_script =
      "bash -c '" + mpirun(2) + " run " + c + " --quiet --out " + b.string() +
      " >/dev/null 2>&1 & pid=$!; for i in $(seq 1 6000); do "
      "if [ -f " + (b / "checkpoint.bin").string() + " ] && [ $(grep -c . " +
      (b / "timeseries.csv").string() + " 2>/dev/null || echo 0) -gt 40 ]; then break; fi; "
      "sleep 0.01; done; kill -9 $(pgrep -P $pid) 2>/dev/null; wait $pid 2>/dev/null; true'";
  ASSERT_EQ(std::system(kill_script.c_str()), 0);
  ASSERT_TRUE(fs::exists(b / "checkpoint.bin"));
  ASSERT_FALSE(fs::exists(b / "summary.json")) << "the run finished before it could be killed";
  fs::copy(b, d / "c", fs::copy_options::recursive);
  const auto resumed = test_support::capture(mpirun(2) + " run " + c + " --quiet --resume --out " + b.string());
  ASSERT_EQ(resumed.rc, 0) << resumed.out;
  EXPECT_EQ(resumed.out.find("another rank grid"), std::string::npos) << resumed.out;
  const auto ja = summary(d / "a"), jb = summary(b);
  EXPECT_TRUE(jb["performance"]["resumed"].get<bool>());
  EXPECT_EQ(ja["measure"].dump(), jb["measure"].dump());
  EXPECT_EQ(test_support::slurp(d / "a" / "timeseries.csv"), test_support::slurp(b / "timeseries.csv"));
  EXPECT_EQ(test_support::slurp(d / "a" / "surface.csv"), test_support::slurp(b / "surface.csv"));
  // Three ranks continue the two-rank checkpoint, cut afresh, and say so.
  const auto other = test_support::capture(mpirun(3) + " run " + c + " --quiet --resume --out " +
                                           (d / "c").string());
  ASSERT_EQ(other.rc, 0) << other.out;
  EXPECT_NE(other.out.find("another rank grid"), std::string::npos) << other.out;
  EXPECT_TRUE(summary(d / "c")["performance"]["resumed"].get<bool>());
}

TEST(RunMpi, BadRankGridIsRefusedWithTheOptionNamed) {
  const auto d = test_support::scratch("run-mpi-bad");
  std::ofstream(d / "case.toml") << tiny_case_toml(0.01, 0.01, 0.01);
  const auto r = test_support::capture(mpirun(2) + " run " + (d / "case.toml").string() +
                                       " --quiet --decomposition 1,3,1 --out " + (d / "o").string());
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.out.find("--decomposition"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d / "o" / "summary.json"));
}
#endif

// `mpirun -np N granlift run` end to end on a tiny cell: rank 0 writes the
// outputs a single process writes, with lift, drag and wall pressure within
// two combined standard errors of the single process's; a run killed with
// SIGKILL and resumed with the same ranks ends bitwise as the uninterrupted
// one; another rank count resumes too (with a note). Built with MPI only.
#include <gtest/gtest.h>

#ifdef GRANLIFT_MPIEXEC
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "../common/cli_support.hpp"

namespace fs = std::filesystem;
using namespace granlift;

namespace {

std::string tiny_case(double pressure, double settle, double measure) {
  return "[intruder]\nsize_ratio = 1\n[flow]\nslip_velocity_scaled = 1.0\n"
         "[domain]\nlength = 4\nwidth = 4\nheight = 16\n[controller]\nexclusion_radius = 1\n"
         "[run]\npressure_time = " + std::to_string(pressure) + "\nsettle_time = " +
         std::to_string(settle) + "\nmeasure_time = " + std::to_string(measure) +
         "\nthreads = 1\n[output]\ncheckpoint_interval = 0.02\n";
}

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

TEST(RunMpi, TwoRanksGiveTheSingleProcessResultsWithinErrors) {
  const auto d = test_support::scratch("run-mpi");
  std::ofstream(d / "case.toml") << tiny_case(0.1, 0.02, 0.2);
  const std::string c = (d / "case.toml").string();
  ASSERT_EQ(test_support::run_granlift("run " + c + " --quiet --out " + (d / "one").string()), 0);
  const auto r = test_support::capture(mpirun(2) + " run " + c + " --quiet --out " + (d / "two").string());
  ASSERT_EQ(r.rc, 0) << r.out;
  // One summary line set, from rank 0.
  EXPECT_EQ(r.out.find("measure phase (mean"), r.out.rfind("measure phase (mean")) << r.out;
  const auto a = summary(d / "one"), b = summary(d / "two");
  EXPECT_EQ(b["performance"]["ranks"], 2);
  EXPECT_EQ(a["particles"]["total"], b["particles"]["total"]);
  for (const char* q : {"lift", "drag", "wall_pressure"}) {
    const double ma = a["measure"][q]["mean"], mb = b["measure"][q]["mean"];
    const double sa = a["measure"][q]["sem"], sb = b["measure"][q]["sem"];
    std::printf("%s: 1 process %.5g +- %.2g, 2 ranks %.5g +- %.2g\n", q, ma, sa, mb, sb);
    EXPECT_LT(std::abs(ma - mb), 2.0 * std::hypot(sa, sb)) << q;
  }
  EXPECT_GT(b["measure"]["wall_pressure"]["mean"].get<double>(), 200.0);
  // Every file a single process writes, with the same header.
  for (fs::path f : {"timeseries.csv", "velocity_profile.csv", "surface.csv", "field_xz.csv",
                     "pathlines.csv", "case.resolved.toml", "checkpoint.bin"}) {
    ASSERT_TRUE(fs::exists(d / "two" / f)) << f;
    const auto one = test_support::slurp(d / "one" / f), two = test_support::slurp(d / "two" / f);
    if (f.extension() == ".csv") {
      EXPECT_EQ(one.substr(0, one.find('\n')), two.substr(0, two.find('\n'))) << f;
    }
  }
}

TEST(RunMpi, KilledRunResumesBitwiseWithTheSameRanksAndContinuesWithOthers) {
  const auto d = test_support::scratch("run-mpi-resume");
  std::ofstream(d / "case.toml") << tiny_case(0.05, 0.02, 0.06);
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
  std::ofstream(d / "case.toml") << tiny_case(0.01, 0.01, 0.01);
  const auto r = test_support::capture(mpirun(2) + " run " + (d / "case.toml").string() +
                                       " --quiet --decomposition 1,3,1 --out " + (d / "o").string());
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.out.find("--decomposition"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d / "o" / "summary.json"));
}
#endif

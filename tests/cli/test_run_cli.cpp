// `granlift run` end to end on a tiny cell: outputs, a real kill and
// resume that must end bitwise identical, and bad input.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "../common/cli_support.hpp"
#include "../common/tiny_case.hpp"
#include "contact/pair_sweep.hpp"

namespace fs = std::filesystem;
using namespace granlift;

namespace {

const std::string kTinyCase = test_support::tiny_case_toml();

fs::path scratch(const std::string& name) { return test_support::scratch("run-" + name); }
int run(const std::string& args) { return test_support::run_granlift(args); }
using test_support::slurp;

}  // namespace

TEST(RunCli, TinyCellWritesSummaryAndTimeseries) {
  const auto d = scratch("outputs");
  std::ofstream(d / "case.toml") << kTinyCase;
  ASSERT_EQ(run("run " + (d / "case.toml").string() + " --quiet --out " + (d / "out").string()), 0);
  const auto j = nlohmann::json::parse(slurp(d / "out" / "summary.json"));
  for (const char* q : {"lift", "drag", "wall_pressure", "packing_fraction", "friction_coefficient",
                        "angular_velocity", "intruder_z", "lift_normal", "lift_tangential"}) {
    ASSERT_TRUE(j["measure"].contains(q)) << q;
    EXPECT_TRUE(j["measure"][q]["mean"].is_number()) << q;
    EXPECT_TRUE(j["measure"][q].contains("sem")) << q;
  }
  EXPECT_GT(j["particles"]["total"].get<int>(), 100);
  EXPECT_NEAR(j["derived"]["inertial_number"].get<double>(), 0.0395, 0.0002);
  // The contact-sweep kernel that ran (contact/pair_sweep.hpp).
  EXPECT_EQ(j["engine"]["kernel"].get<std::string>(), contact::kernel_name());
  EXPECT_DOUBLE_EQ(j["scaled"]["slip"].get<double>(), 1.0);
  EXPECT_TRUE(j["performance"]["particle_steps_per_second"].get<double>() > 0);
  EXPECT_EQ(j["case"]["intruder"]["size_ratio"].get<double>(), 1.0);
  // A sheared dense bed, pushed by walls at P0.
  const double phi = j["measure"]["packing_fraction"]["mean"].get<double>();
  EXPECT_GT(phi, 0.45);
  EXPECT_LT(phi, 0.66);
  // Of the order of P0 = 1000 Pa: the fixed-volume pressure of a 311-particle
  // cell after 0.15 s is chaotic (1,050 to 7,400 Pa when only the neighbour
  // skin changes, 0.02 to 0.3 d: the list is exact, the trajectory is not).
  const double P = j["measure"]["wall_pressure"]["mean"].get<double>();
  EXPECT_GT(P, 200.0);
  EXPECT_LT(P, 12000.0);
  // u_s > 0: the bed streams past the fixed intruder at -u_s, so the drag is along -x.
  EXPECT_LT(j["measure"]["drag"]["mean"].get<double>(), 0.0);
  // The controller keeps the imposed linear profile away from the intruder
  // (six seeds, two builds of the contact sweep: slopes 0.94 to 1.10 of
  // gamma0, chaotic from run to run in this small cell).
  EXPECT_GE(j["profile"]["bins_fitted"].get<int>(), 3);
  EXPECT_NEAR(j["profile"]["slope_relative_to_shear_rate"].get<double>(), 1.0, 0.15);
  // Within 1.5 d of z0 = u_s/gamma0: in this 4 x 4 d_i cell the fixed
  // intruder holds the bed back and the zero of the profile sits low (six
  // seeds: 0.2 to 1.2 d below 0.01 m, chaotic from run to run).
  EXPECT_NEAR(j["profile"]["zero_velocity_z"].get<double>(),
              j["profile"]["expected_zero_velocity_z"].get<double>(), 0.0075);
  EXPECT_TRUE(fs::exists(d / "out" / "velocity_profile.csv"));
  const std::string ts = slurp(d / "out" / "timeseries.csv");
  EXPECT_NE(ts.find("time,phase,intruder_fx"), std::string::npos);
  EXPECT_GT(std::count(ts.begin(), ts.end(), '\n'), 300);
}

TEST(RunCli, KilledRunResumesBitwise) {
  const auto d = scratch("resume");
  std::ofstream(d / "case.toml") << kTinyCase;
  const std::string c = (d / "case.toml").string();
  ASSERT_EQ(run("run " + c + " --quiet --out " + (d / "a").string()), 0);
  // Start B, kill it (SIGKILL) once it has written a checkpoint mid-run.
  const fs::path b = d / "b";
  const std::string kill_script =
      "bash -c '" + std::string(GRANLIFT_BINARY) + " run " + c + " --quiet --out " + b.string() +
      " >/dev/null 2>&1 & pid=$!; for i in $(seq 1 3000); do "
      "if [ -f " + (b / "checkpoint.bin").string() + " ] && [ $(grep -c . " + (b / "timeseries.csv").string() +
      " 2>/dev/null || echo 0) -gt 80 ]; then break; fi; sleep 0.01; done; kill -9 $pid; wait $pid 2>/dev/null; true'";
  ASSERT_EQ(std::system(kill_script.c_str()), 0);
  ASSERT_TRUE(fs::exists(b / "checkpoint.bin"));
  ASSERT_FALSE(fs::exists(b / "summary.json")) << "the run finished before it could be killed";
  ASSERT_EQ(run("run " + c + " --quiet --resume --out " + b.string()), 0);
  auto ja = nlohmann::json::parse(slurp(d / "a" / "summary.json"));
  auto jb = nlohmann::json::parse(slurp(b / "summary.json"));
  EXPECT_TRUE(jb["performance"]["resumed"].get<bool>());
  EXPECT_EQ(ja["measure"].dump(), jb["measure"].dump());
  EXPECT_EQ(slurp(d / "a" / "timeseries.csv"), slurp(b / "timeseries.csv"));
}

TEST(RunCli, ResumeMayLengthenTheMeasurePhaseAndEqualsTheLongerRun) {
  const auto d = scratch("extend");
  std::ofstream(d / "case.toml") << kTinyCase;  // measure_time = 0.3
  const std::string c = (d / "case.toml").string();
  ASSERT_EQ(run("run " + c + " --quiet --out " + (d / "long").string()), 0);
  // A shorter run, finished, then resumed with the longer measure phase.
  const fs::path b = d / "short";
  ASSERT_EQ(run("run " + c + " --quiet --set run.measure_time=0.2 --out " + b.string()), 0);
  ASSERT_EQ(run("run " + c + " --quiet --resume --out " + b.string()), 0);
  EXPECT_EQ(slurp(d / "long" / "timeseries.csv"), slurp(b / "timeseries.csv"));
  auto ja = nlohmann::json::parse(slurp(d / "long" / "summary.json"));
  auto jb = nlohmann::json::parse(slurp(b / "summary.json"));
  EXPECT_EQ(ja["measure"].dump(), jb["measure"].dump());
  // Shortening to an end before the checkpoint is refused, naming the key.
  const auto past = test_support::capture(std::string(GRANLIFT_BINARY) + " run " + c +
                                          " --quiet --resume --set run.measure_time=0.01 --out " +
                                          b.string());
  EXPECT_NE(past.rc, 0);
  EXPECT_NE(past.out.find("measure_time"), std::string::npos) << past.out;
  // Any other change is still a different case.
  const auto other = test_support::capture(std::string(GRANLIFT_BINARY) + " run " + c +
                                           " --quiet --resume --set flow.shear_rate=7 --out " + b.string());
  EXPECT_NE(other.rc, 0);
  EXPECT_NE(other.out.find("different case"), std::string::npos) << other.out;
}

TEST(RunCli, BadCaseFailsCleanlyWithoutSummary) {
  const auto d = scratch("bad");
  std::ofstream(d / "case.toml") << "[flow]\npresure = 1000\n";
  EXPECT_EQ(run("run " + (d / "case.toml").string() + " --out " + (d / "out").string()), 2);
  EXPECT_FALSE(fs::exists(d / "out" / "summary.json"));
  std::ofstream(d / "ok.toml") << kTinyCase;
  EXPECT_EQ(run("run " + (d / "ok.toml").string() + " --out " + (d / "out").string() +
                " --set flow.pressure=-3"), 2);
  EXPECT_EQ(run("run " + (d / "ok.toml").string() + " --out " + (d / "out").string() +
                " --set nonsense"), 2);
  EXPECT_EQ(run("run " + (d / "missing.toml").string() + " --out " + (d / "out").string()), 2);
  EXPECT_FALSE(fs::exists(d / "out" / "summary.json"));
}

TEST(CollideCli, PrintsJsonAndRejectsBadFlags) {
  const std::string base = std::string(GRANLIFT_BINARY) +
                           " collide --d1 0.005 --d2 0.005 --density 2500 --youngs-modulus 5e7 "
                           "--poisson-ratio 0.4 --restitution 0.8 --friction 0.5 --speed 0.1";
  FILE* f = popen((base + " 2>/dev/null").c_str(), "r");
  ASSERT_NE(f, nullptr);
  std::string out;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, f)) out.append(buf, n);
  EXPECT_EQ(pclose(f), 0);
  const auto j = nlohmann::json::parse(out);
  EXPECT_NEAR(j["restitution"].get<double>(), 0.8, 0.004);
  EXPECT_NEAR(j["contact_time"].get<double>(), 421e-6, 3e-6);
  EXPECT_TRUE(j["theory"].contains("contact_time"));
  EXPECT_TRUE(j["theory"].contains("max_overlap"));
  EXPECT_GT(j["max_normal_force"].get<double>(), 0.0);
  EXPECT_EQ(run("collide --d1 0.005 --d2 0.005 --density 2500 --youngs-modulus 5e7 --poisson-ratio 0.4 "
                "--restitution 1.2 --friction 0.5 --speed 0.1"), 2);
  EXPECT_EQ(run("collide --d1 0.005 --density 2500"), 2);
}

TEST(BenchCli, StartsFromARunsCheckpointOfTheSameCaseOnly) {
  const auto d = scratch("bench_from");
  std::ofstream(d / "case.toml") << kTinyCase;
  ASSERT_EQ(run("run " + (d / "case.toml").string() + " --quiet --out " + (d / "r").string()), 0);
  ASSERT_TRUE(fs::exists(d / "r" / "checkpoint.bin"));
  const auto r = test_support::capture(std::string(GRANLIFT_BINARY) + " bench " +
                                       (d / "r" / "case.resolved.toml").string() + " --from " +
                                       (d / "r").string() + " --steps 5 --repeats 1 --threads 1");
  ASSERT_EQ(r.rc, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out.substr(r.out.find('{')));
  EXPECT_EQ(j["start"], "checkpoint " + (d / "r").string());
  // The state is the run's last checkpoint, not a fresh cell at t = 0.
  EXPECT_GT(j["start_time"].get<double>(), 0.0);
  // Another case, or no checkpoint: refused, with the option named.
  const auto other = test_support::capture(std::string(GRANLIFT_BINARY) + " bench " +
                                           (d / "case.toml").string() + " --set flow.shear_rate=7 --from " +
                                           (d / "r").string() + " --steps 5");
  EXPECT_EQ(other.rc, 2);
  EXPECT_NE(other.out.find("different case"), std::string::npos) << other.out;
  const auto none = test_support::capture(std::string(GRANLIFT_BINARY) + " bench " +
                                          (d / "case.toml").string() + " --from " + d.string());
  EXPECT_EQ(none.rc, 2);
  EXPECT_NE(none.out.find("--from"), std::string::npos) << none.out;
}

TEST(BenchCli, OneWarmUpThenOneJsonLinePerThreadCountAndTheLiggghtsState) {
  const auto d = scratch("bench");
  std::ofstream(d / "case.toml") << kTinyCase;
  const auto r = test_support::capture(std::string(GRANLIFT_BINARY) + " bench " +
                                       (d / "case.toml").string() +
                                       // 200 steps: over 10, one stall of the
                                       // machine between phases (150 us seen on a
                                       // loaded 2-core VM) left the phases 22 % of
                                       // the step and failed the check below.
                                       " --warmup 30 --steps 200 --repeats 1 --threads 1,2"
                                       " --liggghts-dir " + (d / "lig").string());
  ASSERT_EQ(r.rc, 0) << r.out;
  std::istringstream lines(r.out);
  std::vector<nlohmann::json> js;
  for (std::string l; std::getline(lines, l);)
    if (!l.empty() && l[0] == '{') js.push_back(nlohmann::json::parse(l));
  ASSERT_EQ(js.size(), 2u) << r.out;
  EXPECT_EQ(js[0]["threads"], 1);
  EXPECT_EQ(js[1]["threads"], 2);
  for (const auto& j : js) {
    EXPECT_GT(j["particle_steps_per_second"].get<double>(), 0.0);
    EXPECT_EQ(j["particles"], js[0]["particles"]);
    // Where a step goes: the parts add up to (at most) the median step.
    double parts = 0.0;
    for (const auto& [name, us] : j["step_phases_us"].items()) {
      EXPECT_GE(us.get<double>(), 0.0) << name;
      parts += us.get<double>();
    }
    EXPECT_GT(j["step_phases_us"]["forces"].get<double>(), 0.0);
    const double step_us = 1e6 * j["wall_seconds_median"].get<double>() / j["steps"].get<double>();
    EXPECT_GT(parts, 0.3 * step_us);
    EXPECT_LT(parts, 3.0 * step_us);
  }
  // The LIGGGHTS input holds the same particles.
  const std::string data = slurp(d / "lig" / "data.lmp");
  EXPECT_NE(data.find(std::to_string(js[0]["particles"].get<long>()) + " atoms"), std::string::npos);
  EXPECT_NE(slurp(d / "lig" / "in.shear").find("hertz tangential history"), std::string::npos);
  // And the LAMMPS input the same state, with pair_style granular.
  const std::string lammps = slurp(d / "lig" / "in.lammps");
  for (const char* w : {"pair_style granular", "hertz/material", "tangential mindlin NULL",
                        "damping tsuji", "read_data data.lmp"})
    EXPECT_NE(lammps.find(w), std::string::npos) << w;
  for (const auto& j : js) EXPECT_EQ(j["kernel"].get<std::string>(), contact::kernel_name());
  // A thread count of 0 is refused with the option named.
  const auto bad = test_support::capture(std::string(GRANLIFT_BINARY) + " bench " +
                                         (d / "case.toml").string() + " --threads 0");
  EXPECT_NE(bad.rc, 0);
  EXPECT_NE(bad.out.find("--threads"), std::string::npos) << bad.out;
}

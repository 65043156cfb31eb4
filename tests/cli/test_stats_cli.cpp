// `granlift stats`: runs the real binary on files with known answers
// (hand-computed series of Zhang 2006's method) and on bad input (exit 2, named problem).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;

struct StatsRun {
  int code = -1;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

class StatsCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("granlift_stats_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  StatsRun run(const std::string& args) {
    const fs::path err = dir_ / "stderr.txt";
    const std::string cmd =
        std::string(GRANLIFT_BINARY) + " stats " + args + " 2>" + err.string();
    StatsRun r;
    FILE* p = ::popen(cmd.c_str(), "r");
    if (!p) return r;
    char buf[4096];
    std::size_t k;
    while ((k = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, k);
    const int st = ::pclose(p);
    r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    r.err = slurp(err);
    return r;
  }
  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  fs::path dir_;
};

// sin(0.3 k), k = 0..39 with a time column t = 0.1 k: n_c = 2,
// g = 4.379308, SE = 0.240317 (computed by hand).
std::string sine_csv() {
  std::string s = "# sin(0.3k)\ntime,signal,other\n";
  for (int k = 0; k < 40; ++k) {
    char line[128];
    std::snprintf(line, sizeof line, "%.3f,%.17g,%d\n", 0.1 * k, std::sin(0.3 * k), k);
    s += line;
  }
  return s;
}

}  // namespace

TEST_F(StatsCli, SineSeriesMatchesTable) {
  const auto f = write("sine.csv", sine_csv());
  const StatsRun r = run(f + " --column signal");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  double mean = 0;
  for (int k = 0; k < 40; ++k) mean += std::sin(0.3 * k) / 40.0;
  EXPECT_NEAR(j.at("mean").get<double>(), mean, 1e-15);
  EXPECT_NEAR(j.at("sem").get<double>(), 0.240317, 1e-6);
  EXPECT_NEAR(j.at("g").get<double>(), 4.379308, 1e-6);
  EXPECT_EQ(j.at("cutoff_lag").get<int>(), 2);
  EXPECT_EQ(j.at("n").get<int>(), 40);
  EXPECT_NEAR(j.at("n_eff").get<double>(), 40.0 / 4.379308, 1e-5);
  EXPECT_TRUE(j.at("sem_blocking").get<double>() > 0.0);
  EXPECT_EQ(j.at("column"), "signal");
  EXPECT_EQ(j.at("file"), f);
}

// --skip-until drops t < T: with T = 2.8 the first 28 rows go, leaving
// k = 28..39, i.e. the 1..12 ramp of §1 when the column is k - 27.
TEST_F(StatsCli, SkipUntilDropsEarlyRows) {
  std::string s = "t,x\n";
  for (int k = 0; k < 40; ++k) s += std::to_string(0.1 * k) + "," + std::to_string(k - 27) + "\n";
  const auto f = write("ramp.csv", s);
  const StatsRun r = run(f + " --column x --skip-until 2.75");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("n").get<int>(), 12);
  EXPECT_DOUBLE_EQ(j.at("mean").get<double>(), 6.5);
  EXPECT_NEAR(j.at("sem").get<double>(), 1.604031, 1e-6);  // §1 table, series 1..12
  EXPECT_EQ(j.at("cutoff_lag").get<int>(), 1);
  EXPECT_EQ(j.at("rows_skipped").get<int>(), 28);
}

// --running: growing windows ending at the whole-series estimate, each with
// the time of its last row; --halves: the first and second halves, here a
// step of 10 between them: not steady.
TEST_F(StatsCli, RunningWindowsAndHalves) {
  const auto f = write("sine.csv", sine_csv());
  const StatsRun r = run(f + " --column signal --running 4 --halves");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.at("running").size(), 4u);
  EXPECT_EQ(j["running"][0]["n"].get<int>(), 10);
  EXPECT_NEAR(j["running"][0]["time"].get<double>(), 0.9, 1e-12);
  EXPECT_EQ(j["running"][3]["n"].get<int>(), 40);
  EXPECT_DOUBLE_EQ(j["running"][3]["sem"].get<double>(), j["sem"].get<double>());
  EXPECT_DOUBLE_EQ(j["running"][3]["mean"].get<double>(), j["mean"].get<double>());
  EXPECT_EQ(j["halves"]["first"]["n"].get<int>(), 20);
  std::string s = "t,x\n";
  for (int k = 0; k < 40; ++k)
    s += std::to_string(0.1 * k) + "," + std::to_string(std::sin(0.3 * k) + (k >= 20 ? 10 : 0)) + "\n";
  const auto step = nlohmann::json::parse(run(write("step.csv", s) + " --column x --halves").out);
  EXPECT_FALSE(step["halves"]["agree"].get<bool>());
  EXPECT_NEAR(step["halves"]["difference"].get<double>(), 10.0, 1.0);
  const StatsRun few = run(write("few.csv", "t,x\n0,1\n1,2\n2,3\n") + " --column x --halves");
  EXPECT_EQ(few.code, 2);
  EXPECT_NE(few.err.find("--halves"), std::string::npos) << few.err;
}

TEST_F(StatsCli, ReadsLiggghtsThermoLog) {
  std::string s =
      "LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0)\n"
      "Step Atoms KinEng c_lift \n";
  const double base[] = {0, 1, 0, 2, 1, 3};
  int step = 0;
  for (double v : base)
    for (int i = 0; i < 4; ++i, step += 100)
      s += std::to_string(step) + " 1000 0.5 " + std::to_string(v) + "\n";
  s += "Loop time of 1 on 1 procs for 2300 steps with 1000 atoms\n";
  const auto f = write("log.liggghts", s);
  const StatsRun r = run(f + " --column c_lift");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("format"), "thermo");
  EXPECT_EQ(j.at("n").get<int>(), 24);
  EXPECT_NEAR(j.at("sem").get<double>(), 0.342241, 1e-6);  // §1 table, repeat-each-4
  EXPECT_NEAR(j.at("g").get<double>(), 2.365430, 1e-6);
}

TEST_F(StatsCli, BadInputExitsTwoAndNamesIt) {
  const auto f = write("sine.csv", sine_csv());
  StatsRun r = run(f + " --column lift");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no column 'lift'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'time', 'signal', 'other'"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());

  r = run((dir_ / "missing.csv").string() + " --column x");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("missing.csv': no such file"), std::string::npos) << r.err;

  const auto bad = write("bad.csv", "t,x\n0,1\n1,oops\n2,3\n");
  r = run(bad + " --column x");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bad.csv:3: column 'x' value 'oops' is not a finite number"),
            std::string::npos)
      << r.err;

  r = run(f);  // no --column
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--column"), std::string::npos) << r.err;

  r = run(f + " --column signal --skip-until soon");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--skip-until"), std::string::npos) << r.err;

  r = run(f + " --column signal --skip-until 100");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("after --skip-until 100"), std::string::npos) << r.err;

  r = run(f + " --column signal --format xml");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--format"), std::string::npos) << r.err;
}

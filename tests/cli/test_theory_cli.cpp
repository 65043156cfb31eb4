// `granlift theory`: runs the real binary on the paper's base case and
// checks the CSV against independent numbers (independently computed values),
// and bad arguments (exit 2, the flag/key named).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

struct TheoryRun {
  int code = -1;
  std::string out, err;
};

TheoryRun run_theory(const std::string& args) {
  const fs::path err =
      fs::temp_directory_path() / ("granlift_theory_cli_" + std::to_string(::getpid()) + ".err");
  const std::string cmd = std::string(GRANLIFT_BINARY) + " theory " + args + " 2>" + err.string();
  TheoryRun r;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t k;
  while ((k = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, k);
  const int st = ::pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  std::ifstream f(err);
  std::stringstream ss;
  ss << f.rdbuf();
  r.err = ss.str();
  fs::remove(err);
  return r;
}

const std::string kCase = std::string(GRANLIFT_TEST_SOURCE_DIR) + "/examples/paper-base.toml";
const char* kHeader =
    "slip_velocity,slip_scaled,lift_saffman,lift_shi_rzehak,lift_leading_hemisphere,"
    "lift_positive_pressure,drag_stokes";

struct Table {
  std::string header;
  std::vector<std::map<std::string, double>> rows;
};

Table parse(const std::string& out) {
  Table t;
  std::stringstream ss(out);
  std::string line;
  std::vector<std::string> cols;
  while (std::getline(ss, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    std::string x;
    while (std::getline(ls, x, ',')) f.push_back(x);
    if (t.header.empty()) {
      t.header = line;
      cols = f;
      continue;
    }
    std::map<std::string, double> row;
    for (std::size_t i = 0; i < f.size() && i < cols.size(); ++i) row[cols[i]] = std::stod(f[i]);
    t.rows.push_back(row);
  }
  return t;
}

// Independent mu(I) (Jing et al. 2022 constants, paper Sec. 3.2).
double eta_of(double gamma, double P0) {
  const double I = gamma * 0.005 / std::sqrt(P0 / 2500.0);
  return (0.36 + 0.55 / (0.73 / I + 1.0)) * P0 / gamma;
}

}  // namespace

TEST(TheoryCli, BaseCaseTable) {
  const auto r = run_theory(kCase + " --slip 0,0.05,0.1,0.2,0.3,0.5");
  ASSERT_EQ(r.code, 0) << r.err;
  const Table t = parse(r.out);
  // stdout is the CSV alone, header first.
  EXPECT_EQ(r.out.rfind(kHeader, 0), 0u) << r.out;
  EXPECT_EQ(t.header, kHeader);
  // stderr states the analogue: rho_f = 1450, eta = 77.65 (§8).
  EXPECT_NE(r.err.find("rho_f=1450 kg/m3"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("eta=77.65"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("a=0.0075 m"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("P0=1000 Pa"), std::string::npos) << r.err;
  ASSERT_EQ(t.rows.size(), 6u);
  const double eta = eta_of(5.0, 1000.0), a = 0.0075, pi = std::numbers::pi;
  // Shi–Rzehak with eta = 77.650 (a python re-implementation of eq. C.2-C.3;
  // §4's table is for 77.72 and reads -0.0130 ... -0.0978).
  const double shi[] = {0.0, -0.01294, -0.02566, -0.04962, -0.07032, -0.09772};
  const double us[] = {0.0, 0.05, 0.1, 0.2, 0.3, 0.5};
  for (int i = 0; i < 6; ++i) {
    const auto& row = t.rows[i];
    EXPECT_DOUBLE_EQ(row.at("slip_velocity"), us[i]);
    EXPECT_NEAR(row.at("slip_scaled"), us[i] / 0.1, 1e-9);
    EXPECT_NEAR(row.at("lift_shi_rzehak"), shi[i], 6e-6) << us[i];
    EXPECT_NEAR(row.at("drag_stokes"), -6 * pi * eta * a * us[i], 1e-8);
    EXPECT_NEAR(row.at("lift_leading_hemisphere"), pi * eta * 5.0 * a * a, 1e-10);
    EXPECT_LE(row.at("lift_saffman"), 0.0);
  }
  // Saffman leading term dominates: at 0.5 m/s, -(9/pi) 2.255 a^2 u sqrt(rho_f gamma eta)
  // plus (11 pi / 8) Re_g Re_s eta^2/rho_f.
  const double reg = 1450 * 5 * a * a / eta, res = 1450 * 0.5 * a / eta;
  EXPECT_NEAR(t.rows[5].at("lift_saffman"),
              eta * eta / 1450 * (-9 / pi * 2.255 * std::sqrt(reg) * res + 11 * pi / 8 * reg * res),
              1e-9);
  // (P>0, tau=0): 0 at u_s = 0, rising towards 5 pi eta gamma a^2/4 (§5);
  // §5's 0.0313 N at u*_s = 1 is for eta = 77.72 (F scales ~ eta here
  // within 0.1%).
  EXPECT_NEAR(t.rows[0].at("lift_positive_pressure"), 0.0, 1e-12);
  EXPECT_NEAR(t.rows[2].at("lift_positive_pressure"), 0.0313 * eta / 77.72, 1e-4);
  EXPECT_NEAR(t.rows[5].at("lift_positive_pressure"), 0.0829 * eta / 77.72, 1e-4);
  EXPECT_LT(t.rows[5].at("lift_positive_pressure"), 1.25 * pi * eta * 5 * a * a);
}

TEST(TheoryCli, OverridesAndPackingFraction) {
  // gamma0 = 10: I = 0.0791, eta = mu(I) P0 / gamma0 (§8).
  auto r = run_theory(kCase + " --slip 0.2 --set flow.shear_rate=10");
  ASSERT_EQ(r.code, 0) << r.err;
  Table t = parse(r.out);
  const double eta = eta_of(10.0, 1000.0), a = 0.0075, pi = std::numbers::pi;
  EXPECT_NEAR(t.rows.at(0).at("lift_leading_hemisphere"), pi * eta * 10.0 * a * a, 1e-10);
  EXPECT_NEAR(t.rows.at(0).at("slip_scaled"), 0.2 / (10.0 * 0.02), 1e-12);
  // R = 4 and phi = 0.6: a = 0.01, rho_f = 1500.
  r = run_theory(kCase + " --slip 0.1 --set intruder.size_ratio=4 --packing-fraction 0.6");
  ASSERT_EQ(r.code, 0) << r.err;
  t = parse(r.out);
  EXPECT_NE(r.err.find("rho_f=1500 kg/m3"), std::string::npos) << r.err;
  const double e5 = eta_of(5.0, 1000.0);
  EXPECT_NEAR(t.rows.at(0).at("drag_stokes"), -6 * pi * e5 * 0.01 * 0.1, 1e-8);
  const double reg = 1500 * 5 * 1e-4 / e5, res = 1500 * 0.1 * 0.01 / e5;
  EXPECT_NEAR(t.rows.at(0).at("lift_saffman"),
              e5 * e5 / 1500 * (-9 / pi * 2.255 * std::sqrt(reg) * res + 11 * pi / 8 * reg * res),
              1e-9);
}

TEST(TheoryCli, NegativeSlipIsAntisymmetric) {
  const auto r = run_theory(kCase + " --slip=-0.2,0.2");
  ASSERT_EQ(r.code, 0) << r.err;
  const Table t = parse(r.out);
  ASSERT_EQ(t.rows.size(), 2u);
  for (const char* c : {"lift_saffman", "lift_shi_rzehak", "lift_leading_hemisphere",
                        "lift_positive_pressure", "drag_stokes"}) {
    EXPECT_NEAR(t.rows[0].at(c), -t.rows[1].at(c), 1e-12) << c;
  }
}

TEST(TheoryCli, BadArgumentsExitTwo) {
  auto r = run_theory(kCase + " --slip 0.1,fast");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--slip"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'fast'"), std::string::npos) << r.err;
  r = run_theory(kCase + " --slip 0.1,,0.2");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--slip"), std::string::npos) << r.err;
  r = run_theory(kCase);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--slip"), std::string::npos) << r.err;
  r = run_theory(kCase + " --slip 0.1 --packing-fraction 1.2");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--packing-fraction"), std::string::npos) << r.err;
  r = run_theory(kCase + " --slip 0.1 --packing-fraction 0");
  EXPECT_EQ(r.code, 2);
  r = run_theory(kCase + " --slip 0.1 --set flow.pressur=500");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("flow.pressur"), std::string::npos) << r.err;
  r = run_theory(kCase + " --slip 0.1 --set flow.pressure=-5");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("flow.pressure"), std::string::npos) << r.err;
  r = run_theory("/nonexistent/case.toml --slip 0.1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("/nonexistent/case.toml"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
}

// `granlift fluid` end to end: bad arguments exit 2 naming the flag; a tiny
// run writes fluid.csv, fluid_surface_<u>.csv and fluid_field_<u>.csv with the
// documented columns. Skipped when the granlift binary has not been built
// (test_fluid does not depend on it).
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;

namespace {
struct CliRun {
  int code = -1;
  std::string out;
};
CliRun run_cli(const std::string& args) {
  const std::string cmd = std::string(GRANLIFT_BINARY) + " " + args + " 2>&1";
  CliRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), p)) r.out += buf.data();
  const int st = pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}
std::string first_line(const fs::path& f, int skip = 0) {
  std::ifstream in(f);
  std::string line;
  for (int i = 0; i <= skip; ++i) std::getline(in, line);
  return line;
}
fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("granlift_fluid_cli_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  std::ofstream(d / "case.toml") << "# paper defaults\n";
  return d;
}
}  // namespace

TEST(FluidCli, BadArgumentsExitTwoNamingTheFlag) {
  if (!fs::exists(GRANLIFT_BINARY)) GTEST_SKIP() << "granlift binary not built";
  const fs::path d = scratch("bad");
  const std::string c = (d / "case.toml").string(), o = (d / "out").string();
  struct Case {
    std::string args, flag;
  };
  for (const Case& k : {Case{"--slip 0.1 --grid huge --out " + o, "--grid"},
                        Case{"--slip 0.1,abc --out " + o, "--slip"},
                        Case{"--slip 0.1 --wall sticky --out " + o, "--wall"},
                        Case{"--slip 0.1 --outer-radius 1 --out " + o, "--outer-radius"},
                        Case{"--slip 0.1 --grid-size 10x8x30 --out " + o, "--grid-size"},
                        Case{"--slip 0.1 --grid-size 10x8 --out " + o, "--grid-size"},
                        Case{"--slip 0.1 --far-field sideways --out " + o, "--far-field"},
                        Case{"--slip 0.1 --far-field upwind --out " + o, "--far-field"},
                        Case{"--slip 0.1 --outer-condition open --out " + o, "--outer-condition"},
                        Case{"--slip 0.1", "--out"}}) {
    const CliRun r = run_cli("fluid " + c + " " + k.args);
    EXPECT_EQ(r.code, 2) << k.args << "\n" << r.out;
    EXPECT_NE(r.out.find(k.flag), std::string::npos) << k.args << "\n" << r.out;
  }
}

TEST(FluidCli, TinyRunWritesTheThreeFiles) {
  if (!fs::exists(GRANLIFT_BINARY)) GTEST_SKIP() << "granlift binary not built";
  const fs::path d = scratch("run");
  // Coarse level in a 3a domain: 6 x 8 x 32 cells, a few seconds.
  const CliRun r = run_cli("fluid " + (d / "case.toml").string() + " --slip 0.1 --outer-radius 3 --out " +
                    (d / "out").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("ETA"), std::string::npos) << r.out;
  EXPECT_EQ(first_line(d / "out" / "fluid.csv", 1),
            "slip_velocity,slip_scaled,lift,drag,torque_y,lift_leading_hemisphere,lift_positive_pressure");
  EXPECT_EQ(first_line(d / "out" / "fluid_surface_0.1.csv"),
            "theta,phi,nx,ny,nz,area,pressure,shear_x,shear_y,shear_z,P_z,tau_z,sigma_z");
  EXPECT_EQ(first_line(d / "out" / "fluid_field_0.1.csv"), "x,z,u,w,p");
  // Row: u_s = 0.1 and u*_s = 0.1/(5 * 0.02) = 1.
  const std::string row = first_line(d / "out" / "fluid.csv", 2);
  EXPECT_EQ(row.rfind("0.1,1,", 0), 0u) << row;
}

TEST(FluidCli, ExplicitGridAndCentralFarField) {
  if (!fs::exists(GRANLIFT_BINARY)) GTEST_SKIP() << "granlift binary not built";
  const fs::path d = scratch("grid");
  const CliRun r = run_cli("fluid " + (d / "case.toml").string() +
                           " --slip 0.1 --outer-radius 3 --grid-size 4x4x16 --far-field central --out " +
                           (d / "out").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("grid 4x4x16"), std::string::npos) << r.out;
  const std::string units = first_line(d / "out" / "fluid.csv");
  EXPECT_NE(units.find("grid=explicit (4x4x16) far_field=central"), std::string::npos) << units;
}

TEST(FluidCli, LimitedFarFieldAndOutflowConditionAreRecorded) {
  if (!fs::exists(GRANLIFT_BINARY)) GTEST_SKIP() << "granlift binary not built";
  const fs::path d = scratch("outflow");
  const CliRun r = run_cli("fluid " + (d / "case.toml").string() +
                           " --slip 0.1 --outer-radius 3 --grid-size 4x4x16 --outer-condition outflow --out " +
                           (d / "out").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string units = first_line(d / "out" / "fluid.csv");
  EXPECT_NE(units.find("far_field=limited outer_radius=3a outer_condition=outflow"), std::string::npos)
      << units;
}

// `granlift fluid` end to end: bad arguments exit 2 naming the flag; a tiny
// run writes fluid.csv (Re_i and C_D from theory/granular_scaling.hpp, d in
// its parameter columns), fluid_surface_<u>.csv, fluid_field_<u>.csv and
// fluid_pathlines_<u>.csv with the documented columns; the plane velocity
// the pathlines follow. The CLI tests are skipped when the granlift binary
// has not been built (test_fluid does not depend on it).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "fluid/post_processing.hpp"
#include "theory/granular_scaling.hpp"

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
// The rows of a CSV file with its header on the first line, column name ->
// cell text.
std::vector<std::map<std::string, std::string>> read_cells(const fs::path& f) {
  std::ifstream in(f);
  std::string line;
  std::vector<std::string> cols;
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (cols.empty()) {
      cols = cells;
      continue;
    }
    EXPECT_EQ(cells.size(), cols.size()) << line;
    std::map<std::string, std::string> r;
    for (std::size_t i = 0; i < cols.size() && i < cells.size(); ++i) r[cols[i]] = cells[i];
    rows.push_back(r);
  }
  return rows;
}
// The same with the numeric cells as numbers.
std::vector<std::map<std::string, double>> read_rows(const fs::path& f) {
  std::vector<std::map<std::string, double>> rows;
  for (const auto& c : read_cells(f)) {
    std::map<std::string, double> r;
    for (const auto& [k, v] : c) {
      char* end = nullptr;
      const double x = std::strtod(v.c_str(), &end);
      if (end != v.c_str() && *end == '\0') r[k] = x;
    }
    rows.push_back(r);
  }
  return rows;
}
// The units sidecar NAME.units.json of NAME.csv as text.
std::string units_of(const fs::path& csv) {
  fs::path j = csv;
  j.replace_extension(".units.json");
  std::ifstream in(j);
  return std::string(std::istreambuf_iterator<char>(in), {});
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

TEST(FluidCli, TinyRunWritesTheFourFiles) {
  if (!fs::exists(GRANLIFT_BINARY)) GTEST_SKIP() << "granlift binary not built";
  const fs::path d = scratch("run");
  // Coarse level in a 3a domain: 6 x 8 x 32 cells, a few seconds.
  const CliRun r = run_cli("fluid " + (d / "case.toml").string() + " --slip 0.1 --outer-radius 3 --out " +
                    (d / "out").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("ETA"), std::string::npos) << r.out;
  const fs::path out = d / "out";
  EXPECT_EQ(first_line(out / "fluid.csv"),
            "slip_velocity,slip_scaled,lift,drag,torque_y,lift_leading_hemisphere,lift_positive_pressure,"
            "reynolds,drag_coefficient,leading_abs_P_z,trailing_min_pressure,abs_P_z,abs_tau_z,"
            "passes_over_top,d,rho,rho_f,eta,a,gamma0,P0,wall,grid,grid_size,far_field,"
            "outer_radius,outer_condition");
  // Every file has its units sidecar.
  for (const char* f : {"fluid.csv", "fluid_surface_0.1.csv", "fluid_field_0.1.csv",
                        "fluid_pathlines_0.1.csv"})
    EXPECT_EQ(units_of(out / f).rfind("{", 0), 0u) << f;
  EXPECT_NE(units_of(out / "fluid.csv").find("\"drag\": \"N\""), std::string::npos);
  EXPECT_NE(units_of(out / "fluid_field_0.1.csv").find("\"u\": \"m/s\""), std::string::npos);
  EXPECT_NE(units_of(out / "fluid_surface_0.1.csv").find("\"pressure\": \"Pa\""), std::string::npos);
  EXPECT_NE(units_of(out / "fluid_pathlines_0.1.csv").find("\"t\": \"s\""), std::string::npos);
  EXPECT_EQ(first_line(out / "fluid_surface_0.1.csv"),
            "theta,phi,nx,ny,nz,area,pressure,shear_x,shear_y,shear_z,P_z,tau_z,sigma_z");
  EXPECT_EQ(first_line(out / "fluid_field_0.1.csv"), "x,z,u,w,p");
  EXPECT_EQ(first_line(out / "fluid_pathlines_0.1.csv"), "line,t,x,z");
  // Row: u_s = 0.1 and u*_s = 0.1/(5 * 0.02) = 1; Re_i and C_D of the paper
  // defaults (rho = 2500 kg/m3, d_i = 1.5 cm) with the row's drag, and the
  // analogue's eta = mu(I) P0/gamma0.
  const std::string row = first_line(out / "fluid.csv", 1);
  EXPECT_EQ(row.rfind("0.1,1,", 0), 0u) << row;
  const auto rows = read_rows(out / "fluid.csv");
  ASSERT_EQ(rows.size(), 1u);
  const auto& q = rows[0];
  EXPECT_DOUBLE_EQ(q.at("d"), 0.005);
  // The surface scalars of the granular neighbourhood: |P_z| on the leading
  // hemisphere about P0 |n_z| (P absolute), shear present, an indicator 0/1.
  EXPECT_GT(q.at("leading_abs_P_z"), 0.3 * 1000.0);
  EXPECT_LT(q.at("trailing_min_pressure"), q.at("leading_abs_P_z") / 0.3);
  EXPECT_GT(q.at("abs_tau_z"), 0.0);
  EXPECT_GT(q.at("abs_P_z"), 0.0);
  EXPECT_TRUE(q.at("passes_over_top") == 0.0 || q.at("passes_over_top") == 1.0);
  namespace th = granlift::theory;
  const double eta = th::granular_viscosity(
      th::mu_of_I(th::inertial_number(5.0, 0.005, 1000.0, 2500.0)), 1000.0, 5.0);
  EXPECT_NEAR(q.at("reynolds"), th::intruder_reynolds(2500.0, 0.015, 0.1, eta), 1e-9 * q.at("reynolds"));
  EXPECT_NEAR(q.at("drag_coefficient"), th::drag_coefficient(q.at("drag"), 2500.0, 0.015, 0.1),
              1e-8 * q.at("drag_coefficient"));
  // Pathlines: seeds every d_i/4 = 3.75 mm within |z| <= 2.5 d_i, on the
  // inflow edge of the |x| <= 10 a window; the first point of each line is
  // its seed, points 0.01 s apart.
  const auto pts = read_rows(out / "fluid_pathlines_0.1.csv");
  ASSERT_FALSE(pts.empty());
  int seeds = 0;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    if (pts[k].at("t") != 0) {
      EXPECT_NEAR(pts[k].at("t") - pts[k - 1].at("t"), 0.01, 1e-6);
      continue;
    }
    ++seeds;
    EXPECT_NEAR(std::abs(pts[k].at("x")), 0.075, 1e-9);
    const double z = pts[k].at("z") / 0.00375;
    EXPECT_NEAR(z, std::round(z), 1e-6);
    EXPECT_LE(std::abs(pts[k].at("z")), 2.5 * 0.015 + 1e-12);
  }
  EXPECT_GT(seeds, 10);
}

TEST(FluidPlaneVelocity, BilinearBetweenThePointsAndNoneInsideOrOutside) {
  // A 5 x 5 grid over |x|, |z| <= 2 with u = 1 + x + 2 z, w = x z (bilinear
  // cells reproduce both), the centre point left out as inside a sphere of
  // radius 0.5: it counts as at rest.
  std::vector<granlift::fluid::FieldPoint> field;
  for (int iz = -2; iz <= 2; ++iz)
    for (int ix = -2; ix <= 2; ++ix)
      if (ix != 0 || iz != 0) field.push_back({double(ix), double(iz), 1.0 + ix + 2.0 * iz, double(ix * iz), 0});
  const granlift::fluid::PlaneFieldVelocity v(field, 0.5);
  EXPECT_DOUBLE_EQ(v.x_min(), -2.0);
  EXPECT_DOUBLE_EQ(v.x_max(), 2.0);
  double u = 0, w = 0;
  ASSERT_TRUE(v(1.5, -1.25, u, w));
  EXPECT_NEAR(u, 1 + 1.5 - 2.5, 1e-12);
  EXPECT_NEAR(w, 1.5 * -1.25, 1e-12);
  ASSERT_TRUE(v(2.0, 2.0, u, w));  // the grid's corner
  EXPECT_NEAR(u, 7.0, 1e-12);
  // Next to the left-out centre: (0.5, 0.5) lies a quarter from it.
  ASSERT_TRUE(v(0.5, 0.5, u, w));
  EXPECT_NEAR(u, 0.25 * (0 + 2 + 3 + 4), 1e-12);
  EXPECT_FALSE(v(0.3, 0.2, u, w));   // inside the sphere
  EXPECT_FALSE(v(2.01, 0.0, u, w));  // outside the grid
  field.pop_back();                  // a grid without its last corner: not regular in x
  field.push_back({1.7, 2.0, 0, 0, 0});
  EXPECT_THROW(granlift::fluid::PlaneFieldVelocity(field, 0.5), granlift::fluid::FluidError);
}

TEST(FluidCli, ExplicitGridAndCentralFarField) {
  if (!fs::exists(GRANLIFT_BINARY)) GTEST_SKIP() << "granlift binary not built";
  const fs::path d = scratch("grid");
  const CliRun r = run_cli("fluid " + (d / "case.toml").string() +
                           " --slip 0.1 --outer-radius 3 --grid-size 4x4x16 --far-field central --out " +
                           (d / "out").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("grid 4x4x16"), std::string::npos) << r.out;
  const auto cells = read_cells(d / "out" / "fluid.csv");
  ASSERT_EQ(cells.size(), 1u);
  EXPECT_EQ(cells[0].at("grid"), "explicit");
  EXPECT_EQ(cells[0].at("grid_size"), "4x4x16");
  EXPECT_EQ(cells[0].at("far_field"), "central");
}

TEST(FluidCli, LimitedFarFieldAndOutflowConditionAreRecorded) {
  if (!fs::exists(GRANLIFT_BINARY)) GTEST_SKIP() << "granlift binary not built";
  const fs::path d = scratch("outflow");
  const CliRun r = run_cli("fluid " + (d / "case.toml").string() +
                           " --slip 0.1 --outer-radius 3 --grid-size 4x4x16 --outer-condition outflow --out " +
                           (d / "out").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto cells = read_cells(d / "out" / "fluid.csv");
  ASSERT_EQ(cells.size(), 1u);
  EXPECT_EQ(cells[0].at("far_field"), "limited");
  EXPECT_EQ(cells[0].at("outer_radius"), "3");
  EXPECT_EQ(cells[0].at("outer_condition"), "outflow");
}

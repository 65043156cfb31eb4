// granlift run's microstructure outputs: surface.csv/.vtp,
// field_xz.csv, pathlines.csv, snapshots + snapshots.pvd; a run killed in
// the measure phase and resumed writes them bitwise identical.
#include <gtest/gtest.h>

#include <iostream>

#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../common/cli_support.hpp"
#include "../common/csv.hpp"
#include "../common/tiny_case.hpp"

namespace fs = std::filesystem;
using namespace granlift;

namespace {

fs::path scratch(const std::string& name) { return test_support::scratch("micro-" + name); }
int run(const std::string& args) { return test_support::run_granlift(args); }
using test_support::slurp;

// A file without its provenance field data (the date and command line of
// the process that wrote it): what must be the same bits after a resume.
std::string without_provenance(const fs::path& p) {
  std::string t = slurp(p);
  const std::string open = "<Array type=\"String\" Name=\"provenance\"";
  for (auto a = t.find(open); a != std::string::npos; a = t.find(open)) {
    const auto b = t.find("</Array>", a);
    if (b == std::string::npos) break;
    t.erase(a, b + 8 - a);
  }
  return t;
}

// Momentum balance in the steady gravity-free cell without body forces: the
// time-mean contact stress of the bed away from the intruder carries the
// walls' load, s_zz =
// the wall pressure and -s_xz / s_zz = the walls' friction coefficient
// (both from summary.json, measured on the walls), and its trace / 3 is the
// pressure column. The field's stress is compressive positive, so the
// shear of the base flow (top wall moving +x) is s_xz < 0.
void expect_bulk_stress_carries_the_walls(const fs::path& run_dir, double tol_pressure,
                                          double tol_mu) {
  SCOPED_TRACE(run_dir.string());
  std::ifstream in(run_dir / "field_xz.csv");
  std::string line;
  std::getline(in, line);
  const auto head = test_support::split_csv(line);
  auto col = [&](const std::string& n) {
    return static_cast<std::size_t>(std::find(head.begin(), head.end(), n) - head.begin());
  };
  const std::size_t z = col("z"), phi = col("packing_fraction"), P = col("pressure"),
                    sxx = col("stress_xx"), syy = col("stress_yy"), szz = col("stress_zz"),
                    sxz = col("stress_xz");
  ASSERT_LT(sxz, head.size()) << line;
  double sum_zz = 0, sum_xz = 0;
  int n = 0;
  while (std::getline(in, line)) {
    const auto v = test_support::split_csv(line);
    const double zz = std::stod(v[szz]);
    EXPECT_NEAR((std::stod(v[sxx]) + std::stod(v[syy]) + zz) / 3.0, std::stod(v[P]),
                1e-6 * std::abs(std::stod(v[P])) + 1e-6);
    if (std::abs(std::stod(v[z])) < 0.01 || std::stod(v[phi]) < 0.4) continue;  // the intruder, the walls
    sum_zz += zz;
    sum_xz += std::stod(v[sxz]);
    ++n;
  }
  ASSERT_GT(n, 20);
  const auto m = nlohmann::json::parse(slurp(run_dir / "summary.json"))["measure"];
  const double Pw = m["wall_pressure"]["mean"], mu = m["friction_coefficient"]["mean"];
  std::printf("bulk s_zz %.1f Pa, wall pressure %.1f Pa; -s_xz/s_zz %.4f, walls' mu %.4f\n",
              sum_zz / n, Pw, -sum_xz / sum_zz, mu);
  EXPECT_NEAR(sum_zz / n, Pw, tol_pressure * Pw);
  EXPECT_NEAR(-sum_xz / sum_zz, mu, tol_mu * mu);
}

}  // namespace

TEST(MicrostructureCli, KilledRunResumesWithIdenticalMaps) {
  const auto d = scratch("resume");
  std::ofstream(d / "case.toml") << test_support::tiny_microstructure_case_toml(0.3);
  const std::string c = (d / "case.toml").string();
  const fs::path a = d / "a", b = d / "b";
  ASSERT_EQ(run("run " + c + " --quiet --out " + a.string()), 0);
  for (const char* f : {"surface.csv", "surface.vtp", "field_xz.csv", "pathlines.csv", "snapshots.pvd"})
    EXPECT_TRUE(fs::exists(a / f)) << f;
  // Snapshots at t = 0, 0.1, 0.2, 0.3 s (0.37 s in all).
  const std::string pvd = slurp(a / "snapshots.pvd");
  EXPECT_EQ(std::count(pvd.begin(), pvd.end(), '\n'), 5 + 4);  // 5 XML lines + 4 data sets
  for (int k = 0; k < 4; ++k) EXPECT_TRUE(fs::exists(a / "snapshots" / ("snap_00000" + std::to_string(k) + ".vtp")));
  EXPECT_NE(pvd.find("timestep=\"0.1\""), std::string::npos);
  const std::string surf = slurp(a / "surface.csv");
  EXPECT_EQ(surf.substr(0, surf.find('\n')),
            "theta,phi,nx,ny,nz,area,pressure,shear_x,shear_y,shear_z,P_z,tau_z,sigma_z");
  EXPECT_EQ(std::count(surf.begin(), surf.end(), '\n'), 1 + 96);  // header, 96 bins

  // Kill B in the measure phase (> 0.15 s: timeseries lines > 150) after
  // a checkpoint, then resume.
  const std::string kill_script =
      "bash -c '" + std::string(GRANLIFT_BINARY) + " run " + c + " --quiet --out " + b.string() +
      " >/dev/null 2>&1 & pid=$!; for i in $(seq 1 6000); do "
      "if [ -f " + (b / "checkpoint.bin").string() + " ] && [ $(grep -c . " + (b / "timeseries.csv").string() +
      " 2>/dev/null || echo 0) -gt 150 ]; then break; fi; sleep 0.01; done; kill -9 $pid; wait $pid 2>/dev/null; true'";
  ASSERT_EQ(std::system(kill_script.c_str()), 0);
  ASSERT_TRUE(fs::exists(b / "checkpoint.bin"));
  ASSERT_FALSE(fs::exists(b / "summary.json")) << "the run finished before it could be killed";
  ASSERT_FALSE(fs::exists(b / "surface.csv"));
  ASSERT_EQ(run("run " + c + " --quiet --resume --out " + b.string()), 0);
  for (const char* f : {"surface.csv", "surface.vtp", "field_xz.csv", "pathlines.csv", "snapshots.pvd",
                        "field_xz.vti", "cell.vtp", "run.pvd"})
    EXPECT_EQ(without_provenance(a / f), without_provenance(b / f)) << f << " differs after kill + resume";
  EXPECT_EQ(without_provenance(a / "snapshots" / "snap_000003.vtp"),
            without_provenance(b / "snapshots" / "snap_000003.vtp"));
  EXPECT_NE(slurp(b / "field_xz.vti").find("Name=\"provenance\""), std::string::npos);

  // A second reader (VTK's own, python3-vtk9) opens the zlib-compressed files.
  const auto r = test_support::capture(
      "/usr/bin/python3 " + (fs::path(GRANLIFT_TEST_SOURCE_DIR) / "tests/cli/read_vtk.py").string() +
      " " + (b / "field_xz.vti").string() + " " + (b / "cell.vtp").string() + " " +
      (b / "snapshots" / "snap_000003.vtp").string() + " " + (b / "run.pvd").string());
  if (r.rc == 3) {
    std::cout << "[ SKIPPED ] VTK read-back: no python3 vtk module (apt-get install python3-vtk9)\n";
  } else {
    ASSERT_EQ(r.rc, 0) << r.out;
    const auto j = nlohmann::json::parse(r.out);
    const auto& vti = j[(b / "field_xz.vti").string()];
    // field_bin = 1 d over l_x = 4 d_i = 4 d: 4 cells in x.
    EXPECT_EQ(vti["dimensions"][0], 5);
    EXPECT_EQ(vti["dimensions"][1], 2);
    for (const char* a : {"cell:velocity", "cell:packing_fraction", "cell:pressure",
                          "cell:pressure_kinetic", "cell:stress"})
      EXPECT_TRUE(vti["arrays"].contains(a)) << a << " " << vti.dump();
    EXPECT_EQ(vti["arrays"]["cell:velocity"]["components"], 3);
    EXPECT_EQ(vti["arrays"]["cell:stress"]["components"], 6);
    EXPECT_GT(vti["arrays"]["cell:stress"]["max"].get<double>(), 0.0);  // Pa, s_zz of the bed
    EXPECT_GT(vti["arrays"]["cell:packing_fraction"]["max"].get<double>(), 0.3);
    EXPECT_LT(vti["arrays"]["cell:packing_fraction"]["max"].get<double>(), 0.9);
    EXPECT_NE(vti["provenance"]["command_line"].get<std::string>().find("--resume"), std::string::npos);
    EXPECT_NEAR(vti["time"].get<double>(), 0.37, 1e-9);
    const auto& cellv = j[(b / "cell.vtp").string()];
    EXPECT_EQ(cellv["lines"], 12);
    EXPECT_EQ(cellv["polys"], 2);
    const auto& snap = j[(b / "snapshots" / "snap_000003.vtp").string()];
    EXPECT_EQ(snap["points"], snap["arrays"]["point:radius"]["tuples"]);
    EXPECT_EQ(snap["arrays"]["point:velocity"]["components"], 3);
    EXPECT_NEAR(snap["time"].get<double>(), 0.3, 1e-12);
    const auto& pvd = j[(b / "run.pvd").string()]["datasets"];
    ASSERT_EQ(pvd.size(), 2u * 4u + 2u);  // 4 snapshots x (particles, walls), cell, field
    EXPECT_EQ(pvd.back()["file"], "field_xz.vti");
    EXPECT_EQ(pvd.back()["part"], "2");
  }
  fs::remove_all(d);
}

// A compacted, sheared tiny cell (0.3 s at P0, then fixed volume) without
// the streamwise controller, whose body force would carry part of the shear
// between the walls (with it, gain 0.1, the bulk -s_xz / s_zz is ~15 %
// below the walls' mu here): the field's stress is the walls' within the
// scatter of a 0.3 s average over one slab 4 x 1 d wide, whose layers'
// s_zz differ by +-20 %: over seeds and checkpoint intervals the slab's s_zz
// came within 16 % of the wall pressure and its -s_xz / s_zz within 15 % of
// the walls' mu, so the test allows 20 % and 25 %: it catches a sign, a
// factor two or a lost contact, and the unit tests (test_flow_field.cpp)
// check the formula exactly.
TEST(MicrostructureCli, BulkStressOfTheFieldCarriesTheWallLoad) {
  const auto d = scratch("stress");
  std::ofstream(d / "case.toml")
      << "[intruder]\nsize_ratio = 1\n[flow]\nslip_velocity_scaled = 1.0\n"
         "[domain]\nlength = 4\nwidth = 4\nheight = 16\n[controller]\nexclusion_radius = 1\n"
         "gain = 0\n[run]\npressure_time = 0.3\nsettle_time = 0.05\nmeasure_time = 0.3\n"
         "threads = 1\n[output]\ncheckpoint_interval = 0\n";
  ASSERT_EQ(run("run " + (d / "case.toml").string() + " --quiet --out " + (d / "a").string()), 0);
  expect_bulk_stress_carries_the_walls(d / "a", 0.20, 0.25);
  // The surroundings' scalars of the same maps (values in
  // tests/measure/test_neighbourhood.cpp): a dense bed behind a slow
  // intruder, the vertical shear traction a fraction of the normal one.
  const auto nb = nlohmann::json::parse(slurp(d / "a" / "summary.json"))["neighbourhood"];
  EXPECT_GT(nb["trailing_bins"].get<int>(), 0) << nb.dump();
  EXPECT_GT(nb["trailing_packing_fraction"].get<double>(), 0.3) << nb.dump();
  EXPECT_GT(nb["leading_abs_P_z"].get<double>(), 0.0) << nb.dump();
  EXPECT_GT(nb["abs_tau_z_over_abs_P_z"].get<double>(), 0.0) << nb.dump();
  EXPECT_LT(nb["abs_tau_z_over_abs_P_z"].get<double>(), 1.0) << nb.dump();
  fs::remove_all(d);
}

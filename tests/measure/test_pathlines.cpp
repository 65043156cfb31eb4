// The one pathline integrator (measure/pathlines.hpp) in analytic fields:
// seeding on the inflow edge, the end of a line at the window's edge and at
// a hole, the periodic direction rule, the fig-9 seeding and the CSV.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "measure/pathlines.hpp"

namespace gm = granlift::measure;

TEST(Pathlines, ShearFlowSeedsOnTheInflowEdgeAndEndsOutside) {
  // u = gamma (z - z0), w = 0 in [-L/2, L/2]: lines above z0 enter at x_min
  // and run rightwards, those below enter at x_max; the seed at z0 does not
  // move and gives no line.
  const double gamma = 5.0, L = 0.04, spacing = 0.002, z0 = 2 * spacing;
  const gm::PlaneVelocity shear = [&](double x, double z, double& u, double& w) {
    if (std::abs(x) > 0.5 * L + 0.01) return false;  // a little margin for the last step
    u = gamma * (z - z0);
    w = 0;
    return true;
  };
  const gm::PathlineSeeding s{spacing, 5 * spacing, 100.0, 0.01};
  const auto pts = gm::integrate_pathlines(shear, {-0.5 * L, 0.5 * L, false}, s);
  ASSERT_FALSE(pts.empty());
  EXPECT_EQ(pts.back().line, 9);  // 11 seeds, the one at z0 skipped
  for (std::size_t q = 0; q < pts.size(); ++q) {
    const auto& p = pts[q];
    const double us = gamma * (p.z - z0);
    const double x0 = us > 0 ? -0.5 * L : 0.5 * L;
    EXPECT_NEAR(p.x, x0 + us * p.t, 1e-12);
    const bool last = q + 1 == pts.size() || pts[q + 1].line != p.line;
    if (last) {
      EXPECT_GT(std::abs(p.x), 0.5 * L) << "line " << p.line << " ends outside";
    } else {
      EXPECT_LE(std::abs(p.x), 0.5 * L);
      EXPECT_NEAR(pts[q + 1].t - p.t, 0.01, 1e-12);
    }
  }
}

TEST(Pathlines, ALineEndsBeforeAHoleInTheField) {
  // Uniform u = 1 m/s around a hole of radius 0.25 m (no velocity there):
  // the line at z = 0 ends before it, lines past it cross the window.
  const gm::PlaneVelocity v = [](double x, double z, double& u, double& w) {
    if (x * x + z * z < 0.0625 || std::abs(x) > 1.1) return false;
    u = 1.0;
    w = 0.0;
    return true;
  };
  const auto pts = gm::integrate_pathlines(v, {-1.0, 1.0, false}, {0.1, 0.5, 10.0, 0.01});
  double end_mid = 0, end_top = 0;
  for (const auto& p : pts) {
    if (std::abs(p.z) < 1e-12) end_mid = p.x;
    if (std::abs(p.z - 0.5) < 1e-12) end_top = p.x;
  }
  EXPECT_LT(end_mid, -0.25);
  EXPECT_GT(end_mid, -0.3);
  EXPECT_GT(end_top, 1.0);
  EXPECT_EQ(pts.back().line, 10);  // 11 seeds, all with u > 0
}

TEST(Pathlines, PeriodicFieldReadsTheDirectionAtXMin) {
  // u < 0 at x_min and u > 0 at x_max: no inflow edge in a bounded window,
  // but in a periodic field the two edges are one place and the line starts
  // at x_max, moving left.
  const gm::PlaneVelocity v = [](double x, double, double& u, double& w) {
    u = x < 0 ? -1.0 : 1.0;
    w = 0.0;
    return true;
  };
  const gm::PathlineSeeding s{1.0, 0.0, 0.05, 0.01};
  EXPECT_TRUE(gm::integrate_pathlines(v, {-1.0, 1.0, false}, s).empty());
  const auto pts = gm::integrate_pathlines(v, {-1.0, 1.0, true}, s);
  ASSERT_EQ(pts.size(), 2u);  // the seed, then outside at once
  EXPECT_DOUBLE_EQ(pts[0].x, 1.0);
  EXPECT_GT(pts[1].x, 1.0);
}

TEST(Pathlines, Fig9SeedingReachesAboveTheZeroVelocityPlane) {
  // Paper base case: d_i = 1.5 cm, d = 5 mm, gamma0 = 5 1/s.
  const auto small = gm::fig9_seeding(0.015, 0.005, 0.05, 5.0);
  EXPECT_DOUBLE_EQ(small.spacing, 0.00375);
  EXPECT_DOUBLE_EQ(small.z_max, 2.5 * 0.015);
  EXPECT_DOUBLE_EQ(small.dt, 0.01);
  EXPECT_NEAR(std::remainder(0.05, small.dt), 0.0, 1e-15);  // fig 9's dots fall on points
  const auto large = gm::fig9_seeding(0.015, 0.005, -0.5, 5.0);
  EXPECT_DOUBLE_EQ(large.z_max, 1.2 * 0.5 / 5.0 + 2 * 0.005);
  EXPECT_GT(large.z_max, 0.5 / 5.0);
}

TEST(Pathlines, CsvHasItsHeaderFirst) {
  const auto path = std::filesystem::temp_directory_path() / "granlift_pathlines_test.csv";
  gm::write_pathlines(path.string(), {{0, 0.0, -0.5, 0.25}, {0, 0.01, -0.49, 0.25}});
  std::ifstream in(path);
  std::string h, r;
  std::getline(in, h);
  std::getline(in, r);
  EXPECT_EQ(h, "line,t,x,z");
  EXPECT_EQ(r, "0,0,-0.5,0.25");
  // The units are in the sidecar granlift_pathlines_test.units.json.
  const auto units = std::filesystem::temp_directory_path() / "granlift_pathlines_test.units.json";
  std::ifstream uj(units);
  std::stringstream ss;
  ss << uj.rdbuf();
  EXPECT_EQ(ss.str(), "{\n  \"line\": \"1\",\n  \"t\": \"s\",\n  \"x\": \"m\",\n  \"z\": \"m\"\n}\n");
  std::filesystem::remove(path);
  std::filesystem::remove(units);
}

TEST(Pathlines, BlockingIndicatorSeesTheFlowPassOverTheTop) {
  // Shear flow relative to the intruder, u = gamma0 z - u_s (u_s > 0): the
  // lines between the intruder and the zero-velocity plane run from +x to
  // -x over its top.
  const double g = 5.0, us = 0.1;
  const gm::PlaneVelocity shear = [&](double, double z, double& u, double& w) {
    u = g * z - us;
    w = 0;
    return true;
  };
  const auto lines = gm::integrate_pathlines(shear, {-0.05, 0.05, false}, {0.005, 0.04, 5.0, 0.01});
  EXPECT_EQ(gm::passes_over_top(lines, us), 1.0);
  // Blocking: above the intruder the line turns back before x = 0; below,
  // a line passes under it (z < 0), which is not over the top.
  const std::vector<gm::PathPoint> blocked = {
      {0, 0.0, 0.05, 0.01}, {0, 0.1, 0.02, 0.012}, {0, 0.2, 0.005, 0.02}, {0, 0.3, 0.03, 0.03},
      {1, 0.0, 0.05, -0.01}, {1, 0.1, 0.0, -0.012}, {1, 0.2, -0.05, -0.01}};
  EXPECT_EQ(gm::passes_over_top(blocked, us), 0.0);
  // Mirrored (u_s < 0: the flow comes from -x and passes under the bottom).
  std::vector<gm::PathPoint> mirrored = blocked;
  for (auto& p : mirrored) p.x = -p.x, p.z = -p.z;
  EXPECT_EQ(gm::passes_over_top(mirrored, -us), 0.0);
  // Line 1 (now from -x to +x at z > 0) is on the far side for u_s < 0;
  // moved to z < 0 it passes over the mirrored top.
  for (int k : {4, 5, 6}) mirrored[static_cast<std::size_t>(k)].z = -0.012;
  EXPECT_EQ(gm::passes_over_top(mirrored, -us), 1.0);
  EXPECT_TRUE(std::isnan(gm::passes_over_top({}, us)));
  // Two lines are not one: the last point of a line and the first of the
  // next do not make a crossing.
  EXPECT_EQ(gm::passes_over_top({{0, 0.0, 0.01, 0.01}, {1, 0.0, -0.01, 0.01}}, us), 0.0);
}

TEST(Pathlines, ReadGivesBackWhatWriteWrote) {
  const auto path = std::filesystem::temp_directory_path() / "granlift_pathlines_read.csv";
  const std::vector<gm::PathPoint> lines = {{0, 0.0, 0.05, 0.01}, {0, 0.01, 0.02, 0.0125}, {3, 0.0, -0.5, -1e-3}};
  gm::write_pathlines(path.string(), lines);
  const auto back = gm::read_pathlines(path.string());
  ASSERT_EQ(back.size(), lines.size());
  for (std::size_t k = 0; k < lines.size(); ++k) {
    EXPECT_EQ(back[k].line, lines[k].line);
    EXPECT_DOUBLE_EQ(back[k].x, lines[k].x);
    EXPECT_DOUBLE_EQ(back[k].z, lines[k].z);
  }
  std::ofstream(path) << "line,t,x,z\n0,0,1\n";
  EXPECT_THROW(gm::read_pathlines(path.string()), std::runtime_error);
  std::filesystem::remove(path);
  std::filesystem::remove(std::filesystem::temp_directory_path() / "granlift_pathlines_read.units.json");
}

// fits.csv: data sets of F_L(u_s) grouped from synthetic summaries, with a
// known parabola about the maximum and a known line through the zero
// crossing, so a wrong grouping, window or propagation changes the numbers.
#include <gtest/gtest.h>

#include "../common/csv.hpp"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "stats/fit.hpp"
#include "study/gather.hpp"
#include "study/lift_fits.hpp"

namespace fs = std::filesystem;
namespace st = granlift::study;

namespace {

constexpr double kLiftScale = 0.01;  // N
constexpr double kSlipScale = 0.2;   // m/s

// F*_L(u*_s) of the base set: a parabola with its maximum 1.2 at u*_s = 1.1
// up to u*_s = 1.5, then a line through zero at u*_s = 3.3.
double base_curve(double u) { return u <= 1.5 ? 1.2 - 0.8 * (u - 1.1) * (u - 1.1) : -0.4 * (u - 3.3); }
const std::vector<double> kSlips = {0, 0.5, 0.75, 1, 1.25, 1.5, 2, 2.5, 3, 3.5, 4};

struct Point {
  double shear_rate = 5, pressure = 1000, size_ratio = 3;
  std::string motion = "fixed", rotation = "none";
  double omega = 0;
  double slip = 0, lift = 0, sem = 0.05;
};

nlohmann::json summary(const Point& r) {
  nlohmann::json j;
  j["case"]["flow"] = {{"shear_rate", r.shear_rate}, {"pressure", r.pressure},
                       {"slip_velocity", r.slip * kSlipScale}};
  j["case"]["intruder"] = {{"size_ratio", r.size_ratio}, {"motion", r.motion},
                           {"rotation", r.rotation}, {"angular_velocity_scaled", r.omega}};
  j["measure"]["lift"] = {{"mean", r.lift * kLiftScale}, {"sem", r.sem * kLiftScale}};
  j["derived"] = {{"inertial_number", 0.03 * r.shear_rate / std::sqrt(r.pressure)},
                  {"lift_scale", kLiftScale}, {"slip_scale", kSlipScale}};
  j["scaled"] = {{"lift", r.lift}, {"lift_sem", r.sem}, {"slip", r.slip},
                 {"drag", -0.5}, {"drag_sem", 0.01}, {"lift_to_drag", 2.0}};
  j["drag_law"] = {{"reynolds", 1.0}, {"drag_coefficient", 24.0}, {"drag_coefficient_sem", 1.0}};
  return j;
}

fs::path fresh_dir(const std::string& name) {
  const auto d = fs::temp_directory_path() / ("granlift_fits_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d / "cases");
  return d;
}

void write_run(const fs::path& dir, const std::string& name, const Point& r) {
  fs::create_directories(dir / "cases" / name);
  std::ofstream(dir / "cases" / name / "summary.json") << summary(r).dump();
}

// The base set written under names that do not sort by slip.
void write_base_set(const fs::path& dir, const Point& proto, const std::string& prefix) {
  for (std::size_t i = 0; i < kSlips.size(); ++i) {
    Point r = proto;
    r.slip = kSlips[i];
    r.lift = r.slip == 0 ? -0.3 : base_curve(r.slip);  // noise about 0 at u_s = 0
    write_run(dir, prefix + std::to_string(kSlips.size() - i), r);
  }
}

using granlift::test_support::split_csv;

// fits.csv as {set id: {column: cell}}, with the header.
struct Table {
  std::vector<std::string> header;
  std::map<std::string, std::map<std::string, std::string>> rows;
  std::vector<std::string> order;  // set ids in file order
};
Table read_fits(const fs::path& dir) {
  Table t;
  std::ifstream in(dir / "fits.csv");
  std::string line;
  std::getline(in, line);
  t.header = split_csv(line);
  while (std::getline(in, line)) {
    const auto cells = split_csv(line);
    EXPECT_EQ(cells.size(), t.header.size()) << line;
    std::map<std::string, std::string> r;
    for (std::size_t k = 0; k < cells.size() && k < t.header.size(); ++k) r[t.header[k]] = cells[k];
    t.order.push_back(r["set"]);
    t.rows[r["set"]] = r;
  }
  return t;
}

double num(const std::map<std::string, std::string>& row, const std::string& col) {
  const auto it = row.find(col);
  EXPECT_TRUE(it != row.end()) << col;
  EXPECT_FALSE(it == row.end() || it->second.empty()) << col << " is empty";
  return it == row.end() || it->second.empty() ? std::nan("") : std::stod(it->second);
}

const char* kHeader =
    "set,shear_rate,pressure,size_ratio,motion,rotation,angular_velocity_scaled,inertial_number,"
    "points,lift_max_scaled,lift_max_scaled_sem,slip_at_lift_max_scaled,"
    "slip_at_lift_max_scaled_sem,zero_crossing_slip_scaled,zero_crossing_slip_scaled_sem,"
    "lift_max,lift_max_sem,zero_crossing_slip,zero_crossing_slip_sem,fit_note";

}  // namespace

TEST(LiftFits, KnownParabolaAndZeroCrossingWithPropagatedErrors) {
  const auto dir = fresh_dir("known");
  write_base_set(dir, Point{}, "base_");
  const auto rep = st::gather(dir, nullptr);
  EXPECT_EQ(rep.fit_sets, 1);
  EXPECT_EQ(rep.fit_left_out, 0);
  std::ifstream in(dir / "fits.csv");
  std::string first;
  std::getline(in, first);
  EXPECT_EQ(first, kHeader);
  const auto t = read_fits(dir);
  ASSERT_EQ(t.rows.size(), 1u);
  const auto& r = t.rows.begin()->second;
  EXPECT_EQ(r.at("set"), "g5_P1000_R3_fixed_none_w0");
  EXPECT_EQ(r.at("points"), "11");
  EXPECT_EQ(r.at("motion"), "fixed");
  EXPECT_EQ(r.at("fit_note"), "");
  EXPECT_NEAR(num(r, "inertial_number"), 0.03 * 5 / std::sqrt(1000.0), 1e-15);
  EXPECT_NEAR(num(r, "lift_max_scaled"), 1.2, 1e-9);
  EXPECT_NEAR(num(r, "slip_at_lift_max_scaled"), 1.1, 1e-9);
  EXPECT_NEAR(num(r, "zero_crossing_slip_scaled"), 3.3, 1e-9);
  EXPECT_NEAR(num(r, "lift_max"), 1.2 * kLiftScale, 1e-11);
  EXPECT_NEAR(num(r, "zero_crossing_slip"), 3.3 * kSlipScale, 1e-9);
  // The line through 2.5, 3, 3.5, 4 (equal sigma s, slope c1):
  // var(x0) = s^2/c1^2 (1/N + (x0 - mean x)^2 / Sxx).
  const double var_x0 = 0.05 * 0.05 / (0.4 * 0.4) * (1.0 / 4 + 0.05 * 0.05 / 1.25);
  EXPECT_NEAR(num(r, "zero_crossing_slip_scaled_sem"), std::sqrt(var_x0), 1e-9);
  EXPECT_NEAR(num(r, "zero_crossing_slip_sem"), std::sqrt(var_x0) * kSlipScale, 1e-9);
  // The parabola through the 5 points about the maximum at u*_s = 1.
  const std::vector<double> x = {0.5, 0.75, 1, 1.25, 1.5}, s(5, 0.05);
  std::vector<double> y;
  for (double u : x) y.push_back(base_curve(u));
  const auto pk = granlift::stats::fit_parabola_peak(x, y, s);
  EXPECT_NEAR(num(r, "lift_max_scaled_sem"), pk.y_max_err, 1e-12);
  EXPECT_NEAR(num(r, "slip_at_lift_max_scaled_sem"), pk.x_max_err, 1e-12);
  EXPECT_NEAR(num(r, "lift_max_sem"), pk.y_max_err * kLiftScale, 1e-12);
  EXPECT_GT(pk.y_max_err, 0.0);

  // The errors come from the points' standard errors: doubling them doubles
  // every error and leaves the values.
  const auto dir2 = fresh_dir("known_sem2");
  Point doubled;
  doubled.sem = 0.1;
  write_base_set(dir2, doubled, "base_");
  st::gather(dir2, nullptr);
  const auto t2 = read_fits(dir2);
  ASSERT_EQ(t2.rows.size(), 1u);
  const auto& r2 = t2.rows.begin()->second;
  EXPECT_NEAR(num(r2, "lift_max_scaled"), 1.2, 1e-9);
  EXPECT_NEAR(num(r2, "lift_max_scaled_sem"), 2 * pk.y_max_err, 1e-12);
  EXPECT_NEAR(num(r2, "zero_crossing_slip_scaled_sem"), 2 * std::sqrt(var_x0), 1e-9);
}

TEST(LiftFits, OneSetPerParameterSetSortedWithReasonsForMissingFits) {
  const auto dir = fresh_dir("sets");
  write_base_set(dir, Point{}, "a_");
  // Another pressure: a parabola with its maximum 1 at 1.5 that stays
  // positive (no reversal) -> no zero crossing.
  for (double u : {0.5, 1.0, 1.5, 2.0, 3.0}) {
    Point r;
    r.pressure = 500;
    r.slip = u;
    r.lift = 1.0 - 0.2 * (u - 1.5) * (u - 1.5);
    write_run(dir, "b_" + std::to_string(u), r);
  }
  // Imposed rotation: omega0* is part of the key.
  for (double w : {1.0, -1.0}) {
    Point r;
    r.rotation = "imposed";
    r.omega = w;
    r.slip = 1;
    r.lift = 0.5;
    write_run(dir, "c_" + std::to_string(w), r);
  }
  // Free rotation: the key has w0 whatever the summary's omega0*.
  Point free;
  free.rotation = "free";
  free.omega = 0.7;
  free.slip = 1;
  write_run(dir, "d_free", free);
  // A free_z intruder at the same gamma0, P0, R.
  Point fz;
  fz.motion = "free_z";
  fz.slip = 1;
  write_run(dir, "e_fz", fz);
  // A stand-in summary without scaled values: left out, counted.
  fs::create_directories(dir / "cases" / "f_stub");
  std::ofstream(dir / "cases" / "f_stub" / "summary.json") << R"({"measure": {"lift": {"mean": 1}}})";

  const auto rep = st::gather(dir, nullptr);
  EXPECT_EQ(rep.fit_left_out, 1);
  const auto t = read_fits(dir);
  EXPECT_EQ(t.order, (std::vector<std::string>{
                         "g5_P500_R3_fixed_none_w0", "g5_P1000_R3_fixed_free_w0",
                         "g5_P1000_R3_fixed_imposed_w-1", "g5_P1000_R3_fixed_imposed_w1",
                         "g5_P1000_R3_fixed_none_w0", "g5_P1000_R3_free_z_none_w0"}));
  EXPECT_EQ(rep.fit_sets, 6);
  // The base set is untouched by its neighbours.
  const auto& base = t.rows.at("g5_P1000_R3_fixed_none_w0");
  EXPECT_EQ(base.at("points"), "11");
  EXPECT_NEAR(num(base, "lift_max_scaled"), 1.2, 1e-9);
  EXPECT_NEAR(num(base, "zero_crossing_slip_scaled"), 3.3, 1e-9);
  const auto& p500 = t.rows.at("g5_P500_R3_fixed_none_w0");
  EXPECT_EQ(p500.at("points"), "5");
  EXPECT_EQ(p500.at("pressure"), "500");
  EXPECT_NEAR(num(p500, "lift_max_scaled"), 1.0, 1e-9);
  EXPECT_NEAR(num(p500, "slip_at_lift_max_scaled"), 1.5, 1e-9);
  EXPECT_EQ(p500.at("zero_crossing_slip_scaled"), "");
  EXPECT_EQ(p500.at("zero_crossing_slip_scaled_sem"), "");
  EXPECT_EQ(p500.at("zero_crossing_slip"), "");
  EXPECT_EQ(p500.at("fit_note"), "no sign change");
  const auto& w1 = t.rows.at("g5_P1000_R3_fixed_imposed_w1");
  EXPECT_EQ(w1.at("angular_velocity_scaled"), "1");
  EXPECT_EQ(w1.at("points"), "1");
  EXPECT_EQ(w1.at("lift_max_scaled"), "");
  EXPECT_EQ(w1.at("fit_note"), "fewer than 3 points for the parabola; fewer than 2 points for the line");
  EXPECT_EQ(t.rows.at("g5_P1000_R3_fixed_free_w0").at("angular_velocity_scaled"), "0");
}

TEST(LiftFits, PointsSortedBySlipAndReasonsForLeftOutPoints) {
  std::vector<std::pair<st::LiftSetKey, st::LiftPoint>> pts;
  for (double u : {3.0, 0.5, 2.0, 1.0}) {
    Point r;
    r.slip = u;
    r.lift = base_curve(u);
    auto p = st::lift_point("u" + std::to_string(u), summary(r));
    ASSERT_TRUE(p.has_value());
    pts.push_back(*p);
  }
  const auto sets = st::lift_sets(pts);
  ASSERT_EQ(sets.size(), 1u);
  std::vector<double> order;
  for (const auto& p : sets[0].points) order.push_back(p.slip_scaled);
  EXPECT_EQ(order, (std::vector<double>{0.5, 1.0, 2.0, 3.0}));
  EXPECT_NEAR(sets[0].points[1].slip, 1.0 * kSlipScale, 1e-15);
  EXPECT_NEAR(sets[0].points[1].lift, base_curve(1.0) * kLiftScale, 1e-15);

  // A point without a standard error is left out of the fits, and said so.
  const std::vector<double> x = {0.5, 0.75, 1, 1.25, 1.5, 2, 2.5, 3, 3.5, 4};
  std::vector<double> y, s;
  for (double u : x) y.push_back(base_curve(u)), s.push_back(0.05);
  s[9] = std::nan("");
  const auto f = st::fit_lift_curve(x, y, s);
  ASSERT_TRUE(f.peak && f.zero);
  EXPECT_EQ(f.notes, (std::vector<std::string>{"1 point(s) without a standard error left out"}));
  EXPECT_NEAR(f.zero->x0, 3.3, 1e-9);
  EXPECT_EQ(f.zero->count, 3u);  // 2.5, 3, 3.5: the 4.0 point has no error
  // A maximum at the end of the slip range is not a maximum of the curve.
  const std::vector<double> xr = {0.5, 1, 1.5, 2, 2.5}, yr = {0.1, 0.5, 0.8, 1.0, 1.1}, sr(5, 0.01);
  const auto rising = st::fit_lift_curve(xr, yr, sr);
  EXPECT_FALSE(rising.peak);
  EXPECT_FALSE(rising.zero);
  EXPECT_EQ(rising.notes, (std::vector<std::string>{"maximum outside the points of the parabola",
                                                     "no sign change"}));
}

TEST(LiftFits, UnitsSidecarNamesEveryColumn) {
  const auto dir = fresh_dir("units");
  write_base_set(dir, Point{}, "a_");
  st::gather(dir, nullptr);
  std::ifstream in(dir / "fits.units.json");
  const auto units = nlohmann::json::parse(in);
  const auto header = read_fits(dir).header;
  EXPECT_EQ(units.size(), header.size());
  for (const auto& h : header) EXPECT_TRUE(units.contains(h)) << h;
  EXPECT_EQ(units["lift_max"], "N");
  EXPECT_EQ(units["lift_max_sem"], "N");
  EXPECT_EQ(units["zero_crossing_slip"], "m/s");
  EXPECT_EQ(units["pressure"], "Pa");
  EXPECT_EQ(units["shear_rate"], "1/s");
  EXPECT_EQ(units["lift_max_scaled"], "1");
}

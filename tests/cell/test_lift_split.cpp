// The lift's split into the normal and the frictional parts of the
// intruder's contact forces (timeseries intruder_fz_normal, summary
// measure.lift_normal / lift_tangential), checked against the surface map,
// which accumulates the same contacts by another route.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>

#include "../common/cli_support.hpp"
#include "../common/csv.hpp"
#include "../common/tiny_case.hpp"
#include "cell/run_case.hpp"
#include "io/case.hpp"

using namespace granlift;

namespace {

// Columns of a CSV file granlift wrote (header on the first line).
std::map<std::string, std::vector<double>> read_columns(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::string line;
  std::getline(f, line);
  const auto names = test_support::split_csv(line);
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(f, line)) {
    const auto cells = test_support::split_csv(line);
    for (std::size_t k = 0; k < names.size(); ++k) cols[names[k]].push_back(std::stod(cells.at(k)));
  }
  return cols;
}

}  // namespace

TEST(LiftSplit, NormalAndFrictionalPartsAddUpAndMatchTheSurfaceMap) {
  // Sampled every step, so that the measure samples and the surface map
  // see the same steps; imposed rotation makes the frictional part large.
  auto c = io::parse_case(test_support::tiny_case_toml(0.05, 0.01, 0.03), "tiny");
  c.intruder.rotation = io::IntruderRotation::Imposed;
  c.intruder.angular_velocity_scaled = 1.0;
  c.run.sample_interval = c.run.time_step;
  const auto dir = test_support::scratch("lift-split");
  const auto j = cell::run_case(c, dir.string(), false, {});

  const auto& m = j["measure"];
  const double lift = m["lift"]["mean"].get<double>();
  const double normal = m["lift_normal"]["mean"].get<double>();
  const double friction = m["lift_tangential"]["mean"].get<double>();
  EXPECT_NEAR(normal + friction, lift, 1e-12 * std::abs(lift) + 1e-15);
  EXPECT_GT(std::abs(friction), 1e-3 * std::abs(normal));  // not trivially zero
  EXPECT_FALSE(j["scaled"]["lift_tangential_sem"].is_null());

  // Every sample, from the pressure phase on, has the split.
  const auto ts = read_columns(dir / "timeseries.csv");
  ASSERT_TRUE(ts.count("intruder_fz_normal"));
  for (double v : ts.at("intruder_fz_normal")) ASSERT_TRUE(std::isfinite(v));

  // The surface map's area integrals of P_z and tau_z are the same means.
  const auto s = read_columns(dir / "surface.csv");
  double pz = 0, tz = 0;
  for (std::size_t k = 0; k < s.at("area").size(); ++k) {
    pz += s.at("P_z")[k] * s.at("area")[k];
    tz += s.at("tau_z")[k] * s.at("area")[k];
  }
  const double scale = std::abs(normal) + std::abs(friction);
  EXPECT_NEAR(pz, normal, 1e-6 * scale);
  EXPECT_NEAR(tz, friction, 1e-6 * scale);
}

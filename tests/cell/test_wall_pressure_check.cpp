// The fixed-volume wall-pressure check: the windows the gap is chosen over,
// the gap selection's pressure error, and the tolerance max(1 %, 2 SE).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cell/wall_pressure_check.hpp"

using namespace granlift;

namespace {

control::WallProtocol protocol(double Tp, double Ts, double Tm) {
  control::WallPair w;
  w.half_gap = 0.05;
  w.area = 1e-3;
  w.pressure = 1000;
  return control::WallProtocol({Tp, Ts, Tm}, w);
}

// Samples every 1 ms over the whole run; the gap is h0 plus white noise of
// relative size `inside` in the selection windows and `outside` elsewhere.
std::vector<measure::Sample> samples(const control::WallProtocol& p, double inside,
                                     double outside, unsigned seed = 7) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  const double h0 = 0.1, dt = 1e-3;
  const auto windows = p.gap_windows();
  std::vector<measure::Sample> out;
  for (double t = dt; t <= p.phases().total_time() + 1e-12; t += dt) {
    bool in = false;
    for (const auto& w : windows) in = in || (t > w.start && t <= w.end);
    const double h = h0 * (1.0 + (in ? inside : outside) * n(rng));
    measure::Sample s;
    s.time = t;
    s.z_top = 0.5 * h;
    s.z_bottom = -0.5 * h;
    out.push_back(s);
  }
  return out;
}

}  // namespace

TEST(WallPressureCheck, PaperPhasesAverageDevelopedPhaseOneAndTheServo) {
  const auto w = protocol(2.0, 2.0, 4.0).gap_windows();
  ASSERT_EQ(w.size(), 2u);
  EXPECT_NEAR(w[0].start, 1.0, 1e-12);  // after the bed's compaction (1 s)
  EXPECT_NEAR(w[0].end, 2.0, 1e-12);
  // Slow servo from 10 relaxation times (0.2 s) to 3/4 of the settle phase;
  // its second half counts.
  EXPECT_NEAR(w[1].start, 2.0 + 0.5 * (0.2 + 1.5), 1e-12);
  EXPECT_NEAR(w[1].end, 3.5, 1e-12);
}

TEST(WallPressureCheck, ShortPressurePhaseCountsOnlyTheServo) {
  const auto w = protocol(0.5, 0.25, 0.5).gap_windows();
  ASSERT_EQ(w.size(), 1u);
  EXPECT_GT(w[0].start, 0.5);
  EXPECT_NEAR(w[0].end, 0.5 + 0.75 * 0.25, 1e-12);
}

TEST(WallPressureCheck, SelectionErrorIsStiffnessTimesTheGapMeansError) {
  const auto p = protocol(2.0, 2.0, 4.0);
  const double sigma = 1e-3;
  // Noise outside the windows (phase 3, the compaction) must not count.
  const double sem = cell::gap_selection_sem(samples(p, sigma, 0.05), p);
  // White noise: each window's mean has error sigma / sqrt(N_i); weighted
  // by T_i / T: sqrt(sum (T_i sigma / sqrt(N_i))^2) / T.
  double var = 0, T = 0;
  for (const auto& w : p.gap_windows()) {
    var += std::pow(w.length() * sigma / std::sqrt(w.length() / 1e-3), 2);
    T += w.length();
  }
  const double expected = p.stiffness() * std::sqrt(var) / T;
  EXPECT_NEAR(sem, expected, 0.25 * expected);
  // A steady gap: no selection error.
  EXPECT_NEAR(cell::gap_selection_sem(samples(p, 0.0, 0.05), p), 0.0, 1e-12);
}

TEST(WallPressureCheck, UnknownWithoutSamplesInTheWindows) {
  const auto p = protocol(2.0, 2.0, 4.0);
  EXPECT_TRUE(std::isnan(cell::gap_selection_sem({}, p)));
}

TEST(WallPressureCheck, ToleranceIsOnePercentOrTwoCombinedErrors) {
  // The wander estimate off (no selection time): the windows' error counts.
  const auto check = [](double mean, double sem, double windows) {
    return cell::check_wall_pressure(mean, sem, 1000.0, windows, 4.0, 0.0);
  };
  // Small errors: the 1 % floor.
  auto c = check(1009.0, 2.0, 0.001);
  EXPECT_NEAR(c.tolerance, 0.01, 1e-12);
  EXPECT_TRUE(c.within);
  EXPECT_FALSE(check(1011.0, 2.0, 0.001).within);
  // Errors of 3 % and 4 % combine to 5 %: tolerance 10 %.
  c = check(1090.0, 30.0, 0.04);
  EXPECT_NEAR(c.sem, 0.05, 1e-12);
  EXPECT_NEAR(c.tolerance, 0.10, 1e-12);
  EXPECT_TRUE(c.within);
  EXPECT_FALSE(check(1110.0, 30.0, 0.04).within);
  // The measure phase's error alone when the selection's is unknown.
  c = check(1000.0, 30.0, NAN);
  EXPECT_NEAR(c.sem, 0.03, 1e-12);
  EXPECT_TRUE(std::isnan(c.selection_sem));
}

TEST(WallPressureCheck, TheWanderEstimateScalesTheMeasureErrorToTheSelectionTime) {
  // Paper phases: T_m = 4 s, T_s = 1 s of phase 1 + 0.65 s of servo; a 2 %
  // measure SE gives a selection error of 2 % sqrt(2 * 4 / 1.65) = 4.40 %.
  const double Ts = cell::gap_selection_time(protocol(2.0, 2.0, 4.0));
  EXPECT_NEAR(Ts, 1.65, 1e-12);
  auto c = cell::check_wall_pressure(1000.0, 20.0, 1000.0, 0.015, 4.0, Ts);
  EXPECT_NEAR(c.selection_sem_wander, 0.02 * std::sqrt(8.0 / 1.65), 1e-12);
  EXPECT_NEAR(c.selection_sem, c.selection_sem_wander, 1e-15);  // the larger one counts
  EXPECT_NEAR(c.sem, std::hypot(0.02, 0.02 * std::sqrt(8.0 / 1.65)), 1e-12);
  // A 9 % deviation: outside the windows-only tolerance (2 x 2.5 %), inside this one.
  EXPECT_FALSE(cell::check_wall_pressure(1090.0, 20.0, 1000.0, 0.015, 4.0, 0.0).within);
  EXPECT_TRUE(cell::check_wall_pressure(1090.0, 20.0, 1000.0, 0.015, 4.0, Ts).within);
  // Longer selection windows shrink it; a larger windows' error wins.
  EXPECT_LT(cell::check_wall_pressure(1000.0, 20.0, 1000.0, 0.0, 4.0, 7.0).selection_sem,
            c.selection_sem);
  EXPECT_NEAR(cell::check_wall_pressure(1000.0, 20.0, 1000.0, 0.08, 4.0, Ts).selection_sem, 0.08,
              1e-15);
  EXPECT_TRUE(std::isnan(cell::wander_selection_sem(0.02, 4.0, 0.0)));
}

TEST(WallPressureCheck, ASummaryOfAnEarlierBuildGetsTheCurrentCheck) {
  // The keys an earlier build wrote: its check had no wander estimate.
  auto j = nlohmann::json::parse(R"({
    "case": {"flow": {"pressure": 1000.0},
             "run": {"pressure_time": 2.0, "settle_time": 2.0, "measure_time": 4.0}},
    "adaptive_measure": {"measure_time": 4.0},
    "measure": {"wall_pressure": {"mean": 899.0, "sem": 21.0},
                "wall_pressure_check": {"ratio": 0.899, "measure_sem": 0.021,
                                        "selection_sem": 0.020, "within": false}}})");
  ASSERT_TRUE(cell::refresh_wall_pressure_check(j));
  const auto& c = j["measure"]["wall_pressure_check"];
  EXPECT_NEAR(c["selection_sem_windows"].get<double>(), 0.020, 1e-15);
  EXPECT_NEAR(c["selection_sem_wander"].get<double>(), 0.021 * std::sqrt(8.0 / 1.65), 1e-12);
  EXPECT_NEAR(c["ratio"].get<double>(), 0.899, 1e-12);
  EXPECT_TRUE(c["within"].get<bool>());  // 10.1 % off, tolerance 2 x 5.1 %
  EXPECT_FALSE(cell::refresh_wall_pressure_check(j));  // already current
  // A summary without the keys is refused, not guessed.
  auto bad = nlohmann::json::parse(R"({"measure": {"wall_pressure_check": {}}})");
  EXPECT_THROW(cell::refresh_wall_pressure_check(bad), nlohmann::json::exception);
}

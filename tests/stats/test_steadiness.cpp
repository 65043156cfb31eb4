// The steadiness checks of a measured series: running estimates end at the
// whole-series estimate; the halves agree on a stationary series and not on
// one with a drift.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <vector>

#include "stats/steadiness.hpp"

namespace gs = granlift::stats;

namespace {

// AR(1), phi = 0.8, from a fixed uniform generator (same series everywhere).
std::vector<double> ar1(std::size_t n, std::uint64_t seed, double drift_per_sample = 0.0) {
  std::mt19937_64 rng(seed);
  std::vector<double> x(n);
  double v = 0;
  for (std::size_t t = 0; t < n; ++t) {
    const double e = (static_cast<double>(rng() >> 11) * 0x1.0p-53 - 0.5) * 3.46;  // var 1
    v = 0.8 * v + e;
    x[t] = v + drift_per_sample * static_cast<double>(t);
  }
  return x;
}

std::vector<double> times(std::size_t n) {
  std::vector<double> t(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = 0.5 + 1e-3 * static_cast<double>(i);
  return t;
}

}  // namespace

TEST(Running, WindowsGrowToTheWholeSeries) {
  const auto x = ar1(1000, 1);
  const auto t = times(x.size());
  const auto r = gs::running_estimates(x, t, 20);
  ASSERT_EQ(r.size(), 20u);
  for (std::size_t k = 1; k < r.size(); ++k) EXPECT_GT(r[k].n, r[k - 1].n);
  EXPECT_EQ(r.back().n, 1000u);
  EXPECT_DOUBLE_EQ(r.back().time, t.back());
  const auto all = gs::mean_with_error(x);
  EXPECT_DOUBLE_EQ(r.back().estimate.mean, all.mean);
  EXPECT_DOUBLE_EQ(r.back().estimate.sem, all.sem);
  EXPECT_EQ(r[0].n, 50u);
  EXPECT_DOUBLE_EQ(r[0].time, t[49]);
  // The error of the mean shrinks as the window grows (roughly 1/sqrt(n)).
  EXPECT_LT(r.back().estimate.sem, 0.5 * r[0].estimate.sem);
}

TEST(Running, ShortSeriesGiveFewerWindowsAndBadArgumentsThrow) {
  const auto x = ar1(10, 2);
  const auto t = times(10);
  const auto r = gs::running_estimates(x, t, 20);
  ASSERT_FALSE(r.empty());
  EXPECT_GE(r.front().n, 8u);
  EXPECT_EQ(r.back().n, 10u);
  EXPECT_TRUE(gs::running_estimates(ar1(5, 2), times(5), 20).empty());
  EXPECT_THROW(gs::running_estimates(x, times(9), 5), std::invalid_argument);
  EXPECT_THROW(gs::running_estimates(x, t, 0), std::invalid_argument);
}

TEST(Halves, AgreeOnStationarySeriesAndNotWithADrift) {
  int agree = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) agree += gs::compare_halves(ar1(4000, seed)).agree;
  EXPECT_GE(agree, 17);  // 2 SE: about 95 % of stationary series agree
  // A drift of 3 standard deviations of x over the series: the halves differ.
  const auto h = gs::compare_halves(ar1(4000, 3, 3.0 / 4000.0));
  EXPECT_FALSE(h.agree);
  EXPECT_GT(h.difference, 0.0);
  EXPECT_GT(h.sigmas, 2.0);
  EXPECT_DOUBLE_EQ(h.difference_sem, std::hypot(h.first.sem, h.second.sem));
  EXPECT_EQ(h.first.n + h.second.n, 4000u);
  EXPECT_THROW(gs::compare_halves(ar1(7, 1)), std::invalid_argument);
}

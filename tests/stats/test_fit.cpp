// Weighted parabola / line fits with propagated uncertainties, on
// synthetic data whose answers are known in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

#include "stats/fit.hpp"

namespace gs = granlift::stats;

namespace {
class Gauss {
 public:
  explicit Gauss(std::uint64_t seed) : rng_(seed) {}
  double operator()() {
    const double u1 = (static_cast<double>(rng_() >> 11) + 0.5) * 0x1.0p-53;
    const double u2 = (static_cast<double>(rng_() >> 11) + 0.5) * 0x1.0p-53;
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  std::mt19937_64 rng_;
};
}  // namespace

TEST(PolyFit, ExactCubicRecovered) {
  std::vector<double> x, y, s;
  for (int i = 0; i < 9; ++i) {
    const double t = 100.0 + 0.5 * i;  // offset x: checks the centring
    x.push_back(t);
    y.push_back(1.0 - 2.0 * (t - 100) + 0.5 * (t - 100) * (t - 100) * (t - 100));
    s.push_back(0.1 + 0.01 * i);
  }
  const auto f = gs::weighted_polyfit(x, y, s, 3);
  for (double t : {100.0, 101.3, 104.0}) {
    EXPECT_NEAR(f.eval(t), 1.0 - 2.0 * (t - 100) + 0.5 * std::pow(t - 100, 3), 1e-9);
  }
  EXPECT_NEAR(f.chi2, 0.0, 1e-12);
  EXPECT_EQ(f.dof, 5);
}

// Straight line, equal sigmas: var(slope) = sigma^2 / sum (x - xbar)^2.
TEST(PolyFit, LineCovarianceClosedForm) {
  std::vector<double> x = {0, 1, 2, 3, 4}, y = {1, 3, 5, 7, 9}, s(5, 0.5);
  const auto f = gs::weighted_polyfit(x, y, s, 1);
  EXPECT_NEAR(f.x_ref, 2.0, 1e-14);
  EXPECT_NEAR(f.coef[0], 5.0, 1e-12);  // value at x_ref
  EXPECT_NEAR(f.coef[1], 2.0, 1e-12);
  EXPECT_NEAR(f.cov[1][1], 0.25 / 10.0, 1e-14);
  EXPECT_NEAR(f.cov[0][0], 0.25 / 5.0, 1e-14);
  EXPECT_NEAR(f.cov[0][1], 0.0, 1e-14);
}

TEST(PolyFit, RejectsBadInput) {
  std::vector<double> x = {0, 1, 2}, y = {0, 1, 2}, s = {1, 0, 1};
  EXPECT_THROW(gs::weighted_polyfit(x, y, s, 1), std::invalid_argument);
  s = {1, 1, 1};
  EXPECT_THROW(gs::weighted_polyfit(x, y, s, 3), std::invalid_argument);  // too few points
  std::vector<double> xr = {1, 1, 1};
  EXPECT_THROW(gs::weighted_polyfit(xr, y, s, 1), std::invalid_argument);  // singular
  std::vector<double> ys = {0, 1};
  EXPECT_THROW(gs::weighted_polyfit(x, ys, s, 1), std::invalid_argument);
}

// Noise-free parabola: the peak is exact.
TEST(PeakFit, ExactParabola) {
  std::vector<double> x, y, s;
  for (int i = 0; i <= 10; ++i) {
    const double u = 0.2 * i;
    x.push_back(u);
    y.push_back(1.02 - 0.8 * (u - 0.97) * (u - 0.97));
    s.push_back(0.02);
  }
  const auto p = gs::fit_parabola_peak(x, y, s);
  EXPECT_NEAR(p.x_max, 0.97, 1e-12);
  EXPECT_NEAR(p.y_max, 1.02, 1e-12);
  EXPECT_NEAR(p.curvature, -0.8, 1e-12);
  EXPECT_GT(p.x_max_err, 0.0);
}

TEST(PeakFit, UpwardParabolaThrows) {
  std::vector<double> x = {-1, 0, 1, 2}, y = {1, 0, 1, 4}, s(4, 0.1);
  EXPECT_THROW(gs::fit_parabola_peak(x, y, s), std::runtime_error);
}

// Monte Carlo: scatter y by its sigma many times; the SD of the fitted
// x_max and y_max must match the propagated errors (first-order
// propagation is accurate when sigma << curvature * range^2).
TEST(PeakFit, PropagatedErrorsMatchMonteCarlo) {
  Gauss g(11);
  std::vector<double> x, y0, s;
  for (int i = 0; i < 9; ++i) {
    const double u = 0.25 * i;  // 0 .. 2, peak at 1.1
    x.push_back(u);
    y0.push_back(1.0 - 0.9 * (u - 1.1) * (u - 1.1));
    s.push_back(0.01 + 0.005 * i);  // unequal weights
  }
  const int reps = 4000;
  double sx = 0, sx2 = 0, sy = 0, sy2 = 0, sxy = 0, err_x = 0, err_y = 0, cxy = 0;
  std::vector<double> y(x.size());
  for (int r = 0; r < reps; ++r) {
    for (std::size_t i = 0; i < x.size(); ++i) y[i] = y0[i] + s[i] * g();
    const auto p = gs::fit_parabola_peak(x, y, s);
    sx += p.x_max;
    sx2 += p.x_max * p.x_max;
    sy += p.y_max;
    sy2 += p.y_max * p.y_max;
    sxy += p.x_max * p.y_max;
    err_x += p.x_max_err;
    err_y += p.y_max_err;
    cxy += p.cov_xy;
  }
  const double R = reps;
  const double mx = sx / R, my = sy / R;
  const double sdx = std::sqrt(sx2 / R - mx * mx), sdy = std::sqrt(sy2 / R - my * my);
  EXPECT_NEAR(mx, 1.1, 3.0 * sdx / std::sqrt(R) + 1e-4);
  EXPECT_NEAR(my, 1.0, 3.0 * sdy / std::sqrt(R) + 1e-4);
  EXPECT_NEAR(err_x / R / sdx, 1.0, 0.05);
  EXPECT_NEAR(err_y / R / sdy, 1.0, 0.05);
  EXPECT_NEAR(cxy / R, sxy / R - mx * my, 0.15 * sdx * sdy);
}

TEST(PeakFit, WindowAroundMaximum) {
  // Lift-like curve: rises, peaks at 1, falls through zero at 3; a global
  // parabola would be biased, a 5-point window about the max is not.
  std::vector<double> x, y, s;
  for (int i = 0; i <= 20; ++i) {
    const double u = 0.25 * i;
    x.push_back(u);
    y.push_back(u < 2 ? 1.0 - 0.5 * (u - 1.0) * (u - 1.0) : 0.5 - 0.5 * (u - 2));
    s.push_back(0.05);
  }
  // Shuffle order: the window is taken in x order.
  std::swap(x[3], x[17]);
  std::swap(y[3], y[17]);
  const auto p = gs::fit_parabola_peak_around_max(x, y, s, 2);
  EXPECT_EQ(p.count, 5u);
  EXPECT_NEAR(p.x_max, 1.0, 1e-10);
  EXPECT_NEAR(p.y_max, 1.0, 1e-10);
}

TEST(ZeroCrossing, ExactLineAndClosedFormError) {
  // y = 2 (x - 3): x0 = 3. Equal sigma s, x symmetric about x0, so
  // var(x0) = var(c0)/c1^2 = s^2/(N c1^2).
  std::vector<double> x = {2.0, 2.5, 3.0, 3.5, 4.0}, y, s(5, 0.1);
  for (double v : x) y.push_back(2.0 * (v - 3.0));
  const auto z = gs::fit_zero_crossing(x, y, s);
  EXPECT_NEAR(z.x0, 3.0, 1e-12);
  EXPECT_NEAR(z.slope, 2.0, 1e-12);
  EXPECT_NEAR(z.x0_err, 0.1 / std::sqrt(5.0) / 2.0, 1e-12);
}

TEST(ZeroCrossing, MonteCarloError) {
  Gauss g(5);
  std::vector<double> x = {2.0, 2.4, 2.8, 3.2, 3.6}, y0, s = {0.02, 0.03, 0.02, 0.04, 0.05};
  for (double v : x) y0.push_back(-0.3 * (v - 3.05));
  const int reps = 4000;
  double m = 0, m2 = 0, e = 0;
  std::vector<double> y(x.size());
  for (int r = 0; r < reps; ++r) {
    for (std::size_t i = 0; i < x.size(); ++i) y[i] = y0[i] + s[i] * g();
    const auto z = gs::fit_zero_crossing(x, y, s);
    m += z.x0;
    m2 += z.x0 * z.x0;
    e += z.x0_err;
  }
  const double mean = m / reps, sd = std::sqrt(m2 / reps - mean * mean);
  EXPECT_NEAR(mean, 3.05, 4.0 * sd / std::sqrt(reps));
  EXPECT_NEAR(e / reps / sd, 1.0, 0.05);
}

TEST(ZeroCrossing, AroundFirstSignChange) {
  std::vector<double> x, y, s;
  for (int i = 0; i <= 12; ++i) {
    const double u = 0.5 * i;
    x.push_back(u);
    // negative at 0 excluded: start positive, cross at 3 linearly nearby.
    y.push_back(u < 1.0 ? 0.5 + u : 1.5 - 0.5 * u);
    s.push_back(0.01);
  }
  const auto z = gs::fit_zero_crossing_around_sign_change(x, y, s, 2);
  EXPECT_EQ(z.count, 4u);
  EXPECT_NEAR(z.x0, 3.0, 1e-10);
  EXPECT_NEAR(z.slope, -0.5, 1e-10);
  EXPECT_THROW(gs::fit_zero_crossing_around_sign_change(x, std::vector<double>(13, 1.0), s, 2),
               std::runtime_error);
}

TEST(ZeroCrossing, AfterTheMaximumIgnoresSignChangesBeforeIt) {
  // Lift-like: noise below zero near x = 0, a maximum at 1, then a linear
  // fall through zero at 3.25 (the reversal at finite slip).
  std::vector<double> x, y, s;
  for (int i = 0; i <= 10; ++i) {
    const double u = 0.5 * i;
    x.push_back(u);
    y.push_back(u == 0.0 ? -0.2 : u <= 1.0 ? u : 1.0 - (u - 1.0) / 2.25);
    s.push_back(0.02);
  }
  const auto z = gs::fit_zero_crossing_after_max(x, y, s, 2);
  EXPECT_NEAR(z.x0, 3.25, 1e-12);
  EXPECT_NEAR(z.slope, -1.0 / 2.25, 1e-12);
  // Two points on each side of the change (3.0 | 3.5): 2.5, 3.0, 3.5, 4.0.
  EXPECT_EQ(z.count, 4u);
  EXPECT_DOUBLE_EQ(z.x_first, 2.5);
  EXPECT_DOUBLE_EQ(z.x_last, 4.0);
  // Equal sigma, x symmetric about x0: var(x0) = s^2 / (N c1^2).
  EXPECT_NEAR(z.x0_err, 0.02 / std::sqrt(4.0) * 2.25, 1e-12);
  // The first sign change overall is the noise at x = 0.
  EXPECT_LT(gs::fit_zero_crossing_around_sign_change(x, y, s, 2).x0, 0.5);
}

TEST(ZeroCrossing, AfterTheMaximumWindowStopsAtTheMaximum) {
  // The fall comes right after the maximum: the window holds no point of
  // the rising side.
  const std::vector<double> x = {0.5, 1.0, 1.5, 2.0, 2.5}, y = {0.5, 0.8, 1.0, -0.5, -2.0},
                            s(5, 0.1);
  const auto z = gs::fit_zero_crossing_after_max(x, y, s, 2);
  EXPECT_EQ(z.first, 2u);
  EXPECT_EQ(z.count, 3u);
  EXPECT_DOUBLE_EQ(z.x_first, 1.5);
}

TEST(ZeroCrossing, AfterTheMaximumThrowsWithoutAFall) {
  // Negative before the maximum, positive after it: no reversal.
  const std::vector<double> x = {0, 1, 2, 3}, y = {-0.5, 0.5, 1.0, 0.7}, s(4, 0.1);
  EXPECT_THROW(gs::fit_zero_crossing_after_max(x, y, s, 2), gs::NoSignChange);
}

TEST(PeakFit, OpeningUpwardsIsNoMaximum) {
  const std::vector<double> x = {0, 1, 2, 3, 4}, y = {4, 1, 0, 1, 4}, s(5, 0.1);
  EXPECT_THROW(gs::fit_parabola_peak(x, y, s), gs::NoMaximum);
  const auto p = gs::fit_parabola_peak_around_max(std::vector<double>{0, 1, 2, 3, 4, 5, 6},
                                                  std::vector<double>{0, 1, 1.8, 2, 1.8, 1, 0},
                                                  std::vector<double>(7, 0.1), 1);
  EXPECT_DOUBLE_EQ(p.x_first, 2.0);  // the window 2, 3, 4 about the maximum at 3
  EXPECT_DOUBLE_EQ(p.x_last, 4.0);
  EXPECT_NEAR(p.x_max, 3.0, 1e-12);
}

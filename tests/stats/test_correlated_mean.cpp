// Zhang (2006) SE of a correlated mean: hand-checked series (the table in
// docs/statistics.md) and AR(1) series of known variance of the mean.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

#include "stats/correlated_mean.hpp"

namespace gs = granlift::stats;

namespace {

// Box–Muller on mt19937_64 so the series are identical on every platform
// (std::normal_distribution is implementation-defined).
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

// x_t = phi x_{t-1} + e_t, e ~ N(0,1), started from the stationary law.
std::vector<double> ar1(std::size_t n, double phi, Gauss& g) {
  std::vector<double> x(n);
  x[0] = g() / std::sqrt(1.0 - phi * phi);
  for (std::size_t t = 1; t < n; ++t) x[t] = phi * x[t - 1] + g();
  return x;
}

struct Expected {
  std::size_t nc;
  double g, naive, se;
};

void expect_table_row(const std::vector<double>& x, const Expected& e) {
  const gs::MeanEstimate m = gs::mean_with_error(x);
  EXPECT_EQ(m.cutoff_lag, e.nc);
  EXPECT_NEAR(m.g, e.g, 1e-6);
  EXPECT_NEAR(m.sem_naive, e.naive, 1e-6);
  EXPECT_NEAR(m.sem, e.se, 1e-6);
  EXPECT_FALSE(m.g_fallback);
  EXPECT_EQ(m.n, x.size());
  const double n = static_cast<double>(x.size());
  EXPECT_DOUBLE_EQ(m.n_eff, n / m.g);
  EXPECT_NEAR(m.n_eff, n / e.g, 1e-6 * n / e.g);  // table g has 7 digits
}

}  // namespace

// The hand-checked table of docs/statistics.md, Validation.
TEST(ZhangSE, Ramp1To12) {
  std::vector<double> x;
  for (int i = 1; i <= 12; ++i) x.push_back(i);
  expect_table_row(x, {1, 2.375, 1.040833, 1.604031});
  EXPECT_DOUBLE_EQ(gs::mean_with_error(x).mean, 6.5);
}

TEST(ZhangSE, Alternating16) {
  std::vector<double> x;
  for (int i = 0; i < 8; ++i) {
    x.push_back(1.0);
    x.push_back(-1.0);
  }
  expect_table_row(x, {2, 0.7734375, 0.258199, 0.227074});
}

TEST(ZhangSE, Sine40) {
  std::vector<double> x;
  for (int k = 0; k < 40; ++k) x.push_back(std::sin(0.3 * k));
  expect_table_row(x, {2, 4.379308, 0.114837, 0.240317});
}

TEST(ZhangSE, RepeatEach4) {
  const double base[] = {0, 1, 0, 2, 1, 3};
  std::vector<double> x;
  for (double v : base)
    for (int i = 0; i < 4; ++i) x.push_back(v);
  expect_table_row(x, {1, 2.365430, 0.222524, 0.342241});
}

TEST(ZhangSE, ConstantSeriesHasZeroError) {
  const std::vector<double> x(100, 0.25);
  const auto m = gs::mean_with_error(x);
  EXPECT_DOUBLE_EQ(m.mean, 0.25);
  EXPECT_EQ(m.sem, 0.0);
  EXPECT_EQ(m.sem_blocking, 0.0);
  EXPECT_EQ(m.cutoff_lag, 0u);
}

TEST(ZhangSE, RejectsShortAndNonFinite) {
  EXPECT_THROW(gs::mean_with_error(std::vector<double>{1.0}), std::invalid_argument);
  EXPECT_THROW(gs::mean_with_error(std::vector<double>{1.0, NAN, 2.0}), std::invalid_argument);
  try {
    gs::mean_with_error(std::vector<double>{1.0, 2.0, INFINITY});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sample 2"), std::string::npos) << e.what();
  }
}

// (1,-1)x12: lags 1..3 are significant and alternate, g = -0.6875 (from a separate
// implementation of the Method steps); the guard must take over.
TEST(ZhangSE, NegativeGFallsBack) {
  std::vector<double> x;
  for (int i = 0; i < 12; ++i) {
    x.push_back(1.0);
    x.push_back(-1.0);
  }
  const auto m = gs::mean_with_error(x);
  EXPECT_EQ(m.cutoff_lag, 3u);
  EXPECT_NEAR(m.g_zhang, -0.6875, 1e-12);
  EXPECT_TRUE(m.g_fallback);
  EXPECT_GT(m.g, 0.0);
  EXPECT_TRUE(std::isfinite(m.sem));
  EXPECT_NEAR(m.sem, m.sem_naive * std::sqrt(m.g), 1e-15);
}

TEST(Autocorrelation, FftMatchesDirectSums) {
  Gauss g(7);
  const auto x = ar1(3001, 0.8, g);
  const auto direct = gs::autocorrelation(x, 3000);
  const auto viafft = gs::autocorrelation_fft(x);
  ASSERT_EQ(direct.size(), viafft.size());
  for (std::size_t k = 0; k < direct.size(); ++k) EXPECT_NEAR(direct[k], viafft[k], 1e-12) << k;
  // AR(1): r_1 close to phi.
  EXPECT_NEAR(direct[0], 0.8, 0.05);
}

// Many AR(1) realisations: the average estimated SE must match the
// empirical SD of the realised means, and the asymptotic
// sigma_e/(1-phi)/sqrt(n) = sigma_x/sqrt(n) sqrt((1+phi)/(1-phi)).
// At n = 4000 with 400 realisations the SE is 0.0310 against 0.0310
// (phi = 0.5) and 0.151 against 0.161 (phi = 0.9); tolerances below allow for the SD of a
// 400-sample SD (3.5%) plus the known small-sample bias at phi = 0.9.
struct Ar1Case {
  double phi, tol_empirical, tol_blocking;
};
class Ar1Test : public ::testing::TestWithParam<Ar1Case> {};

TEST_P(Ar1Test, MeanSeMatchesEmpiricalAndAsymptotic) {
  const auto [phi, tol, tol_blk] = GetParam();
  const std::size_t n = 4000, reps = 400;
  Gauss g(20260101 + static_cast<std::uint64_t>(phi * 100));
  double sum_m = 0, sum_m2 = 0, sum_se = 0, sum_blk = 0;
  int fallbacks = 0;
  for (std::size_t r = 0; r < reps; ++r) {
    const auto x = ar1(n, phi, g);
    const auto e = gs::mean_with_error(x);
    sum_m += e.mean;
    sum_m2 += e.mean * e.mean;
    sum_se += e.sem;
    sum_blk += e.sem_blocking;
    fallbacks += e.g_fallback;
  }
  const double R = static_cast<double>(reps);
  const double sd_emp = std::sqrt((sum_m2 - sum_m * sum_m / R) / (R - 1));
  const double se_mean = sum_se / R, blk_mean = sum_blk / R;
  const double asym = 1.0 / (1.0 - phi) / std::sqrt(static_cast<double>(n));
  std::printf("phi=%.2f  mean SE %.5f  blocking %.5f  empirical SD %.5f  asymptotic %.5f\n", phi,
              se_mean, blk_mean, sd_emp, asym);
  EXPECT_EQ(fallbacks, 0);  // the "first" rule never needs the guard
  EXPECT_NEAR(se_mean / sd_emp, 1.0, tol) << "SE " << se_mean << " empirical " << sd_emp;
  EXPECT_NEAR(se_mean / asym, 1.0, tol) << "SE " << se_mean << " asymptotic " << asym;
  EXPECT_NEAR(blk_mean / asym, 1.0, tol_blk) << "blocking " << blk_mean << " asymptotic " << asym;
}

INSTANTIATE_TEST_SUITE_P(Phi, Ar1Test,
                         ::testing::Values(Ar1Case{0.0, 0.08, 0.08}, Ar1Case{0.5, 0.08, 0.10},
                                           Ar1Case{0.9, 0.12, 0.15}));

// A long, strongly correlated series (correlation time ~100 samples) takes
// the FFT path (cut-off lag > 128) and must still be right.
TEST(ZhangSE, LongSeriesFftPath) {
  Gauss g(99);
  const double phi = 0.99;
  const std::size_t n = 400000;
  const auto x = ar1(n, phi, g);
  const auto e = gs::mean_with_error(x);
  std::printf("n=%zu phi=%.2f: n_c=%zu g=%.2f SE %.5f blocking %.5f asymptotic %.5f\n", n, phi,
              e.cutoff_lag, e.g, e.sem, e.sem_blocking,
              1.0 / (1.0 - phi) / std::sqrt(static_cast<double>(n)));
  EXPECT_GT(e.cutoff_lag, 128u);
  const double asym = 1.0 / (1.0 - phi) / std::sqrt(static_cast<double>(n));
  EXPECT_NEAR(e.sem / asym, 1.0, 0.2) << e.sem << " vs " << asym;
  EXPECT_NEAR(e.sem_blocking / asym, 1.0, 0.25) << e.sem_blocking << " vs " << asym;
  EXPECT_NEAR(e.n_eff, n * (1 - phi) / (1 + phi), 0.4 * n * (1 - phi) / (1 + phi));
}

// Blocking on white noise: every level estimates sigma/sqrt(n); the
// plateau criterion picks a level and the SE is within its error.
TEST(Blocking, WhiteNoisePlateau) {
  Gauss g(3);
  std::vector<double> x(1 << 14);
  for (double& v : x) v = 2.0 * g();
  const auto b = gs::blocking_sem(x);
  EXPECT_TRUE(b.converged);
  const double expect = 2.0 / std::sqrt(static_cast<double>(x.size()));
  EXPECT_NEAR(b.sem, expect, 3.0 * b.levels[b.level].sem_error + 1e-12);
  EXPECT_EQ(b.levels.front().blocks, x.size());
  EXPECT_EQ(b.levels[1].blocks, x.size() / 2);
  EXPECT_EQ(b.levels[1].block_size, 2u);
}

// Pairwise averaging by hand: 1..8 -> level 1 = {1.5, 3.5, 5.5, 7.5}.
TEST(Blocking, LevelsByHand) {
  const std::vector<double> x = {1, 2, 3, 4, 5, 6, 7, 8};
  const auto b = gs::blocking_sem(x);
  ASSERT_EQ(b.levels.size(), 3u);  // 8, 4 and 2 blocks; 1 block is no level
  // level 0: c0' = 5.25, sem = sqrt(5.25/7)
  EXPECT_NEAR(b.levels[0].sem, std::sqrt(5.25 / 7.0), 1e-14);
  // level 1: {1.5,3.5,5.5,7.5}, c0' = 5, sem = sqrt(5/3)
  EXPECT_NEAR(b.levels[1].sem, std::sqrt(5.0 / 3.0), 1e-14);
  // level 2: {2.5, 6.5}, c0' = 4, sem = 2
  EXPECT_NEAR(b.levels[2].sem, 2.0, 1e-14);
}

#include "stats/correlated_mean.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <string>

namespace granlift::stats {
namespace {

void check_series(std::span<const double> x, const char* who) {
  if (x.size() < 2) {
    throw std::invalid_argument(std::string(who) + ": need at least 2 samples, got " +
                                std::to_string(x.size()));
  }
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) {
      throw std::invalid_argument(std::string(who) + ": sample " + std::to_string(i) +
                                  " is not finite");
    }
  }
}

double mean_of(std::span<const double> x) {
  // Two-pass: a shifted sum keeps the mean accurate for series with a large
  // offset (forces of ~0.1 N riding on fluctuations of ~1e-3).
  double sum = 0.0;
  for (double v : x) sum += v;
  double m = sum / static_cast<double>(x.size());
  double corr = 0.0;
  for (double v : x) corr += v - m;
  return m + corr / static_cast<double>(x.size());
}

// In-place iterative radix-2 FFT; a.size() must be a power of 2.
void fft(std::vector<std::complex<double>>& a, bool inverse) {
  const std::size_t n = a.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const double ang = 2.0 * std::numbers::pi / static_cast<double>(len) * (inverse ? 1.0 : -1.0);
    const std::size_t half = len / 2;
    // Twiddles computed directly per index (not by repeated multiplication)
    // so the round-off does not grow with len.
    std::vector<std::complex<double>> w(half);
    for (std::size_t k = 0; k < half; ++k) {
      w[k] = std::polar(1.0, ang * static_cast<double>(k));
    }
    for (std::size_t i = 0; i < n; i += len) {
      for (std::size_t k = 0; k < half; ++k) {
        const std::complex<double> u = a[i + k];
        const std::complex<double> v = a[i + k + half] * w[k];
        a[i + k] = u + v;
        a[i + k + half] = u - v;
      }
    }
  }
}

}  // namespace

std::vector<double> autocorrelation(std::span<const double> x, std::size_t max_lag) {
  check_series(x, "autocorrelation");
  const std::size_t n = x.size();
  max_lag = std::min(max_lag, n - 1);
  const double m = mean_of(x);
  std::vector<double> d(n);
  double c0 = 0.0;
  for (std::size_t t = 0; t < n; ++t) {
    d[t] = x[t] - m;
    c0 += d[t] * d[t];
  }
  std::vector<double> r(max_lag, 0.0);
  if (c0 == 0.0) return r;
  for (std::size_t k = 1; k <= max_lag; ++k) {
    double c = 0.0;
    for (std::size_t t = 0; t + k < n; ++t) c += d[t] * d[t + k];
    r[k - 1] = c / c0;
  }
  return r;
}

std::vector<double> autocorrelation_fft(std::span<const double> x) {
  check_series(x, "autocorrelation_fft");
  const std::size_t n = x.size();
  const double m = mean_of(x);
  std::size_t len = 1;
  while (len < 2 * n) len <<= 1;  // zero-padding to >= 2n avoids wrap-around
  std::vector<std::complex<double>> a(len, 0.0);
  for (std::size_t t = 0; t < n; ++t) a[t] = x[t] - m;
  fft(a, false);
  for (auto& v : a) v = std::norm(v);
  fft(a, true);
  std::vector<double> r(n - 1, 0.0);
  const double c0 = a[0].real();
  if (c0 <= 0.0) return r;
  for (std::size_t k = 1; k < n; ++k) r[k - 1] = a[k].real() / c0;
  return r;
}

BlockingResult blocking_sem(std::span<const double> x) {
  check_series(x, "blocking_sem");
  BlockingResult res;
  std::vector<double> cur(x.begin(), x.end());
  std::size_t block_size = 1;
  while (cur.size() >= 2) {
    const std::size_t nb = cur.size();
    const double m = mean_of(cur);
    double c0 = 0.0;
    for (double v : cur) c0 += (v - m) * (v - m);
    c0 /= static_cast<double>(nb);  // biased c0' of Flyvbjerg–Petersen eq. (27)
    BlockingLevel lv;
    lv.block_size = block_size;
    lv.blocks = nb;
    lv.sem = std::sqrt(c0 / static_cast<double>(nb - 1));
    lv.sem_error = lv.sem / std::sqrt(2.0 * static_cast<double>(nb - 1));
    res.levels.push_back(lv);
    // Pairwise averaging; an odd last sample is dropped (F–P eq. 20).
    std::vector<double> next(nb / 2);
    for (std::size_t i = 0; i < next.size(); ++i) next[i] = 0.5 * (cur[2 * i] + cur[2 * i + 1]);
    cur = std::move(next);
    block_size *= 2;
  }
  const double n = static_cast<double>(x.size());
  const double sem0 = res.levels.front().sem;
  if (sem0 == 0.0) {  // constant series
    res.sem = 0.0;
    res.converged = true;
    return res;
  }
  for (std::size_t j = 0; j < res.levels.size(); ++j) {
    const double b = static_cast<double>(res.levels[j].block_size);
    const double ratio = res.levels[j].sem / sem0;
    if (b * b * b > 2.0 * n * std::pow(ratio, 4)) {
      res.level = j;
      res.sem = res.levels[j].sem;
      res.converged = true;
      return res;
    }
  }
  // No plateau: report the largest estimate that still has a usable number
  // of blocks, as the least optimistic available answer.
  res.level = 0;
  for (std::size_t j = 0; j < res.levels.size(); ++j) {
    if (res.levels[j].blocks >= 16 && res.levels[j].sem > res.levels[res.level].sem) {
      res.level = j;
    }
  }
  res.sem = res.levels[res.level].sem;
  res.converged = false;
  return res;
}

MeanEstimate mean_with_error(std::span<const double> x) {
  check_series(x, "mean_with_error");
  MeanEstimate est;
  const std::size_t n = x.size();
  const double nd = static_cast<double>(n);
  est.n = n;
  est.mean = mean_of(x);

  std::vector<double> d(n);
  double c0 = 0.0;
  for (std::size_t t = 0; t < n; ++t) {
    d[t] = x[t] - est.mean;
    c0 += d[t] * d[t];
  }
  const double s = std::sqrt(c0 / (nd - 1.0));
  est.sem_naive = s / std::sqrt(nd);

  const BlockingResult blk = blocking_sem(x);
  est.sem_blocking = blk.sem;
  est.blocking_converged = blk.converged;

  if (c0 == 0.0) {  // constant series: no fluctuation, nothing to correlate
    est.sem = 0.0;
    est.n_eff = nd;
    return est;
  }

  // Cut-off search (docs/statistics.md, Method steps 3-4, "first" rule). r_k is
  // computed lag by lag with direct sums while that is cheap; if the series
  // stays correlated beyond kDirectLags, all lags come from one FFT.
  constexpr std::size_t kDirectLags = 128;
  const std::size_t cap = n / 4;
  std::vector<double> r_fft;
  auto r_at = [&](std::size_t k) -> double {
    if (k <= kDirectLags) {
      double c = 0.0;
      for (std::size_t t = 0; t + k < n; ++t) c += d[t] * d[t + k];
      return c / c0;
    }
    if (r_fft.empty()) r_fft = autocorrelation_fft(x);
    return r_fft[k - 1];
  };
  std::vector<double> r;  // significant lags r_1..r_{n_c}
  double sum_r2 = 0.0;    // sum_{j<k} r_j^2 for the Bartlett band
  for (std::size_t k = 1; k <= cap; ++k) {
    const double rk = r_at(k);
    const double sigma_k = std::sqrt((1.0 + 2.0 * sum_r2) / nd);
    if (std::abs(rk) <= 1.96 * sigma_k) break;
    r.push_back(rk);
    sum_r2 += rk * rk;
  }
  est.cutoff_lag = r.size();

  // g = 1 + (2/n) sum_{k=1}^{n_c} (n-k) r_k (docs/statistics.md, Method step 5).
  double g = 1.0;
  for (std::size_t k = 1; k <= r.size(); ++k) {
    g += 2.0 / nd * (nd - static_cast<double>(k)) * r[k - 1];
  }
  est.g_zhang = g;
  if (!(g > 0.0)) {
    // A negative variance estimate: fall back to blocking, which is
    // positive by construction, or to the uncorrelated value.
    est.g_fallback = true;
    const double gb = (est.sem_blocking / est.sem_naive) * (est.sem_blocking / est.sem_naive);
    g = (gb > 0.0 && std::isfinite(gb)) ? gb : 1.0;
  }
  est.g = g;
  est.sem = est.sem_naive * std::sqrt(g);
  est.n_eff = nd / g;
  return est;
}

}  // namespace granlift::stats

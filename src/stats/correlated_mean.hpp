#pragma once
// Mean and standard error of a time-correlated series.
//
// The paper's error bars are "standard error of F_L considering temporal
// correlations (zhang2006calculation)": N. F. Zhang, Metrologia 43 (2006)
// S276. The series is treated as MA(n_c): the sample autocorrelation r_k is
// kept up to the cut-off lag n_c given by the Bartlett band, and the variance
// of the mean is inflated by g (docs/statistics.md, Method). Flyvbjerg–Petersen
// blocking (J. Chem. Phys. 91, 461, 1989) is computed alongside as an
// independent cross-check and as the fallback when g <= 0.
#include <cstddef>
#include <span>
#include <vector>

namespace granlift::stats {

// One level of pairwise block averaging.
struct BlockingLevel {
  std::size_t block_size = 1;  // original samples per block, 2^level
  std::size_t blocks = 0;      // n' at this level
  double sem = 0.0;            // sqrt(c0'/(n'-1)), c0' the biased block variance
  double sem_error = 0.0;      // sem / sqrt(2 (n'-1)): the error of sem itself
};

struct BlockingResult {
  double sem = 0.0;               // SEM at the chosen (plateau) level
  std::size_t level = 0;          // index into `levels`
  bool converged = false;         // false: no level met the plateau criterion
  std::vector<BlockingLevel> levels;
};

// Flyvbjerg–Petersen blocking. The plateau is the smallest block size B
// (a power of 2) with B^3 > 2 n (sem_B / sem_1)^4 (Lee, Needs & Towler,
// PRB 83, 2011; the criterion used by pyblock): blocks are then long
// compared with the correlation time implied by the growth of sem_B. When
// no level qualifies (series too short for its correlation time) the
// largest sem among levels with at least 16 blocks is returned and
// `converged` is false. Requires n >= 2.
BlockingResult blocking_sem(std::span<const double> x);

// Sample autocorrelation r_k, k = 1..max_lag (docs/statistics.md, Method step 2):
// r_k = sum_{t<n-k} (x_t - m)(x_{t+k} - m) / sum_t (x_t - m)^2.
// Direct sums, O(n max_lag). A constant series gives r_k = 0.
std::vector<double> autocorrelation(std::span<const double> x, std::size_t max_lag);
// The same for all lags 1..n-1 by FFT (zero-padded, O(n log n)).
std::vector<double> autocorrelation_fft(std::span<const double> x);

struct MeanEstimate {
  double mean = 0.0;
  double sem = 0.0;           // Zhang: s/sqrt(n) * sqrt(g)
  double sem_naive = 0.0;     // s/sqrt(n), ignoring correlation
  double sem_blocking = 0.0;  // Flyvbjerg–Petersen cross-check
  bool blocking_converged = false;
  std::size_t n = 0;
  double n_eff = 0.0;         // n / g
  std::size_t cutoff_lag = 0; // n_c: number of significant lags kept
  double g = 1.0;             // variance inflation factor actually used
  double g_zhang = 1.0;       // g from the formula, before any fallback
  bool g_fallback = false;    // g_zhang <= 0: g taken from blocking (or 1)
};

// Zhang (2006) with the "first in-band lag" cut-off rule (the literal
// "largest significant lag" rule picks up spurious lags near n/4 on long
// series; docs/statistics.md, Method):
//   sigma_k = sqrt((1 + 2 sum_{j<k} r_j^2)/n); n_c = (first k with
//   |r_k| <= 1.96 sigma_k) - 1, capped at floor(n/4);
//   g = 1 + (2/n) sum_{k=1}^{n_c} (n-k) r_k.
// If g <= 0 the blocking estimate is used instead, g = (sem_blocking/
// sem_naive)^2 (or g = 1 if that is not positive), and g_fallback is set.
// The r_k are computed directly until the cut-off is found, switching to an
// FFT when the cut-off lag grows large, so long strongly correlated series
// stay O(n log n). Throws std::invalid_argument if n < 2 or a value is not
// finite (naming its index).
MeanEstimate mean_with_error(std::span<const double> x);

}  // namespace granlift::stats

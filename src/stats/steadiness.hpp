#pragma once
// Is a measured series steady? Two views a researcher checks before
// trusting a mean (docs/statistics.md, Steadiness): the running mean and its
// correlated standard error (Zhang 2006, stats/correlated_mean.hpp) as the
// averaging window grows, and the means of the first and second halves,
// which agree within their errors when the series has no drift.
#include <cstddef>
#include <span>
#include <vector>

#include "stats/correlated_mean.hpp"

namespace granlift::stats {

struct RunningEstimate {
  std::size_t n = 0;   // samples in the window (the first n)
  double time = 0;     // first-column value of the last sample in it
  MeanEstimate estimate;
};

// The estimate of the first n samples for `points` window lengths spread
// evenly up to x.size() (the last is the whole series), each at least
// `min_n` samples (fewer points when the series is short). `t` gives the
// times (t.size() == x.size()). Throws std::invalid_argument if the sizes
// differ, points < 1 or min_n < 2.
std::vector<RunningEstimate> running_estimates(std::span<const double> x,
                                               std::span<const double> t, std::size_t points,
                                               std::size_t min_n = 8);

struct HalvesCheck {
  MeanEstimate first, second;  // the first floor(n/2) samples and the rest
  double difference = 0;       // second.mean - first.mean
  double difference_sem = 0;   // hypot(first.sem, second.sem), halves independent
  double sigmas = 0;           // |difference| / difference_sem (inf if sem is 0 and difference is not)
  bool agree = false;          // |difference| <= 2 difference_sem
};

// The halves check. Throws std::invalid_argument when n < 8 (4 a half).
HalvesCheck compare_halves(std::span<const double> x);

}  // namespace granlift::stats

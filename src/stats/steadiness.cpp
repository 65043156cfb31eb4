#include "stats/steadiness.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace granlift::stats {

std::vector<RunningEstimate> running_estimates(std::span<const double> x,
                                               std::span<const double> t, std::size_t points,
                                               std::size_t min_n) {
  if (x.size() != t.size())
    throw std::invalid_argument("running_estimates: values and times differ in length");
  if (points < 1) throw std::invalid_argument("running_estimates: points must be >= 1");
  if (min_n < 2) throw std::invalid_argument("running_estimates: min_n must be >= 2");
  std::vector<RunningEstimate> out;
  const std::size_t n = x.size();
  if (n < min_n) return out;
  std::size_t last = 0;
  for (std::size_t k = 1; k <= points; ++k) {
    const std::size_t m = std::max(min_n, (n * k + points - 1) / points);
    if (m <= last) continue;
    last = m;
    out.push_back({m, t[m - 1], mean_with_error(x.first(m))});
  }
  return out;
}

HalvesCheck compare_halves(std::span<const double> x) {
  if (x.size() < 8)
    throw std::invalid_argument("compare_halves: " + std::to_string(x.size()) +
                                " samples; need at least 8 (4 a half)");
  const std::size_t h = x.size() / 2;
  HalvesCheck c;
  c.first = mean_with_error(x.first(h));
  c.second = mean_with_error(x.subspan(h));
  c.difference = c.second.mean - c.first.mean;
  c.difference_sem = std::hypot(c.first.sem, c.second.sem);
  c.sigmas = c.difference_sem > 0 ? std::abs(c.difference) / c.difference_sem
             : c.difference == 0  ? 0.0
                                  : std::numeric_limits<double>::infinity();
  c.agree = std::abs(c.difference) <= 2.0 * c.difference_sem;
  return c;
}

}  // namespace granlift::stats

#include "cell/wall_pressure_check.hpp"

#include <algorithm>
#include <cmath>

#include "stats/correlated_mean.hpp"

namespace granlift::cell {

double gap_selection_sem(const std::vector<measure::Sample>& samples,
                         const control::WallProtocol& protocol) {
  const auto windows = protocol.gap_windows();
  if (windows.empty()) return NAN;
  // The gap is the time-weighted mean of the windows' means, so its
  // variance is the sum of (T_i / T)^2 times each mean's variance (the
  // windows are far apart compared with the gap's correlation time).
  double weighted_var = 0, total_time = 0, weighted_gap = 0;
  for (const auto& w : windows) {
    std::vector<double> h;
    for (const auto& s : samples)
      if (s.time > w.start && s.time <= w.end) h.push_back(s.z_top - s.z_bottom);
    if (h.size() < 4) return NAN;
    const auto e = stats::mean_with_error(h);
    weighted_var += std::pow(w.length() * e.sem, 2);
    weighted_gap += w.length() * e.mean;
    total_time += w.length();
  }
  const double gap = weighted_gap / total_time;
  return protocol.stiffness() * std::sqrt(weighted_var) / total_time / gap;
}

WallPressureCheck check_wall_pressure(double mean, double mean_sem, double P0,
                                      double selection_sem) {
  WallPressureCheck c;
  c.ratio = mean / P0;
  c.measure_sem = mean_sem / P0;
  c.selection_sem = selection_sem;
  const double sm = std::isfinite(c.measure_sem) ? c.measure_sem : 0.0;
  const double ss = std::isfinite(selection_sem) ? selection_sem : 0.0;
  c.sem = std::hypot(sm, ss);
  c.tolerance = std::max(0.01, 2.0 * c.sem);
  c.within = std::abs(c.ratio - 1.0) <= c.tolerance;
  return c;
}

nlohmann::json to_json(const WallPressureCheck& c) {
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  return {{"ratio", c.ratio},
          {"ratio_sem", num(c.sem)},
          {"measure_sem", num(c.measure_sem)},
          {"selection_sem", num(c.selection_sem)},
          {"relative_deviation", c.ratio - 1.0},
          {"tolerance", c.tolerance},
          {"within", c.within}};
}

}  // namespace granlift::cell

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

double gap_selection_time(const control::WallProtocol& protocol) {
  double T = 0;
  for (const auto& w : protocol.gap_windows()) T += w.length();
  return T;
}

double wander_selection_sem(double measure_sem_relative, double measure_time,
                            double selection_time) {
  if (!(measure_sem_relative >= 0 && measure_time > 0 && selection_time > 0)) return NAN;
  return measure_sem_relative * std::sqrt(2.0 * measure_time / selection_time);
}

WallPressureCheck check_wall_pressure(double mean, double mean_sem, double P0,
                                      double selection_windows, double measure_time,
                                      double selection_time) {
  WallPressureCheck c;
  c.ratio = mean / P0;
  c.measure_sem = mean_sem / P0;
  c.selection_sem_windows = selection_windows;
  c.selection_sem_wander = wander_selection_sem(c.measure_sem, measure_time, selection_time);
  const double sw = std::isfinite(selection_windows) ? selection_windows : 0.0;
  const double sv = std::isfinite(c.selection_sem_wander) ? c.selection_sem_wander : 0.0;
  c.selection_sem = std::isfinite(selection_windows) || std::isfinite(c.selection_sem_wander)
                        ? std::max(sw, sv)
                        : NAN;
  const double sm = std::isfinite(c.measure_sem) ? c.measure_sem : 0.0;
  const double ss = std::isfinite(c.selection_sem) ? c.selection_sem : 0.0;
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
          {"selection_sem_windows", num(c.selection_sem_windows)},
          {"selection_sem_wander", num(c.selection_sem_wander)},
          {"relative_deviation", c.ratio - 1.0},
          {"tolerance", c.tolerance},
          {"within", c.within}};
}

bool refresh_wall_pressure_check(nlohmann::json& summary) {
  auto& old = summary.at("measure").at("wall_pressure_check");
  if (old.contains("selection_sem_wander")) return false;
  const auto& pw = summary.at("measure").at("wall_pressure");
  const auto& run = summary.at("case").at("run");
  const double measure_time = summary.contains("adaptive_measure")
                                  ? summary["adaptive_measure"].at("measure_time").get<double>()
                                  : run.at("measure_time").get<double>();
  const control::WallProtocol protocol(
      {run.at("pressure_time").get<double>(), run.at("settle_time").get<double>(), measure_time},
      control::WallPair{});
  auto number = [](const nlohmann::json& v) { return v.is_null() ? NAN : v.get<double>(); };
  const auto c = check_wall_pressure(pw.at("mean").get<double>(), number(pw.at("sem")),
                                     summary.at("case").at("flow").at("pressure").get<double>(),
                                     number(old.at("selection_sem")), measure_time,
                                     gap_selection_time(protocol));
  old = to_json(c);
  return true;
}

}  // namespace granlift::cell

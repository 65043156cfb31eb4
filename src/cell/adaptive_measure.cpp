#include "cell/adaptive_measure.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "stats/correlated_mean.hpp"

namespace granlift::cell {

AdaptiveMeasure::AdaptiveMeasure(const io::CaseSpec& c, double lift_scale)
    : target_(c.run.target_sem),
      max_time_(c.run.max_measure_time > 0 ? c.run.max_measure_time : 4.0 * c.run.measure_time),
      step_(0.25 * c.run.measure_time),
      lift_scale_(lift_scale),
      stopped_by_(c.run.target_sem > 0 ? "" : "off") {}

double AdaptiveMeasure::lift_sem(const std::vector<measure::Sample>& samples) const {
  std::vector<double> lift;
  for (const auto& s : samples)
    if (s.phase == 3) lift.push_back(s.fz / lift_scale_);
  if (lift.size() < 4) return std::numeric_limits<double>::infinity();
  const double sem = stats::mean_with_error(lift).sem;
  return std::isfinite(sem) ? sem : std::numeric_limits<double>::infinity();
}

bool AdaptiveMeasure::extend(ShearCell& cell, const std::vector<measure::Sample>& samples) {
  if (target_ <= 0) return false;
  const double now = cell.spec().run.measure_time;
  const double sem = lift_sem(samples);
  if (sem <= target_) {
    stopped_by_ = "target_sem";
    return false;
  }
  if (now >= max_time_ * (1 - 1e-12)) {
    stopped_by_ = "max_measure_time";
    return false;
  }
  // The standard error falls as 1/sqrt(T): aim at the target, by at least
  // one step, at most to the limit.
  const double wanted = std::isfinite(sem) ? now * (sem / target_) * (sem / target_) : now + step_;
  cell.set_measure_time(std::min(max_time_, std::max(now + step_, wanted)));
  return true;
}

nlohmann::json AdaptiveMeasure::summary(const ShearCell& cell,
                                        const std::vector<measure::Sample>& samples) const {
  const double sem = lift_sem(samples);
  return {{"target_sem", target_},
          {"max_measure_time", target_ > 0 ? nlohmann::json(max_time_) : nlohmann::json(nullptr)},
          {"measure_time", cell.spec().run.measure_time},
          {"lift_sem", std::isfinite(sem) ? nlohmann::json(sem) : nlohmann::json(nullptr)},
          {"stopped_by", stopped_by_.empty() ? "max_measure_time" : stopped_by_}};
}

}  // namespace granlift::cell

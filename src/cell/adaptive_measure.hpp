#pragma once
// Adaptive averaging (run.target_sem): the measure phase goes on, in steps
// of at least a quarter of run.measure_time, until the correlated standard
// error of F*_L (stats/correlated_mean.hpp) reaches run.target_sem or the
// phase reaches run.max_measure_time. Off when run.target_sem = 0.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cell/shear_cell.hpp"
#include "io/case.hpp"
#include "measure/timeseries.hpp"

namespace granlift::cell {

class AdaptiveMeasure {
 public:
  explicit AdaptiveMeasure(const io::CaseSpec& c, double lift_scale);

  // At the planned end of the measure phase: if the target is not reached
  // and the limit allows, lengthens the cell's measure phase and returns
  // true; otherwise records why it stopped and returns false.
  bool extend(ShearCell& cell, const std::vector<measure::Sample>& samples);

  // summary.json's "adaptive_measure": the target, the measure phase used,
  // the standard error reached and what ended the phase.
  nlohmann::json summary(const ShearCell& cell, const std::vector<measure::Sample>& samples) const;

  // The correlated standard error of F*_L over the measure-phase samples
  // (infinite below 4 samples).
  double lift_sem(const std::vector<measure::Sample>& samples) const;

 private:
  double target_ = 0, max_time_ = 0, step_ = 0, lift_scale_ = 1;
  std::string stopped_by_;
};

}  // namespace granlift::cell

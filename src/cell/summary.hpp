#pragma once
// summary.json of a run: the case, the derived scales, the measure-phase
// means with correlation-aware standard errors (stats/correlated_mean.hpp,
// Zhang 2006), the paper's scaled forces, the drag law, the velocity
// profile check and the run's performance. SI units throughout.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cell/shear_cell.hpp"
#include "measure/timeseries.hpp"
#include "measure/velocity_profile.hpp"

namespace granlift::cell {

struct RunPerformance {
  double particle_steps_per_second = 0;  // over the measure phase
  double wall_seconds = 0;
  int threads = 0;
  bool resumed = false;
  int checkpoint_threads = 0;            // threads of the checkpoint resumed from (0: none)
  std::vector<std::string> implausible;  // plausibility findings run anyway
};

nlohmann::json run_summary(const ShearCell& cell, const std::vector<measure::Sample>& samples,
                           const measure::VelocityProfile& profile, const RunPerformance& perf);

// The mean, its correlated standard error and the sample counts of a series,
// as summary.json records them ({"mean", "sem", "sem_blocking", "n", "n_eff"};
// "sem" null below 4 samples).
nlohmann::json mean_estimate(const std::vector<double>& v);

}  // namespace granlift::cell

#pragma once
// How close the fixed-volume wall pressure comes to P0 (paper, Methods:
// within 1 %), with both of its uncertainties: the measure phase's own
// standard error and the error of the gap the pressure phase selected.
// The second is the correlated standard error of the time-averaged gap over
// the selection windows (control::WallProtocol::gap_windows) turned into a
// pressure error by the bed's stiffness -d ln P / d ln h; the bed breathes
// slowly (0.25 s means of the gap at P0 wander by ~0.1 %), so at R = 1 this
// error is as large as the measure phase's (docs/shear-cell.md).
#include <vector>

#include <nlohmann/json.hpp>

#include "control/wall_protocol.hpp"
#include "measure/timeseries.hpp"

namespace granlift::cell {

struct WallPressureCheck {
  double ratio = 0;            // measure-phase mean wall pressure / P0
  double measure_sem = 0;      // its standard error, / P0
  double selection_sem = 0;    // the gap selection's pressure error, / P0 (NaN: unknown)
  double sem = 0;              // both together, / P0
  double tolerance = 0;        // max(1 %, 2 sem), / P0
  bool within = false;         // |ratio - 1| <= tolerance
};

// Standard error (relative) of the fixed-volume pressure that the gap
// selection alone causes; NaN when a window holds fewer than 4 samples.
double gap_selection_sem(const std::vector<measure::Sample>& samples,
                         const control::WallProtocol& protocol);

WallPressureCheck check_wall_pressure(double mean, double mean_sem, double P0,
                                      double selection_sem);

nlohmann::json to_json(const WallPressureCheck& c);

}  // namespace granlift::cell

#pragma once
// How close the fixed-volume wall pressure comes to P0 (paper, Methods:
// within 1 %), with both of its uncertainties: the measure phase's own
// standard error and the error of the gap the selection windows chose
// (control::WallProtocol::gap_windows). The selection's error has two
// estimates, and the larger counts (docs/shear-cell.md, "Two errors, one
// check"):
//  - windows: the correlated standard error of the time-averaged gap over
//    the windows, turned into pressure by the bed's stiffness -d ln P/d ln h.
//    It sees only fluctuations shorter than the windows.
//  - wander: the gap that carries P0 wanders on a time scale of seconds,
//    as long as the windows, so the selection can pin it down no better
//    than a fixed-volume mean over the windows' length T_s would (the
//    measure phase's SE scaled by sqrt(T_m/T_s)), and it moves again
//    between the windows and the measure phase by as much: together
//    measure_sem sqrt(2 T_m / T_s). Calibrated on the R = 1 campaign runs.
#include <vector>

#include <nlohmann/json.hpp>

#include "control/wall_protocol.hpp"
#include "measure/timeseries.hpp"

namespace granlift::cell {

struct WallPressureCheck {
  double ratio = 0;            // measure-phase mean wall pressure / P0
  double measure_sem = 0;      // its standard error, / P0
  double selection_sem_windows = NAN;  // from the windows' gap fluctuations, / P0
  double selection_sem_wander = NAN;   // from the measure phase's SE, / P0
  double selection_sem = 0;    // the larger of the two, / P0 (NaN: both unknown)
  double sem = 0;              // both together, / P0
  double tolerance = 0;        // max(1 %, 2 sem), / P0
  bool within = false;         // |ratio - 1| <= tolerance
};

// Standard error (relative) of the fixed-volume pressure that the gap
// selection alone causes; NaN when a window holds fewer than 4 samples.
double gap_selection_sem(const std::vector<measure::Sample>& samples,
                         const control::WallProtocol& protocol);

// The total length T_s of the selection windows, s.
double gap_selection_time(const control::WallProtocol& protocol);

// measure_sem_relative * sqrt(2 T_m / T_s); NaN unless all are positive.
double wander_selection_sem(double measure_sem_relative, double measure_time,
                            double selection_time);

// `selection_windows`: gap_selection_sem; `measure_time`, `selection_time`
// for the wander estimate (s).
WallPressureCheck check_wall_pressure(double mean, double mean_sem, double P0,
                                      double selection_windows, double measure_time,
                                      double selection_time);

nlohmann::json to_json(const WallPressureCheck& c);

// A summary.json of a build without the wander estimate gets the current
// check, from what the summary holds (the measure phase's mean and SE, the
// windows' selection error, the case's phases); true if it changed. Throws
// nlohmann::json::exception when the summary lacks those keys.
bool refresh_wall_pressure_check(nlohmann::json& summary);

}  // namespace granlift::cell

#pragma once
// The health warnings of a finished run, for summary.json's "warnings" and
// the console (thresholds: io/case_limits.hpp): each {"code", "text"}.
//   wall_pressure             measure-phase wall pressure outside max(1 %, 2 SE) of P0
//   packing_fraction          measure-phase packing fraction outside 0.55-0.62
//   bed_beyond_walls          bed particles leaked beyond the rough walls
//   short_measure_phase       fewer than a few lift correlation times measured
//   not_bitwise_reproducible  resumed from a checkpoint of another thread count
//   implausible_case          run with --allow-implausible despite the findings
#include <nlohmann/json.hpp>

#include "cell/summary.hpp"

namespace granlift::cell {

// From a summary's "case", "measure" and "particles" and the run's facts.
nlohmann::json run_warnings(const nlohmann::json& summary, const RunPerformance& perf);

}  // namespace granlift::cell

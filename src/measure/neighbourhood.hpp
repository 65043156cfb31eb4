#pragma once
// Scalars of the measure-phase maps that the paper's statements about the
// intruder's surroundings are made of (He et al. JFM §3.4-3.5): the void
// behind a fast intruder (Fig. 8 insets), the vertical shear traction
// against the vertical normal traction (Figs. 12-14), the leading
// hemisphere's |P_z| and the trailing side's pressure (Figs. 9, 13).
//
// Leading is the side the intruder moves towards relative to the bed far
// away: +x for u_s >= 0 (the bed far away moves along -x past it; at
// u_s = 0 the +x side), -x for u_s < 0; trailing is the other side.
#include <cmath>
#include <vector>

#include <nlohmann/json.hpp>

#include "measure/flow_field.hpp"
#include "measure/surface_map.hpp"

namespace granlift::measure {

struct NeighbourhoodScalars {
  // Mean packing fraction of the xz-field bins behind the intruder: bin
  // centres beyond the intruder radius a and within a + shell of its centre,
  // within 45 degrees of the trailing direction (a bin the bed never
  // reached counts as phi = 0, the void).
  double trailing_packing_fraction = NAN;
  int trailing_bins = 0;
  double leading_abs_P_z = NAN;        // Pa, area mean of |P_z| over the leading hemisphere
  double trailing_min_pressure = NAN;  // Pa, the smallest bin pressure on the trailing hemisphere
  double abs_P_z = NAN;                // N, sum of |P_z| A over the sphere
  double abs_tau_z = NAN;              // N, sum of |tau_z| A over the sphere
  double passes_over_top = NAN;        // 1 / 0: the blocking indicator (measure/pathlines.hpp)
};

// `radius`: the intruder's, m; `shell`: the width of the trailing region,
// m (one bed diameter in the summary); `slip_velocity`: u_s, m/s (its sign
// picks the leading side).
NeighbourhoodScalars neighbourhood_scalars(const std::vector<SurfaceBin>& surface,
                                           const std::vector<FieldBin>& field, double radius,
                                           double shell, double slip_velocity);

// summary.json's "neighbourhood" (null where there were no samples).
nlohmann::json to_json(const NeighbourhoodScalars& s);

}  // namespace granlift::measure

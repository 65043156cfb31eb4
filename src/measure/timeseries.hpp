#pragma once
// One sample of the shear cell's observables and the CSV it is written to.
#include <array>
#include <cstdio>
#include <iterator>
#include <string>
#include <vector>

#include "io/csv_table.hpp"

namespace granlift::measure {

struct Sample {
  double time = 0;          // s
  int phase = 0;            // 1 pressure, 2 settle, 3 measure
  double fx = 0, fy = 0, fz = 0;  // net contact force on the intruder, N (fz = lift, fx = drag)
  double ty = 0;            // contact torque on the intruder about y, N m
  double intruder_z = 0;    // m
  double intruder_wy = 0;   // rad/s
  double p_top = 0, p_bottom = 0;  // wall pressures (contact force / area), Pa
  double z_top = 0, z_bottom = 0;  // wall planes, m
  double wall_shear = 0;    // mean wall shear stress, Pa
  double packing_fraction = 0;     // bulk, away from walls and intruder
  // z-component of the normal parts (f.n)n of the intruder's contact forces,
  // N; fz - fz_normal is the frictional (tangential) part of the lift. The
  // paper attributes the rotation shifts of Fig. 15 to the tangential part
  // (Sec. 3.6). NaN in samples of a run resumed from a checkpoint that
  // predates it.
  double fz_normal = 0;
};

// The columns of timeseries.csv with their units (io/csv_table.hpp). phase:
// 1 = pressure-controlled, 2 = fixed-volume settling, 3 = fixed-volume
// measuring; intruder_fz is the lift, intruder_fx the drag, intruder_fz_normal
// the lift's part from normal contact forces (the rest is frictional).
inline constexpr io::CsvColumn kTimeseriesColumns[] = {
    {"time", "s"},
    {"phase", "1"},
    {"intruder_fx", "N"},
    {"intruder_fy", "N"},
    {"intruder_fz", "N"},
    {"intruder_ty", "N m"},
    {"intruder_z", "m"},
    {"intruder_wy", "rad/s"},
    {"wall_pressure_top", "Pa"},
    {"wall_pressure_bottom", "Pa"},
    {"wall_z_top", "m"},
    {"wall_z_bottom", "m"},
    {"wall_shear_stress", "Pa"},
    {"packing_fraction", "1"},
    {"intruder_fz_normal", "N"},
};

// A sample's values in the order of kTimeseriesColumns (phase as a number):
// the one mapping of Sample to the columns, for the CSV and the Python
// binding.
inline std::array<double, std::size(kTimeseriesColumns)> timeseries_row(const Sample& r) {
  return {r.time,       static_cast<double>(r.phase), r.fx,         r.fy,
          r.fz,         r.ty,                         r.intruder_z, r.intruder_wy,
          r.p_top,      r.p_bottom,                   r.z_top,      r.z_bottom,
          r.wall_shear, r.packing_fraction,           r.fz_normal};
}

// Writes all samples to `path` and its units sidecar, atomically (temporary
// file, then rename); false if either cannot be written.
bool write_timeseries(const std::string& path, const std::vector<Sample>& s);

}  // namespace granlift::measure

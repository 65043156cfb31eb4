#pragma once
// One sample of the shear cell's observables and the CSV it is written to.
#include <cstdio>
#include <string>
#include <vector>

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
};

inline const char* timeseries_header() {
  return "time,phase,intruder_fx,intruder_fy,intruder_fz,intruder_ty,intruder_z,intruder_wy,"
         "wall_pressure_top,wall_pressure_bottom,wall_z_top,wall_z_bottom,wall_shear_stress,"
         "packing_fraction";
}
inline const char* timeseries_units() {
  return "# s,-,N,N,N,N m,m,rad/s,Pa,Pa,m,m,Pa,- | phase 1 = pressure-controlled, 2 = fixed "
         "volume settling, 3 = fixed volume measuring; intruder_fz is the lift, intruder_fx the "
         "drag";
}

// Writes all samples to `path` atomically (temporary file, then rename).
bool write_timeseries(const std::string& path, const std::vector<Sample>& s);

}  // namespace granlift::measure

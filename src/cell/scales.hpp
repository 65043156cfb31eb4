#pragma once
// The derived scales of a case (SI): what `granlift info` prints and
// summary.json records. Each comes from its one formula in theory/.
#include "io/case.hpp"

namespace granlift::cell {

struct CellScales {
  double d = 0, d_i = 0;
  double inertial_number = 0, mu_I = 0, viscosity = 0;
  double controller_gain = 0;  // K_s, kg/s
  double rayleigh_time = 0;    // of the smallest bed particle, s
  double lift_scale = 0;       // P0 (d_i + d)^2 / 4, N
  double slip_scale = 0;       // gamma0 (d_i + d), m/s
  double length = 0, width = 0, height = 0;  // m
};
CellScales cell_scales(const io::CaseSpec& c);

}  // namespace granlift::cell

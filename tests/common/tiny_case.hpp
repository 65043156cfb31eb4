#pragma once
// The smallest shear cell worth simulating in a test: R = 1 in a 4 x 4 x 16
// d_i box (about 500 particles), phases of a few hundred steps, one thread.
// Tests set what they need on top with io::set_case_value or their own TOML.
#include <string>

namespace granlift::test_support {

inline std::string tiny_case_toml(double pressure_time = 0.15, double settle_time = 0.02,
                                  double measure_time = 0.3) {
  return "[intruder]\nsize_ratio = 1\n[flow]\nslip_velocity_scaled = 1.0\n"
         "[domain]\nlength = 4\nwidth = 4\nheight = 16\n[controller]\nexclusion_radius = 1\n"
         "[run]\npressure_time = " + std::to_string(pressure_time) +
         "\nsettle_time = " + std::to_string(settle_time) +
         "\nmeasure_time = " + std::to_string(measure_time) +
         "\nthreads = 1\n[output]\ncheckpoint_interval = 0.02\n";
}

}  // namespace granlift::test_support

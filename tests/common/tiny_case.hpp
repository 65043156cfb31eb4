#pragma once
// The smallest shear cell worth simulating in a test: R = 1 in a 4 x 4 x 16
// d_i box (about 500 particles), phases of a few hundred steps, one thread.
// Tests set what they need on top with io::set_case_value or their own TOML.
// The tiny fixtures that python tests share are files in tests/data, read
// here through GRANLIFT_TEST_SOURCE_DIR with the one value a test changes.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace granlift::test_support {

inline std::string tiny_case_toml(double pressure_time = 0.15, double settle_time = 0.02,
                                  double measure_time = 0.3, int seed = 1) {
  return "[intruder]\nsize_ratio = 1\n[flow]\nslip_velocity_scaled = 1.0\n"
         "[domain]\nlength = 4\nwidth = 4\nheight = 16\n[controller]\nexclusion_radius = 1\n"
         "[run]\npressure_time = " + std::to_string(pressure_time) +
         "\nsettle_time = " + std::to_string(settle_time) +
         "\nmeasure_time = " + std::to_string(measure_time) +
         "\nthreads = 1\nseed = " + std::to_string(seed) +
         "\n[output]\ncheckpoint_interval = 0.02\n";
}

// The text of tests/data/NAME.
inline std::string test_data(const std::string& name) {
  const auto p = std::filesystem::path(GRANLIFT_TEST_SOURCE_DIR) / "tests" / "data" / name;
  std::ifstream f(p, std::ios::binary);
  if (!f) throw std::runtime_error("cannot read " + p.string());
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// TOML text with its one line "KEY = ..." made "KEY = VALUE" (VALUE written
// as 0.002, not 0.002000). A KEY the text lacks or holds twice is an error:
// a changed data file cannot leave a test on another value unnoticed.
inline std::string with_value(std::string toml, const std::string& key, double value) {
  const std::string head = key + " = ";
  std::size_t at = toml.rfind(head, 0) == 0 ? 0 : toml.find("\n" + head);
  if (at == std::string::npos) throw std::runtime_error("no line '" + head + "...' to set");
  if (at != 0) ++at;
  if (toml.find("\n" + head, at) != std::string::npos)
    throw std::runtime_error("more than one line '" + head + "...'");
  std::ostringstream v;
  v << value;
  const auto end = toml.find('\n', at);
  toml.replace(at, end == std::string::npos ? std::string::npos : end - at, head + v.str());
  return toml;
}

// tests/data/tiny-study.toml: two tiny cells along the slip (128
// particles), sampled every 0.001 s for MEASURE_TIME (the file's 0.004 s).
inline std::string tiny_study_toml(double measure_time = 0.004) {
  return with_value(test_data("tiny-study.toml"), "run.measure_time", measure_time);
}

// tests/data/tiny-microstructure-case.toml: the tiny cell 12 d_i high with
// the microstructure outputs on, measured for MEASURE_TIME (the file's 0.1 s).
inline std::string tiny_microstructure_case_toml(double measure_time = 0.1) {
  return with_value(test_data("tiny-microstructure-case.toml"), "measure_time", measure_time);
}

}  // namespace granlift::test_support

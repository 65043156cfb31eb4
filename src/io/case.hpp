#pragma once
// A granlift case: the fully resolved contents of a case file (TOML).
// Sections, keys and meanings are fixed (docs/case-files.md); every key
// defaults to the paper's value (He et al., JFM, §2). All quantities SI
// unless noted.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "contact/material.hpp"

namespace granlift::io {

struct BedSpec {
  double diameter = 0.005;       // m, mean bed diameter d
  double polydispersity = 0.10;  // +- fraction of d, uniform distribution
  double density = contact::kDefaultDensity;  // kg/m3
};

// The [material] section is the contact law's material, its defaults the
// paper's.
using MaterialSpec = contact::Material;

enum class IntruderMotion { Fixed, FreeZ, SpringZ };
enum class IntruderRotation { None, Free, Imposed };

struct IntruderSpec {
  double size_ratio = 3.0;                  // R = d_i / d
  IntruderMotion motion = IntruderMotion::Fixed;
  double spring_stiffness = 200.0;          // N/m (spring_z)
  IntruderRotation rotation = IntruderRotation::None;
  double angular_velocity_scaled = 0.0;     // omega0* = omega0/gamma0, about +y
};

struct FlowSpec {
  double pressure = 1000.0;    // P0, Pa
  double shear_rate = 5.0;     // gamma0, 1/s
  double slip_velocity = 0.1;  // u_s = -u0, m/s (resolved even if given scaled)
  // Set when the case gave slip_velocity_scaled (u*_s); then slip_velocity
  // is derived from it as u*_s gamma0 (d_i + d).
  std::optional<double> slip_velocity_scaled;
};

struct DomainSpec {  // in intruder diameters
  double length = 10.0;  // l_x / d_i (streamwise, periodic)
  double width = 10.0;   // l_y / d_i (spanwise, periodic)
  double height = 54.0;  // l_z / d_i (between the walls)
};

struct ControllerSpec {
  double gain = 0.1;              // K~_s
  double exclusion_radius = 3.0;  // in intruder diameters
};

struct RunSpec {
  double time_step = 1e-5;        // s
  double pressure_time = 2.0;     // s, phase 1 (walls under +-P0 A)
  double settle_time = 2.0;       // s, phase 2 before measuring (fixed volume)
  double measure_time = 4.0;      // s, phase 3 (fixed volume, averaging)
  double sample_interval = 1e-3;  // s
  // Adaptive averaging: lengthen phase 3 until the correlated standard
  // error of F*_L is at most target_sem (0 = off), up to max_measure_time
  // (0 = 4 x measure_time).
  double target_sem = 0.0;
  double max_measure_time = 0.0;  // s
  std::uint64_t seed = 1;
  int threads = 0;                // 0 = all cores
};

enum class VtkCompression { Zlib, None };

struct OutputSpec {
  double checkpoint_interval = 0.5;  // simulated s; 0 = off
  double snapshot_interval = 0.0;    // simulated s; 0 = off
  // Microstructure (paper §3.4): equal-area bins on the intruder surface for
  // the contact-stress maps (about this many; see measure/surface_map.hpp)
  // and the xz bin size of the flow field, in bed diameters d.
  int surface_bins = 400;
  double field_bin = 0.5;
  double dump_interval = 0.0;  // simulated s between LAMMPS text dumps; 0 = off
  // The ParaView files' binary arrays: zlib-compressed or raw.
  VtkCompression vtk_compression = VtkCompression::Zlib;
};

struct CaseSpec {
  BedSpec bed;
  MaterialSpec material;
  IntruderSpec intruder;
  FlowSpec flow;
  DomainSpec domain;
  ControllerSpec controller;
  RunSpec run;
  OutputSpec output;

  // Derived helpers (SI).
  double intruder_diameter() const { return intruder.size_ratio * bed.diameter; }
  double u0() const { return -flow.slip_velocity; }
};

// A bad case: names the key, the value and what is allowed. The CLI prints
// what() and exits non-zero.
struct CaseError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Reads a case file and applies `--set section.key=value` overrides (in
// order). Throws CaseError (key, value, what is allowed) on any bad input:
// unreadable file, TOML syntax, unknown section/key (with "did you mean"),
// wrong type, out-of-range value, inconsistent combination.
CaseSpec load_case(const std::string& path, const std::vector<std::string>& overrides = {});
// The text of an input file (a case or a study): a regular file of at most
// limits::kMaxCaseFileBytes, else CaseError naming `what` and the path.
std::string read_input_file(const std::string& path, const std::string& what);
// The same from TOML text; `source` names it in error messages.
CaseSpec parse_case(const std::string& toml_text, const std::string& source,
                    const std::vector<std::string>& overrides = {});
// Checks ranges and consistency of a resolved case; throws CaseError.
void validate_case(const CaseSpec& c);
// The fully resolved case, every key, in the case-file layout
// (sections -> keys); round-trips through parse_case.
nlohmann::json case_to_json(const CaseSpec& c);
std::string case_to_toml(const CaseSpec& c);
// Every key of the layout as "section.key", in file order.
std::vector<std::string> case_keys();
// The comment of a "section.key" (its unit first, e.g. "m, mean bed particle
// diameter d"), as in case_to_toml; "" for an unknown key.
std::string case_key_comment(const std::string& key);
// The inverse of case_to_json (the same checks and messages as a file; when
// both slip forms are present, slip_velocity_scaled is the one used).
CaseSpec case_from_json(const nlohmann::json& j, const std::string& source = "json");

}  // namespace granlift::io

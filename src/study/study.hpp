#pragma once
// Studies: a TOML file that expands into many granlift cases (grids or
// one-at-a-time variations around a base case, in named groups), their
// stable names, and cost estimates. See docs/studies.md for the file layout.
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/case.hpp"

namespace granlift::study {

// A bad study file: names the place (group, axis, key), the value and what
// is allowed.
struct StudyError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// One expanded case.
struct StudyCase {
  std::string name;                    // directory name under DIR/cases/ (stable)
  std::vector<std::string> groups;     // groups that asked for it (deduplicated)
  std::filesystem::path case_file;     // base case file, empty = paper defaults
  std::vector<std::string> overrides;  // "section.key=value", applied in order
  std::vector<std::string> varied;     // the axis assignments alone, for display
  io::CaseSpec spec;                   // fully resolved
};

struct Study {
  std::filesystem::path source;  // the study file ("" when parsed from text)
  std::string title;             // optional `title = "..."`
  std::vector<StudyCase> cases;  // in expansion order
};

// Reads a study file; case file paths are relative to its directory.
Study load_study(const std::filesystem::path& path);
// The same from text; `base_dir` resolves relative case file paths.
Study parse_study(const std::string& toml_text, const std::string& source,
                  const std::filesystem::path& base_dir);

// Stable directory name of a resolved case: the physics keys that differ
// from the paper defaults ("size_ratio=1__slip_velocity_scaled=0.5") plus a
// short hash of the whole resolved case except run.threads, so two cases
// share a name exactly when they are the same simulation.
std::string case_name(const io::CaseSpec& c);
// FNV-1a 64-bit hash of the resolved case (run.threads excluded), 8 hex digits.
std::string case_hash(const io::CaseSpec& c);

// Cost of one case at a nominal speed (docs/studies.md gives the formulas).
struct CostEstimate {
  double bed_particles = 0;    // phi (V_box - V_intruder) / (pi <d^3> / 6)
  double wall_particles = 0;   // 2 l_x l_y / d^2
  double particles = 0;        // bed + wall + 1 (the intruder)
  double steps = 0;            // (pressure + settle + measure time) / dt
  double particle_steps = 0;   // particles * steps
  double seconds = 0;          // particle_steps / rate
};
inline constexpr double kPackingFraction = 0.58;
inline constexpr double kDefaultRate = 2e6;  // particle-steps per second
CostEstimate estimate_cost(const io::CaseSpec& c, double rate = kDefaultRate);

// "1h 02m 05s" / "3m 12s" / "45s".
std::string format_duration(double seconds);

}  // namespace granlift::study

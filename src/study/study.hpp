#pragma once
// Studies: a TOML file that expands into many granlift cases (grids or
// one-at-a-time variations around a base case, in named groups) and their
// stable names. See docs/studies.md for the file layout.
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

}  // namespace granlift::study

#pragma once
// The study file as written: its title, groups, their base overrides and
// axes of values (docs/studies.md gives the layout). study.cpp expands it
// into cases.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace granlift::study {

// Overrides applied to every case of a group: an optional case file and
// "section.key=value" texts in order.
struct BaseOverrides {
  std::optional<std::filesystem::path> case_file;
  std::vector<std::string> overrides;
};

// One axis: one or more keys (zipped) and their list of values.
struct Axis {
  std::vector<std::string> keys;
  std::vector<std::vector<std::string>> values;  // [point][key], as --set value texts
  bool cross = false;                            // one_at_a_time: crossed with every variation
};

struct Group {
  std::string name;
  std::string mode;  // "grid" or "one_at_a_time"
  BaseOverrides base;
  std::vector<Axis> axes;
  bool include_base = true;
};

struct StudyFile {
  std::string title;
  std::vector<Group> groups;  // a file without [[group]] has one, "main"
};

// Parses and checks a study file's text; case file paths are resolved
// against `base_dir`. Throws StudyError naming the place, key and value.
StudyFile read_study_file(const std::string& toml_text, const std::string& source,
                          const std::filesystem::path& base_dir);

}  // namespace granlift::study

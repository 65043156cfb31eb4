#pragma once
// Gathering a sweep: every DIR/cases/*/summary.json into DIR/results.csv,
// and the lift curves' fits into DIR/fits.csv (docs/studies.md).
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/study.hpp"

namespace granlift::study {

// Flattens nested objects to "a.b.c" -> scalar; arrays become their JSON
// text in one cell.
void flatten(const nlohmann::json& j, const std::string& prefix,
             std::vector<std::pair<std::string, nlohmann::json>>& out);

// One CSV field: the text bare, or double-quoted (quotes doubled) when it
// holds a comma, quote or line break (RFC 4180).
std::string csv_field(std::string_view text);

struct GatherReport {
  int rows = 0;
  int done = 0;
  int fit_sets = 0;          // rows of fits.csv
  int fit_left_out = 0;      // done runs without what the fits need
  std::vector<std::string> problems;  // unreadable summaries etc.
};
// Reads DIR/cases/*/summary.json (and case.toml where there is no summary)
// and writes DIR/results.csv: name, status, groups, case.* columns in
// case-file order, then every other summary quantity (sorted); union over
// all cases, missing values empty. `study` (may be null) supplies groups.
// Also writes DIR/fits.csv from the done runs, and each table's units
// sidecar (results.units.json, fits.units.json; io/csv_table.hpp).
GatherReport gather(const std::filesystem::path& out_dir, const Study* study);

}  // namespace granlift::study

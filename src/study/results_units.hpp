#pragma once
// The units of results.csv's columns (DIR/results.units.json, the sidecar of
// io/csv_table.hpp): the case keys' units from the case layout
// (io::case_key_comment), those of the run summary (cell/summary.cpp) by the
// column's name.
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace granlift::study {

// The unit of one results.csv column ("1" dimensionless, "" text); `text`:
// the column holds text or true/false in some row.
std::string result_column_unit(const std::string& column, bool text);
// {column: unit} for the (column, text) pairs in order.
nlohmann::ordered_json results_units(const std::vector<std::pair<std::string, bool>>& columns);

}  // namespace granlift::study

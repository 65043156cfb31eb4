#pragma once
// The tables a report reads: DIR/results.csv (one row per case, written by
// `granlift sweep`), DIR/fits.csv (one row per data set) and
// DIR/fluid/fluid.csv (`granlift fluid`). Cells are kept as text; a cell is
// numeric when it parses completely as a number.
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace granlift::report {

// A malformed table; what() names the file, line and problem.
struct TableError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Table {
  std::string source;                       // file name, for messages
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> comments;        // '#' lines, without the '#'
  bool has(const std::string& column) const;
  // Index of `column`, or -1.
  int index(const std::string& column) const;
};

// Parses CSV text: the first non-'#' line is the header; fields may be
// double-quoted ("" inside quotes is a quote). A row with more fields than
// the header is an error; missing trailing fields are empty.
Table parse_table(const std::string& text, const std::string& source);
// Reads a file; std::nullopt when it does not exist. Throws TableError when
// it exists but cannot be read or parsed.
std::optional<Table> read_table(const std::string& path);

// The cell as a number; std::nullopt for an empty or non-numeric cell.
std::optional<double> to_number(const std::string& cell);

}  // namespace granlift::report

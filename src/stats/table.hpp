#pragma once
// Reading one numeric column of a time-series table for `granlift stats`:
// a CSV file (header row, comma separated, '#' comment lines) or the thermo
// output of a LIGGGHTS/LAMMPS log ("Step ..." header followed by numeric
// rows, ended by "Loop time ..."), so DEM series from either code can be
// averaged the same way.
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace granlift::stats {

// Bad table or request; what() names the file, line, column and value.
struct TableError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

enum class TableFormat { Auto, Csv, ThermoLog };

struct ColumnRequest {
  std::string column;                 // header name, exact match
  std::optional<double> skip_until;   // drop rows whose first column < this
  TableFormat format = TableFormat::Auto;
};

struct ColumnData {
  std::vector<double> values;
  std::vector<std::string> header;  // of the table the values came from
  TableFormat format = TableFormat::Csv;  // detected format
  std::size_t rows_skipped = 0;           // dropped by skip_until
};

// Parses CSV text. Rows must have as many fields as the header; fields are
// trimmed, a double-quoted header name is unquoted. Only the requested
// column (and the first column when skip_until is set) must be numeric.
// Throws TableError: no header, unknown column (listing those available),
// wrong field count, non-numeric value. `source` names the input in messages.
ColumnData read_csv_column(const std::string& text, const std::string& source,
                           const ColumnRequest& req);
// Parses LIGGGHTS/LAMMPS thermo blocks: a line starting with "Step" gives
// the header; numeric rows with that many fields follow; any other line
// ends the block ("WARNING" lines inside a block are skipped). Blocks whose
// header has the column are concatenated; a row repeating the last kept
// step (the boundary between two runs) is dropped.
ColumnData read_thermo_column(const std::string& text, const std::string& source,
                              const ColumnRequest& req);
// True if the text looks like a thermo log (a "Step" header line followed
// by a numeric row of the same width).
bool looks_like_thermo_log(const std::string& text);
// Reads the file and dispatches on req.format (Auto: thermo log if it looks
// like one, else CSV). Throws TableError if the file cannot be read.
ColumnData read_column(const std::string& path, const ColumnRequest& req);

}  // namespace granlift::stats

#pragma once
// The one CSV rule of granlift: the header is the first line of every CSV
// file (no comment lines, so pandas.read_csv and numpy.genfromtxt(names=True)
// read it as it is) and each column's unit is in a sidecar beside it,
// NAME.units.json for NAME.csv: a JSON object {column: unit} in column order,
// "1" for a dimensionless number, "" for text (docs/studies.md, "Units").
#include <span>
#include <string>

#include <nlohmann/json.hpp>

namespace granlift::io {

struct CsvColumn {
  const char* name;
  const char* unit;  // "1" dimensionless, "" text
};

// "a,b,c": the header line (without the newline).
std::string csv_header(std::span<const CsvColumn> columns);
// {column: unit} in column order.
nlohmann::ordered_json csv_units(std::span<const CsvColumn> columns);

// NAME.units.json for NAME.csv (a path without ".csv" gets ".units.json" appended).
std::string units_sidecar_path(const std::string& csv_path);
// Writes the sidecar of `csv_path` atomically. Throws std::runtime_error
// naming the file if it cannot.
void write_units_json(const std::string& csv_path, const nlohmann::ordered_json& units);
void write_units_sidecar(const std::string& csv_path, std::span<const CsvColumn> columns);

}  // namespace granlift::io

#include "io/csv_table.hpp"

#include "io/atomic_file.hpp"

namespace granlift::io {

std::string csv_header(std::span<const CsvColumn> columns) {
  std::string h;
  for (const auto& c : columns) {
    if (!h.empty()) h += ',';
    h += c.name;
  }
  return h;
}

nlohmann::ordered_json csv_units(std::span<const CsvColumn> columns) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const auto& c : columns) j[c.name] = c.unit;
  return j;
}

std::string units_sidecar_path(const std::string& csv_path) {
  const std::string ext = ".csv";
  const bool has_ext =
      csv_path.size() > ext.size() && csv_path.compare(csv_path.size() - ext.size(), ext.size(), ext) == 0;
  return (has_ext ? csv_path.substr(0, csv_path.size() - ext.size()) : csv_path) + ".units.json";
}

void write_units_json(const std::string& csv_path, const nlohmann::ordered_json& units) {
  write_file_atomically(units_sidecar_path(csv_path), units.dump(2) + "\n");
}

void write_units_sidecar(const std::string& csv_path, std::span<const CsvColumn> columns) {
  write_units_json(csv_path, csv_units(columns));
}

}  // namespace granlift::io

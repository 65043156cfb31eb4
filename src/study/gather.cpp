// Gathering a sweep directory into results.csv and fits.csv.
#include "study/gather.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "io/atomic_file.hpp"
#include "io/provenance.hpp"
#include "io/csv_table.hpp"
#include "study/results_units.hpp"
#include "study/lift_fits.hpp"
#include "study/sweep.hpp"

namespace granlift::study {

namespace fs = std::filesystem;

void flatten(const nlohmann::json& j, const std::string& prefix,
             std::vector<std::pair<std::string, nlohmann::json>>& out) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      flatten(it.value(), prefix.empty() ? it.key() : prefix + "." + it.key(), out);
    return;
  }
  if (j.is_array()) {
    out.emplace_back(prefix, j.dump());
    return;
  }
  out.emplace_back(prefix, j);
}

std::string csv_field(std::string_view s) {
  if (s.find_first_of(",\"\n\r") == std::string_view::npos) return std::string(s);
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

namespace {

std::string csv_cell(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return csv_field(v.get<std::string>());
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  return csv_field(v.dump());
}

}  // namespace

GatherReport gather(const fs::path& out_dir, const Study* study) {
  GatherReport rep;
  std::map<std::string, std::string> groups;
  if (study) {
    for (const auto& c : study->cases) groups[c.name] = fmt::format("{}", fmt::join(c.groups, ";"));
  } else if (std::ifstream in(out_dir / "study.json"); in) {
    try {
      const auto j = nlohmann::json::parse(in);
      for (const auto& c : j.at("cases"))
        groups[c.at("name").get<std::string>()] =
            fmt::format("{}", fmt::join(c.at("groups").get<std::vector<std::string>>(), ";"));
    } catch (const std::exception& e) {
      rep.problems.push_back(fmt::format("{}: {}", (out_dir / "study.json").string(), e.what()));
    }
  }
  std::vector<fs::path> dirs;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(out_dir / "cases", ec))
    if (e.is_directory()) dirs.push_back(e.path());
  std::sort(dirs.begin(), dirs.end());

  struct Row {
    std::map<std::string, nlohmann::json> cells;
  };
  std::vector<Row> rows;
  std::set<std::string> columns;
  std::vector<std::pair<LiftSetKey, LiftPoint>> points;  // the done runs, for fits.csv
  // Which build ran each case: results.provenance.json beside the table
  // (strings of many words do not belong in its columns).
  nlohmann::json case_provenance = nlohmann::json::object();
  for (const auto& d : dirs) {
    Row row;
    const std::string name = d.filename().string();
    std::string status = case_status(d);
    nlohmann::json doc = nlohmann::json::object();
    if (status == "done") {
      try {
        std::ifstream in(d / kSummaryFile);
        doc = nlohmann::json::parse(in);
        if (!doc.is_object()) throw std::runtime_error("not a JSON object");
        ++rep.done;
        if (auto p = lift_point(name, doc)) points.push_back(std::move(*p));
        else ++rep.fit_left_out;
      } catch (const std::exception& e) {
        rep.problems.push_back(fmt::format("{}: {}", (d / kSummaryFile).string(), e.what()));
        status = "invalid";
        doc = nlohmann::json::object();
      }
    }
    if (!doc.contains("case")) {
      // No (usable) summary: still list the case with its parameters.
      try {
        doc["case"] = io::case_to_json(io::load_case((d / kCaseFile).string()));
      } catch (const std::exception& e) {
        if (fs::exists(d / kCaseFile))
          rep.problems.push_back(fmt::format("{}: {}", (d / kCaseFile).string(), e.what()));
      }
    }
    case_provenance[name] = doc.contains("provenance") ? doc["provenance"] : nlohmann::json(nullptr);
    doc.erase("provenance");
    std::vector<std::pair<std::string, nlohmann::json>> flat;
    flatten(doc, "", flat);
    for (auto& [k, v] : flat) {
      if (k.empty() || k == "name" || k == "status" || k == "groups") continue;  // reserved
      columns.insert(k);
      row.cells[k] = v;
    }
    row.cells["name"] = name;
    row.cells["status"] = status;
    row.cells["groups"] = groups.count(name) ? groups[name] : "";
    rows.push_back(std::move(row));
  }
  // Column order: fixed, then the case in case-file order, then the rest.
  std::vector<std::string> order{"name", "status", "groups"};
  for (const auto& k : io::case_keys())
    if (columns.erase("case." + k)) order.push_back("case." + k);
  std::vector<std::string> rest_case, rest;
  for (const auto& k : columns) (k.rfind("case.", 0) == 0 ? rest_case : rest).push_back(k);
  order.insert(order.end(), rest_case.begin(), rest_case.end());
  order.insert(order.end(), rest.begin(), rest.end());

  std::string csv;
  for (std::size_t i = 0; i < order.size(); ++i) csv += (i ? "," : "") + csv_field(order[i]);
  csv += "\n";
  for (const auto& r : rows) {
    for (std::size_t i = 0; i < order.size(); ++i) {
      auto it = r.cells.find(order[i]);
      csv += (i ? "," : "") + (it == r.cells.end() ? std::string() : csv_cell(it->second));
    }
    csv += "\n";
  }
  std::vector<std::pair<std::string, bool>> typed;
  for (const auto& c : order) {
    bool text = false;
    for (const auto& r : rows) {
      auto it = r.cells.find(c);
      if (it != r.cells.end() && !it->second.is_number() && !it->second.is_null()) text = true;
    }
    typed.emplace_back(c, text);
  }
  io::write_units_json((out_dir / "results.csv").string(), results_units(typed));
  io::write_file_atomically((out_dir / "results.csv").string(), csv);
  io::write_file_atomically(
      (out_dir / "results.provenance.json").string(),
      nlohmann::json{{"about", "provenance of results.csv: the build and command that gathered it, "
                               "and per case (by name) the one that wrote its summary.json (null: "
                               "no summary)"},
                     {"gathered_by", io::provenance_json(io::collect_provenance())},
                     {"cases", case_provenance}}
              .dump(2) + "\n");
  rep.rows = static_cast<int>(rows.size());

  auto sets = lift_sets(std::move(points));
  io::write_file_atomically((out_dir / "fits.csv").string(), fits_csv(sets));
  io::write_units_json((out_dir / "fits.csv").string(), fits_units());
  rep.fit_sets = static_cast<int>(sets.size());
  return rep;
}

}  // namespace granlift::study

#include "study/results_units.hpp"

#include <array>
#include <string_view>
#include <utility>

#include "io/case.hpp"

namespace granlift::study {
namespace {

bool starts_with(std::string_view s, std::string_view p) { return s.substr(0, p.size()) == p; }
bool ends_with(std::string_view s, std::string_view p) {
  return s.size() >= p.size() && s.substr(s.size() - p.size()) == p;
}

// The unit a case key's comment starts with ("m, mean bed ..." -> "m"; a
// comment that starts with no unit: dimensionless).
std::string case_unit(const std::string& key) {
  const std::string comment = io::case_key_comment(key);
  std::string_view first(comment);
  first = first.substr(0, first.find(','));
  if (starts_with(first, "simulated ")) first.remove_prefix(10);
  for (std::string_view u : {"m", "kg/m3", "Pa", "N/m", "1/s", "m/s", "s"})
    if (first == u) return std::string(u);
  return "1";
}

// The run summary's quantities (cell/summary.cpp) that carry a unit; every
// other number of the summary is dimensionless.
constexpr std::array<std::pair<std::string_view, std::string_view>, 22> kSummaryUnits{{
    {"measure.lift", "N"},
    {"measure.drag", "N"},
    {"measure.spring_lift", "N"},
    {"measure.wall_pressure", "Pa"},
    {"measure.angular_velocity", "rad/s"},
    {"measure.intruder_z", "m"},
    {"measure.wall_pressure_check.tolerance", "Pa"},
    {"derived.viscosity", "Pa s"},
    {"derived.controller_gain", "kg/s"},
    {"derived.rayleigh_time", "s"},
    {"derived.intruder_diameter", "m"},
    {"derived.lift_scale", "N"},
    {"derived.slip_scale", "m/s"},
    {"derived.domain", "m"},
    {"performance.particle_steps_per_second", "1/s"},
    {"performance.wall_seconds", "s"},
    {"profile.slope", "1/s"},
    {"profile.zero_velocity_z", "m"},
    {"profile.expected_zero_velocity_z", "m"},
    {"profile.fit_range_abs_z", "m"},
    {"adaptive_measure.measure_time", "s"},
    {"adaptive_measure.max_measure_time", "s"},
}};

}  // namespace

std::string result_column_unit(const std::string& column, bool text) {
  if (text || column == "name" || column == "status" || column == "groups") return "";
  if (starts_with(column, "case.")) return case_unit(column.substr(5));
  // measure.<q>.mean / .sem / .sem_blocking carry q's unit; .n and .n_eff are counts.
  std::string_view c(column);
  if (starts_with(c, "measure.") && (ends_with(c, ".n") || ends_with(c, ".n_eff"))) return "1";
  for (const auto& [prefix, unit] : kSummaryUnits)
    if (c == prefix || (starts_with(c, prefix) && c.size() > prefix.size() && c[prefix.size()] == '.'))
      return std::string(unit);
  return "1";
}

nlohmann::ordered_json results_units(const std::vector<std::pair<std::string, bool>>& columns) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const auto& [c, text] : columns) j[c] = result_column_unit(c, text);
  return j;
}

}  // namespace granlift::study

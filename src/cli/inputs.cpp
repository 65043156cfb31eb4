#include "cli/inputs.hpp"

#include <cmath>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>

namespace granlift::cli {

std::optional<io::CaseSpec> load_case_or_report(const std::string& command, const std::string& path,
                                                const std::vector<std::string>& sets,
                                                CommandContext& ctx) {
  try {
    return io::load_case(path, sets);
  } catch (const io::CaseError& e) {
    std::cerr << "granlift " << command << ": " << e.what() << "\n";
    ctx.exit_code = 2;
    return std::nullopt;
  }
}

std::vector<double> parse_velocity_list(const std::string& flag, const std::string& list) {
  std::vector<double> out;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto b = item.find_first_not_of(" \t");
    const auto e = item.find_last_not_of(" \t");
    if (b == std::string::npos) {
      throw CLI::ValidationError(flag, "empty entry in '" + list +
                                               "': give comma-separated velocities in m/s, "
                                               "e.g. 0,0.05,0.1");
    }
    const std::string v = item.substr(b, e - b + 1);
    double x = 0.0;
    std::size_t pos = 0;
    try {
      x = std::stod(v, &pos);
    } catch (const std::exception&) {
      pos = 0;
    }
    if (pos != v.size() || !std::isfinite(x)) {
      throw CLI::ValidationError(flag, "'" + v + "' is not a finite number (m/s) in '" +
                                               list + "'");
    }
    out.push_back(x);
  }
  if (out.empty() || (!list.empty() && list.back() == ',')) {
    throw CLI::ValidationError(flag, "'" + list +
                                             "' is not a list of velocities: give "
                                             "comma-separated values in m/s, e.g. 0,0.05,0.1");
  }
  return out;
}


}  // namespace granlift::cli

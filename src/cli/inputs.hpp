#pragma once
// What the commands read from their command line, parsed and checked the
// same way by every command: the case (file plus --set overrides) and lists
// of velocities (--slip).
#include <optional>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "io/case.hpp"

namespace granlift::cli {

// Loads CASE with the --set overrides. On bad input prints
// "granlift COMMAND: <what is wrong>" to stderr, sets the exit code 2 and
// returns nothing.
std::optional<io::CaseSpec> load_case_or_report(const std::string& command, const std::string& path,
                                                const std::vector<std::string>& sets,
                                                CommandContext& ctx);

// "0,0.05,0.1" -> {0, 0.05, 0.1} (m/s). Throws CLI::ValidationError naming
// `flag` and the entry that is not a finite number.
std::vector<double> parse_velocity_list(const std::string& flag, const std::string& list);

}  // namespace granlift::cli

#pragma once
// Option checks whose messages say what is allowed in plain words.
#include <cmath>
#include <string>

#include <CLI/CLI.hpp>

namespace granlift::cli {

inline CLI::Validator number_check(std::string what, bool (*ok)(double)) {
  return CLI::Validator(
      [what, ok](std::string& s) -> std::string {
        double v = 0;
        try {
          std::size_t pos = 0;
          v = std::stod(s, &pos);
          if (pos != s.size()) throw std::invalid_argument(s);
        } catch (const std::exception&) {
          return "'" + s + "' is not a number";
        }
        if (!std::isfinite(v) || !ok(v)) return "value " + s + " is not allowed: must be " + what;
        return {};
      },
      what);
}
inline CLI::Validator positive() {
  return number_check("> 0", [](double v) { return v > 0; });
}
inline CLI::Validator non_negative() {
  return number_check(">= 0", [](double v) { return v >= 0; });
}

}  // namespace granlift::cli

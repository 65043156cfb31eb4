#pragma once
// The case file's keys (io/case.hpp) as a table, one entry per key: its
// section, name, kind, unit and how it is read from and written to a
// CaseSpec; and the error a bad value gives. Shared by the parser
// (io/case.cpp) and the value checks (io/case_check.cpp).
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <fmt/format.h>

#include "io/case.hpp"

namespace granlift::io::case_table {

enum class Kind { Real, OptionalReal, Integer, Choice };

// The value of one key as stored in a CaseSpec.
using Value = std::variant<std::monostate, double, std::int64_t, std::string>;

struct KeyDef {
  std::string_view section;
  std::string_view name;
  Kind kind;
  std::string_view comment;  // unit / meaning, used in messages and TOML output
  std::vector<std::string_view> choices;  // Kind::Choice
  std::function<Value(const CaseSpec&)> get;
  std::function<void(CaseSpec&, const Value&)> set;
  std::string full() const { return fmt::format("{}.{}", section, name); }
};

// Every key, in the order case files and messages list them.
const std::vector<KeyDef>& keys();
// The key section.name, or null.
const KeyDef* find_key(std::string_view section, std::string_view name);

// A bad value of one key: the key and the whole message.
struct KeyError {
  std::string key;
  std::string message;  // "flow.pressure = -5: must be > 0 (Pa)"
};

// Throws KeyError "KEY = VALUE: ALLOWED".
[[noreturn]] inline void bad(const std::string& key, const std::string& value,
                             const std::string& allowed) {
  throw KeyError{key, fmt::format("{} = {}: {}", key, value, allowed)};
}

// The out-of-range and consistency checks of a resolved case; throws
// KeyError naming one key (io/case_check.cpp).
void check_case(const CaseSpec& c);

}  // namespace granlift::io::case_table

// Case files: TOML -> CaseSpec, with one clear message per bad input.
//
// Every key is described once in a table (io/case_keys.hpp) that drives
// parsing, type checks, "did you mean" suggestions, JSON and TOML output, so
// the layout cannot drift between reader and writers; the value checks of a
// resolved case are io/case_check.cpp.
#include "io/case.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>
#include <string_view>
#include <variant>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "io/case_keys.hpp"
#include "io/case_limits.hpp"
#include "io/suggest.hpp"

namespace granlift::io {
namespace {

using namespace case_table;

std::vector<std::string_view> section_names() {
  std::vector<std::string_view> s;
  for (const auto& k : keys())
    if (std::find(s.begin(), s.end(), k.section) == s.end()) s.push_back(k.section);
  return s;
}

std::string suggest_key(std::string_view section, std::string_view name) {
  std::vector<std::string> in_section;
  for (const auto& k : keys())
    if (k.section == section) in_section.emplace_back(k.name);
  if (auto c = closest_match(name, in_section); !c.empty())
    return fmt::format("; did you mean '{}.{}'?", section, c);
  // The right key in the wrong section (e.g. [flow] time_step).
  std::vector<std::string> all;
  for (const auto& k : keys()) {
    if (k.name == name) return fmt::format("; did you mean '{}'?", k.full());
    all.push_back(std::string(k.name));
  }
  if (auto c = closest_match(name, all); !c.empty())
    for (const auto& k : keys())
      if (k.name == c) return fmt::format("; did you mean '{}'?", k.full());
  std::string list;
  for (const auto& n : in_section) list += (list.empty() ? "" : ", ") + n;
  return fmt::format(" (keys of [{}]: {})", section, list);
}

std::string suggest_section(std::string_view section) {
  std::vector<std::string> names;
  for (auto s : section_names()) names.emplace_back(s);
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  if (auto c = closest_match(section, names); !c.empty())
    return fmt::format("; did you mean '{}'? (sections: {})", c, list);
  return fmt::format(" (sections: {})", list);
}

// Shortest text that reads back as the same double, always TOML-float shaped.
std::string real_text(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::string s = fmt::format("{}", v);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

// A TOML basic string: quotes and backslashes escaped, control characters
// (a NUL included, which would end a C string) as \uXXXX.
std::string quote(std::string_view s) {
  std::string out = "\"";
  for (char ch : s) {
    const auto u = static_cast<unsigned char>(ch);
    if (u < 0x20 || u == 0x7f) {
      out += fmt::format("\\u{:04X}", u);
      continue;
    }
    if (ch == '"' || ch == '\\') out += '\\';
    out += ch;
  }
  return out + "\"";
}

// A value as echoed in a message: at most kEchoChars characters of it.
constexpr std::size_t kEchoChars = 60;
std::string shortened(const std::string& s) {
  if (s.size() <= kEchoChars) return s;
  return fmt::format("{}... ({} characters)", s.substr(0, kEchoChars), s.size());
}

// A key's value as read from a file or a --set, before type conversion.
struct Raw {
  enum class Type { Integer, Float, String, Bool, Other } type = Type::Other;
  std::int64_t i = 0;
  double f = 0.0;
  std::string s;       // string value, or TOML type name for Other
  std::string origin;  // "case.toml:12" or "--set flow.pressure=5"
  std::string repr() const {
    switch (type) {
      case Type::Integer: return std::to_string(i);
      case Type::Float: return real_text(f);
      case Type::String: return shortened(quote(s));
      case Type::Bool: return i ? "true" : "false";
      case Type::Other: return shortened(s);
    }
    return s;
  }
};

Raw raw_from_node(const toml::node& n, std::string origin) {
  Raw r;
  r.origin = std::move(origin);
  if (auto v = n.as_integer()) {
    r.type = Raw::Type::Integer, r.i = v->get();
  } else if (auto v = n.as_floating_point()) {
    r.type = Raw::Type::Float, r.f = v->get();
  } else if (auto v = n.as_string()) {
    r.type = Raw::Type::String, r.s = v->get();
  } else if (auto v = n.as_boolean()) {
    r.type = Raw::Type::Bool, r.i = v->get() ? 1 : 0;
  } else if (n.is_array()) {
    r.s = "an array";
  } else if (n.is_table()) {
    r.s = "a table";
  } else {
    r.s = "a date/time";
  }
  return r;
}

// Internal: a bad value of a named key; the caller adds where it came from.

std::string allowed_choices(const KeyDef& k) {
  std::string list;
  for (auto c : k.choices) list += (list.empty() ? "" : ", ") + quote(c);
  return fmt::format("must be one of {}", list);
}

Value convert(const KeyDef& k, const Raw& r) {
  const std::string key = k.full();
  switch (k.kind) {
    case Kind::Real:
    case Kind::OptionalReal:
      // An integer is fine where a float is expected (pressure = 1000).
      if (r.type == Raw::Type::Integer) return static_cast<double>(r.i);
      if (r.type == Raw::Type::Float) return r.f;
      bad(key, r.repr(), fmt::format("must be a number ({})", k.comment));
    case Kind::Integer:
      if (r.type == Raw::Type::Integer) {
        // Shown as given: a negative seed is not echoed as its unsigned wrap.
        if (k.name == "seed" && r.i < 0) bad(key, r.repr(), "must be an integer in [0, 2^63)");
        if (k.name == "threads" &&
            (r.i < std::numeric_limits<int>::min() || r.i > std::numeric_limits<int>::max()))
          bad(key, r.repr(), "must be an integer >= 0 (0 = all cores)");
        return r.i;
      }
      if (r.type == Raw::Type::Float && std::isfinite(r.f) && r.f == std::floor(r.f))
        bad(key, r.repr(), fmt::format("must be an integer, write {} ({})",
                                       static_cast<long long>(r.f), k.comment));
      bad(key, r.repr(), fmt::format("must be an integer ({})", k.comment));
    case Kind::Choice:
      if (r.type == Raw::Type::String) {
        if (std::find(k.choices.begin(), k.choices.end(), r.s) == k.choices.end())
          bad(key, r.repr(), allowed_choices(k));
        return r.s;
      }
      bad(key, r.repr(), allowed_choices(k));
  }
  return {};
}

using Entries = std::map<std::string, std::pair<const KeyDef*, Raw>>;

// Collects the keys of a parsed file, rejecting unknown sections and keys.
void collect_file(const toml::table& root, const std::string& source, Entries& out) {
  auto where = [&](const toml::node& n) {
    const auto line = n.source().begin.line;
    return line > 0 ? fmt::format("{}:{}", source, line) : source;
  };
  for (auto&& [sec_key, sec_node] : root) {
    const std::string sec{sec_key.str()};
    if (sec_node.is_array_of_tables())
      throw CaseError(fmt::format("{}: [[{}]] is an array of tables; a case has one [{}] section",
                                  where(sec_node), sec, sec));
    if (!sec_node.is_table()) {
      // A key outside any section (e.g. a leading "pressure = 5").
      std::string hint;
      for (const auto& k : keys())
        if (k.name == sec) hint = fmt::format("; did you mean '{}' under [{}]?", k.full(), k.section);
      throw CaseError(fmt::format("{}: '{}' is outside any section; keys belong to a [section]{}",
                                  where(sec_node), sec,
                                  hint.empty() ? suggest_section(sec) : hint));
    }
    const auto sections = section_names();
    if (std::find(sections.begin(), sections.end(), sec) == sections.end())
      throw CaseError(fmt::format("{}: unknown section [{}]{}", where(sec_node), sec,
                                  suggest_section(sec)));
    for (auto&& [key, node] : *sec_node.as_table()) {
      const std::string name{key.str()};
      const KeyDef* k = find_key(sec, name);
      if (!k)
        throw CaseError(fmt::format("{}: unknown key '{}.{}'{}", where(node), sec, name,
                                    suggest_key(sec, name)));
      out[k->full()] = {k, raw_from_node(node, where(node))};
    }
  }
  const bool has_slip = out.count("flow.slip_velocity");
  const bool has_scaled = out.count("flow.slip_velocity_scaled");
  if (has_slip && has_scaled)
    throw CaseError(fmt::format(
        "{}: flow.slip_velocity = {} and flow.slip_velocity_scaled = {} are both given: give one "
        "(slip_velocity in m/s, or slip_velocity_scaled = u_s / (gamma0 (d_i + d)))",
        out["flow.slip_velocity_scaled"].second.origin, out["flow.slip_velocity"].second.repr(),
        out["flow.slip_velocity_scaled"].second.repr()));
}

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return std::string(s.substr(b, e - b + 1));
}

void apply_override(const std::string& expr, Entries& out) {
  const std::string origin = fmt::format("--set {}", shortened(expr));
  const auto eq = expr.find('=');
  if (eq == std::string::npos)
    throw CaseError(fmt::format("{}: expected section.key=value (e.g. flow.pressure=500)", origin));
  const std::string lhs = trim(std::string_view(expr).substr(0, eq));
  const std::string rhs = trim(std::string_view(expr).substr(eq + 1));
  const auto dot = lhs.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == lhs.size() ||
      lhs.find('.', dot + 1) != std::string::npos)
    throw CaseError(fmt::format("{}: '{}' is not section.key (e.g. flow.pressure=500)", origin,
                                lhs));
  const std::string sec = lhs.substr(0, dot), name = lhs.substr(dot + 1);
  const auto sections = section_names();
  if (std::find(sections.begin(), sections.end(), sec) == sections.end())
    throw CaseError(fmt::format("{}: unknown section '{}'{}", origin, sec, suggest_section(sec)));
  const KeyDef* k = find_key(sec, name);
  if (!k)
    throw CaseError(fmt::format("{}: unknown key '{}'{}", origin, lhs, suggest_key(sec, name)));
  if (rhs.empty())
    throw CaseError(fmt::format("{}: empty value for {}", origin, lhs));
  Raw r;
  bool parsed = false;
  try {
    const toml::table t = toml::parse("v = " + rhs);
    if (const toml::node* n = t.get("v"); n && t.size() == 1) {
      r = raw_from_node(*n, origin);
      parsed = true;
    }
  } catch (const toml::parse_error&) {
  }
  if (!parsed) {
    // Bare words are strings (--set intruder.motion=free_z); anything else
    // that is not TOML is reported by the type check of the key.
    r.type = Raw::Type::String;
    r.s = rhs;
    r.origin = origin;
  }
  // A dimensional and a scaled slip velocity exclude each other: the newer
  // one replaces the older, so --set can switch a file's form.
  if (k->name == "slip_velocity") out.erase("flow.slip_velocity_scaled");
  if (k->name == "slip_velocity_scaled") out.erase("flow.slip_velocity");
  out[k->full()] = {k, r};
}

CaseSpec from_entries(const Entries& entries, const std::string& source) {
  CaseSpec c;
  std::map<std::string, std::string> origin;
  for (const auto& [name, e] : entries) {
    const auto& [k, raw] = e;
    try {
      k->set(c, convert(*k, raw));
    } catch (const KeyError& err) {
      throw CaseError(fmt::format("{}: {}", raw.origin, err.message));
    }
    origin[name] = raw.origin;
  }
  // u*_s -> u_s needs the final gamma0, d and R, so it is resolved last.
  if (c.flow.slip_velocity_scaled && std::isfinite(c.flow.shear_rate))
    c.flow.slip_velocity =
        *c.flow.slip_velocity_scaled * c.flow.shear_rate * (c.intruder_diameter() + c.bed.diameter);
  try {
    check_case(c);
  } catch (const KeyError& err) {
    const auto it = origin.find(err.key);
    std::string where = it != origin.end() ? it->second : source;
    if (it == origin.end() && err.key == "flow.slip_velocity" && origin.count("flow.slip_velocity_scaled"))
      where = origin["flow.slip_velocity_scaled"];
    throw CaseError(fmt::format("{}: {}{}", where, err.message,
                                it == origin.end() ? " [default value]" : ""));
  }
  return c;
}

}  // namespace

CaseSpec parse_case(const std::string& toml_text, const std::string& source,
                    const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse(toml_text, source);
  } catch (const toml::parse_error& e) {
    throw CaseError(fmt::format("{}:{}:{}: TOML syntax error: {}", source,
                                e.source().begin.line, e.source().begin.column, e.description()));
  }
  Entries entries;
  collect_file(root, source, entries);
  for (const auto& o : overrides) apply_override(o, entries);
  return from_entries(entries, source);
}

std::string read_input_file(const std::string& path, const std::string& what) {
  // Only a regular file of an input's size is read: a device (/dev/zero) or
  // a FIFO would be read forever or wait forever.
  namespace fs = std::filesystem;
  std::error_code ec;
  const auto st = fs::status(path, ec);
  if (!fs::exists(st)) throw CaseError(fmt::format("cannot read {} '{}': no such file", what, path));
  if (fs::is_directory(st))
    throw CaseError(fmt::format("cannot read {} '{}': it is a directory", what, path));
  if (!fs::is_regular_file(st))
    throw CaseError(fmt::format("cannot read {} '{}': not a regular file (a device, FIFO or "
                                "socket); give a TOML file",
                                what, path));
  const auto size = fs::file_size(path, ec);
  if (ec) throw CaseError(fmt::format("cannot read {} '{}': {}", what, path, ec.message()));
  if (size > limits::kMaxCaseFileBytes)
    throw CaseError(fmt::format("cannot read {} '{}': {} bytes, more than the limit of {} bytes",
                                what, path, size, limits::kMaxCaseFileBytes));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CaseError(fmt::format("cannot read {} '{}': cannot open it", what, path));
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (in.bad() || in.gcount() != static_cast<std::streamsize>(size))
    throw CaseError(fmt::format("cannot read {} '{}': read error", what, path));
  return text;
}

CaseSpec load_case(const std::string& path, const std::vector<std::string>& overrides) {
  return parse_case(read_input_file(path, "case file"), path, overrides);
}

void validate_case(const CaseSpec& c) {
  try {
    check_case(c);
  } catch (const KeyError& err) {
    throw CaseError(err.message);
  }
}

std::vector<std::string> case_keys() {
  std::vector<std::string> out;
  for (const auto& k : keys()) out.push_back(k.full());
  return out;
}

std::string case_key_comment(const std::string& key) {
  for (const auto& k : keys())
    if (k.full() == key) return std::string(k.comment);
  return {};
}

nlohmann::json case_to_json(const CaseSpec& c) {
  // The resolved view: slip_velocity always (m/s), slip_velocity_scaled too
  // when the case was given in scaled form.
  nlohmann::json j = nlohmann::json::object();
  for (auto s : section_names()) j[std::string(s)] = nlohmann::json::object();
  for (const auto& k : keys()) {
    const Value v = k.get(c);
    auto& slot = j[std::string(k.section)];
    if (auto d = std::get_if<double>(&v)) slot[std::string(k.name)] = *d;
    else if (auto i = std::get_if<std::int64_t>(&v)) slot[std::string(k.name)] = *i;
    else if (auto s = std::get_if<std::string>(&v)) slot[std::string(k.name)] = *s;
  }
  return j;
}

CaseSpec case_from_json(const nlohmann::json& j, const std::string& source) {
  // Through TOML text so that every check and message is the same as for a
  // file. The JSON view carries both slip forms; the scaled one is primary.
  if (!j.is_object()) throw CaseError(fmt::format("{}: a case must be a JSON object", source));
  nlohmann::json copy = j;
  if (copy.contains("flow") && copy["flow"].is_object() &&
      copy["flow"].contains("slip_velocity_scaled") && copy["flow"].contains("slip_velocity"))
    copy["flow"].erase("slip_velocity");
  std::string text;
  for (auto& [sec, body] : copy.items()) {
    if (!body.is_object())
      throw CaseError(fmt::format("{}: '{}' must be an object (a section)", source, sec));
    text += fmt::format("[{}]\n", sec);
    for (auto& [key, v] : body.items()) {
      std::string val;
      if (v.is_number_integer()) val = std::to_string(v.get<std::int64_t>());
      else if (v.is_number()) val = real_text(v.get<double>());
      else if (v.is_string()) val = quote(v.get<std::string>());
      else if (v.is_boolean()) val = v.get<bool>() ? "true" : "false";
      else val = "[]";  // reported as a wrong type by the parser
      text += fmt::format("{} = {}\n", quote(key), val);
    }
  }
  return parse_case(text, source);
}

std::string case_to_toml(const CaseSpec& c) {
  std::string out =
      "# granlift case (fully resolved; every key listed). Units in comments.\n";
  std::string_view section;
  for (const auto& k : keys()) {
    if (k.section != section) {
      section = k.section;
      out += fmt::format("\n[{}]\n", section);
    }
    const Value v = k.get(c);
    std::string text;
    if (auto d = std::get_if<double>(&v)) text = real_text(*d);
    else if (auto i = std::get_if<std::int64_t>(&v)) text = std::to_string(*i);
    else if (auto s = std::get_if<std::string>(&v)) text = quote(*s);
    const bool scaled_form = c.flow.slip_velocity_scaled.has_value();
    if (k.name == "slip_velocity" && k.section == "flow" && scaled_form) {
      // Both forms in one file are an error; keep the resolved value visible.
      out += fmt::format("# slip_velocity = {}  # m/s, resolved from slip_velocity_scaled\n",
                         real_text(c.flow.slip_velocity));
      continue;
    }
    if (std::holds_alternative<std::monostate>(v)) continue;
    std::string line = fmt::format("{} = {}", k.name, text);
    if (line.size() < 34) line.resize(34, ' ');
    out += fmt::format("{}  # {}\n", line, k.comment);
  }
  return out;
}

}  // namespace granlift::io

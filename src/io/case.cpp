// Case files: TOML -> CaseSpec, with one clear message per bad input.
//
// Every key is described once in a table (kKeys) that drives parsing, type
// checks, "did you mean" suggestions, JSON and TOML output, so the layout
// cannot drift between reader and writers.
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

#include "io/case_limits.hpp"
#include "io/suggest.hpp"

namespace granlift::io {
namespace {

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

template <class Enum>
KeyDef choice_key(std::string_view sec, std::string_view name, std::string_view comment,
                  std::vector<std::string_view> choices,
                  std::function<Enum&(CaseSpec&)> ref) {
  // Choices are listed in the order of the enum's values.
  auto names = choices;
  return KeyDef{sec,
                name,
                Kind::Choice,
                comment,
                choices,
                [ref, names](const CaseSpec& c) -> Value {
                  auto& cc = const_cast<CaseSpec&>(c);
                  return std::string(names.at(static_cast<std::size_t>(ref(cc))));
                },
                [ref, names](CaseSpec& c, const Value& v) {
                  const auto& s = std::get<std::string>(v);
                  for (std::size_t i = 0; i < names.size(); ++i)
                    if (names[i] == s) ref(c) = static_cast<Enum>(i);
                }};
}

#define GL_REAL(sec, field, member, comment)                                      \
  KeyDef {                                                                        \
    #sec, #field, Kind::Real, comment, {},                                        \
        [](const CaseSpec& c) -> Value { return c.member.field; },               \
        [](CaseSpec& c, const Value& v) { c.member.field = std::get<double>(v); } \
  }

const std::vector<KeyDef>& keys() {
  // Immutable description of the layout (constant data, not state), built
  // on first use.
  static const std::vector<KeyDef> k = [] {
    std::vector<KeyDef> v;
    v.push_back(GL_REAL(bed, diameter, bed, "m, mean bed particle diameter d"));
    v.push_back(GL_REAL(bed, polydispersity, bed, "+- fraction of d, uniform distribution"));
    v.push_back(GL_REAL(bed, density, bed, "kg/m3, particle density (bed and intruder)"));
    v.push_back(GL_REAL(material, youngs_modulus, material, "Pa, Young's modulus E"));
    v.push_back(GL_REAL(material, poisson_ratio, material, "Poisson's ratio nu"));
    v.push_back(GL_REAL(material, friction, material, "particle friction coefficient mu_p"));
    v.push_back(GL_REAL(material, restitution, material, "coefficient of restitution e"));
    v.push_back(GL_REAL(intruder, size_ratio, intruder, "R = d_i / d"));
    v.push_back(choice_key<IntruderMotion>(
        "intruder", "motion", "vertical degree of freedom of the intruder",
        {"fixed", "free_z", "spring_z"},
        [](CaseSpec& c) -> IntruderMotion& { return c.intruder.motion; }));
    v.push_back(GL_REAL(intruder, spring_stiffness, intruder, "N/m, vertical spring (spring_z)"));
    v.push_back(choice_key<IntruderRotation>(
        "intruder", "rotation", "rotation of the intruder about y", {"none", "free", "imposed"},
        [](CaseSpec& c) -> IntruderRotation& { return c.intruder.rotation; }));
    v.push_back(GL_REAL(intruder, angular_velocity_scaled, intruder,
                        "omega0* = omega0 / gamma0 about +y (rotation = \"imposed\")"));
    v.push_back(GL_REAL(flow, pressure, flow, "Pa, overburden pressure P0"));
    v.push_back(GL_REAL(flow, shear_rate, flow, "1/s, imposed shear rate gamma0"));
    v.push_back(GL_REAL(flow, slip_velocity, flow, "m/s, u_s = -u0"));
    v.push_back(KeyDef{"flow", "slip_velocity_scaled", Kind::OptionalReal,
                       "u*_s = u_s / (gamma0 (d_i + d)); replaces slip_velocity",
                       {},
                       [](const CaseSpec& c) -> Value {
                         if (c.flow.slip_velocity_scaled) return *c.flow.slip_velocity_scaled;
                         return std::monostate{};
                       },
                       [](CaseSpec& c, const Value& v) {
                         if (std::holds_alternative<double>(v))
                           c.flow.slip_velocity_scaled = std::get<double>(v);
                         else
                           c.flow.slip_velocity_scaled.reset();
                       }});
    v.push_back(GL_REAL(domain, length, domain, "l_x / d_i, streamwise (periodic)"));
    v.push_back(GL_REAL(domain, width, domain, "l_y / d_i, spanwise (periodic)"));
    v.push_back(GL_REAL(domain, height, domain, "l_z / d_i, between the walls"));
    v.push_back(GL_REAL(controller, gain, controller, "K~_s, dimensionless stabilising gain"));
    v.push_back(GL_REAL(controller, exclusion_radius, controller,
                        "in d_i, no control within this radius of the intruder"));
    v.push_back(GL_REAL(run, time_step, run, "s"));
    v.push_back(GL_REAL(run, pressure_time, run, "s, phase 1: walls under +-P0"));
    v.push_back(GL_REAL(run, settle_time, run, "s, phase 2: fixed volume, not measured"));
    v.push_back(GL_REAL(run, measure_time, run, "s, phase 3: fixed volume, averaged"));
    v.push_back(GL_REAL(run, sample_interval, run, "s, between samples in phase 3"));
    v.push_back(GL_REAL(run, target_sem, run,
                        "target standard error of F*_L: phase 3 is lengthened until it is reached "
                        "(0 = off)"));
    v.push_back(GL_REAL(run, max_measure_time, run,
                        "s, the longest phase 3 with run.target_sem (0 = 4 x run.measure_time)"));
    v.push_back(KeyDef{"run", "seed", Kind::Integer, "random seed (>= 0)", {},
                       [](const CaseSpec& c) -> Value {
                         return static_cast<std::int64_t>(c.run.seed);
                       },
                       [](CaseSpec& c, const Value& v) {
                         c.run.seed = static_cast<std::uint64_t>(std::get<std::int64_t>(v));
                       }});
    v.push_back(KeyDef{"run", "threads", Kind::Integer, "OpenMP threads, 0 = all cores", {},
                       [](const CaseSpec& c) -> Value {
                         return static_cast<std::int64_t>(c.run.threads);
                       },
                       [](CaseSpec& c, const Value& v) {
                         c.run.threads = static_cast<int>(std::get<std::int64_t>(v));
                       }});
    v.push_back(GL_REAL(output, checkpoint_interval, output, "simulated s, 0 = off"));
    v.push_back(GL_REAL(output, snapshot_interval, output, "simulated s, 0 = off"));
    v.push_back(KeyDef{"output", "surface_bins", Kind::Integer,
                       "about this many equal-area bins on the intruder surface (stress maps)", {},
                       [](const CaseSpec& c) -> Value {
                         return static_cast<std::int64_t>(c.output.surface_bins);
                       },
                       [](CaseSpec& c, const Value& v) {
                         // Clamped so that a huge value fails validation, not wraps.
                         c.output.surface_bins = static_cast<int>(std::clamp<std::int64_t>(
                             std::get<std::int64_t>(v), -1, 1 << 30));
                       }});
    v.push_back(GL_REAL(output, field_bin, output, "in d, xz bin size of the flow field"));
    v.push_back(GL_REAL(output, dump_interval, output,
                        "simulated s between LAMMPS dump files (dumps/), 0 = off"));
    v.push_back(choice_key<VtkCompression>(
        "output", "vtk_compression", "binary arrays of the ParaView files", {"zlib", "none"},
        [](CaseSpec& c) -> VtkCompression& { return c.output.vtk_compression; }));
    return v;
  }();
  return k;
}
#undef GL_REAL

const KeyDef* find_key(std::string_view section, std::string_view name) {
  for (const auto& k : keys())
    if (k.section == section && k.name == name) return &k;
  return nullptr;
}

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
struct KeyError {
  std::string key;
  std::string message;  // "flow.pressure = -5: must be > 0 (Pa)"
};

[[noreturn]] void bad(const std::string& key, const std::string& value,
                      const std::string& allowed) {
  throw KeyError{key, fmt::format("{} = {}: {}", key, value, allowed)};
}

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

// Out-of-range and consistency checks; throws KeyError naming one key.
void check(const CaseSpec& c) {
  // As the user would write it (-5, 1e-05); derived limits to 4 digits.
  auto num = [](double v) { return fmt::format("{}", v); };
  auto lim = [](double v) { return fmt::format("{:.4g}", v); };
  auto finite = [&](const char* key, double v, const char* unit) {
    if (!std::isfinite(v)) bad(key, num(v), fmt::format("must be a finite number ({})", unit));
  };
  for (const auto& k : keys()) {
    const Value v = k.get(c);
    if (auto d = std::get_if<double>(&v)) finite(k.full().c_str(), *d, k.comment.data());
  }
  auto positive = [&](const char* key, double v, const char* unit) {
    if (!(v > 0)) bad(key, num(v), fmt::format("must be > 0 ({})", unit));
  };
  auto nonneg = [&](const char* key, double v, const char* unit) {
    if (!(v >= 0)) bad(key, num(v), fmt::format("must be >= 0 ({})", unit));
  };
  positive("bed.diameter", c.bed.diameter, "m");
  if (!(c.bed.polydispersity >= 0 && c.bed.polydispersity < 0.5))
    bad("bed.polydispersity", num(c.bed.polydispersity),
        "must be in [0, 0.5) (fraction of d; 0.1 = +-10%)");
  positive("bed.density", c.bed.density, "kg/m3");
  positive("material.youngs_modulus", c.material.youngs_modulus, "Pa");
  if (!(c.material.poisson_ratio >= 0 && c.material.poisson_ratio < 0.5))
    bad("material.poisson_ratio", num(c.material.poisson_ratio),
        "must be in [0, 0.5) (0.5 is incompressible; use 0.49)");
  nonneg("material.friction", c.material.friction, "mu_p");
  if (!(c.material.restitution > 0 && c.material.restitution <= 1))
    bad("material.restitution", num(c.material.restitution), "must be in (0, 1]");
  // Below R = 0.5 the "intruder" fits the pores of the bed and the paper's
  // lift scaling has no meaning; R = 0.5 still lets sub-bed sizes be tried.
  if (!(c.intruder.size_ratio >= 0.5))
    bad("intruder.size_ratio", num(c.intruder.size_ratio), "must be >= 0.5 (R = d_i / d)");
  positive("intruder.spring_stiffness", c.intruder.spring_stiffness, "N/m");
  if (c.intruder.angular_velocity_scaled != 0 &&
      c.intruder.rotation != IntruderRotation::Imposed)
    bad("intruder.angular_velocity_scaled", num(c.intruder.angular_velocity_scaled),
        "is only used with intruder.rotation = \"imposed\"; set rotation = \"imposed\" or "
        "leave angular_velocity_scaled at 0");
  positive("flow.pressure", c.flow.pressure, "Pa");
  // gamma0 = 0 gives I = 0, so the controller gain K_s and u*_s are undefined.
  positive("flow.shear_rate", c.flow.shear_rate, "1/s; 0 makes I = 0 and K_s undefined");
  const double d = c.bed.diameter, di = c.intruder_diameter();
  if (c.flow.slip_velocity_scaled) {
    const double expect = *c.flow.slip_velocity_scaled * c.flow.shear_rate * (di + d);
    if (std::abs(c.flow.slip_velocity - expect) > 1e-9 * std::max(1.0, std::abs(expect)))
      bad("flow.slip_velocity", num(c.flow.slip_velocity),
          fmt::format("must equal slip_velocity_scaled * shear_rate * (d_i + d) = {} m/s",
                      lim(expect)));
  }
  nonneg("controller.gain", c.controller.gain, "K~_s; 0 = no controller");
  nonneg("controller.exclusion_radius", c.controller.exclusion_radius, "intruder diameters");

  // Domain: the periodic box must hold the intruder and a contacting shell
  // of the largest bed particles on each side; with the controller on, the
  // exclusion sphere must fit in one periodic cell (else it overlaps its own
  // image and the controller acts on almost nothing near the intruder row).
  // The walls must leave room for the exclusion sphere plus two of the
  // largest bed particles on each side (so the flow between wall and
  // intruder is not just the wall roughness).
  const double dmax = d * (1 + c.bed.polydispersity);
  const double excl = c.controller.gain > 0 ? 2 * c.controller.exclusion_radius : 0.0;
  const double min_lw = std::max(1 + 2 * dmax / di, excl);
  for (auto [key, v] : {std::pair{"domain.length", c.domain.length},
                        std::pair{"domain.width", c.domain.width}})
    if (!(v >= min_lw))
      bad(key, num(v),
          c.controller.gain > 0
              ? fmt::format("must be >= {} intruder diameters (the larger of 1 + 2 d_max/d_i = {} "
                            "and 2 * controller.exclusion_radius = {})",
                            lim(min_lw), lim(1 + 2 * dmax / di), lim(excl))
              : fmt::format("must be >= {} intruder diameters (1 + 2 d_max/d_i: the intruder and "
                            "a shell of the largest bed particles; controller off)",
                            lim(min_lw)));
  const double min_h = std::max(1.0, excl) + 4 * dmax / di;
  if (!(c.domain.height >= min_h))
    bad("domain.height", num(c.domain.height),
        fmt::format("must be >= {} intruder diameters (max(1, 2 * controller.exclusion_radius "
                    "if the controller is on) + 4 d_max/d_i)",
                    lim(min_h)));

  positive("run.time_step", c.run.time_step, "s");
  nonneg("run.pressure_time", c.run.pressure_time, "s");
  nonneg("run.settle_time", c.run.settle_time, "s");
  positive("run.measure_time", c.run.measure_time, "s");
  positive("run.sample_interval", c.run.sample_interval, "s");
  if (c.run.sample_interval > c.run.measure_time)
    bad("run.sample_interval", num(c.run.sample_interval),
        fmt::format("must be <= run.measure_time = {} s", num(c.run.measure_time)));
  if (c.run.sample_interval < c.run.time_step)
    bad("run.sample_interval", num(c.run.sample_interval),
        fmt::format("must be >= run.time_step = {} s (one sample per step at most)",
                    num(c.run.time_step)));
  nonneg("run.target_sem", c.run.target_sem, "standard error of F*_L; 0 = off");
  nonneg("run.max_measure_time", c.run.max_measure_time, "s; 0 = 4 x run.measure_time");
  if (c.run.max_measure_time > 0 && c.run.max_measure_time < c.run.measure_time)
    bad("run.max_measure_time", num(c.run.max_measure_time),
        fmt::format("must be >= run.measure_time = {} s (or 0 = 4 x run.measure_time)",
                    num(c.run.measure_time)));
  if (c.run.threads < 0) bad("run.threads", std::to_string(c.run.threads), "must be >= 0 (0 = all cores)");
  // seed is unsigned in CaseSpec; TOML integers are signed, so > 2^63 cannot
  // be written back.
  if (c.run.seed > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
    bad("run.seed", std::to_string(c.run.seed), "must be in [0, 2^63)");
  nonneg("output.checkpoint_interval", c.output.checkpoint_interval, "simulated s; 0 = off");
  nonneg("output.snapshot_interval", c.output.snapshot_interval, "simulated s; 0 = off");
  nonneg("output.dump_interval", c.output.dump_interval, "simulated s; 0 = off");
  // At least 2 polar bands x 4 azimuthal sectors; the upper bound keeps the
  // map's memory and the CSV small (a bin must still see many contacts).
  if (c.output.surface_bins < 8 || c.output.surface_bins > 100000)
    bad("output.surface_bins", std::to_string(c.output.surface_bins), "must be in [8, 100000]");
  if (!(c.output.field_bin >= 0.05 && c.output.field_bin <= 10))
    bad("output.field_bin", num(c.output.field_bin), "must be in [0.05, 10] bed diameters d");

  // Hertz contacts need a fraction of the Rayleigh time of the smallest particle.
  const double r_min = 0.5 * d * (1 - c.bed.polydispersity);
  const double t_r = contact::rayleigh_time(r_min, c.bed.density, c.material.youngs_modulus,
                                            c.material.poisson_ratio);
  if (c.run.time_step > 0.2 * t_r)
    bad("run.time_step", num(c.run.time_step),
        fmt::format("must be <= 0.2 t_R = {} s (Rayleigh time t_R = {} s of the smallest bed "
                    "particle, r_min = {} m, E = {} Pa)",
                    lim(0.2 * t_r), lim(t_r), lim(r_min), num(c.material.youngs_modulus)));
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
    check(c);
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
    check(c);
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

// Reading a study file: TOML -> groups of axes, with one clear message per
// bad input (the place, the key or value, and what is allowed).
#include "study/study_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "io/suggest.hpp"
#include "study/study.hpp"

namespace granlift::study {
namespace {

namespace fs = std::filesystem;

std::string did_you_mean(std::string_view s, const std::vector<std::string_view>& allowed) {
  std::string list;
  for (auto a : allowed) list += fmt::format("{}'{}'", list.empty() ? "" : ", ", a);
  if (const auto best = io::closest_match(s, allowed); !best.empty())
    return fmt::format("; did you mean '{}'? (allowed: {})", best, list);
  return fmt::format(" (allowed: {})", list);
}

std::string where(const std::string& source, const toml::node& n) {
  const auto line = n.source().begin.line;
  return line > 0 ? fmt::format("{}:{}", source, line) : source;
}

void check_keys(const toml::table& t, const std::vector<std::string_view>& allowed,
                const std::string& source, const std::string& context) {
  for (auto&& [k, v] : t) {
    if (std::find(allowed.begin(), allowed.end(), k.str()) == allowed.end())
      throw StudyError(fmt::format("{}: unknown key '{}' in {}{}", where(source, v), k.str(),
                                   context, did_you_mean(k.str(), allowed)));
  }
}

// A scalar TOML value as the text of a --set value (round-trips exactly).
std::string value_text(const toml::node& n, const std::string& source, const std::string& what) {
  if (auto v = n.as_integer()) return std::to_string(v->get());
  if (auto v = n.as_floating_point()) {
    std::string s = fmt::format("{}", v->get());
    return s;
  }
  if (auto v = n.as_boolean()) return v->get() ? "true" : "false";
  if (auto v = n.as_string()) {
    std::string out = "\"";
    for (char c : v->get()) {
      if (c == '"' || c == '\\') out += '\\';
      out += c;
    }
    return out + "\"";
  }
  throw StudyError(fmt::format("{}: {} must be a number, string or boolean", where(source, n), what));
}

double number_of(const toml::node& n, const std::string& source, const std::string& what) {
  if (auto v = n.as_integer()) return static_cast<double>(v->get());
  if (auto v = n.as_floating_point()) return v->get();
  throw StudyError(fmt::format("{}: {} must be a number", where(source, n), what));
}

// Rounds a computed range value to 12 significant digits so that
// 0.1 + 2 * 0.1 is written (and named) 0.3, not 0.30000000000000004.
std::string range_text(double v) {
  const double r = std::stod(fmt::format("{:.12g}", v));
  return fmt::format("{}", r == 0 ? 0.0 : r);
}

// Inline overrides of a [base] table: `flow.pressure = 1000` (a dotted key,
// i.e. a sub-table) or `"flow.pressure" = 1000`; `case` names a case file.
BaseOverrides read_base(const toml::table& t, const std::string& source, const fs::path& dir,
                        const std::string& context) {
  BaseOverrides b;
  for (auto&& [k, v] : t) {
    const std::string key{k.str()};
    if (key == "case") {
      auto s = v.as_string();
      if (!s)
        throw StudyError(fmt::format("{}: {}.case must be a string (a case file path)",
                                     where(source, v), context));
      fs::path p = s->get();
      b.case_file = p.is_absolute() ? p : dir / p;
    } else if (auto sub = v.as_table()) {
      for (auto&& [k2, v2] : *sub) {
        const std::string full = fmt::format("{}.{}", key, k2.str());
        b.overrides.push_back(fmt::format("{}={}", full,
                                          value_text(v2, source, context + "." + full)));
      }
    } else if (key.find('.') != std::string::npos) {
      b.overrides.push_back(fmt::format("{}={}", key, value_text(v, source, context + "." + key)));
    } else {
      throw StudyError(fmt::format(
          "{}: {}.{} is neither 'case' nor section.key (write e.g. flow.pressure = 1000)",
          where(source, v), context, key));
    }
  }
  // As in a case file, one base gives one form of the slip velocity.
  auto has = [&](const char* k) {
    return std::any_of(b.overrides.begin(), b.overrides.end(),
                       [&](const std::string& o) { return o.rfind(std::string(k) + "=", 0) == 0; });
  };
  if (has("flow.slip_velocity") && has("flow.slip_velocity_scaled"))
    throw StudyError(fmt::format("{}: {} gives both flow.slip_velocity and "
                                 "flow.slip_velocity_scaled; give one",
                                 where(source, t), context));
  return b;
}

Axis read_axis(const toml::table& t, const std::string& source, const std::string& context) {
  check_keys(t, {"key", "keys", "values", "from", "to", "step", "count", "cross"}, source, context);
  const toml::node& at = t;
  Axis a;
  if (t.contains("key") == t.contains("keys"))
    throw StudyError(fmt::format("{}: {} needs exactly one of 'key' (one key) or 'keys' (zipped "
                                 "keys)", where(source, at), context));
  if (auto k = t.get("key")) {
    auto s = k->as_string();
    if (!s) throw StudyError(fmt::format("{}: {}.key must be a string like \"flow.pressure\"",
                                         where(source, *k), context));
    a.keys.push_back(s->get());
  } else {
    auto arr = t.get("keys")->as_array();
    if (!arr || arr->empty())
      throw StudyError(fmt::format("{}: {}.keys must be a non-empty array of \"section.key\" "
                                   "strings", where(source, *t.get("keys")), context));
    for (auto& e : *arr) {
      auto s = e.as_string();
      if (!s) throw StudyError(fmt::format("{}: {}.keys must hold strings", where(source, e), context));
      a.keys.push_back(s->get());
    }
  }
  for (const auto& k : a.keys)
    if (k.find('.') == std::string::npos)
      throw StudyError(fmt::format("{}: {} key '{}' must be section.key (e.g. flow.pressure)",
                                   where(source, at), context, k));
  if (auto c = t.get("cross")) {
    auto b = c->as_boolean();
    if (!b) throw StudyError(fmt::format("{}: {}.cross must be true or false", where(source, *c), context));
    a.cross = b->get();
  }
  const bool has_values = t.contains("values");
  const bool has_range = t.contains("from") || t.contains("to") || t.contains("step") || t.contains("count");
  if (has_values == has_range)
    throw StudyError(fmt::format("{}: {} ({}) needs either 'values = [...]' or a range "
                                 "('from', 'to' and 'step' or 'count')",
                                 where(source, at), context, a.keys.front()));
  if (has_values) {
    auto arr = t.get("values")->as_array();
    if (!arr || arr->empty())
      throw StudyError(fmt::format("{}: {}.values must be a non-empty array",
                                   where(source, *t.get("values")), context));
    for (auto& e : *arr) {
      if (a.keys.size() == 1) {
        a.values.push_back({value_text(e, source, context + ".values")});
        continue;
      }
      auto tuple = e.as_array();
      if (!tuple || tuple->size() != a.keys.size())
        throw StudyError(fmt::format("{}: {}.values: each entry must be an array of {} values "
                                     "(one per key of 'keys')",
                                     where(source, e), context, a.keys.size()));
      std::vector<std::string> point;
      for (auto& x : *tuple) point.push_back(value_text(x, source, context + ".values"));
      a.values.push_back(point);
    }
    return a;
  }
  if (a.keys.size() != 1)
    throw StudyError(fmt::format("{}: {}: a range needs a single 'key'; zipped 'keys' need "
                                 "'values'", where(source, at), context));
  if (!t.contains("from") || !t.contains("to"))
    throw StudyError(fmt::format("{}: {} ({}): a range needs 'from' and 'to'", where(source, at),
                                 context, a.keys.front()));
  if (t.contains("step") == t.contains("count"))
    throw StudyError(fmt::format("{}: {} ({}): a range needs exactly one of 'step' or 'count'",
                                 where(source, at), context, a.keys.front()));
  const double from = number_of(*t.get("from"), source, context + ".from");
  const double to = number_of(*t.get("to"), source, context + ".to");
  constexpr std::size_t kMaxValues = 100000;
  if (auto s = t.get("step")) {
    const double step = number_of(*s, source, context + ".step");
    if (!(step != 0) || !std::isfinite(step) || (to - from) / step < 0)
      throw StudyError(fmt::format("{}: {}.step = {}: must be non-zero and lead from {} to {}",
                                   where(source, *s), context, step, from, to));
    // Inclusive of `to` when it lies on the grid (up to round-off).
    const double n = std::floor((to - from) / step + 1e-9);
    if (n + 1 > kMaxValues)
      throw StudyError(fmt::format("{}: {}: {} values from {} to {} step {}; at most {} allowed",
                                   where(source, *s), context, n + 1, from, to, step, kMaxValues));
    for (std::int64_t i = 0; i <= static_cast<std::int64_t>(n); ++i)
      a.values.push_back({range_text(from + static_cast<double>(i) * step)});
  } else {
    const auto* cn = t.get("count");
    auto ci = cn->as_integer();
    if (!ci || ci->get() < 1 || static_cast<std::size_t>(ci->get()) > kMaxValues)
      throw StudyError(fmt::format("{}: {}.count must be an integer in [1, {}]",
                                   where(source, *cn), context, kMaxValues));
    const auto count = ci->get();
    for (std::int64_t i = 0; i < count; ++i)
      a.values.push_back({range_text(
          count == 1 ? from : from + (to - from) * static_cast<double>(i) / static_cast<double>(count - 1))});
  }
  return a;
}

std::string read_mode(const toml::table& t, const std::string& source, const std::string& context,
                      const std::string& dflt) {
  auto n = t.get("mode");
  if (!n) return dflt;
  auto s = n->as_string();
  const std::string v = s ? s->get() : "";
  if (v != "grid" && v != "one_at_a_time")
    throw StudyError(fmt::format("{}: {}.mode = {}: must be \"grid\" or \"one_at_a_time\"",
                                 where(source, *n), context,
                                 s ? fmt::format("\"{}\"", v) : std::string("(not a string)")));
  return v;
}

std::vector<Axis> read_axes(const toml::node* n, const std::string& source,
                            const std::string& context) {
  std::vector<Axis> out;
  if (!n) return out;
  auto arr = n->as_array();
  if (!arr || !arr->is_array_of_tables())
    throw StudyError(fmt::format("{}: {} must be written as [[axis]] tables", where(source, *n), context));
  int i = 0;
  for (auto& e : *arr)
    out.push_back(read_axis(*e.as_table(), source, fmt::format("{}[{}]", context, i++)));
  return out;
}

}  // namespace

StudyFile read_study_file(const std::string& text, const std::string& source,
                          const fs::path& base_dir) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw StudyError(fmt::format("{}:{}:{}: TOML syntax error: {}", source, e.source().begin.line,
                                 e.source().begin.column, e.description()));
  }
  check_keys(root, {"title", "mode", "base", "axis", "group"}, source, "the study file");
  StudyFile file;
  if (auto t = root.get("title")) {
    auto s = t->as_string();
    if (!s) throw StudyError(fmt::format("{}: title must be a string", where(source, *t)));
    file.title = s->get();
  }
  const std::string mode = read_mode(root, source, "study", "grid");
  BaseOverrides base;
  if (auto b = root.get("base")) {
    if (!b->is_table()) throw StudyError(fmt::format("{}: [base] must be a table", where(source, *b)));
    base = read_base(*b->as_table(), source, base_dir, "base");
  }
  std::vector<Group> groups;
  if (auto gn = root.get("group")) {
    if (root.contains("axis"))
      throw StudyError(fmt::format("{}: top-level [[axis]] cannot be combined with [[group]]; "
                                   "move the axes into the groups ([[group.axis]])",
                                   where(source, *root.get("axis"))));
    auto arr = gn->as_array();
    if (!arr || !arr->is_array_of_tables())
      throw StudyError(fmt::format("{}: groups must be written as [[group]] tables", where(source, *gn)));
    std::set<std::string> seen;
    int i = 0;
    for (auto& e : *arr) {
      const auto& t = *e.as_table();
      const std::string ctx = fmt::format("group[{}]", i++);
      check_keys(t, {"name", "mode", "base", "axis", "include_base"}, source, ctx);
      Group g;
      auto nm = t.get("name");
      if (!nm || !nm->as_string() || nm->as_string()->get().empty())
        throw StudyError(fmt::format("{}: {} needs name = \"...\" (used in results.csv)",
                                     where(source, e), ctx));
      g.name = nm->as_string()->get();
      if (!seen.insert(g.name).second)
        throw StudyError(fmt::format("{}: group name '{}' is used twice", where(source, *nm), g.name));
      const std::string gctx = fmt::format("group '{}'", g.name);
      g.mode = read_mode(t, source, gctx, mode);
      if (auto ib = t.get("include_base")) {
        if (!ib->as_boolean())
          throw StudyError(fmt::format("{}: {}.include_base must be true or false", where(source, *ib), gctx));
        g.include_base = ib->as_boolean()->get();
      }
      g.base = base;
      if (auto b = t.get("base")) {
        if (!b->is_table())
          throw StudyError(fmt::format("{}: {}.base must be a table", where(source, *b), gctx));
        BaseOverrides gb = read_base(*b->as_table(), source, base_dir, gctx + ".base");
        if (gb.case_file) g.base.case_file = gb.case_file;
        g.base.overrides.insert(g.base.overrides.end(), gb.overrides.begin(), gb.overrides.end());
      }
      g.axes = read_axes(t.get("axis"), source, gctx + ".axis");
      groups.push_back(std::move(g));
    }
  } else {
    Group g;
    g.name = "main";
    g.mode = mode;
    g.base = base;
    g.axes = read_axes(root.get("axis"), source, "axis");
    groups.push_back(std::move(g));
  }
  file.groups = std::move(groups);
  return file;
}

}  // namespace granlift::study

// Study files -> lists of resolved cases.
#include "study/study.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <optional>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <toml++/toml.h>

namespace granlift::study {
namespace {

namespace fs = std::filesystem;

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string did_you_mean(std::string_view s, const std::vector<std::string_view>& allowed) {
  std::string best, list;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (auto a : allowed) {
    list += fmt::format("{}'{}'", list.empty() ? "" : ", ", a);
    if (auto d = edit_distance(s, a); d < best_d) best_d = d, best = a;
  }
  if (best_d <= std::max<std::size_t>(2, s.size() / 3))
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
struct Base {
  std::optional<fs::path> case_file;
  std::vector<std::string> overrides;
};

Base read_base(const toml::table& t, const std::string& source, const fs::path& dir,
               const std::string& context) {
  Base b;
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

// One axis: one or more keys (zipped) and their list of values.
struct Axis {
  std::vector<std::string> keys;
  std::vector<std::vector<std::string>> values;  // [point][key]
  bool cross = false;
};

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

struct Group {
  std::string name;
  std::string mode;
  Base base;
  std::vector<Axis> axes;
  bool include_base = true;
};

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

// Points of a group: lists of (key, value) assignments.
using Point = std::vector<std::pair<std::string, std::string>>;

std::vector<Point> product(const std::vector<const Axis*>& axes) {
  std::vector<Point> pts{Point{}};
  for (const Axis* a : axes) {
    std::vector<Point> next;
    for (const auto& p : pts)
      for (const auto& vals : a->values) {
        Point q = p;
        for (std::size_t k = 0; k < a->keys.size(); ++k) q.emplace_back(a->keys[k], vals[k]);
        next.push_back(std::move(q));
      }
    pts = std::move(next);
  }
  return pts;
}

std::vector<Point> expand(const Group& g) {
  std::vector<const Axis*> all, cross, single;
  for (const auto& a : g.axes) {
    all.push_back(&a);
    (a.cross ? cross : single).push_back(&a);
  }
  if (g.mode == "grid") return product(all);
  // one_at_a_time: every single-axis value alone (around the base), each
  // crossed with the product of the `cross = true` axes.
  std::vector<Point> out;
  for (const auto& c : product(cross)) {
    if (g.include_base) out.push_back(c);
    for (const Axis* a : single)
      for (const auto& vals : a->values) {
        Point q = c;
        for (std::size_t k = 0; k < a->keys.size(); ++k) q.emplace_back(a->keys[k], vals[k]);
        out.push_back(std::move(q));
      }
  }
  return out;
}

std::uint64_t fnv1a(std::string_view s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

}  // namespace

std::string case_hash(const io::CaseSpec& c) {
  // run.threads does not change the simulation; it is set per machine.
  auto j = io::case_to_json(c);
  j["run"].erase("threads");
  const std::uint64_t h = fnv1a(j.dump());
  return fmt::format("{:08x}", static_cast<std::uint32_t>(h ^ (h >> 32)));
}

std::string case_name(const io::CaseSpec& c) {
  const auto j = io::case_to_json(c);
  const auto d = io::case_to_json(io::CaseSpec{});
  static constexpr std::string_view kPhysics[] = {"bed", "material", "intruder",
                                                  "flow", "domain", "controller"};
  std::string slug;
  for (const auto& full : io::case_keys()) {
    const auto dot = full.find('.');
    const std::string sec = full.substr(0, dot), key = full.substr(dot + 1);
    if (std::find(std::begin(kPhysics), std::end(kPhysics), sec) == std::end(kPhysics)) continue;
    if (key == "slip_velocity" && c.flow.slip_velocity_scaled) continue;  // named by u*_s
    const auto& v = j[sec];
    if (!v.contains(key)) continue;
    if (d[sec].contains(key) && d[sec][key] == v[key]) continue;
    std::string text = v[key].is_string() ? v[key].get<std::string>()
                                          : fmt::format("{}", v[key].get<double>());
    std::string part = fmt::format("{}={}", key, text);
    for (auto& ch : part)
      if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '-' || ch == '+' ||
            ch == '=' || ch == '_'))
        ch = '_';
    slug += (slug.empty() ? "" : "__") + part;
  }
  if (slug.empty()) slug = "base";
  if (slug.size() > 160) slug.resize(160);  // file names stay well under 255
  return slug + "__" + case_hash(c);
}

Study parse_study(const std::string& text, const std::string& source, const fs::path& base_dir) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw StudyError(fmt::format("{}:{}:{}: TOML syntax error: {}", source, e.source().begin.line,
                                 e.source().begin.column, e.description()));
  }
  check_keys(root, {"title", "mode", "base", "axis", "group"}, source, "the study file");
  Study study;
  study.source = source;
  if (auto t = root.get("title")) {
    auto s = t->as_string();
    if (!s) throw StudyError(fmt::format("{}: title must be a string", where(source, *t)));
    study.title = s->get();
  }
  const std::string mode = read_mode(root, source, "study", "grid");
  Base base;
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
        Base gb = read_base(*b->as_table(), source, base_dir, gctx + ".base");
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

  // Case file texts, read once each.
  std::map<fs::path, std::string> texts;
  auto case_text = [&](const fs::path& p, const std::string& ctx) -> const std::string& {
    auto it = texts.find(p);
    if (it != texts.end()) return it->second;
    std::ifstream in(p, std::ios::binary);
    if (!in || fs::is_directory(p))
      throw StudyError(fmt::format("{}: {}: cannot read case file '{}'", source, ctx, p.string()));
    std::stringstream ss;
    ss << in.rdbuf();
    return texts[p] = ss.str();
  };

  std::map<std::string, std::size_t> by_name;
  for (const auto& g : groups) {
    for (const auto& pt : expand(g)) {
      StudyCase sc;
      sc.case_file = g.base.case_file.value_or(fs::path{});
      sc.overrides = g.base.overrides;
      for (const auto& [k, v] : pt) {
        sc.overrides.push_back(fmt::format("{}={}", k, v));
        sc.varied.push_back(fmt::format("{}={}", k, v));
      }
      const std::string label =
          sc.varied.empty() ? std::string("the base case") : fmt::format("case {}", fmt::join(sc.varied, " "));
      try {
        sc.spec = sc.case_file.empty()
                      ? io::parse_case("", "(paper defaults)", sc.overrides)
                      : io::parse_case(case_text(sc.case_file, fmt::format("group '{}'", g.name)),
                                       sc.case_file.string(), sc.overrides);
      } catch (const io::CaseError& e) {
        throw StudyError(fmt::format("{}: group '{}', {}: {}", source, g.name, label, e.what()));
      }
      sc.name = case_name(sc.spec);
      if (auto it = by_name.find(sc.name); it != by_name.end()) {
        auto& existing = study.cases[it->second].groups;
        if (std::find(existing.begin(), existing.end(), g.name) == existing.end())
          existing.push_back(g.name);
        continue;
      }
      sc.groups = {g.name};
      by_name[sc.name] = study.cases.size();
      study.cases.push_back(std::move(sc));
    }
  }
  return study;
}

Study load_study(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec) || fs::is_directory(path, ec))
    throw StudyError(fmt::format("cannot read study file '{}': {}", path.string(),
                                 fs::exists(path, ec) ? "it is a directory" : "no such file"));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw StudyError(fmt::format("cannot read study file '{}'", path.string()));
  std::stringstream ss;
  ss << in.rdbuf();
  Study s = parse_study(ss.str(), path.string(), path.parent_path());
  s.source = path;
  return s;
}

CostEstimate estimate_cost(const io::CaseSpec& c, double rate) {
  CostEstimate e;
  const double d = c.bed.diameter, di = c.intruder_diameter(), p = c.bed.polydispersity;
  const double lx = c.domain.length * di, ly = c.domain.width * di, lz = c.domain.height * di;
  // <d^3> of d uniform in d(1 +- p) is d^3 (1 + p^2).
  const double mean_d3 = d * d * d * (1 + p * p);
  const double v_int = std::numbers::pi * di * di * di / 6;
  e.bed_particles = kPackingFraction * (lx * ly * lz - v_int) / (std::numbers::pi * mean_d3 / 6);
  // Each rough wall: about one particle per d^2 of wall area.
  e.wall_particles = 2 * lx * ly / (d * d);
  e.particles = e.bed_particles + e.wall_particles + 1;
  e.steps = (c.run.pressure_time + c.run.settle_time + c.run.measure_time) / c.run.time_step;
  e.particle_steps = e.particles * e.steps;
  e.seconds = rate > 0 ? e.particle_steps / rate : 0;
  return e;
}

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const auto t = static_cast<std::int64_t>(std::llround(s));
  const auto h = t / 3600, m = (t % 3600) / 60, sec = t % 60;
  if (h > 0) return fmt::format("{}h {:02}m {:02}s", h, m, sec);
  if (m > 0) return fmt::format("{}m {:02}s", m, sec);
  return fmt::format("{}s", sec);
}

}  // namespace granlift::study

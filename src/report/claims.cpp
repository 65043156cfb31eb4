// Claims file -> claims, with messages that name the place, key and value.
#include "report/claims.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <toml++/toml.h>

#include "report/expression.hpp"

namespace granlift::report {

const char* to_string(Kind k) {
  switch (k) {
    case Kind::Band: return "band";
    case Kind::Paired: return "paired";
    case Kind::Monotonic: return "monotonic";
    case Kind::Spread: return "spread";
    case Kind::NotMeasurableYet: return "not_measurable_yet";
  }
  return "?";
}
const char* to_string(Source s) {
  switch (s) {
    case Source::Results: return "results";
    case Source::Fits: return "fits";
    case Source::Fluid: return "fluid";
  }
  return "?";
}
const char* to_string(Over o) {
  switch (o) {
    case Over::Each: return "each";
    case Over::Mean: return "mean";
    case Over::Max: return "max";
    case Over::Min: return "min";
  }
  return "?";
}
const char* to_string(Combine c) {
  switch (c) {
    case Combine::Difference: return "difference";
    case Combine::Ratio: return "ratio";
    case Combine::Sum: return "sum";
    case Combine::ShiftRatio: return "shift_ratio";
  }
  return "?";
}

namespace {

const std::vector<std::string> kClaimKeys = {
    "id",      "figure",  "paper_figure", "statement", "kind",      "source",  "group",
    "where",   "quantity", "over",        "paper",     "tolerance", "band",    "above",
    "below",   "paper_text", "justification", "sigma", "against",   "match",   "mirror",
    "combine", "along",   "direction",    "missing",   "also"};
const std::vector<std::string> kAgainstKeys = {"group", "where", "quantity", "source"};
const std::vector<std::string> kFilterOps = {"<=", ">=", "!=", "=", "<", ">"};

class Reader {
 public:
  Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const toml::node& n, const std::string& what) const {
    const auto line = n.source().begin.line;
    throw ClaimsError(line > 0 ? fmt::format("{}:{}: {}{}", source_, line, ctx_, what)
                               : fmt::format("{}: {}{}", source_, ctx_, what));
  }
  void set_context(const std::string& c) { ctx_ = c; }

  static std::string list(const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += fmt::format("{}'{}'", s.empty() ? "" : ", ", x);
    return s;
  }

  void check_keys(const toml::table& t, const std::vector<std::string>& allowed,
                  const std::string& where) const {
    for (auto&& [k, v] : t)
      if (std::find(allowed.begin(), allowed.end(), std::string(k.str())) == allowed.end())
        fail(v, fmt::format("unknown key '{}'{} (allowed: {})", k.str(), where, list(allowed)));
  }

  std::string string(const toml::table& t, const char* key, bool required) const {
    const toml::node* n = t.get(key);
    if (!n) {
      if (required) fail(t, fmt::format("'{}' is required (a string)", key));
      return {};
    }
    auto s = n->as_string();
    if (!s) fail(*n, fmt::format("{} must be a string", key));
    return s->get();
  }

  std::optional<double> number(const toml::table& t, const char* key) const {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    double v = 0;
    if (auto i = n->as_integer()) v = static_cast<double>(i->get());
    else if (auto f = n->as_floating_point()) v = f->get();
    else fail(*n, fmt::format("{} must be a number", key));
    if (!std::isfinite(v)) fail(*n, fmt::format("{} = {}: must be finite", key, v));
    return v;
  }

  std::string choice(const toml::table& t, const char* key, const std::vector<std::string>& allowed,
                     const std::string& fallback) const {
    const std::string s = string(t, key, false);
    if (s.empty() && !t.contains(key)) return fallback;
    if (std::find(allowed.begin(), allowed.end(), s) == allowed.end())
      fail(*t.get(key), fmt::format("{} = '{}': allowed: {}", key, s, list(allowed)));
    return s;
  }

  std::vector<std::string> strings(const toml::table& t, const char* key, bool allow_single) const {
    const toml::node* n = t.get(key);
    std::vector<std::string> out;
    if (!n) return out;
    if (auto s = n->as_string(); s && allow_single) return {s->get()};
    auto a = n->as_array();
    if (!a)
      fail(*n, fmt::format("{} must be {}an array of strings", key,
                           allow_single ? "a string or " : ""));
    for (auto& e : *a) {
      auto s = e.as_string();
      if (!s) fail(e, fmt::format("{} must hold strings", key));
      out.push_back(s->get());
    }
    return out;
  }

  Filter filter(const std::string& text, const toml::node& at) const {
    Filter f;
    f.text = text;
    auto trim = [](std::string s) {
      const auto b = s.find_first_not_of(" \t");
      if (b == std::string::npos) return std::string();
      const auto e = s.find_last_not_of(" \t");
      return s.substr(b, e - b + 1);
    };
    auto unquote = [&](std::string s) {
      s = trim(s);
      if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = s.substr(1, s.size() - 2);
      return s;
    };
    const std::string usage =
        "write KEY OP VALUE with OP one of = != < <= > >=, or KEY in [v1, v2, ...] "
        "(e.g. \"flow.slip_velocity_scaled <= 1\")";
    if (auto p = text.find(" in "); p != std::string::npos) {
      f.key = trim(text.substr(0, p));
      f.op = "in";
      std::string rest = trim(text.substr(p + 4));
      if (rest.size() < 2 || rest.front() != '[' || rest.back() != ']')
        fail(at, fmt::format("where '{}': the list after 'in' must be [v1, v2, ...]; {}", text, usage));
      std::stringstream ss(rest.substr(1, rest.size() - 2));
      std::string item;
      while (std::getline(ss, item, ',')) {
        item = unquote(item);
        if (item.empty()) fail(at, fmt::format("where '{}': empty value in the list", text));
        f.values.push_back(item);
      }
      if (f.values.empty()) fail(at, fmt::format("where '{}': the list is empty", text));
    } else {
      std::size_t best = std::string::npos;
      std::string op;
      for (const auto& o : kFilterOps) {
        const auto p2 = text.find(o);
        if (p2 != std::string::npos && (best == std::string::npos || p2 < best ||
                                        (p2 == best && o.size() > op.size()))) {
          best = p2;
          op = o;
        }
      }
      if (best == std::string::npos) fail(at, fmt::format("where '{}': no operator; {}", text, usage));
      f.key = trim(text.substr(0, best));
      f.op = op;
      const std::string v = unquote(text.substr(best + op.size()));
      if (v.empty()) fail(at, fmt::format("where '{}': no value after '{}'; {}", text, op, usage));
      f.values.push_back(v);
    }
    if (f.key.empty() || f.key.find_first_of(" \t<>=!") != std::string::npos)
      fail(at, fmt::format("where '{}': '{}' is not a key; {}", text, f.key, usage));
    return f;
  }

  Selection selection(const toml::table& t) const {
    Selection s;
    s.groups = strings(t, "group", true);
    if (const toml::node* w = t.get("where")) {
      auto a = w->as_array();
      if (!a) fail(*w, "where must be an array of strings like \"flow.pressure = 1000\"");
      for (auto& e : *a) {
        auto str = e.as_string();
        if (!str) fail(e, "where must hold strings like \"flow.pressure = 1000\"");
        s.where.push_back(filter(str->get(), e));
      }
    }
    s.quantity = string(t, "quantity", false);
    if (!s.quantity.empty()) {
      try {
        Expression e(s.quantity);
      } catch (const ExpressionError& e) {
        fail(*t.get("quantity"), e.what());
      }
    }
    return s;
  }

 private:
  std::string source_;
  std::string ctx_;
};

Claim read_claim(const toml::table& t, const Reader& base_reader, double default_sigma) {
  Reader r = base_reader;
  Claim c;
  c.line = static_cast<int>(t.source().begin.line);
  c.id = r.string(t, "id", true);
  if (c.id.empty() || !std::all_of(c.id.begin(), c.id.end(), [](char ch) {
        return std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_';
      }))
    r.fail(*t.get("id"), fmt::format("id = '{}': use letters, digits, '-' and '_' only", c.id));
  r.set_context(fmt::format("claim '{}': ", c.id));
  r.check_keys(t, kClaimKeys, " in a [[claim]]");
  c.figure = r.string(t, "figure", true);
  c.paper_figure = r.string(t, "paper_figure", false);
  c.statement = r.string(t, "statement", true);
  const std::string kind = r.choice(
      t, "kind", {"band", "paired", "monotonic", "spread", "not_measurable_yet"}, "band");
  c.kind = kind == "paired"               ? Kind::Paired
           : kind == "monotonic"          ? Kind::Monotonic
           : kind == "spread"             ? Kind::Spread
           : kind == "not_measurable_yet" ? Kind::NotMeasurableYet
                                          : Kind::Band;
  c.paper_text = r.string(t, "paper_text", false);
  c.paper = r.number(t, "paper");
  if (c.kind == Kind::NotMeasurableYet) {
    c.missing = r.string(t, "missing", true);
    if (c.missing.empty()) r.fail(t, "missing must say what granlift would have to write");
    c.justification = r.string(t, "justification", false);
    return c;
  }
  if (t.contains("missing"))
    r.fail(*t.get("missing"), fmt::format("'missing' belongs to kind = \"not_measurable_yet\" (this "
                                          "claim has kind = \"{}\")", kind));
  const std::string source = r.choice(t, "source", {"results", "fits", "fluid"}, "results");
  c.source = source == "fits" ? Source::Fits : source == "fluid" ? Source::Fluid : Source::Results;
  c.cases = r.selection(t);
  if (c.source == Source::Fluid && !c.cases.groups.empty())
    r.fail(*t.get("group"), "group has no meaning for source = \"fluid\" (fluid.csv rows are not "
                            "study cases); select rows with 'where'");
  if (c.cases.quantity.empty()) r.fail(t, "'quantity' is required (a column or an expression)");
  c.justification = r.string(t, "justification", true);
  if (c.justification.empty()) r.fail(t, "justification must say why the tolerance is what it is");
  c.sigma = r.number(t, "sigma").value_or(default_sigma);
  if (c.sigma < 0) r.fail(*t.get("sigma"), fmt::format("sigma = {}: must be >= 0", c.sigma));
  const std::string over = r.choice(t, "over", {"each", "mean", "max", "min"}, "each");
  c.over = over == "mean" ? Over::Mean : over == "max" ? Over::Max : over == "min" ? Over::Min : Over::Each;

  // The band: band = [lo, hi], or paper +- tolerance, or above / below.
  const auto tol = r.number(t, "tolerance");
  const auto above = r.number(t, "above"), below = r.number(t, "below");
  const bool has_band = t.contains("band");
  const int forms = (has_band ? 1 : 0) + (tol ? 1 : 0) + ((above || below) ? 1 : 0);
  if (forms != 1)
    r.fail(t, "give exactly one of: band = [lo, hi]; paper = x with tolerance = t; above = lo "
              "and/or below = hi");
  if (has_band) {
    auto a = t.get("band")->as_array();
    if (!a || a->size() != 2) r.fail(*t.get("band"), "band must be [lo, hi]");
    double v[2];
    for (int i = 0; i < 2; ++i) {
      const toml::node& e = *a->get(static_cast<std::size_t>(i));
      if (auto x = e.as_integer()) v[i] = static_cast<double>(x->get());
      else if (auto f = e.as_floating_point()) v[i] = f->get();
      else r.fail(e, "band must hold two numbers");
    }
    if (!(v[0] <= v[1])) r.fail(*t.get("band"), fmt::format("band = [{}, {}]: needs lo <= hi", v[0], v[1]));
    c.lo = v[0];
    c.hi = v[1];
  } else if (tol) {
    if (!c.paper) r.fail(*t.get("tolerance"), "tolerance needs paper = the paper's value");
    if (*tol < 0) r.fail(*t.get("tolerance"), fmt::format("tolerance = {}: must be >= 0", *tol));
    c.lo = *c.paper - *tol;
    c.hi = *c.paper + *tol;
  } else {
    if (above) c.lo = *above;
    if (below) c.hi = *below;
    if (above && below && *above > *below)
      r.fail(t, fmt::format("above = {} is more than below = {}", *above, *below));
  }

  auto forbid = [&](const char* key, const char* for_kind) {
    if (t.contains(key))
      r.fail(*t.get(key), fmt::format("'{}' belongs to kind = \"{}\" (this claim has kind = \"{}\")",
                                      key, for_kind, kind));
  };
  if (c.kind != Kind::Paired) {
    forbid("against", "paired");
    forbid("mirror", "paired");
    forbid("combine", "paired");
    forbid("also", "paired");
  }
  if (c.kind != Kind::Monotonic) {
    forbid("along", "monotonic");
    forbid("direction", "monotonic");
  }
  if (c.kind != Kind::Paired && c.kind != Kind::Spread) forbid("match", "paired or spread");
  c.match = r.strings(t, "match", false);
  if (c.kind == Kind::Paired) {
    const toml::node* a = t.get("against");
    if (!a || !a->as_table())
      r.fail(t, "kind = \"paired\" needs against = { group = ..., where = [...], quantity = ... }");
    r.check_keys(*a->as_table(), kAgainstKeys, " in 'against'");
    c.against = r.selection(*a->as_table());
    if (c.against.quantity.empty()) c.against.quantity = c.cases.quantity;
    const std::string as = r.choice(*a->as_table(), "source", {"results", "fits", "fluid"}, source);
    c.against_source = as == "fits" ? Source::Fits : as == "fluid" ? Source::Fluid : Source::Results;
    if (c.against_source == Source::Fluid && !c.against.groups.empty())
      r.fail(*a->as_table()->get("group"), "group has no meaning for source = \"fluid\" in 'against'");
    if (const toml::node* m = t.get("mirror")) {
      auto b = m->as_boolean();
      if (!b) r.fail(*m, "mirror must be true or false");
      c.mirror = b->get();
      if (c.mirror && c.match.empty()) r.fail(*m, "mirror = true needs a key in 'match'");
    }
    const std::string comb =
        r.choice(t, "combine", {"difference", "ratio", "sum", "shift_ratio"}, "difference");
    c.combine = comb == "ratio"         ? Combine::Ratio
                : comb == "sum"         ? Combine::Sum
                : comb == "shift_ratio" ? Combine::ShiftRatio
                                        : Combine::Difference;
    if (const toml::node* al = t.get("also")) {
      if (c.combine != Combine::ShiftRatio)
        r.fail(*al, "'also' (a third set) belongs to combine = \"shift_ratio\"");
      if (!al->as_table()) r.fail(*al, "also must be { group = ..., where = [...], quantity = ... }");
      r.check_keys(*al->as_table(), {"group", "where", "quantity"}, " in 'also'");
      c.also = r.selection(*al->as_table());
      if (c.also->quantity.empty()) c.also->quantity = c.against.quantity;
    } else if (c.combine == Combine::ShiftRatio) {
      r.fail(t, "combine = \"shift_ratio\" needs also = { group = ..., where = [...] }: the set c "
                "of (a - b) / (b - c)");
    }
  }
  if (c.kind == Kind::Monotonic) {
    c.along = r.string(t, "along", true);
    c.increasing = r.choice(t, "direction", {"increasing", "decreasing"}, "increasing") == "increasing";
  }
  return c;
}

}  // namespace

ClaimsFile parse_claims(const std::string& text, const std::string& source) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw ClaimsError(fmt::format("{}:{}: TOML syntax: {}", source, e.source().begin.line,
                                  e.description()));
  }
  Reader r(source);
  r.check_keys(root, {"title", "sigma", "claim"}, " at the top level");
  const double sigma = r.number(root, "sigma").value_or(2.0);
  if (sigma < 0) r.fail(*root.get("sigma"), fmt::format("sigma = {}: must be >= 0", sigma));
  ClaimsFile f;
  f.source = source;
  const toml::node* claims = root.get("claim");
  if (!claims) throw ClaimsError(fmt::format("{}: no [[claim]] tables", source));
  auto arr = claims->as_array();
  if (!arr) r.fail(*claims, "'claim' must be an array of tables: write [[claim]]");
  std::set<std::string> ids;
  for (auto& e : *arr) {
    auto t = e.as_table();
    if (!t) r.fail(e, "'claim' must be an array of tables: write [[claim]]");
    Claim c = read_claim(*t, r, sigma);
    if (!ids.insert(c.id).second)
      r.fail(*t, fmt::format("id = '{}' is used by an earlier claim; ids must be unique", c.id));
    f.claims.push_back(std::move(c));
  }
  return f;
}

ClaimsFile load_claims(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ClaimsError(fmt::format("{}: cannot read the claims file", path));
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_claims(ss.str(), path);
}

}  // namespace granlift::report

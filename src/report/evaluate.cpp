// Claims against a study directory's tables.
#include "report/evaluate.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "io/case.hpp"
#include "study/cost.hpp"
#include "study/gather.hpp"
#include "study/study.hpp"
#include "study/study_file.hpp"
#include "report/view.hpp"
#include "theory/fluid_lift.hpp"

namespace granlift::report {

namespace fs = std::filesystem;

const char* to_string(Verdict v) {
  switch (v) {
    case Verdict::Pass: return "pass";
    case Verdict::Fail: return "fail";
    case Verdict::NotRun: return "not run";
    case Verdict::NotMeasurableYet: return "not measurable yet";
  }
  return "?";
}

bool consistent(const Measured& v, double lo, double hi, double sigma) {
  if (!std::isfinite(v.value)) return false;
  const double s = sigma * (std::isfinite(v.se) ? v.se : 0.0);
  return v.value + s >= lo && v.value - s <= hi;
}

StudyData load_study_data(const fs::path& dir, const fs::path& study_file) {
  StudyData d;
  d.dir = dir;
  d.results = read_table((dir / "results.csv").string());
  d.fits = read_table((dir / "fits.csv").string());
  d.fluid = read_table((dir / "fluid" / "fluid.csv").string());
  if (!study_file.empty()) {
    d.study = study::load_study(study_file);
    d.study_note = fmt::format("study {} (--study)", study_file.string());
    return d;
  }
  std::ifstream in(dir / "study.json");
  if (!in) {
    d.study_note = fmt::format("no {}: the cases a claim needs are those results.csv lists",
                               (dir / "study.json").string());
    return d;
  }
  std::string source;
  try {
    source = nlohmann::json::parse(in).at("source").get<std::string>();
  } catch (const std::exception& e) {
    d.study_note = fmt::format("{} unreadable ({}): the cases a claim needs are those results.csv lists",
                               (dir / "study.json").string(), e.what());
    return d;
  }
  std::error_code ec;
  if (source.empty() || !fs::exists(source, ec)) {
    d.study_note = fmt::format("the study file '{}' named by {} is not there: the cases a claim "
                               "needs are those results.csv lists (give --study FILE)",
                               source, (dir / "study.json").string());
    return d;
  }
  d.study = study::load_study(source);
  d.study_note = fmt::format("study {} (from {})", source, (dir / "study.json").string());
  return d;
}

namespace {

using namespace view;

// The flattened resolved case, "section.key" -> text, for filters.
std::map<std::string, std::string> case_cells(const io::CaseSpec& spec) {
  std::vector<std::pair<std::string, nlohmann::json>> flat;
  study::flatten(io::case_to_json(spec), "", flat);
  std::map<std::string, std::string> out;
  for (auto& [k, v] : flat)
    out[k] = v.is_string() ? v.get<std::string>() : v.is_null() ? std::string() : v.dump();
  return out;
}

bool spec_matches(const study::StudyCase& sc, const Selection& s) {
  if (!s.groups.empty() &&
      std::none_of(sc.groups.begin(), sc.groups.end(), [&](const std::string& g) {
        return std::find(s.groups.begin(), s.groups.end(), g) != s.groups.end();
      }))
    return false;
  const auto cells = case_cells(sc.spec);
  for (const auto& f : s.where) {
    auto it = cells.find(f.key);
    if (it == cells.end()) continue;  // not a case key (e.g. a fits column): no say here
    if (!holds(f, it->second)) return false;
  }
  return true;
}

// The cases behind a selection and which of them are not done.
void needed_cases(const Selection& s, Source src, const StudyData& d, ClaimResult& res,
                  std::set<std::string>& seen) {
  if (src == Source::Fluid) return;
  std::map<std::string, std::string> status;
  if (d.results) {
    const int n = d.results->index("name"), st = d.results->index("status");
    if (n >= 0)
      for (const auto& row : d.results->rows)
        status[row[static_cast<std::size_t>(n)]] = st >= 0 ? row[static_cast<std::size_t>(st)] : "done";
  }
  if (d.study) {
    for (const auto& sc : d.study->cases) {
      if (!spec_matches(sc, s) || !seen.insert(sc.name).second) continue;
      ++res.needed;
      const auto it = status.find(sc.name);
      const std::string st = it == status.end() ? "absent" : it->second;
      if (st == "done") continue;
      const double ps = study::estimate_cost(sc.spec).particle_steps;
      res.missing.push_back({sc.name, st, ps, fmt::format("{}", fmt::join(sc.varied, " "))});
      res.missing_particle_steps += ps;
    }
    return;
  }
  if (!d.results) return;
  View v(*d.results, Source::Results, nullptr);
  Selection cases_only = s;
  // Without the study, the case keys of results.csv decide; a filter on a
  // non-case column (fits) is left out.
  cases_only.where.erase(std::remove_if(cases_only.where.begin(), cases_only.where.end(),
                                        [&](const Filter& f) { return v.key_column(f.key) < 0; }),
                         cases_only.where.end());
  for (std::size_t r = 0; r < v.size(); ++r) {
    if (!v.matches(r, cases_only)) continue;
    const std::string name = v.label(r);
    if (!seen.insert(name).second) continue;
    ++res.needed;
    if (v.done(r)) continue;
    double ps = 0;
    try {
      ps = study::estimate_cost(io::load_case((d.dir / "cases" / name / "case.toml").string()))
               .particle_steps;
    } catch (const std::exception&) {
    }
    res.missing.push_back({name, v.status(r), ps, ""});
    res.missing_particle_steps += ps;
  }
}

const Table* table_for(Source s, const StudyData& d) {
  switch (s) {
    case Source::Results: return d.results ? &*d.results : nullptr;
    case Source::Fits: return d.fits ? &*d.fits : nullptr;
    case Source::Fluid: return d.fluid ? &*d.fluid : nullptr;
  }
  return nullptr;
}

std::string table_name(Source s) {
  switch (s) {
    case Source::Results: return "results.csv";
    case Source::Fits: return "fits.csv";
    case Source::Fluid: return "fluid/fluid.csv";
  }
  return "?";
}

std::string how_to_make(Source s) {
  switch (s) {
    case Source::Results: return "run the study: granlift sweep STUDY.toml --out DIR";
    case Source::Fits: return "DIR/fits.csv (the per-data-set lift fits) is written from results.csv";
    case Source::Fluid:
      return "run the fluid analogue: granlift fluid examples/paper-base.toml --slip LIST --out DIR/fluid";
  }
  return "";
}

// Rows of a selection with their quantity; problems go to res.reasons.
std::vector<std::pair<std::size_t, Measured>> rows_of(const View& v, const Selection& s,
                                                      const Expression& e, ClaimResult& res) {
  std::vector<std::pair<std::size_t, Measured>> out;
  for (std::size_t r = 0; r < v.size(); ++r) {
    if (!v.done(r) || !v.matches(r, s)) continue;
    try {
      out.emplace_back(r, v.quantity(r, e));
    } catch (const std::exception& ex) {
      res.reasons.push_back(ex.what());
    }
  }
  return out;
}

// Distance of v outside [lo, hi] less the sigma allowance (> 0: inconsistent).
double excess(const Measured& m, double lo, double hi, double sigma) {
  const double d = m.value < lo ? lo - m.value : m.value > hi ? m.value - hi
                                                               : -std::min(m.value - lo, hi - m.value);
  return d - sigma * m.se;
}

void reduce(const Claim& c, ClaimResult& res) {
  for (auto& it : res.items) it.consistent = consistent(it.m, c.lo, c.hi, c.sigma);
  if (res.items.empty()) return;
  switch (c.over) {
    case Over::Each: {
      auto worst = std::max_element(res.items.begin(), res.items.end(), [&](const Item& a, const Item& b) {
        return excess(a.m, c.lo, c.hi, c.sigma) < excess(b.m, c.lo, c.hi, c.sigma);
      });
      res.value = worst->m;
      res.value_label = fmt::format("least favourable of {}: {}", res.items.size(), worst->label);
      return;
    }
    case Over::Mean: {
      double s = 0, v = 0;
      for (const auto& it : res.items) s += it.m.value, v += it.m.se * it.m.se;
      const double n = static_cast<double>(res.items.size());
      res.value = Measured{s / n, std::sqrt(v) / n};
      res.value_label = fmt::format("mean of {}", res.items.size());
      return;
    }
    case Over::Max:
    case Over::Min: {
      auto cmp = [](const Item& a, const Item& b) { return a.m.value < b.m.value; };
      auto it = c.over == Over::Max ? std::max_element(res.items.begin(), res.items.end(), cmp)
                                    : std::min_element(res.items.begin(), res.items.end(), cmp);
      res.value = it->m;
      res.value_label = fmt::format("{} of {}: {}", to_string(c.over), res.items.size(), it->label);
      return;
    }
  }
}

Measured combine(Combine how, const Measured& a, const Measured& b) {
  switch (how) {
    case Combine::Difference: return {a.value - b.value, std::hypot(a.se, b.se)};
    case Combine::Sum: return {a.value + b.value, std::hypot(a.se, b.se)};
    case Combine::Ratio: {
      const double q = a.value / b.value;
      return {q, std::hypot(a.se / b.value, q * b.se / b.value)};
    }
    case Combine::ShiftRatio: break;  // three sets: shift_ratio below
  }
  return {};
}

// (a - b) / (b - c), the SE propagated to first order (a, b, c independent).
Measured shift_ratio(const Measured& a, const Measured& b, const Measured& c) {
  const double s = a.value - b.value, t = b.value - c.value, q = s / t;
  const double da = 1.0 / t, db = -(a.value - c.value) / (t * t), dc = s / (t * t);
  return {q, std::sqrt(std::pow(da * a.se, 2) + std::pow(db * b.se, 2) + std::pow(dc * c.se, 2))};
}

std::string keys_text(const View& v, std::size_t r, const std::vector<std::string>& keys) {
  std::vector<std::string> parts;
  for (const auto& k : keys) parts.push_back(k + "=" + v.key(r, k));
  return fmt::format("{}", fmt::join(parts, " "));
}

std::string no_columns(Source s, const std::vector<std::string>& columns) {
  return fmt::format("{} has no column {} (granlift does not write it yet, or the table predates it)",
                     table_name(s), fmt::format("'{}'", fmt::join(columns, "', '")));
}

void evaluate_one(const Claim& c, const StudyData& d, ClaimResult& res) {
  std::set<std::string> seen;
  needed_cases(c.cases, c.source, d, res, seen);
  if (c.kind == Kind::Paired) needed_cases(c.against, c.against_source, d, res, seen);
  if (c.also) needed_cases(*c.also, c.against_source, d, res, seen);
  const Table* t = table_for(c.source, d);
  if (!t) {
    res.reasons.push_back(fmt::format("no {} in {} ({})", table_name(c.source), d.dir.string(),
                                      how_to_make(c.source)));
    return;
  }
  const View v(*t, c.source, d.results ? &*d.results : nullptr);
  const Expression e(c.cases.quantity);
  if (const auto absent = v.absent(e); !absent.empty()) {
    res.reasons.push_back(no_columns(c.source, absent));
    return;
  }
  // The rows of `against`: the same table, or (against.source) another.
  std::optional<Expression> eb;
  std::optional<View> va;
  if (c.kind == Kind::Paired) {
    eb.emplace(c.against.quantity);
    const Table* ta = table_for(c.against_source, d);
    if (!ta) {
      res.reasons.push_back(fmt::format("no {} in {} ({})", table_name(c.against_source),
                                        d.dir.string(), how_to_make(c.against_source)));
      return;
    }
    va.emplace(*ta, c.against_source, d.results ? &*d.results : nullptr);
    if (const auto absent = va->absent(*eb); !absent.empty()) {
      res.reasons.push_back(no_columns(c.against_source, absent));
      return;
    }
  }
  const auto rows = rows_of(v, c.cases, e, res);
  switch (c.kind) {
    case Kind::Band:
      for (const auto& [r, m] : rows) res.items.push_back({v.label(r), m, true});
      break;
    case Kind::Paired: {
      const auto other = rows_of(*va, c.against, *eb, res);
      std::optional<Expression> ec;
      std::vector<std::pair<std::size_t, Measured>> third;
      if (c.also) {
        ec.emplace(c.also->quantity);
        if (const auto absent = va->absent(*ec); !absent.empty()) {
          res.reasons.push_back(no_columns(c.against_source, absent));
          break;
        }
        third = rows_of(*va, *c.also, *ec, res);
      }
      // The one row of `set` with row r's match keys, or null (with a reason).
      auto partner = [&](std::size_t r, const std::vector<std::pair<std::size_t, Measured>>& set,
                         const char* name) -> const std::pair<std::size_t, Measured>* {
        std::vector<const std::pair<std::size_t, Measured>*> hits;
        for (const auto& o : set) {
          bool same = true;
          for (std::size_t k = 0; k < c.match.size() && same; ++k) {
            std::string a = v.key(r, c.match[k]);
            if (k == 0 && c.mirror)
              if (const auto x = to_number(a)) a = fmt::format("{}", -*x);
            same = same_value(a, va->key(o.first, c.match[k]));
          }
          if (same) hits.push_back(&o);
        }
        if (hits.size() == 1) return hits[0];
        res.reasons.push_back(fmt::format("{}: {} rows of '{}' match {}", v.label(r), hits.size(), name,
                                          c.match.empty() ? std::string("(no match keys)")
                                                          : keys_text(v, r, c.match)));
        return nullptr;
      };
      for (const auto& [r, m] : rows) {
        const auto* b = partner(r, other, "against");
        if (!b) continue;
        if (!c.also) {
          res.items.push_back({fmt::format("{} vs {}", v.label(r), va->label(b->first)),
                               combine(c.combine, m, b->second), true});
          continue;
        }
        const auto* cc = partner(r, third, "also");
        if (!cc) continue;
        res.items.push_back({fmt::format("({} - {}) / ({} - {})", v.label(r), va->label(b->first),
                                         va->label(b->first), va->label(cc->first)),
                             shift_ratio(m, b->second, cc->second), true});
      }
      break;
    }
    case Kind::Monotonic: {
      std::vector<std::pair<double, std::pair<std::size_t, Measured>>> sorted;
      for (const auto& rm : rows) {
        const auto x = to_number(v.key(rm.first, c.along));
        if (!x) {
          res.reasons.push_back(fmt::format("{}: no number for '{}'", v.label(rm.first), c.along));
          continue;
        }
        sorted.push_back({*x, rm});
      }
      std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      for (std::size_t k = 1; k < sorted.size(); ++k) {
        if (sorted[k].first == sorted[k - 1].first) {
          res.reasons.push_back(fmt::format("two rows with {} = {}: narrow 'where' to one row per value",
                                            c.along, fmt_num(sorted[k].first)));
          res.items.clear();
          break;
        }
        const Measured step = combine(Combine::Difference, sorted[k].second.second, sorted[k - 1].second.second);
        const double sign = c.increasing ? 1.0 : -1.0;
        res.items.push_back({fmt::format("{} {} -> {}", c.along, fmt_num(sorted[k - 1].first),
                                         fmt_num(sorted[k].first)),
                             {sign * step.value, step.se}, true});
      }
      break;
    }
    case Kind::Spread: {
      std::map<std::string, std::vector<std::pair<std::size_t, Measured>>> buckets;
      for (const auto& rm : rows) buckets[keys_text(v, rm.first, c.match)].push_back(rm);
      for (const auto& [key, members] : buckets) {
        if (members.size() < 2) continue;
        auto cmp = [](const auto& a, const auto& b) { return a.second.value < b.second.value; };
        const auto hi = *std::max_element(members.begin(), members.end(), cmp);
        const auto lo = *std::min_element(members.begin(), members.end(), cmp);
        res.items.push_back({fmt::format("{}{}max {} - min {} ({} rows)", key, key.empty() ? "" : ": ",
                                         v.label(hi.first), v.label(lo.first), members.size()),
                             combine(Combine::Difference, hi.second, lo.second), true});
      }
      break;
    }
    case Kind::NotMeasurableYet: break;
  }
  if (res.items.empty() && res.reasons.empty())
    res.reasons.push_back(fmt::format("no finished rows of {} match this claim's selection",
                                      table_name(c.source)));
  reduce(c, res);
}

}  // namespace

std::vector<ClaimResult> evaluate(const ClaimsFile& claims, const StudyData& data) {
  std::vector<ClaimResult> out;
  for (const auto& c : claims.claims) {
    ClaimResult r;
    r.claim = &c;
    if (c.kind == Kind::NotMeasurableYet) {
      r.verdict = Verdict::NotMeasurableYet;
      r.reasons.push_back(c.missing);
      out.push_back(std::move(r));
      continue;
    }
    try {
      evaluate_one(c, data, r);
    } catch (const std::exception& e) {
      r.reasons.push_back(e.what());
      r.items.clear();
      r.value.reset();
    }
    if (!r.value || !r.missing.empty()) {
      r.verdict = Verdict::NotRun;
      r.partial = r.value.has_value();
      if (!r.missing.empty())
        r.reasons.insert(r.reasons.begin(),
                         fmt::format("{} of {} needed cases are not done", r.missing.size(), r.needed));
    } else if (c.over == Over::Each) {
      r.verdict = std::all_of(r.items.begin(), r.items.end(), [](const Item& i) { return i.consistent; })
                      ? Verdict::Pass
                      : Verdict::Fail;
    } else {
      r.verdict = consistent(*r.value, c.lo, c.hi, c.sigma) ? Verdict::Pass : Verdict::Fail;
    }
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace granlift::report

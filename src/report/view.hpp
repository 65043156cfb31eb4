#pragma once
// A report table (results.csv, fits.csv, fluid.csv) seen through a claim's
// source: row selection by case keys and filters, row labels, and the
// value and standard error of a quantity on a row (docs/report.md,
// "Inputs"). Used by report/evaluate.cpp only.
#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "report/claims.hpp"
#include "report/evaluate.hpp"
#include "report/expression.hpp"
#include "report/table.hpp"
#include "theory/fluid_lift.hpp"

namespace granlift::report::view {

// The keys that make a data set (fits.csv's row key) as case keys.
inline const std::vector<std::pair<std::string, std::string>> kDataSetKeys = {
    {"flow.shear_rate", "shear_rate"},         {"flow.pressure", "pressure"},
    {"intruder.size_ratio", "size_ratio"},     {"intruder.motion", "motion"},
    {"intruder.rotation", "rotation"},         {"intruder.angular_velocity_scaled", "angular_velocity_scaled"}};

inline std::string unquote(std::string s) {
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = s.substr(1, s.size() - 2);
  return s;
}

inline bool same_value(const std::string& a, const std::string& b) {
  const auto x = to_number(a), y = to_number(b);
  if (x && y) return *x == *y || std::abs(*x - *y) <= 1e-9 * std::max(std::abs(*x), std::abs(*y));
  return unquote(a) == unquote(b);
}

// Does `cell` satisfy the filter? An empty cell satisfies nothing.
inline bool holds(const Filter& f, const std::string& cell) {
  if (cell.empty()) return false;
  if (f.op == "in")
    return std::any_of(f.values.begin(), f.values.end(),
                       [&](const std::string& v) { return same_value(cell, v); });
  const std::string& v = f.values.front();
  if (f.op == "=") return same_value(cell, v);
  if (f.op == "!=") return !same_value(cell, v);
  const auto x = to_number(cell), y = to_number(v);
  if (!x || !y) return false;
  if (f.op == "<") return *x < *y && !same_value(cell, v);
  if (f.op == "<=") return *x <= *y || same_value(cell, v);
  if (f.op == ">") return *x > *y && !same_value(cell, v);
  return *x >= *y || same_value(cell, v);  // >=
}

inline std::string fmt_num(double v) { return fmt::format("{:.4g}", v); }

// One table seen through a claim's source: rows, key lookup, quantities.
class View {
 public:
  View(const Table& t, Source s, const Table* results) : t_(t), s_(s), results_(results) {
    if (s_ == Source::Fluid) read_fluid_analogue();
  }

  std::size_t size() const { return t_.rows.size(); }

  // The cell for a filter/match key, or "" when the row has none.
  std::string key(std::size_t r, const std::string& k) const {
    const int i = key_column(k);
    std::string cell = i >= 0 ? t_.rows[r][static_cast<std::size_t>(i)] : std::string();
    if (cell.empty() && s_ == Source::Results && k == "flow.slip_velocity_scaled") {
      const int j = t_.index("scaled.slip");  // a case given in m/s
      if (j >= 0) cell = t_.rows[r][static_cast<std::size_t>(j)];
    }
    return cell;
  }
  int key_column(const std::string& k) const {
    if (t_.has(k)) return t_.index(k);
    if (s_ == Source::Results) return t_.index("case." + k);
    // fluid.csv rows by the case keys of the flow they solve
    if (s_ == Source::Fluid && k == "flow.slip_velocity") return t_.index("slip_velocity");
    if (s_ == Source::Fluid && k == "flow.slip_velocity_scaled") return t_.index("slip_scaled");
    if (s_ == Source::Fits)
      for (const auto& [ck, fk] : kDataSetKeys)
        if (ck == k) return t_.index(fk);
    return -1;
  }

  std::string label(std::size_t r) const {
    if (s_ == Source::Results && t_.has("name")) return key(r, "name");
    std::vector<std::string> parts;
    if (s_ == Source::Fits) {
      for (const auto& [ck, fk] : kDataSetKeys) {
        const int i = t_.index(fk);
        if (i >= 0 && !t_.rows[r][static_cast<std::size_t>(i)].empty())
          parts.push_back(fk + "=" + t_.rows[r][static_cast<std::size_t>(i)]);
      }
    } else {
      for (const char* c : {"slip_scaled", "slip_velocity"}) {
        const int i = t_.index(c);
        if (i >= 0) {
          parts.push_back(std::string(c) + "=" + t_.rows[r][static_cast<std::size_t>(i)]);
          break;
        }
      }
    }
    return parts.empty() ? fmt::format("row {}", r + 1) : fmt::format("{}", fmt::join(parts, " "));
  }

  bool done(std::size_t r) const {
    if (s_ != Source::Results) return true;
    const int i = t_.index("status");
    return i < 0 || t_.rows[r][static_cast<std::size_t>(i)] == "done";
  }
  std::string status(std::size_t r) const {
    const int i = t_.index("status");
    return i < 0 ? std::string("done") : t_.rows[r][static_cast<std::size_t>(i)];
  }

  bool in_groups(std::size_t r, const std::vector<std::string>& groups) const {
    if (groups.empty()) return true;
    if (s_ == Source::Results) return row_in_groups(t_, r, groups);
    // A data set is in a group when some case of the group belongs to it.
    if (!results_) return false;
    for (std::size_t q = 0; q < results_->rows.size(); ++q) {
      if (!row_in_groups(*results_, q, groups)) continue;
      bool same = true;
      for (const auto& [ck, fk] : kDataSetKeys) {
        const int i = t_.index(fk), j = results_->index("case." + ck);
        if (i < 0 || j < 0) continue;
        if (!same_value(t_.rows[r][static_cast<std::size_t>(i)],
                        results_->rows[q][static_cast<std::size_t>(j)]))
          same = false;
      }
      if (same) return true;
    }
    return false;
  }

  bool matches(std::size_t r, const Selection& s) const {
    if (!in_groups(r, s.groups)) return false;
    for (const auto& f : s.where)
      if (!holds(f, key(r, f.key))) return false;
    return true;
  }

  // Columns an expression reads that this table cannot give.
  std::vector<std::string> absent(const Expression& e) const {
    std::vector<std::string> out;
    for (const auto& c : e.columns())
      if (!virtual_column(c) && !t_.has(c)) out.push_back(c);
    return out;
  }

  // The quantity on row r; throws std::runtime_error naming an empty cell.
  Measured quantity(std::size_t r, const Expression& e) const {
    return e.evaluate([&](const std::string& c) -> Measured {
      if (virtual_column(c)) return theory_value(r, c);
      const auto v = to_number(t_.rows[r][static_cast<std::size_t>(t_.index(c))]);
      if (!v)
        throw std::runtime_error(fmt::format("{}: {} has no number in column '{}'", t_.source,
                                             label(r), c));
      Measured m{*v, 0.0};
      const std::string se_col = c.size() > 5 && c.compare(c.size() - 5, 5, ".mean") == 0
                                     ? c.substr(0, c.size() - 5) + ".sem"
                                     : c + "_sem";
      if (const int j = t_.index(se_col); j >= 0)
        if (const auto s = to_number(t_.rows[r][static_cast<std::size_t>(j)])) m.se = *s;
      return m;
    });
  }

 private:
  static bool row_in_groups(const Table& t, std::size_t r, const std::vector<std::string>& groups) {
    const int i = t.index("groups");
    if (i < 0) return false;
    std::stringstream ss(t.rows[r][static_cast<std::size_t>(i)]);
    std::string g;
    while (std::getline(ss, g, ';'))
      if (std::find(groups.begin(), groups.end(), g) != groups.end()) return true;
    return false;
  }

  // theory.lift_saffman and theory.lift_shi_rzehak (N): the fluid-theory
  // lift (paper eqs. C.1, C.2) for the row's flow, from the theory module.
  static bool virtual_column(const std::string& c) {
    return c == "theory.lift_saffman" || c == "theory.lift_shi_rzehak";
  }
  double number(std::size_t r, const std::string& col) const {
    const int i = t_.index(col);
    const auto v = i >= 0 ? to_number(t_.rows[r][static_cast<std::size_t>(i)]) : std::nullopt;
    if (!v)
      throw std::runtime_error(fmt::format("{}: {} has no number in column '{}' (needed for the "
                                           "fluid-theory lift)", t_.source, label(r), col));
    return *v;
  }
  Measured theory_value(std::size_t r, const std::string& c) const {
    theory::FluidAnalogue f;
    double slip = 0;
    if (s_ == Source::Results) {
      const double d = number(r, "case.bed.diameter");
      f = theory::granular_fluid_analogue(d, d * number(r, "case.intruder.size_ratio"),
                                          number(r, "case.bed.density"), number(r, "case.flow.pressure"),
                                          number(r, "case.flow.shear_rate"));
      slip = number(r, "case.flow.slip_velocity");
    } else if (s_ == Source::Fluid && fluid_) {
      f = *fluid_;
      slip = number(r, "slip_velocity");
    } else {
      throw std::runtime_error(fmt::format(
          "{}: {} is known only for results.csv rows and for a fluid.csv with the columns "
          "rho_f, eta, a, gamma0 and P0 (granlift fluid writes them)", t_.source, c));
    }
    const double v = c == "theory.lift_saffman" ? theory::saffman_lift(f, slip)
                                                : theory::shi_rzehak_lift(f, slip);
    return {v, 0.0};
  }
  // fluid.csv's parameter columns (the same on every row): rho_f (kg/m3),
  // eta (Pa s), a (m), gamma0 (1/s), P0 (Pa).
  void read_fluid_analogue() {
    if (t_.rows.empty()) return;
    auto at = [&](const char* c) -> std::optional<double> {
      const int i = t_.index(c);
      return i < 0 ? std::nullopt : to_number(t_.rows.front()[static_cast<std::size_t>(i)]);
    };
    const auto rho_f = at("rho_f"), eta = at("eta"), a = at("a"), gamma0 = at("gamma0");
    if (!rho_f || !eta || !a || !gamma0) return;
    theory::FluidAnalogue f;
    f.density = *rho_f;
    f.viscosity = *eta;
    f.radius = *a;
    f.shear_rate = *gamma0;
    f.pressure = at("P0").value_or(0.0);
    fluid_ = f;
  }

  const Table& t_;
  Source s_;
  const Table* results_;
  std::optional<theory::FluidAnalogue> fluid_;
};

}  // namespace granlift::report::view

// Data sets of F_L(u_s) and their fits for fits.csv.
#include "study/lift_fits.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <map>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "io/csv_table.hpp"
#include "study/gather.hpp"

namespace granlift::study {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const nlohmann::json* find(const nlohmann::json& j, std::initializer_list<const char*> path) {
  const nlohmann::json* p = &j;
  for (const char* k : path) {
    if (!p->is_object()) return nullptr;
    auto it = p->find(k);
    if (it == p->end()) return nullptr;
    p = &*it;
  }
  return p;
}

// The number at `path`, NaN if absent, null or not a number.
double number_at(const nlohmann::json& j, std::initializer_list<const char*> path) {
  const auto* p = find(j, path);
  return p && p->is_number() ? p->get<double>() : kNaN;
}

std::string text_at(const nlohmann::json& j, std::initializer_list<const char*> path) {
  const auto* p = find(j, path);
  return p && p->is_string() ? p->get<std::string>() : std::string{};
}

// The columns of fits.csv with their units.
constexpr io::CsvColumn kColumns[] = {
    {"set", ""},
    {"shear_rate", "1/s"},
    {"pressure", "Pa"},
    {"size_ratio", "1"},
    {"motion", ""},
    {"rotation", ""},
    {"angular_velocity_scaled", "1"},
    {"inertial_number", "1"},
    {"points", "1"},
    {"lift_max_scaled", "1"},
    {"lift_max_scaled_sem", "1"},
    {"slip_at_lift_max_scaled", "1"},
    {"slip_at_lift_max_scaled_sem", "1"},
    {"zero_crossing_slip_scaled", "1"},
    {"zero_crossing_slip_scaled_sem", "1"},
    {"lift_max", "N"},
    {"lift_max_sem", "N"},
    {"zero_crossing_slip", "m/s"},
    {"zero_crossing_slip_sem", "m/s"},
    {"fit_note", ""},
};

std::string number_cell(double v) { return std::isfinite(v) ? fmt::format("{}", v) : std::string{}; }

}  // namespace

std::string LiftSetKey::id() const {
  return fmt::format("g{}_P{}_R{}_{}_{}_w{}", shear_rate, pressure, size_ratio, motion, rotation,
                     angular_velocity_scaled);
}

std::optional<std::pair<LiftSetKey, LiftPoint>> lift_point(const std::string& name,
                                                           const nlohmann::json& s) {
  LiftSetKey k;
  k.shear_rate = number_at(s, {"case", "flow", "shear_rate"});
  k.pressure = number_at(s, {"case", "flow", "pressure"});
  k.size_ratio = number_at(s, {"case", "intruder", "size_ratio"});
  k.motion = text_at(s, {"case", "intruder", "motion"});
  k.rotation = text_at(s, {"case", "intruder", "rotation"});
  k.angular_velocity_scaled =
      k.rotation == "imposed" ? number_at(s, {"case", "intruder", "angular_velocity_scaled"}) : 0.0;
  LiftPoint p;
  p.name = name;
  p.slip_scaled = number_at(s, {"scaled", "slip"});
  p.lift_scaled = number_at(s, {"scaled", "lift"});
  p.lift_scaled_sem = number_at(s, {"scaled", "lift_sem"});
  p.slip = number_at(s, {"case", "flow", "slip_velocity"});
  p.lift = number_at(s, {"measure", "lift", "mean"});
  p.lift_sem = number_at(s, {"measure", "lift", "sem"});
  p.inertial_number = number_at(s, {"derived", "inertial_number"});
  for (double v : {k.shear_rate, k.pressure, k.size_ratio, k.angular_velocity_scaled,
                   p.slip_scaled, p.lift_scaled})
    if (!std::isfinite(v)) return std::nullopt;
  if (k.motion.empty() || k.rotation.empty()) return std::nullopt;
  return std::make_pair(std::move(k), std::move(p));
}

std::vector<LiftSet> lift_sets(std::vector<std::pair<LiftSetKey, LiftPoint>> points) {
  std::map<LiftSetKey, std::vector<LiftPoint>> by_key;
  for (auto& [k, p] : points) by_key[k].push_back(std::move(p));
  std::vector<LiftSet> sets;
  for (auto& [k, pts] : by_key) {
    std::stable_sort(pts.begin(), pts.end(), [](const LiftPoint& a, const LiftPoint& b) {
      return a.slip_scaled < b.slip_scaled;
    });
    sets.push_back({k, std::move(pts)});
  }
  return sets;
}

CurveFits fit_lift_curve(const std::vector<double>& x, const std::vector<double>& y,
                         const std::vector<double>& s) {
  CurveFits out;
  std::vector<double> xs, ys, ss;
  std::size_t positive = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(x[i] > 0) || !std::isfinite(x[i]) || !std::isfinite(y[i])) continue;
    ++positive;
    if (!(s[i] > 0) || !std::isfinite(s[i])) continue;
    xs.push_back(x[i]);
    ys.push_back(y[i]);
    ss.push_back(s[i]);
  }
  if (positive == 0) {
    out.notes.push_back("no points with positive slip");
    return out;
  }
  if (xs.size() < positive)
    out.notes.push_back(fmt::format("{} point(s) without a standard error left out",
                                    positive - xs.size()));
  if (xs.size() < 3) {
    out.notes.push_back("fewer than 3 points for the parabola");
  } else {
    try {
      const auto pk = stats::fit_parabola_peak_around_max(xs, ys, ss, kFitHalfWindow);
      if (pk.x_max < pk.x_first || pk.x_max > pk.x_last)
        out.notes.push_back("maximum outside the points of the parabola");
      else
        out.peak = pk;
    } catch (const stats::NoMaximum&) {
      out.notes.push_back("no maximum (the parabola opens upwards)");
    } catch (const std::exception& e) {
      out.notes.push_back(e.what());
    }
  }
  if (xs.size() < 2) {
    out.notes.push_back("fewer than 2 points for the line");
  } else {
    try {
      const auto z = stats::fit_zero_crossing_after_max(xs, ys, ss, kFitHalfWindow);
      if (!(z.slope < 0))
        out.notes.push_back("the line about the sign change does not fall");
      else if (z.x0 < z.x_first || z.x0 > z.x_last)
        out.notes.push_back("zero crossing outside the points of the line");
      else
        out.zero = z;
    } catch (const stats::NoSignChange&) {
      out.notes.push_back("no sign change");
    } catch (const std::exception& e) {
      out.notes.push_back(e.what());
    }
  }
  return out;
}

std::string fits_csv(const std::vector<LiftSet>& sets) {
  std::string csv = io::csv_header(kColumns) + "\n";
  for (const auto& set : sets) {
    std::vector<double> us, fs, es, u, f, e;
    for (const auto& p : set.points) {
      us.push_back(p.slip_scaled);
      fs.push_back(p.lift_scaled);
      es.push_back(p.lift_scaled_sem);
      u.push_back(p.slip);
      f.push_back(p.lift);
      e.push_back(p.lift_sem);
    }
    const CurveFits scaled = fit_lift_curve(us, fs, es);
    const CurveFits unscaled = fit_lift_curve(u, f, e);
    std::vector<std::string> notes = scaled.notes;
    for (const auto& n : unscaled.notes)
      if (std::find(scaled.notes.begin(), scaled.notes.end(), n) == scaled.notes.end())
        notes.push_back(fmt::format("unscaled: {}", n));
    const std::string note = fmt::format("{}", fmt::join(notes, "; "));
    const auto& k = set.key;
    const std::vector<std::string> cells{
        k.id(),
        number_cell(k.shear_rate),
        number_cell(k.pressure),
        number_cell(k.size_ratio),
        k.motion,
        k.rotation,
        number_cell(k.angular_velocity_scaled),
        number_cell(set.points.front().inertial_number),
        std::to_string(set.points.size()),
        scaled.peak ? number_cell(scaled.peak->y_max) : "",
        scaled.peak ? number_cell(scaled.peak->y_max_err) : "",
        scaled.peak ? number_cell(scaled.peak->x_max) : "",
        scaled.peak ? number_cell(scaled.peak->x_max_err) : "",
        scaled.zero ? number_cell(scaled.zero->x0) : "",
        scaled.zero ? number_cell(scaled.zero->x0_err) : "",
        unscaled.peak ? number_cell(unscaled.peak->y_max) : "",
        unscaled.peak ? number_cell(unscaled.peak->y_max_err) : "",
        unscaled.zero ? number_cell(unscaled.zero->x0) : "",
        unscaled.zero ? number_cell(unscaled.zero->x0_err) : "",
        note,
    };
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (i) csv += ',';
      csv += csv_field(cells[i]);
    }
    csv += '\n';
  }
  return csv;
}

nlohmann::ordered_json fits_units() { return io::csv_units(kColumns); }

}  // namespace granlift::study

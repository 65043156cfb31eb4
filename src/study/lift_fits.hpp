#pragma once
// The lift curves of a study and their fits: the done runs that share
// (gamma0, P0, R, motion, rotation, omega0*) form one data set F_L(u_s);
// each set gets F_L,max from a parabola about the maximum and u_s,F_L=0
// from a line about the zero crossing (paper Sec. 3.1.2), written to
// DIR/fits.csv (docs/studies.md).
#include <filesystem>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "stats/fit.hpp"

namespace granlift::study {

// What makes a data set: everything but the slip velocity that the paper
// varies. omega0* counts only when the rotation is imposed (else 0).
struct LiftSetKey {
  double shear_rate = 0;  // gamma0, 1/s
  double pressure = 0;    // P0, Pa
  double size_ratio = 0;  // R
  std::string motion;     // fixed, free_z, spring_z
  std::string rotation;   // none, free, imposed
  double angular_velocity_scaled = 0;  // omega0*
  // "g5_P1000_R3_fixed_none_w0".
  std::string id() const;
  auto tie() const {
    return std::tie(shear_rate, pressure, size_ratio, motion, rotation, angular_velocity_scaled);
  }
  bool operator<(const LiftSetKey& o) const { return tie() < o.tie(); }
  bool operator==(const LiftSetKey& o) const { return tie() == o.tie(); }
};

// One done run of a set. A missing or non-finite standard error is NaN.
struct LiftPoint {
  std::string name;                 // the case directory
  double slip_scaled = 0;           // u*_s (scaled.slip)
  double lift_scaled = 0;           // F*_L (scaled.lift)
  double lift_scaled_sem = 0;       // its standard error (scaled.lift_sem)
  double slip = 0;                  // u_s, m/s (case.flow.slip_velocity)
  double lift = 0;                  // F_L, N (measure.lift.mean)
  double lift_sem = 0;              // N (measure.lift.sem)
  double inertial_number = 0;       // I (derived.inertial_number), NaN if absent
};

struct LiftSet {
  LiftSetKey key;
  std::vector<LiftPoint> points;  // sorted by u*_s
};

// The point of a summary.json, with its set key; nothing if the summary
// lacks a key or value the fits need (e.g. a stand-in run's summary).
std::optional<std::pair<LiftSetKey, LiftPoint>> lift_point(const std::string& name,
                                                           const nlohmann::json& summary);
// Groups points into sets, sorted by key, points by u*_s.
std::vector<LiftSet> lift_sets(std::vector<std::pair<LiftSetKey, LiftPoint>> points);

// Points on each side of the maximum and of the sign change that the fits
// use: 5 for the parabola, up to 4 for the line.
inline constexpr std::size_t kFitHalfWindow = 2;

// The fits of one curve y(x) with standard errors s: empty where a fit is
// impossible, with the reasons in `notes`.
struct CurveFits {
  std::optional<stats::PeakFit> peak;
  std::optional<stats::ZeroCrossingFit> zero;
  std::vector<std::string> notes;
};
// Uses the points with x > 0 and a positive finite s.
CurveFits fit_lift_curve(const std::vector<double>& x, const std::vector<double>& y,
                         const std::vector<double>& s);

// fits.csv: the header line, then one row per set.
std::string fits_csv(const std::vector<LiftSet>& sets);
// fits.units.json: {column: unit} in column order ("1": dimensionless,
// "": text).
nlohmann::ordered_json fits_units();

}  // namespace granlift::study

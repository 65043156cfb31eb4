// The out-of-range and consistency checks of a resolved case
// (io/case_keys.hpp: check_case).
#include <cmath>
#include <string>

#include <fmt/format.h>

#include "contact/material.hpp"
#include "io/case_keys.hpp"
#include "io/case_limits.hpp"

namespace granlift::io::case_table {

void check_case(const CaseSpec& c) {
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

}  // namespace granlift::io::case_table

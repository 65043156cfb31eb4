// Cost of a case: particles times steps (docs/studies.md, "Cost estimate").
#include "study/cost.hpp"

#include <cmath>
#include <cstdint>
#include <numbers>

#include <fmt/format.h>

#include "theory/fluid_lift.hpp"

namespace granlift::study {

CostEstimate estimate_cost(const io::CaseSpec& c, double rate) {
  CostEstimate e;
  const double d = c.bed.diameter, di = c.intruder_diameter(), p = c.bed.polydispersity;
  const double lx = c.domain.length * di, ly = c.domain.width * di, lz = c.domain.height * di;
  // <d^3> of d uniform in d(1 +- p) is d^3 (1 + p^2).
  const double mean_d3 = d * d * d * (1 + p * p);
  const double v_int = std::numbers::pi * di * di * di / 6;
  e.bed_particles = theory::kDefaultPackingFraction * (lx * ly * lz - v_int) /
                    (std::numbers::pi * mean_d3 / 6);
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

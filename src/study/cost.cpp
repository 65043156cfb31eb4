// Cost of a case: particles times steps (docs/studies.md, "Cost estimate").
#include "study/cost.hpp"

#include <cmath>
#include <cstdint>
#include <numbers>

#include <fmt/format.h>

#include "io/case_plausibility.hpp"

namespace granlift::study {

CostEstimate estimate_cost(const io::CaseSpec& c, double rate) {
  CostEstimate e;
  const auto n = io::estimate_particles(c);
  e.bed_particles = n.bed;
  e.wall_particles = n.wall;
  e.particles = n.total;
  e.steps = (c.run.pressure_time + c.run.settle_time + c.run.measure_time) / c.run.time_step;
  e.particle_steps = e.particles * e.steps;
  e.seconds = rate > 0 ? e.particle_steps / rate : 0;
  return e;
}

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  // Beyond a million hours the count no longer fits the formats below.
  if (s >= 3.6e9) return fmt::format("{:.3g}h", s / 3600);
  const auto t = static_cast<std::int64_t>(std::llround(s));
  const auto h = t / 3600, m = (t % 3600) / 60, sec = t % 60;
  if (h > 0) return fmt::format("{}h {:02}m {:02}s", h, m, sec);
  if (m > 0) return fmt::format("{}m {:02}s", m, sec);
  return fmt::format("{}s", sec);
}

}  // namespace granlift::study

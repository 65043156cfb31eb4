#include "cell/health.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "io/case_limits.hpp"

namespace granlift::cell {

std::string HealthFailure::message() const {
  return fmt::format("health check '{}' failed at step {} (t = {:.6g} s){}: {}", check, step, time,
                     tag >= 0 ? fmt::format(", particle tag {}", tag) : std::string(), detail);
}

std::optional<HealthFailure> check_health(const ShearCell& cell) {
  namespace L = io::limits;
  const auto& sim = cell.sim();
  const auto& p = sim.particles;
  const auto& box = sim.box;
  const std::uint64_t step = sim.step_count;
  const double time = static_cast<double>(step) * sim.dt;
  auto fail = [&](const char* check, long long tag, std::string detail) {
    return HealthFailure{check, tag, step, time, std::move(detail)};
  };
  const auto& w = cell.wall_protocol().walls();
  if (!std::isfinite(w.half_gap) || !std::isfinite(w.velocity))
    return fail("non_finite", -1, fmt::format("the walls' half-gap is {} m and their speed {} m/s",
                                              w.half_gap, w.velocity));
  if (!(w.half_gap > 0))
    return fail("walls", -1, fmt::format("the walls' half-gap is {:.4g} m: they have crossed", w.half_gap));
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double v[] = {p.x[i],  p.y[i],  p.z[i],  p.vx[i], p.vy[i], p.vz[i],
                        p.wx[i], p.wy[i], p.wz[i], p.fx[i], p.fy[i], p.fz[i]};
    static const char* names[] = {"x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "fx", "fy", "fz"};
    for (int a = 0; a < 12; ++a)
      if (!std::isfinite(v[a]))
        return fail("non_finite", p.tag[i], fmt::format("its {} is {}", names[a], v[a]));
  }
  const double h = w.half_gap, zmax = h + L::kEscapeGaps * 2.0 * h;
  const double lx = box.length(0), ly = box.length(1);
  for (std::size_t i = 0; i < n; ++i) {
    const bool out_x = p.x[i] < box.lo[0] - L::kEscapeBoxLengths * lx || p.x[i] > box.hi[0] + L::kEscapeBoxLengths * lx;
    const bool out_y = p.y[i] < box.lo[1] - L::kEscapeBoxLengths * ly || p.y[i] > box.hi[1] + L::kEscapeBoxLengths * ly;
    if (std::abs(p.z[i]) > zmax || out_x || out_y)
      return fail("escaped", p.tag[i],
                  fmt::format("it is at ({:.4g}, {:.4g}, {:.4g}) m, outside the walls' gap |z| <= "
                              "{:.4g} m widened by {} gap(s) or the box widened by {} length(s)",
                              p.x[i], p.y[i], p.z[i], h, L::kEscapeGaps, L::kEscapeBoxLengths));
  }
  // Overlaps of the contact-list pairs and of the intruder's pairs.
  auto overlap_failure = [&](std::uint32_t i, std::uint32_t j) -> std::optional<HealthFailure> {
    const double dx = box.minimum_image(p.x[i] - p.x[j], 0);
    const double dy = box.minimum_image(p.y[i] - p.y[j], 1);
    const double dz = box.minimum_image(p.z[i] - p.z[j], 2);
    const double overlap = p.radius[i] + p.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz);
    const double r = std::min(p.radius[i], p.radius[j]);
    if (overlap > L::kMaxOverlapOfRadius * r)
      return fail("overlap", p.tag[i],
                  fmt::format("it overlaps particle tag {} by {:.3g} of the smaller radius, more than {}",
                              p.tag[j], overlap / r, L::kMaxOverlapOfRadius));
    return std::nullopt;
  };
  const auto& nl = sim.neighbors;
  for (std::size_t k = 0; k < nl.partner.size(); ++k)
    if (auto f = overlap_failure(nl.owner[k], nl.partner[k])) return f;
  for (std::size_t k = 0; k < nl.tracked_i.size(); ++k)
    if (auto f = overlap_failure(nl.tracked_i[k], nl.tracked_j[k])) return f;
  return std::nullopt;
}

}  // namespace granlift::cell

#include "measure/neighbourhood.hpp"

#include <algorithm>
#include <numbers>

namespace granlift::measure {

NeighbourhoodScalars neighbourhood_scalars(const std::vector<SurfaceBin>& surface,
                                           const std::vector<FieldBin>& field, double radius,
                                           double shell, double slip_velocity) {
  NeighbourhoodScalars s;
  const double lead = slip_velocity >= 0 ? 1.0 : -1.0;  // +x or -x
  const double cos45 = std::numbers::sqrt2 / 2;
  double phi_sum = 0;
  for (const auto& b : field) {
    const double r = std::hypot(b.x, b.z);
    if (r <= radius || r > radius + shell || -lead * b.x < cos45 * r) continue;
    phi_sum += b.packing_fraction;
    ++s.trailing_bins;
  }
  if (s.trailing_bins > 0) s.trailing_packing_fraction = phi_sum / s.trailing_bins;

  double lead_area = 0, lead_pz = 0, pz = 0, tz = 0, trail_min = INFINITY;
  for (const auto& b : surface) {
    pz += std::abs(b.P_z) * b.area;
    tz += std::abs(b.tau_z) * b.area;
    if (lead * b.nx > 0) {
      lead_pz += std::abs(b.P_z) * b.area;
      lead_area += b.area;
    } else if (lead * b.nx < 0) {
      trail_min = std::min(trail_min, b.pressure);
    }
  }
  if (!surface.empty()) {
    s.abs_P_z = pz;
    s.abs_tau_z = tz;
  }
  if (lead_area > 0) s.leading_abs_P_z = lead_pz / lead_area;
  if (std::isfinite(trail_min)) s.trailing_min_pressure = trail_min;
  return s;
}

nlohmann::json to_json(const NeighbourhoodScalars& s) {
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  return {{"trailing_packing_fraction", num(s.trailing_packing_fraction)},
          {"trailing_bins", s.trailing_bins},
          {"leading_abs_P_z", num(s.leading_abs_P_z)},
          {"trailing_min_pressure", num(s.trailing_min_pressure)},
          {"abs_P_z", num(s.abs_P_z)},
          {"abs_tau_z", num(s.abs_tau_z)},
          {"passes_over_top", num(s.passes_over_top)},
          {"abs_tau_z_over_abs_P_z", num(s.abs_P_z > 0 ? s.abs_tau_z / s.abs_P_z : NAN)}};
}

}  // namespace granlift::measure

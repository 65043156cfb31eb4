#include "control/wall_protocol.hpp"

#include <algorithm>

namespace granlift::control {

WallProtocol::WallProtocol(const Phases& phases, const WallPair& walls) : phases_(phases) {
  state_.walls = walls;
  state_.pressure_ema = walls.pressure;
}

void WallProtocol::update(std::uint64_t step_count, double dt, double ft, double fb) {
  auto& s = state_;
  auto& w = s.walls;
  const double t = static_cast<double>(step_count) * dt;
  const double Tp = phases_.pressure_time;
  if (phases_.at(step_count, dt) == 1) {
    w.pressure_step(ft, fb, dt);
    // The fixed volume starts from the gap averaged over the end of phase 1.
    const double window = std::min(0.5, 0.25 * Tp);
    if (t >= Tp - window) {
      s.gap_sum += w.half_gap * dt;
      s.gap_time += dt;
    }
    return;
  }
  if (!s.gap_frozen) {
    s.target_half_gap = s.gap_time > 0 ? s.gap_sum / s.gap_time : w.half_gap;
    s.gap_frozen = true;
  }
  // Relax to the target gap with time constant tau. Then, during the settle
  // phase up to its last quarter, trim the gap slowly on the running-average
  // wall pressure: the fixed-volume pressure is a steep function of the gap.
  // The measure phase is strictly fixed-volume.
  const double tau = std::min(0.02, std::max(phases_.settle_time, dt) / 20.0);
  const double since = t - Tp;
  const double P0 = w.pressure;
  const double p_now = w.wall_pressure(ft, fb);
  constexpr double kEmaTime = 0.05;   // s
  constexpr double kTrimRate = 0.05;  // 1/s: relative gap rate per unit relative pressure error
  if (since < 10.0 * tau) {
    w.velocity = (s.target_half_gap - w.half_gap) / tau;
    s.pressure_ema = P0;
  } else if (phases_.at(step_count, dt) == 2 && since < 0.75 * phases_.settle_time) {
    s.pressure_ema += (p_now - s.pressure_ema) * dt / kEmaTime;
    w.velocity = -kTrimRate * w.half_gap * (P0 - s.pressure_ema) / P0;
  } else {
    w.velocity = 0.0;
  }
}

}  // namespace granlift::control

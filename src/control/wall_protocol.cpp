#include "control/wall_protocol.hpp"

#include <algorithm>

namespace granlift::control {

WallProtocol::WallProtocol(const Phases& phases, const WallPair& walls, const GapSelection& selection)
    : phases_(phases), selection_(selection) {
  state_.walls = walls;
}

double GapSelection::window_start(double Tp) const {
  return std::max(0.5 * Tp, std::min(compaction_time, 0.75 * Tp));
}

bool WallProtocol::phase1_counts() const {
  // A phase 1 too short for the bed to finish compacting biases its window
  // towards a wide gap; then the servo's window alone counts (it has
  // followed the compaction).
  return selection_.window_start(phases_.pressure_time) >= selection_.compaction_time;
}

std::vector<TimeWindow> WallProtocol::gap_windows() const {
  const double Tp = phases_.pressure_time;
  std::vector<TimeWindow> w;
  if (phase1_counts() && Tp > 0) w.push_back({selection_.window_start(Tp), Tp});
  if (servo_end() > servo_average_start()) w.push_back({Tp + servo_average_start(), Tp + servo_end()});
  return w;
}

double WallProtocol::relax_time() const {
  return std::min(0.02, std::max(phases_.settle_time, 1e-12) / 80.0);
}

void WallProtocol::update(std::uint64_t step_count, double dt, double ft, double fb) {
  auto& s = state_;
  auto& w = s.walls;
  const double t = static_cast<double>(step_count) * dt;
  const double Tp = phases_.pressure_time;
  if (phases_.at(step_count, dt) == 1) {
    w.pressure_step(ft, fb, dt);
    // The developed part of phase 1: the bed has compacted and only
    // breathes about the gap that carries P0.
    if (t >= selection_.window_start(Tp)) {
      s.gap_sum += w.half_gap * dt;
      s.gap_time += dt;
    }
    return;
  }
  if (!s.gap_frozen) {
    s.target_half_gap = s.gap_time > 0 ? s.gap_sum / s.gap_time : w.half_gap;
    s.phase1_gap_sum = s.gap_sum;
    s.phase1_gap_time = s.gap_time;
    s.gap_frozen = true;
  }
  const double since = t - Tp;
  const double tau = relax_time();
  const bool servo = phases_.at(step_count, dt) == 2 && since >= 10.0 * tau && since < servo_end();
  if (servo) {
    // Slow servo on the instantaneous wall pressure: d ln h/dt = (P - P0) /
    // (stiffness P0 servo_time). Its time-averaged gap is, like phase 1's,
    // the gap at which the mean pressure is P0.
    const double P0 = w.pressure;
    const double p_now = w.wall_pressure(ft, fb);
    w.velocity = w.half_gap * (p_now - P0) / (selection_.stiffness * P0 * selection_.servo_time);
    if (since >= servo_average_start()) {
      s.gap_sum += w.half_gap * dt;
      s.gap_time += dt;
    }
    return;
  }
  if (since >= servo_end() && !s.gap_final) {
    // Both windows together: the fixed-volume gap (gap_windows()).
    const bool phase1_developed = phase1_counts();
    const double sum = phase1_developed ? s.gap_sum : s.gap_sum - s.phase1_gap_sum;
    const double time = phase1_developed ? s.gap_time : s.gap_time - s.phase1_gap_time;
    s.target_half_gap = time > 0 ? sum / time : w.half_gap;
    s.gap_final = true;
  }
  // Relax to the target gap, then hold it. The final relaxation takes at
  // most the last quarter of phase 2: phase 3 is strictly fixed-volume.
  if (phases_.at(step_count, dt) == 3) {
    w.velocity = 0.0;
    return;
  }
  const double relax = s.gap_final ? std::min(0.02, phases_.settle_time / 40.0) : tau;
  const double relax_start = s.gap_final ? servo_end() : 0.0;
  w.velocity = since - relax_start < 10.0 * relax ? (s.target_half_gap - w.half_gap) / relax : 0.0;
}

}  // namespace granlift::control

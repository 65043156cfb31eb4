#pragma once
// The shear cell's wall protocol (paper, Methods): phase 1 holds the walls
// at pressure P0; phase 2 fixes the volume and lets the flow settle; phase 3
// measures at that fixed volume. This class decides, step by step, how the
// wall pair moves: the pressure servo in phase 1, then the fixed gap.
#include <cstdint>

#include "control/wall_pair.hpp"

namespace granlift::control {

// Phase lengths, s. Phases are counted in steps (exact), not accumulated time.
struct Phases {
  double pressure_time = 0, settle_time = 0, measure_time = 0;
  double total_time() const { return pressure_time + settle_time + measure_time; }
  // 1 pressure, 2 settle, 3 measure, at step `step_count` of length dt.
  int at(std::uint64_t step_count, double dt) const {
    const double t = static_cast<double>(step_count) * dt;
    if (t < pressure_time - 0.5 * dt) return 1;
    if (t < pressure_time + settle_time - 0.5 * dt) return 2;
    return 3;
  }
};

// Everything the protocol carries from step to step (checkpointed).
struct WallProtocolState {
  WallPair walls;
  double gap_sum = 0;          // time integral of h over the averaging window, m s
  double gap_time = 0;         // length of that window so far, s
  double target_half_gap = 0;  // the fixed-volume half-gap, m
  bool gap_frozen = false;
  double pressure_ema = 0;     // running-average wall pressure during the trim, Pa
};

class WallProtocol {
 public:
  WallProtocol() = default;
  WallProtocol(const Phases& phases, const WallPair& walls);

  // Sets the walls' velocity for the next drift from the contact forces on
  // the walls (z components, N) at step `step_count`.
  void update(std::uint64_t step_count, double dt, double force_top_z, double force_bottom_z);
  // Moves the walls by the drift that is about to happen.
  void advance(double dt) { state_.walls.half_gap += state_.walls.velocity * dt; }

  const WallPair& walls() const { return state_.walls; }
  const Phases& phases() const { return phases_; }
  const WallProtocolState& state() const { return state_; }
  void restore(const WallProtocolState& s) { state_ = s; }

 private:
  Phases phases_;
  WallProtocolState state_;
};

}  // namespace granlift::control

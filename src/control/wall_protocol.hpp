#pragma once
// The shear cell's wall protocol (paper, Methods): phase 1 holds the walls
// at pressure P0; phase 2 fixes the volume and lets the flow settle; phase 3
// measures at that fixed volume. This class decides, step by step, how the
// wall pair moves. The fixed-volume gap is the time-averaged gap of the
// walls while the mean wall pressure is held at P0: over the developed part
// of phase 1 (pressure servo), then over a slow pressure servo in the
// middle of phase 2; the last quarter of phase 2 and all of phase 3 are at that
// gap. docs/shear-cell.md gives the measurements behind this choice.
#include <cstdint>
#include <vector>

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
  double gap_sum = 0;          // time integral of h over the averaging windows, m s
  double gap_time = 0;         // length of those windows so far, s
  double phase1_gap_sum = 0, phase1_gap_time = 0;  // phase 1's share of the two, m s and s
  double target_half_gap = 0;  // the gap the walls are relaxing to or held at, m
  bool gap_frozen = false;     // phase 1 is over
  bool gap_final = false;      // the fixed-volume gap is chosen
};

// Tuning of the fixed-volume gap selection (docs/shear-cell.md).
// A stretch of time, s since the start of the run.
struct TimeWindow {
  double start = 0, end = 0;
  double length() const { return end - start; }
};

struct GapSelection {
  // Nominal stiffness -d ln P / d ln h of the sheared bed at fixed volume,
  // measured 100-160 at R = 1, P0 = 1000 Pa, gamma0 = 5 1/s: sets the slow
  // servo's gain so that a pressure error decays in about `servo_time`.
  double stiffness = 100.0;
  // s, a little longer than the pressure's correlation time. Not shortened
  // for short settle phases: the bed's pressure answers a gap change with a
  // delay of a few hundredths of a second, and a faster servo overshoots
  // (+13 % at settle 0.25 s with settle/8).
  double servo_time = 0.25;
  // The bed compacts from its lattice start for about this long (measured
  // at R = 1); phase 1's averaging window starts after it, and in the
  // second half of the phase, but no later than its last quarter.
  double compaction_time = 1.0;  // s
  double window_start(double pressure_time) const;
};

class WallProtocol {
 public:
  WallProtocol() = default;
  WallProtocol(const Phases& phases, const WallPair& walls, const GapSelection& selection = {});

  // Sets the walls' velocity for the next drift from the contact forces on
  // the walls (z components, N) at step `step_count`.
  void update(std::uint64_t step_count, double dt, double force_top_z, double force_bottom_z);
  // Moves the walls by the drift that is about to happen.
  void advance(double dt) { state_.walls.half_gap += state_.walls.velocity * dt; }

  const WallPair& walls() const { return state_.walls; }
  const Phases& phases() const { return phases_; }
  void set_measure_time(double t) { phases_.measure_time = t; }
  const WallProtocolState& state() const { return state_; }
  // The windows whose time-averaged gap becomes the fixed-volume gap, in
  // the order they are averaged (phase 1's developed part when it counts,
  // then the slow servo's second half); the gap is their time-weighted mean.
  std::vector<TimeWindow> gap_windows() const;
  // -d ln P / d ln h used to turn a gap error into a pressure error.
  double stiffness() const { return selection_.stiffness; }
  void restore(const WallProtocolState& s) { state_ = s; }

 private:
  // The settle phase's stages, s since its start: relaxation to the phase-1
  // gap until relax_end, slow servo until servo_end (gap averaged over its
  // second half), relaxation to the chosen gap, then fixed.
  double relax_time() const;
  bool phase1_counts() const;
  double servo_end() const { return 0.75 * phases_.settle_time; }
  double servo_average_start() const { return 0.5 * (10.0 * relax_time() + servo_end()); }

  Phases phases_;
  GapSelection selection_;
  WallProtocolState state_;
};

}  // namespace granlift::control

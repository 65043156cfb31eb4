// The wall protocol: pressure servo, then a fixed gap chosen as the
// time-averaged gap under pressure control, held exactly through phase 3.
// Driven by a synthetic bed whose pressure is a steep function of the gap,
// P = P0 (h_eq(t) / h)^kappa, with h_eq breathing slowly as a real sheared
// bed's does (docs/shear-cell.md).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "control/wall_protocol.hpp"

using namespace granlift::control;

namespace {

struct SyntheticBed {
  double h_eq0 = 0.1;       // m
  double breathing = 2e-4;  // relative amplitude of h_eq
  double period = 0.37;     // s
  double kappa = 130;       // -d ln P / d ln h
  double h_eq(double t) const {
    return h_eq0 * (1.0 + breathing * std::sin(2 * std::numbers::pi * t / period));
  }
  double pressure(double t, double h, double P0) const { return P0 * std::pow(h_eq(t) / h, kappa); }
};

struct ProtocolRun {
  double chosen_gap = 0, mean_h_eq_measure = 0, mean_pressure_measure = 0;
  double gap_at_measure_start = 0, max_gap_change_in_measure = 0;
};

ProtocolRun run(const Phases& ph, const SyntheticBed& bed, double start_gap) {
  WallPair w;
  w.half_gap = start_gap;
  w.area = 1e-3;
  w.pressure = 1000;
  w.mass = 0.05;
  WallProtocol p(ph, w);
  const double dt = 1e-5;
  const auto steps = static_cast<std::uint64_t>(std::llround(ph.total_time() / dt));
  ProtocolRun r;
  double n = 0;
  for (std::uint64_t k = 0; k < steps; ++k) {
    const double t = k * dt;
    const double P = bed.pressure(t, p.walls().half_gap, w.pressure);
    p.update(k, dt, P * w.area, -P * w.area);
    p.advance(dt);
    if (ph.at(k, dt) == 3) {
      if (n == 0) r.gap_at_measure_start = p.walls().half_gap;
      r.max_gap_change_in_measure =
          std::max(r.max_gap_change_in_measure, std::abs(p.walls().half_gap - r.gap_at_measure_start));
      r.mean_h_eq_measure += bed.h_eq(t);
      r.mean_pressure_measure += bed.pressure(t, p.walls().half_gap, w.pressure);
      ++n;
    }
  }
  r.mean_h_eq_measure /= n;
  r.mean_pressure_measure /= n;
  r.chosen_gap = p.state().target_half_gap;
  EXPECT_TRUE(p.state().gap_final);
  return r;
}

}  // namespace

TEST(WallProtocol, PhasesAreCountedInSteps) {
  const Phases ph{0.02, 0.01, 0.03};
  EXPECT_EQ(ph.at(0, 1e-3), 1);
  EXPECT_EQ(ph.at(19, 1e-3), 1);
  EXPECT_EQ(ph.at(20, 1e-3), 2);
  EXPECT_EQ(ph.at(29, 1e-3), 2);
  EXPECT_EQ(ph.at(30, 1e-3), 3);
}

TEST(WallProtocol, TheFixedGapCarriesP0OnAverageAndPhase3IsStrictlyFixedVolume) {
  // The paper's phases. The bed breathes by 2e-4 of the gap (2.6 % in
  // pressure at kappa = 130): a gap taken from a short window or chased on
  // the instantaneous pressure would miss P0 by several per cent.
  const SyntheticBed bed;
  const ProtocolRun r = run({2.0, 2.0, 1.0}, bed, 1.003 * bed.h_eq0);
  EXPECT_EQ(r.max_gap_change_in_measure, 0.0);
  EXPECT_NEAR(r.gap_at_measure_start, r.chosen_gap, 1e-8 * bed.h_eq0);  // e^-10 of the last step
  // Within 0.5 % of P0 (the breathing alone spans +-2.6 %).
  EXPECT_NEAR(std::log(r.chosen_gap / bed.h_eq0) * bed.kappa, 0.0, 0.005);
  EXPECT_NEAR(r.mean_pressure_measure / 1000.0, 1.0, 0.01);
}

TEST(WallProtocol, ThePhase1WindowFollowsCompactionThenTakesTheSecondHalf) {
  const GapSelection g;  // compaction_time 1 s
  EXPECT_DOUBLE_EQ(g.window_start(2.0), 1.0);     // the paper's phase: its second half
  EXPECT_DOUBLE_EQ(g.window_start(8.0), 4.0);     // long: the second half
  EXPECT_DOUBLE_EQ(g.window_start(0.5), 0.375);   // short, still compacting: the last quarter
  EXPECT_DOUBLE_EQ(g.window_start(1.2), 0.9);
}

TEST(WallProtocol, ShortPhasesStillEndWithAFixedGapBeforeTheMeasurePhase) {
  const SyntheticBed bed;
  const ProtocolRun r = run({0.15, 0.02, 0.05}, bed, 1.001 * bed.h_eq0);
  EXPECT_EQ(r.max_gap_change_in_measure, 0.0);
  EXPECT_NEAR(r.gap_at_measure_start, r.chosen_gap, 1e-6 * bed.h_eq0);
}

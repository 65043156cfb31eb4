// Adaptive averaging (run.target_sem): the measure phase is lengthened until
// the standard error of F*_L reaches the target or the limit; the summary
// says which, and a resumed adaptive run continues where it was.
#include <gtest/gtest.h>

#include "../common/cli_support.hpp"
#include "../common/tiny_case.hpp"
#include "cell/run_case.hpp"
#include "io/case.hpp"

using namespace granlift;

namespace {
io::CaseSpec tiny_adaptive(double target, double max_time) {
  auto c = io::parse_case(test_support::tiny_case_toml(0.02, 0.02, 0.04), "tiny");
  c.run.target_sem = target;
  c.run.max_measure_time = max_time;
  return c;
}
}  // namespace

TEST(AdaptiveMeasure, AnUnreachableTargetRunsToTheLimitAndSaysSo) {
  const auto dir = test_support::scratch("adaptive-limit");
  const auto j = cell::run_case(tiny_adaptive(1e-9, 0.07), dir.string(), false, {});
  const auto& a = j["adaptive_measure"];
  EXPECT_EQ(a["stopped_by"], "max_measure_time");
  EXPECT_DOUBLE_EQ(a["measure_time"].get<double>(), 0.07);
  // Samples cover the lengthened phase (1 ms sampling).
  EXPECT_GE(j["measure"]["lift"]["n"].get<int>(), 69);
  EXPECT_DOUBLE_EQ(j["case"]["run"]["measure_time"].get<double>(), 0.04);  // the case as given
}

TEST(AdaptiveMeasure, AReachedTargetStopsAtThePlannedEnd) {
  const auto dir = test_support::scratch("adaptive-reached");
  const auto j = cell::run_case(tiny_adaptive(1e6, 0.2), dir.string(), false, {});
  EXPECT_EQ(j["adaptive_measure"]["stopped_by"], "target_sem");
  EXPECT_DOUBLE_EQ(j["adaptive_measure"]["measure_time"].get<double>(), 0.04);
  EXPECT_LE(j["measure"]["lift"]["n"].get<int>(), 41);
}

TEST(AdaptiveMeasure, OffByDefault) {
  const auto dir = test_support::scratch("adaptive-off");
  const auto j = cell::run_case(tiny_adaptive(0, 0), dir.string(), false, {});
  EXPECT_EQ(j["adaptive_measure"]["stopped_by"], "off");
  EXPECT_DOUBLE_EQ(j["adaptive_measure"]["measure_time"].get<double>(), 0.04);
}

TEST(AdaptiveMeasure, ResumingAFinishedAdaptiveRunGivesTheSameResult) {
  // The last checkpoint lies in the lengthened part of phase 3, past the
  // case's own measure_time: the resumed run adopts the phase it had reached.
  const auto dir = test_support::scratch("adaptive-resume");
  const auto c = tiny_adaptive(1e-9, 0.07);
  const auto a = cell::run_case(c, dir.string(), false, {});
  const auto b = cell::run_case(c, dir.string(), true, {});
  EXPECT_TRUE(b["performance"]["resumed"].get<bool>());
  EXPECT_EQ(a["measure"]["lift"]["mean"].get<double>(), b["measure"]["lift"]["mean"].get<double>());
  EXPECT_EQ(b["adaptive_measure"]["stopped_by"], "max_measure_time");
}

// The microstructure output keys: output.surface_bins and
// output.field_bin -- defaults, overrides, round trip and range errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "io/case.hpp"

namespace gio = granlift::io;

namespace {
std::string error_of(const std::string& text, std::vector<std::string> sets = {}) {
  try {
    gio::parse_case(text, "t.toml", sets);
  } catch (const gio::CaseError& e) {
    return e.what();
  }
  return "";
}
#define EXPECT_HAS(msg, part) EXPECT_NE((msg).find(part), std::string::npos) << "message: " << (msg)
}  // namespace

TEST(CaseMicrostructureKeys, Defaults) {
  const auto c = gio::parse_case("", "empty.toml");
  EXPECT_EQ(c.output.surface_bins, 400);
  EXPECT_DOUBLE_EQ(c.output.field_bin, 0.5);
}

TEST(CaseMicrostructureKeys, FileAndOverride) {
  const auto c = gio::parse_case("[output]\nsurface_bins = 100\nfield_bin = 1.0\n", "t.toml",
                                 {"output.field_bin=0.25"});
  EXPECT_EQ(c.output.surface_bins, 100);
  EXPECT_DOUBLE_EQ(c.output.field_bin, 0.25);
}

TEST(CaseMicrostructureKeys, RoundTripThroughTomlAndJson) {
  const auto c = gio::parse_case("[output]\nsurface_bins = 96\nfield_bin = 0.75\n", "t.toml");
  const auto t = gio::parse_case(gio::case_to_toml(c), "round.toml");
  EXPECT_EQ(t.output.surface_bins, 96);
  EXPECT_DOUBLE_EQ(t.output.field_bin, 0.75);
  const auto j = gio::case_from_json(gio::case_to_json(c));
  EXPECT_EQ(j.output.surface_bins, 96);
  EXPECT_DOUBLE_EQ(j.output.field_bin, 0.75);
  const auto keys = gio::case_keys();
  EXPECT_NE(std::find(keys.begin(), keys.end(), "output.surface_bins"), keys.end());
  EXPECT_NE(std::find(keys.begin(), keys.end(), "output.field_bin"), keys.end());
}

TEST(CaseMicrostructureKeys, RangeErrorsNameKeyValueAndLimits) {
  EXPECT_HAS(error_of("", {"output.surface_bins=4"}), "output.surface_bins = 4: must be in [8, 100000]");
  EXPECT_HAS(error_of("", {"output.surface_bins=99999999999"}), "output.surface_bins");
  EXPECT_HAS(error_of("", {"output.field_bin=0"}), "output.field_bin = 0: must be in [0.05, 10]");
  EXPECT_HAS(error_of("", {"output.field_bin=20"}), "output.field_bin = 20");
  EXPECT_HAS(error_of("[output]\nsurface_bins = 1.5\n"), "output.surface_bins");
  EXPECT_EQ(error_of("", {"output.surface_bins=8", "output.field_bin=0.05"}), "");
}

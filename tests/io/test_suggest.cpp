// The shared "did you mean": edit distance and the nearest allowed name.
#include <gtest/gtest.h>

#include <string>
#include <string_view>
#include <vector>

#include "io/suggest.hpp"

namespace gi = granlift::io;

TEST(Suggest, EditDistanceCountsInsertionsDeletionsSubstitutions) {
  EXPECT_EQ(gi::edit_distance("", ""), 0u);
  EXPECT_EQ(gi::edit_distance("abc", ""), 3u);
  EXPECT_EQ(gi::edit_distance("", "ab"), 2u);
  EXPECT_EQ(gi::edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(gi::edit_distance("pressure", "presure"), 1u);
  EXPECT_EQ(gi::edit_distance("shear_rate", "shaer_rate"), 2u);  // a swap is two edits
  EXPECT_EQ(gi::edit_distance("flow", "flow"), 0u);
}

TEST(Suggest, ClosestMatchOnlyForPlausibleTypos) {
  const std::vector<std::string> keys{"pressure", "shear_rate", "slip_velocity"};
  EXPECT_EQ(gi::closest_match("presure", keys), "pressure");
  EXPECT_EQ(gi::closest_match("slip_velocty", keys), "slip_velocity");
  EXPECT_EQ(gi::closest_match("temperature", keys), "");  // too far: no suggestion
  // Within max(2, |s|/3) edits: 2 for short names.
  const std::vector<std::string_view> modes{"grid", "one_at_a_time"};
  EXPECT_EQ(gi::closest_match("gird", modes), "grid");
  EXPECT_EQ(gi::closest_match("xyz", modes), "");
  // The first of equally near candidates.
  EXPECT_EQ(gi::closest_match("ab", std::vector<std::string>{"aa", "bb"}), "aa");
}

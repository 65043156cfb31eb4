// Every case of the shipped studies passes the plausibility check of
// `granlift run` (io/case_plausibility.hpp): a sweep never has a case
// refused for physics it asked for.
#include <gtest/gtest.h>

#include <string>

#include "io/case_plausibility.hpp"
#include "study/study.hpp"

using namespace granlift;

TEST(StudyPlausibility, EveryShippedStudyCaseIsPlausible) {
  for (const char* name : {"paper-study.toml", "paper-campaign.toml", "small-study.toml"}) {
    const auto study = study::load_study(std::string(GRANLIFT_TEST_SOURCE_DIR) + "/examples/" + name);
    ASSERT_FALSE(study.cases.empty()) << name;
    for (const auto& c : study.cases) {
      std::string why;
      for (const auto& f : io::plausibility_findings(c.spec)) why += f.message + "\n";
      EXPECT_EQ(why, "") << name << ": " << c.name;
    }
  }
}

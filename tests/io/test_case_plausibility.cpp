// The plausibility and size checks: the shipped examples pass without a
// finding; each absurd combination is named with its number; the particle
// estimate is the one the study's cost uses.
#include <gtest/gtest.h>

#include <string>

#include "io/case.hpp"
#include "io/case_limits.hpp"
#include "io/case_plausibility.hpp"

using namespace granlift;

namespace {
std::string findings(const io::CaseSpec& c) {
  std::string s;
  for (const auto& f : io::plausibility_findings(c)) s += f.key + " ";
  return s;
}
io::CaseSpec example(const char* name) {
  return io::load_case(std::string(GRANLIFT_TEST_SOURCE_DIR) + "/examples/" + name);
}
}  // namespace

TEST(CasePlausibility, TheShippedExamplesPass) {
  for (const char* name : {"quickstart.toml", "paper-base.toml"}) {
    const auto c = example(name);
    EXPECT_EQ(findings(c), "") << name;
    EXPECT_NO_THROW(io::check_plausibility(c));
    EXPECT_NO_THROW(io::check_case_size(c, 2));
  }
  // The paper's largest slip (u*_s = 5 at R = 3) and a stiff material with
  // its smaller time step, as in examples/paper-study.toml, pass too.
  auto c = example("paper-base.toml");
  c.flow.slip_velocity = 0.5;
  EXPECT_EQ(findings(c), "");
  c.material.youngs_modulus = 1e9;
  c.run.time_step = 2.5e-6;
  EXPECT_EQ(findings(c), "");
}

TEST(CasePlausibility, EachAbsurdCombinationIsNamedWithItsNumber) {
  const auto base = example("paper-base.toml");
  auto c = base;
  c.flow.pressure = 1e9;
  EXPECT_EQ(findings(c), "flow.pressure ");
  c = base;
  c.material.youngs_modulus = 1;
  c.flow.pressure = 1e4;
  c.run.time_step = 1e-5;
  EXPECT_NE(findings(c).find("flow.pressure"), std::string::npos);
  c = base;
  c.flow.shear_rate = 1e5;
  EXPECT_NE(findings(c).find("flow.shear_rate"), std::string::npos);
  c = base;
  c.flow.slip_velocity = 1e3;
  EXPECT_EQ(findings(c), "flow.slip_velocity run.time_step ");
  c = base;
  c.flow.slip_velocity = 18;  // 9 times the walls' speed, 7.5 steps per collision
  c.run.time_step = 1.75e-5;  // within 0.2 t_R = 1.78e-5 s
  EXPECT_EQ(findings(c), "run.time_step ");
  try {
    io::check_plausibility(c);
    FAIL();
  } catch (const io::CaseError& e) {
    EXPECT_NE(std::string(e.what()).find("run.time_step = 1.75e-05 s"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--allow-implausible"), std::string::npos);
  }
}

TEST(CasePlausibility, AnOversizedCaseIsRefusedWithTheEstimate) {
  auto c = example("paper-base.toml");
  c.domain.length = 1e4;
  c.domain.width = 1e4;
  try {
    io::check_case_size(c, 1);
    FAIL();
  } catch (const io::CaseError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("domain.length = 1e+04"), std::string::npos) << m;
    EXPECT_NE(m.find("GB of memory"), std::string::npos) << m;
  }
  c.domain.length = 1e300;
  EXPECT_THROW(io::check_case_size(c, 1), io::CaseError);
  // The estimate is near what the cell builds (R = 1 quick start: 6,000).
  const auto n = io::estimate_particles(example("quickstart.toml"));
  EXPECT_GT(n.total, 5000);
  EXPECT_LT(n.total, 8000);
}

TEST(CaseFile, OnlyRegularFilesOfACasesSizeAreRead) {
  for (const char* path : {"/dev/zero", "/dev/null"}) {
    try {
      io::load_case(path);
      FAIL() << path;
    } catch (const io::CaseError& e) {
      EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
    }
  }
}

TEST(CaseFile, ValuesAreEchoedAsGivenShortenedAndWithoutRawControlCharacters) {
  auto msg = [](const std::string& toml, std::vector<std::string> sets = {}) {
    try {
      io::parse_case(toml, "case.toml", sets);
    } catch (const io::CaseError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(msg("", {"run.seed=-5"}).find("run.seed = -5: must be an integer in [0, 2^63)"),
            std::string::npos)
      << msg("", {"run.seed=-5"});
  const std::string nul = msg("[intruder]\nmotion = \"fi\\u0000xed\"\n");
  EXPECT_NE(nul.find("\"fi\\u0000xed\": must be one of \"fixed\""), std::string::npos) << nul;
  const std::string huge = msg("", {"run.seed=" + std::string(300, '9')});
  EXPECT_LT(huge.size(), 400u) << huge;
  EXPECT_NE(huge.find("... (302 characters)"), std::string::npos) << huge;  // quoted
}

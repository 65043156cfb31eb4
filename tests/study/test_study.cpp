// Study files: expansion (grid, one-at-a-time, ranges, zipped keys, groups),
// naming stability, errors, cost estimates and the example studies.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <set>

#include <unistd.h>

#include "study/cost.hpp"
#include "study/study.hpp"

namespace fs = std::filesystem;
namespace st = granlift::study;

namespace {

st::Study parse(const std::string& text, const fs::path& dir = fs::temp_directory_path()) {
  return st::parse_study(text, "s.toml", dir);
}

std::string error_of(const std::string& text, const fs::path& dir = fs::temp_directory_path()) {
  try {
    parse(text, dir);
  } catch (const st::StudyError& e) {
    return e.what();
  }
  return "";
}

std::vector<std::vector<std::string>> varied(const st::Study& s) {
  std::vector<std::vector<std::string>> v;
  for (const auto& c : s.cases) v.push_back(c.varied);
  return v;
}

#define EXPECT_HAS(msg, part) EXPECT_NE((msg).find(part), std::string::npos) << "message: " << (msg)

fs::path fresh_dir(const std::string& name) {
  const auto d = fs::temp_directory_path() / ("granlift_study_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(StudyExpand, GridIsTheFullProductFirstAxisSlowest) {
  const auto s = parse(R"(
[[axis]]
key = "flow.pressure"
values = [250, 500]
[[axis]]
key = "flow.slip_velocity_scaled"
values = [0, 1, 2]
)");
  ASSERT_EQ(s.cases.size(), 6u);
  EXPECT_EQ(s.cases[0].varied, (std::vector<std::string>{"flow.pressure=250", "flow.slip_velocity_scaled=0"}));
  EXPECT_EQ(s.cases[2].varied, (std::vector<std::string>{"flow.pressure=250", "flow.slip_velocity_scaled=2"}));
  EXPECT_EQ(s.cases[3].varied, (std::vector<std::string>{"flow.pressure=500", "flow.slip_velocity_scaled=0"}));
  EXPECT_DOUBLE_EQ(s.cases[5].spec.flow.pressure, 500);
  EXPECT_NEAR(s.cases[5].spec.flow.slip_velocity, 2 * 5 * 0.02, 1e-12);
  EXPECT_EQ(s.cases[0].groups, std::vector<std::string>{"main"});
}

TEST(StudyExpand, OneAtATimeVariesEachAxisAloneAroundTheBase) {
  const auto s = parse(R"(
mode = "one_at_a_time"
[base]
flow.slip_velocity_scaled = 1
[[axis]]
key = "flow.shear_rate"
values = [2.5, 10]
[[axis]]
key = "flow.pressure"
values = [250, 1000, 2000]   # 1000 is the base value: the same case as the base
)");
  ASSERT_EQ(s.cases.size(), 5u);  // base, 2 shear rates, 2 new pressures
  EXPECT_TRUE(s.cases[0].varied.empty());
  EXPECT_DOUBLE_EQ(s.cases[0].spec.flow.shear_rate, 5);
  EXPECT_EQ(s.cases[1].varied, std::vector<std::string>{"flow.shear_rate=2.5"});
  EXPECT_DOUBLE_EQ(s.cases[1].spec.flow.pressure, 1000);  // other axes at the base
  EXPECT_EQ(s.cases[4].varied, std::vector<std::string>{"flow.pressure=2000"});
  EXPECT_DOUBLE_EQ(s.cases[4].spec.flow.shear_rate, 5);
  for (const auto& c : s.cases) EXPECT_DOUBLE_EQ(*c.spec.flow.slip_velocity_scaled, 1.0);
}

TEST(StudyExpand, OneAtATimeWithCrossAxisAndNoBase) {
  const auto s = parse(R"(
[[group]]
name = "mat"
mode = "one_at_a_time"
include_base = false
[[group.axis]]
key = "flow.slip_velocity_scaled"
values = [1, 3]
cross = true
[[group.axis]]
key = "material.friction"
values = [0.3, 0.7]
)");
  ASSERT_EQ(s.cases.size(), 4u);
  EXPECT_EQ(s.cases[0].varied, (std::vector<std::string>{"flow.slip_velocity_scaled=1", "material.friction=0.3"}));
  EXPECT_EQ(s.cases[3].varied, (std::vector<std::string>{"flow.slip_velocity_scaled=3", "material.friction=0.7"}));
}

TEST(StudyExpand, RangesWithStepAndCount) {
  auto s = parse("[[axis]]\nkey = \"flow.slip_velocity_scaled\"\nfrom = 0\nto = 0.3\nstep = 0.1\n");
  EXPECT_EQ(varied(s), (std::vector<std::vector<std::string>>{{"flow.slip_velocity_scaled=0"},
                                                              {"flow.slip_velocity_scaled=0.1"},
                                                              {"flow.slip_velocity_scaled=0.2"},
                                                              {"flow.slip_velocity_scaled=0.3"}}));
  s = parse("[[axis]]\nkey = \"flow.slip_velocity_scaled\"\nfrom = 5\nto = 0\nstep = -2.5\n");
  EXPECT_EQ(varied(s), (std::vector<std::vector<std::string>>{{"flow.slip_velocity_scaled=5"},
                                                              {"flow.slip_velocity_scaled=2.5"},
                                                              {"flow.slip_velocity_scaled=0"}}));
  // `to` off the grid is not reached.
  s = parse("[[axis]]\nkey = \"flow.pressure\"\nfrom = 100\nto = 350\nstep = 100\n");
  EXPECT_EQ(s.cases.size(), 3u);
  s = parse("[[axis]]\nkey = \"flow.pressure\"\nfrom = 250\nto = 2000\ncount = 3\n");
  EXPECT_EQ(varied(s), (std::vector<std::vector<std::string>>{
                           {"flow.pressure=250"}, {"flow.pressure=1125"}, {"flow.pressure=2000"}}));
}

TEST(StudyExpand, ZippedKeysMoveTogether) {
  const auto s = parse(R"(
[[axis]]
keys = ["material.youngs_modulus", "run.time_step"]
values = [[1e7, 1e-5], [1e9, 2.5e-6]]
)");
  ASSERT_EQ(s.cases.size(), 2u);
  EXPECT_DOUBLE_EQ(s.cases[1].spec.material.youngs_modulus, 1e9);
  EXPECT_DOUBLE_EQ(s.cases[1].spec.run.time_step, 2.5e-6);
}

TEST(StudyExpand, StringAndBoolValuesAndInlineBase) {
  const auto s = parse(R"(
[base]
"intruder.rotation" = "free"
flow.pressure = 500
[[axis]]
key = "intruder.motion"
values = ["fixed", "free_z"]
)");
  ASSERT_EQ(s.cases.size(), 2u);
  EXPECT_EQ(s.cases[1].spec.intruder.motion, granlift::io::IntruderMotion::FreeZ);
  EXPECT_EQ(s.cases[1].spec.intruder.rotation, granlift::io::IntruderRotation::Free);
  EXPECT_DOUBLE_EQ(s.cases[0].spec.flow.pressure, 500);
}

TEST(StudyExpand, GroupsAddTheirBaseAndShareIdenticalCases) {
  const auto s = parse(R"(
[base]
flow.pressure = 1000
[[group]]
name = "a"
[[group.axis]]
key = "flow.slip_velocity_scaled"
values = [0, 1]
[[group]]
name = "b"
[group.base]
flow.shear_rate = 10
[[group.axis]]
key = "flow.slip_velocity_scaled"
values = [1]
[[group]]
name = "c"
[[group.axis]]
key = "flow.shear_rate"
values = [5, 10]
[[group.axis]]
key = "flow.slip_velocity_scaled"
values = [1]
)");
  // a: (5,0) (5,1); b: (10,1); c: (5,1)=a's, (10,1)=b's.
  ASSERT_EQ(s.cases.size(), 3u);
  EXPECT_EQ(s.cases[1].groups, (std::vector<std::string>{"a", "c"}));
  EXPECT_EQ(s.cases[2].groups, (std::vector<std::string>{"b", "c"}));
  EXPECT_DOUBLE_EQ(s.cases[2].spec.flow.shear_rate, 10);
  EXPECT_NEAR(s.cases[2].spec.flow.slip_velocity, 10 * 0.02, 1e-12);
}

TEST(StudyExpand, BaseCaseFileIsRelativeToTheStudy) {
  const auto dir = fresh_dir("basefile");
  std::ofstream(dir / "b.toml") << "[flow]\npressure = 250\n";
  const auto s = parse("[base]\ncase = \"b.toml\"\n[[axis]]\nkey = \"flow.shear_rate\"\nvalues = [5]\n", dir);
  ASSERT_EQ(s.cases.size(), 1u);
  EXPECT_DOUBLE_EQ(s.cases[0].spec.flow.pressure, 250);
  EXPECT_EQ(s.cases[0].case_file, dir / "b.toml");
  // A study without axes is its base case alone.
  EXPECT_EQ(parse("[base]\ncase = \"b.toml\"\n", dir).cases.size(), 1u);
  EXPECT_HAS(error_of("[base]\ncase = \"nope.toml\"\n", dir), "cannot read case file");
}

TEST(StudyNames, StableReadableAndUniquePerSimulation) {
  const std::string text = R"(
[[axis]]
key = "flow.pressure"
values = [250, 500]
[[axis]]
key = "flow.slip_velocity_scaled"
values = [0, 1]
)";
  const auto a = parse(text), b = parse(text);
  std::set<std::string> names;
  for (std::size_t i = 0; i < a.cases.size(); ++i) {
    EXPECT_EQ(a.cases[i].name, b.cases[i].name);
    names.insert(a.cases[i].name);
  }
  EXPECT_EQ(names.size(), 4u);
  EXPECT_EQ(a.cases[1].name.rfind("pressure=250__slip_velocity_scaled=1__", 0), 0u) << a.cases[1].name;
  // Axis order in the file does not change the names.
  const auto c = parse(R"(
[[axis]]
key = "flow.slip_velocity_scaled"
values = [1, 0]
[[axis]]
key = "flow.pressure"
values = [500, 250]
)");
  std::set<std::string> names_c;
  for (const auto& x : c.cases) names_c.insert(x.name);
  EXPECT_EQ(names, names_c);
  // The name is the simulation: threads do not change it, anything else does.
  granlift::io::CaseSpec p;
  const auto base = st::case_name(p);
  p.run.threads = 7;
  EXPECT_EQ(st::case_name(p), base);
  p.run.seed = 2;
  EXPECT_NE(st::case_name(p), base);
  EXPECT_EQ(st::case_name(p).rfind("base__", 0), 0u);
  // Pinned: a change here renames every existing case directory.
  EXPECT_EQ(st::case_name(granlift::io::CaseSpec{}), "base__" + st::case_hash(granlift::io::CaseSpec{}));
  EXPECT_EQ(st::case_hash(granlift::io::CaseSpec{}).size(), 8u);
  for (char ch : a.cases[0].name) EXPECT_TRUE(std::isalnum(static_cast<unsigned char>(ch)) || std::string("._=+-").find(ch) != std::string::npos) << a.cases[0].name;
}

TEST(StudyNames, NegativeAndStringValuesAreSafeInNames) {
  const auto s = parse("[[axis]]\nkey = \"flow.slip_velocity_scaled\"\nvalues = [-0.5]\n"
                       "[[axis]]\nkey = \"intruder.motion\"\nvalues = [\"free_z\"]\n");
  EXPECT_EQ(s.cases[0].name.rfind("motion=free_z__slip_velocity_scaled=-0.5__", 0), 0u) << s.cases[0].name;
}

TEST(StudyErrors, OneClearMessageEach) {
  EXPECT_HAS(error_of("[[axis]\n"), "s.toml:1");
  EXPECT_HAS(error_of("titel = \"x\"\n"), "did you mean 'title'");
  EXPECT_HAS(error_of("mode = \"grd\"\n"), "mode = \"grd\": must be \"grid\" or \"one_at_a_time\"");
  EXPECT_HAS(error_of("[[axis]]\nkey = \"flow.pressure\"\nvalue = [1]\n"), "did you mean 'values'");
  EXPECT_HAS(error_of("[[axis]]\nkey = \"flow.pressure\"\n"), "needs either 'values = [...]' or a range");
  EXPECT_HAS(error_of("[[axis]]\nvalues = [1]\n"), "exactly one of 'key'");
  EXPECT_HAS(error_of("[[axis]]\nkey = \"pressure\"\nvalues = [1]\n"), "must be section.key");
  EXPECT_HAS(error_of("[[axis]]\nkey = \"flow.pressure\"\nvalues = []\n"), "non-empty array");
  EXPECT_HAS(error_of("[[axis]]\nkey = \"flow.pressure\"\nfrom = 1\nto = 2\n"), "exactly one of 'step' or 'count'");
  EXPECT_HAS(error_of("[[axis]]\nkey = \"flow.pressure\"\nfrom = 1\nto = 2\nstep = -1\n"), "step = -1");
  EXPECT_HAS(error_of("[[axis]]\nkey = \"flow.pressure\"\nfrom = 1\nto = 2\ncount = 0\n"), "count must be an integer");
  EXPECT_HAS(error_of("[[axis]]\nkeys = [\"flow.pressure\", \"flow.shear_rate\"]\nvalues = [[1]]\n"), "array of 2 values");
  EXPECT_HAS(error_of("[[axis]]\nkey = \"flow.pressure\"\nvalues = [[1]]\n"), "must be a number, string or boolean");
  // Case errors name the group and the case, then the case-file message.
  auto m = error_of("[[group]]\nname = \"g\"\n[[group.axis]]\nkey = \"flow.pressure\"\nvalues = [-5]\n");
  EXPECT_HAS(m, "group 'g', case flow.pressure=-5");
  EXPECT_HAS(m, "flow.pressure = -5: must be > 0 (Pa)");
  EXPECT_HAS(error_of("[[axis]]\nkey = \"flow.presure\"\nvalues = [1]\n"), "did you mean 'flow.pressure'");
  EXPECT_HAS(error_of("[[group]]\nname = \"g\"\n[[group]]\nname = \"g\"\n"), "used twice");
  EXPECT_HAS(error_of("[[group]]\nmode = \"grid\"\n"), "needs name");
  EXPECT_HAS(error_of("[[axis]]\nkey = \"flow.pressure\"\nvalues = [1]\n[[group]]\nname = \"g\"\n"),
             "cannot be combined with [[group]]");
  EXPECT_HAS(error_of("[base]\npressure = 5\n"), "neither 'case' nor section.key");
  EXPECT_HAS(error_of("[base]\nflow.slip_velocity = 0.1\nflow.slip_velocity_scaled = 1\n"),
             "gives both flow.slip_velocity and flow.slip_velocity_scaled");
}

TEST(StudyCost, MatchesTheDocumentedFormula) {
  granlift::io::CaseSpec c;  // paper base: R = 3, box 0.15 x 0.15 x 0.81 m
  const auto e = st::estimate_cost(c, 2e6);
  const double pi = std::numbers::pi;
  const double di = 0.015, d = 0.005;
  const double v = 0.15 * 0.15 * 0.81 - pi * di * di * di / 6;
  const double bed = 0.58 * v / (pi * d * d * d * (1 + 0.01) / 6);
  EXPECT_NEAR(e.bed_particles, bed, 1e-6 * bed);
  EXPECT_NEAR(e.wall_particles, 2 * 0.15 * 0.15 / (d * d), 1e-9);
  EXPECT_NEAR(e.particles, bed + 1800 + 1, 1e-6 * bed);
  EXPECT_NEAR(e.steps, 8.0 / 1e-5, 1e-6);
  EXPECT_NEAR(e.particle_steps, e.particles * e.steps, 1);
  EXPECT_NEAR(e.seconds, e.particle_steps / 2e6, 1e-6);
  // The paper's 5000-350000 particles for R = 1..4 (the estimate: 6.1e3 .. 3.8e5).
  c.intruder.size_ratio = 1;
  EXPECT_NEAR(st::estimate_cost(c).particles, 6.1e3, 0.2e3);
  c.intruder.size_ratio = 4;
  EXPECT_NEAR(st::estimate_cost(c).particles, 3.8e5, 0.1e5);
  EXPECT_EQ(st::format_duration(3725), "1h 02m 05s");
  EXPECT_EQ(st::format_duration(59.4), "59s");
}

TEST(StudyExamples, PaperStudyHoldsEveryFigure) {
  const auto s = st::load_study(fs::path(GRANLIFT_TEST_SOURCE_DIR) / "examples/paper-study.toml");
  std::map<std::string, int> per_group;
  for (const auto& c : s.cases)
    for (const auto& g : c.groups) ++per_group[g];
  EXPECT_EQ(per_group["fig2"], 17);
  EXPECT_EQ(per_group["fig3"], 6);
  EXPECT_EQ(per_group["fig4a"], 27);
  EXPECT_EQ(per_group["fig4b"], 36);
  EXPECT_EQ(per_group["fig4c"], 36);
  EXPECT_EQ(per_group["fig12a-imposed"], 14);
  EXPECT_EQ(per_group["fig12a-free"], 7);
  EXPECT_EQ(per_group["figA1"], 8);
  EXPECT_EQ(per_group["material"], 18);  // (base + 8 variations) x 2 slip velocities
  bool stiff = false, free_z = false;
  for (const auto& c : s.cases) {
    if (c.spec.material.youngs_modulus == 1e9) {
      stiff = true;
      EXPECT_DOUBLE_EQ(c.spec.run.time_step, 2.5e-6);
    }
    if (c.spec.intruder.motion == granlift::io::IntruderMotion::FreeZ) free_z = true;
    EXPECT_NE(c.spec.material.poisson_ratio, 0.5);
  }
  EXPECT_TRUE(stiff);
  EXPECT_TRUE(free_z);
}

TEST(StudyExamples, SmallStudyIsSmall) {
  const auto s = st::load_study(fs::path(GRANLIFT_TEST_SOURCE_DIR) / "examples/small-study.toml");
  ASSERT_EQ(s.cases.size(), 5u);
  double total = 0;
  for (const auto& c : s.cases) {
    EXPECT_DOUBLE_EQ(c.spec.intruder.size_ratio, 1);
    total += st::estimate_cost(c.spec).seconds;
  }
  EXPECT_LT(total, 5 * 60);  // at the nominal 2e6 particle-steps/s: a few minutes
}

// Case files: defaults, overrides, the slip-velocity rule, round trips and
// one test per class of bad input (each checks the key, value and what is
// allowed appear in the single message).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "io/case.hpp"

namespace gio = granlift::io;

namespace {

// The message of the CaseError thrown by f, or "" if none was thrown.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const gio::CaseError& e) {
    return e.what();
  }
  return "";
}

std::string parse_error(const std::string& text, std::vector<std::string> sets = {}) {
  return error_of([&] { gio::parse_case(text, "t.toml", sets); });
}

#define EXPECT_HAS(msg, part) EXPECT_NE((msg).find(part), std::string::npos) << "message: " << (msg)

}  // namespace

TEST(Case, EmptyFileGivesPaperDefaults) {
  const auto c = gio::parse_case("", "empty.toml");
  EXPECT_DOUBLE_EQ(c.bed.diameter, 0.005);
  EXPECT_DOUBLE_EQ(c.bed.polydispersity, 0.10);
  EXPECT_DOUBLE_EQ(c.bed.density, 2500);
  EXPECT_DOUBLE_EQ(c.material.youngs_modulus, 5e7);
  EXPECT_DOUBLE_EQ(c.material.poisson_ratio, 0.4);
  EXPECT_DOUBLE_EQ(c.material.friction, 0.5);
  EXPECT_DOUBLE_EQ(c.material.restitution, 0.8);
  EXPECT_DOUBLE_EQ(c.intruder.size_ratio, 3);
  EXPECT_EQ(c.intruder.motion, gio::IntruderMotion::Fixed);
  EXPECT_EQ(c.intruder.rotation, gio::IntruderRotation::None);
  EXPECT_DOUBLE_EQ(c.flow.pressure, 1000);
  EXPECT_DOUBLE_EQ(c.flow.shear_rate, 5);
  EXPECT_DOUBLE_EQ(c.flow.slip_velocity, 0.1);
  EXPECT_FALSE(c.flow.slip_velocity_scaled.has_value());
  EXPECT_DOUBLE_EQ(c.domain.height, 54);
  EXPECT_DOUBLE_EQ(c.controller.gain, 0.1);
  EXPECT_DOUBLE_EQ(c.run.time_step, 1e-5);
  EXPECT_EQ(c.run.seed, 1u);
  EXPECT_EQ(c.run.threads, 0);
  EXPECT_DOUBLE_EQ(c.output.checkpoint_interval, 0.5);
}

TEST(Case, ReadsEveryKindOfValue) {
  const auto c = gio::parse_case(R"(
[bed]
diameter = 0.004
[intruder]
size_ratio = 2          # integer where a float is expected is fine
motion = "spring_z"
rotation = "imposed"
angular_velocity_scaled = -1
[flow]
pressure = 500
[run]
seed = 42
threads = 3
)",
                                 "t.toml");
  EXPECT_DOUBLE_EQ(c.bed.diameter, 0.004);
  EXPECT_DOUBLE_EQ(c.intruder.size_ratio, 2.0);
  EXPECT_EQ(c.intruder.motion, gio::IntruderMotion::SpringZ);
  EXPECT_EQ(c.intruder.rotation, gio::IntruderRotation::Imposed);
  EXPECT_DOUBLE_EQ(c.intruder.angular_velocity_scaled, -1.0);
  EXPECT_DOUBLE_EQ(c.flow.pressure, 500);
  EXPECT_EQ(c.run.seed, 42u);
  EXPECT_EQ(c.run.threads, 3);
  EXPECT_DOUBLE_EQ(c.intruder_diameter(), 0.008);
}

TEST(Case, ScaledSlipResolvesWithFinalShearRateAndSize) {
  // u_s = u*_s gamma0 (d_i + d): 2 * 10 * (4*0.005 + 0.005) = 0.5 m/s, with
  // gamma0 and R from overrides applied after the file.
  const auto c = gio::parse_case("[flow]\nslip_velocity_scaled = 2\n", "t.toml",
                                 {"flow.shear_rate=10", "intruder.size_ratio=4"});
  ASSERT_TRUE(c.flow.slip_velocity_scaled.has_value());
  EXPECT_DOUBLE_EQ(*c.flow.slip_velocity_scaled, 2.0);
  EXPECT_NEAR(c.flow.slip_velocity, 0.5, 1e-12);
  EXPECT_NEAR(c.u0(), -0.5, 1e-12);
}

TEST(Case, BothSlipFormsInOneFileIsAnError) {
  const auto m = parse_error("[flow]\nslip_velocity = 0.1\nslip_velocity_scaled = 1\n");
  EXPECT_HAS(m, "flow.slip_velocity");
  EXPECT_HAS(m, "flow.slip_velocity_scaled");
  EXPECT_HAS(m, "both");
}

TEST(Case, OverrideOfOneSlipFormReplacesTheOther) {
  auto c = gio::parse_case("[flow]\nslip_velocity_scaled = 3\n", "t.toml",
                           {"flow.slip_velocity=0.25"});
  EXPECT_FALSE(c.flow.slip_velocity_scaled.has_value());
  EXPECT_DOUBLE_EQ(c.flow.slip_velocity, 0.25);
  c = gio::parse_case("[flow]\nslip_velocity = 0.3\n", "t.toml", {"flow.slip_velocity_scaled=0.5"});
  ASSERT_TRUE(c.flow.slip_velocity_scaled.has_value());
  EXPECT_NEAR(c.flow.slip_velocity, 0.5 * 5 * 0.02, 1e-12);
}

TEST(Case, OverridesApplyInOrderAfterTheFile) {
  const auto c = gio::parse_case("[flow]\npressure = 250\n", "t.toml",
                                 {"flow.pressure=500", "flow.pressure = 2000",
                                  "intruder.motion=free_z", "intruder.rotation=\"free\""});
  EXPECT_DOUBLE_EQ(c.flow.pressure, 2000);
  EXPECT_EQ(c.intruder.motion, gio::IntruderMotion::FreeZ);
  EXPECT_EQ(c.intruder.rotation, gio::IntruderRotation::Free);
}

TEST(Case, LoadCaseReadsFileAndReportsUnreadable) {
  const auto dir = std::filesystem::temp_directory_path() / "granlift_test_case";
  std::filesystem::create_directories(dir);
  const auto path = (dir / "c.toml").string();
  std::ofstream(path) << "[flow]\npressure = 250\n";
  EXPECT_DOUBLE_EQ(gio::load_case(path).flow.pressure, 250);
  EXPECT_DOUBLE_EQ(gio::load_case(path, {"flow.pressure=300"}).flow.pressure, 300);
  auto m = error_of([&] { gio::load_case((dir / "missing.toml").string()); });
  EXPECT_HAS(m, "cannot read case file");
  EXPECT_HAS(m, "missing.toml");
  m = error_of([&] { gio::load_case(dir.string()); });
  EXPECT_HAS(m, "directory");
  // Errors inside a file name the file and line.
  std::ofstream(path) << "[flow]\n\npressure = -5\n";
  m = error_of([&] { gio::load_case(path); });
  EXPECT_HAS(m, "c.toml:3");
  EXPECT_HAS(m, "flow.pressure = -5");
}

TEST(CaseErrors, TomlSyntaxErrorNamesLine) {
  const auto m = parse_error("[flow]\npressure = 1000\nshear_rate = = 5\n");
  EXPECT_HAS(m, "t.toml:3");
  EXPECT_HAS(m, "TOML syntax error");
}

TEST(CaseErrors, UnknownSectionSuggestsClosest) {
  const auto m = parse_error("[flw]\npressure = 1000\n");
  EXPECT_HAS(m, "unknown section [flw]");
  EXPECT_HAS(m, "did you mean 'flow'");
}

TEST(CaseErrors, UnknownKeySuggestsClosest) {
  auto m = parse_error("[flow]\npresure = 1000\n");
  EXPECT_HAS(m, "unknown key 'flow.presure'");
  EXPECT_HAS(m, "did you mean 'flow.pressure'");
  // The right key in the wrong section.
  m = parse_error("[flow]\ntime_step = 1e-5\n");
  EXPECT_HAS(m, "did you mean 'run.time_step'");
  // Nothing close: list the section's keys instead.
  m = parse_error("[bed]\nzzzzzzzzzzzz = 1\n");
  EXPECT_HAS(m, "keys of [bed]: diameter, polydispersity, density");
}

TEST(CaseErrors, KeyOutsideSection) {
  const auto m = parse_error("pressure = 1000\n");
  EXPECT_HAS(m, "outside any section");
  EXPECT_HAS(m, "flow.pressure");
}

TEST(CaseErrors, WrongType) {
  auto m = parse_error("[flow]\npressure = \"high\"\n");
  EXPECT_HAS(m, "flow.pressure = \"high\": must be a number");
  m = parse_error("[run]\nthreads = 2.5\n");
  EXPECT_HAS(m, "run.threads = 2.5: must be an integer");
  m = parse_error("[run]\nseed = 3.0\n");
  EXPECT_HAS(m, "write 3");
  m = parse_error("[intruder]\nmotion = 1\n");
  EXPECT_HAS(m, "intruder.motion = 1: must be one of \"fixed\", \"free_z\", \"spring_z\"");
  m = parse_error("[bed]\ndiameter = [1, 2]\n");
  EXPECT_HAS(m, "bed.diameter = an array");
  m = parse_error("[flow]\npressure = true\n");
  EXPECT_HAS(m, "flow.pressure = true");
}

TEST(CaseErrors, BadEnumValuesListAllowed) {
  auto m = parse_error("[intruder]\nmotion = \"free\"\n");
  EXPECT_HAS(m, "intruder.motion = \"free\": must be one of \"fixed\", \"free_z\", \"spring_z\"");
  m = parse_error("[intruder]\nrotation = \"spin\"\n");
  EXPECT_HAS(m, "intruder.rotation = \"spin\": must be one of \"none\", \"free\", \"imposed\"");
}

struct RangeCase {
  const char* set;       // --set expression
  const char* expected;  // part of the message
};

class CaseRange : public ::testing::TestWithParam<RangeCase> {};

TEST_P(CaseRange, OutOfRangeIsOneClearMessage) {
  const auto& p = GetParam();
  const auto m = parse_error("", {p.set});
  EXPECT_HAS(m, p.expected);
  EXPECT_HAS(m, "--set");  // where it came from
}

INSTANTIATE_TEST_SUITE_P(
    AllKeys, CaseRange,
    ::testing::Values(
        RangeCase{"bed.diameter=0", "bed.diameter = 0: must be > 0 (m)"},
        RangeCase{"bed.polydispersity=0.5", "bed.polydispersity = 0.5: must be in [0, 0.5)"},
        RangeCase{"bed.polydispersity=-0.1", "bed.polydispersity = -0.1: must be in [0, 0.5)"},
        RangeCase{"bed.density=-1", "bed.density = -1: must be > 0 (kg/m3)"},
        RangeCase{"material.youngs_modulus=0", "material.youngs_modulus = 0: must be > 0 (Pa)"},
        RangeCase{"material.poisson_ratio=0.5", "material.poisson_ratio = 0.5: must be in [0, 0.5)"},
        RangeCase{"material.poisson_ratio=-0.1", "material.poisson_ratio = -0.1"},
        RangeCase{"material.friction=-0.1", "material.friction = -0.1: must be >= 0"},
        RangeCase{"material.restitution=0", "material.restitution = 0: must be in (0, 1]"},
        RangeCase{"material.restitution=1.01", "material.restitution = 1.01: must be in (0, 1]"},
        RangeCase{"intruder.size_ratio=0.4", "intruder.size_ratio = 0.4: must be >= 0.5"},
        RangeCase{"intruder.spring_stiffness=0", "intruder.spring_stiffness = 0: must be > 0"},
        RangeCase{"intruder.angular_velocity_scaled=1", "rotation = \"imposed\""},
        RangeCase{"flow.pressure=-5", "flow.pressure = -5: must be > 0 (Pa)"},
        RangeCase{"flow.shear_rate=0", "flow.shear_rate = 0: must be > 0 (1/s; 0 makes I = 0"},
        RangeCase{"flow.slip_velocity=nan", "flow.slip_velocity = nan: must be a finite number"},
        RangeCase{"controller.gain=-1", "controller.gain = -1: must be >= 0"},
        RangeCase{"controller.exclusion_radius=-1", "controller.exclusion_radius = -1: must be >= 0"},
        RangeCase{"domain.length=5", "domain.length = 5: must be >= 6 intruder diameters"},
        RangeCase{"domain.width=1", "domain.width = 1: must be >= 6"},
        RangeCase{"domain.height=6", "domain.height = 6: must be >="},
        RangeCase{"run.time_step=0", "run.time_step = 0: must be > 0 (s)"},
        RangeCase{"run.time_step=2e-5", "run.time_step = 2e-05: must be <= 0.2 t_R"},
        RangeCase{"run.pressure_time=-1", "run.pressure_time = -1: must be >= 0 (s)"},
        RangeCase{"run.settle_time=-1", "run.settle_time = -1: must be >= 0 (s)"},
        RangeCase{"run.measure_time=0", "run.measure_time = 0: must be > 0 (s)"},
        RangeCase{"run.sample_interval=0", "run.sample_interval = 0: must be > 0 (s)"},
        RangeCase{"run.sample_interval=5", "run.sample_interval = 5: must be <= run.measure_time"},
        RangeCase{"run.sample_interval=1e-6", "must be >= run.time_step"},
        RangeCase{"run.threads=-1", "run.threads = -1: must be >= 0"},
        RangeCase{"run.seed=-1", "run.seed"},
        RangeCase{"output.checkpoint_interval=-1", "output.checkpoint_interval = -1: must be >= 0"},
        RangeCase{"output.snapshot_interval=-1", "output.snapshot_interval = -1: must be >= 0"}));

TEST(CaseErrors, RayleighLimitTracksMaterial) {
  // Paper case: r_min = 2.25 mm, G = E/2.8, t_R = 88.8 us, so 1e-5 s passes;
  // E = 1e9 Pa gives t_R = 19.9 us and the default 1e-5 s fails.
  EXPECT_NO_THROW(gio::parse_case("", "t.toml"));
  const auto m = parse_error("[material]\nyoungs_modulus = 1e9\n");
  EXPECT_HAS(m, "run.time_step = 1e-05: must be <= 0.2 t_R = 3.971e-06");
  EXPECT_HAS(m, "[default value]");
  EXPECT_NO_THROW(gio::parse_case("[material]\nyoungs_modulus = 1e9\n[run]\ntime_step = 2e-6\n", "t"));
}

TEST(CaseErrors, DomainWithoutControllerOnlyNeedsIntruderShell) {
  // gain = 0: the exclusion sphere no longer constrains the box.
  EXPECT_NO_THROW(gio::parse_case("[controller]\ngain = 0\n[domain]\nlength = 3\nwidth = 3\nheight = 4\n", "t"));
  EXPECT_HAS(parse_error("[controller]\ngain = 0\n[domain]\nlength = 1.2\n"), "domain.length = 1.2");
}

TEST(CaseErrors, BadSetExpressions) {
  EXPECT_HAS(parse_error("", {"flow.pressure"}), "expected section.key=value");
  EXPECT_HAS(parse_error("", {"pressure=5"}), "'pressure' is not section.key");
  EXPECT_HAS(parse_error("", {"a.b.c=5"}), "is not section.key");
  EXPECT_HAS(parse_error("", {"flow.pressure="}), "empty value for flow.pressure");
  EXPECT_HAS(parse_error("", {"flow.presure=5"}), "did you mean 'flow.pressure'");
  EXPECT_HAS(parse_error("", {"flw.pressure=5"}), "did you mean 'flow'");
  EXPECT_HAS(parse_error("", {"flow.pressure=abc"}), "flow.pressure = \"abc\": must be a number");
  EXPECT_HAS(parse_error("", {"intruder.motion=sideways"}), "intruder.motion = \"sideways\"");
}

TEST(CaseErrors, ValidateCaseIsSeparatelyCallable) {
  gio::CaseSpec c;
  EXPECT_NO_THROW(gio::validate_case(c));
  c.flow.pressure = -5;
  EXPECT_EQ(error_of([&] { gio::validate_case(c); }), "flow.pressure = -5: must be > 0 (Pa)");
  c = {};
  c.flow.slip_velocity_scaled = 2.0;  // inconsistent with slip_velocity = 0.1
  EXPECT_HAS(error_of([&] { gio::validate_case(c); }), "must equal slip_velocity_scaled");
}

TEST(CaseRoundTrip, TomlAndJsonReproduceTheCase) {
  for (const std::vector<std::string>& sets :
       {std::vector<std::string>{},
        {"flow.slip_velocity_scaled=2.5", "intruder.size_ratio=1", "intruder.motion=spring_z",
         "intruder.rotation=imposed", "intruder.angular_velocity_scaled=-1", "run.seed=12345",
         "bed.polydispersity=0.0", "material.restitution=0.99", "run.time_step=3.3e-6"}}) {
    const auto c = gio::parse_case("", "t", sets);
    const auto j = gio::case_to_json(c);
    const auto toml = gio::case_to_toml(c);
    const auto back = gio::parse_case(toml, "roundtrip.toml");
    EXPECT_EQ(gio::case_to_json(back), j) << toml;
    EXPECT_EQ(gio::case_to_json(gio::case_from_json(j)), j);
  }
}

TEST(CaseRoundTrip, JsonHasEverySectionAndKey) {
  const auto j = gio::case_to_json(gio::parse_case("[flow]\nslip_velocity_scaled = 1\n", "t"));
  for (const char* sec : {"bed", "material", "intruder", "flow", "domain", "controller", "run", "output"})
    EXPECT_TRUE(j.contains(sec)) << sec;
  EXPECT_EQ(j["intruder"]["motion"], "fixed");
  EXPECT_EQ(j["run"]["seed"], 1);
  EXPECT_DOUBLE_EQ(j["flow"]["slip_velocity"].get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(j["flow"]["slip_velocity_scaled"].get<double>(), 1.0);
  EXPECT_FALSE(gio::case_to_json(gio::CaseSpec{})["flow"].contains("slip_velocity_scaled"));
  EXPECT_EQ(j["run"].size(), 9u);  // with target_sem and max_measure_time
  EXPECT_DOUBLE_EQ(j["run"]["target_sem"].get<double>(), 0.0);
}

TEST(CaseExamples, PaperBaseIsThePaperCase) {
  const auto c = gio::load_case(std::string(GRANLIFT_TEST_SOURCE_DIR) + "/examples/paper-base.toml");
  EXPECT_EQ(gio::case_to_json(c), gio::case_to_json(gio::CaseSpec{}));
}

TEST(CaseErrors, StructuralMistakes) {
  EXPECT_HAS(parse_error("[[bed]]\ndiameter = 0.005\n"), "[[bed]] is an array of tables");
  EXPECT_HAS(parse_error("[flow.pressure]\nx = 1\n"), "flow.pressure = a table: must be a number");
  EXPECT_HAS(parse_error("[run]\nthreads = 99999999999\n"), "run.threads = 99999999999");
  EXPECT_HAS(error_of([] { gio::case_from_json(nlohmann::json::array()); }), "must be a JSON object");
  EXPECT_HAS(error_of([] { gio::case_from_json({{"flow", {{"pressure", -1}}}}); }),
             "flow.pressure = -1: must be > 0");
}

TEST(CaseKeys, EveryKeyInFileOrder) {
  const auto k = gio::case_keys();
  ASSERT_GE(k.size(), 31u);
  EXPECT_EQ(k.front(), "bed.diameter");
  EXPECT_EQ(std::count(k.begin(), k.end(), "flow.slip_velocity_scaled"), 1);
  // Every key is in the JSON view (slip_velocity_scaled only when given).
  const auto j = gio::case_to_json(gio::parse_case("[flow]\nslip_velocity_scaled = 1\n", "t"));
  for (const auto& full : k) {
    const auto dot = full.find('.');
    EXPECT_TRUE(j[full.substr(0, dot)].contains(full.substr(dot + 1))) << full;
  }
}

TEST(CaseErrors, AdaptiveAveragingKeysAreChecked) {
  auto m = parse_error("[run]\ntarget_sem = -0.1\n");
  EXPECT_HAS(m, "run.target_sem");
  EXPECT_HAS(m, "must be >= 0");
  m = parse_error("[run]\nmeasure_time = 4\ntarget_sem = 0.05\nmax_measure_time = 2\n");
  EXPECT_HAS(m, "run.max_measure_time");
  EXPECT_HAS(m, "must be >= run.measure_time = 4 s");
  EXPECT_EQ(parse_error("[run]\ntarget_sem = 0.05\nmax_measure_time = 16\n"), "");
}

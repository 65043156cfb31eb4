// Claims judged against a hand-written study directory: known pass, fail,
// not run (missing case, column, table) and not-measurable verdicts, and the
// pages they give.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "report/claims.hpp"
#include "report/evaluate.hpp"
#include "report/render.hpp"

namespace granlift::report {
namespace {

namespace fs = std::filesystem;

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A 1x1 PNG, for a figure to embed.
const unsigned char kPng[] = {
    0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48, 0x44, 0x52,
    0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x01, 0x08, 0x02, 0x00, 0x00, 0x00, 0x90, 0x77, 0x53,
    0xde, 0x00, 0x00, 0x00, 0x0c, 0x49, 0x44, 0x41, 0x54, 0x08, 0xd7, 0x63, 0xf8, 0xcf, 0xc0, 0x00,
    0x00, 0x03, 0x01, 0x01, 0x00, 0x18, 0xdd, 0x8d, 0xb0, 0x00, 0x00, 0x00, 0x00, 0x49, 0x45, 0x4e,
    0x44, 0xae, 0x42, 0x60, 0x82};

const char* kResults =
    "name,status,groups,case.flow.shear_rate,case.flow.pressure,case.intruder.size_ratio,"
    "case.intruder.motion,case.intruder.rotation,case.intruder.angular_velocity_scaled,"
    "case.flow.slip_velocity_scaled,measure.lift.mean,measure.lift.sem,scaled.lift,scaled.lift_sem\n"
    "u0,done,g,5,1000,3,fixed,none,0,0,0.005,0.01,0.05,0.1\n"
    "u1,done,g,5,1000,3,fixed,none,0,1,0.1,0.01,1.0,0.1\n"
    "u3,done,g,5,1000,3,fixed,none,0,3,0,0.01,0.0,0.1\n"
    "um1,done,g,5,1000,3,fixed,none,0,-1,-0.09,0.01,-0.9,0.1\n"
    "u5,pending,g,5,1000,3,fixed,none,0,5,,,,\n"
    "p500,done,p,5,500,3,fixed,none,0,1,0.3,0.01,3,0.1\n"
    "p1000,done,p;g2,5,1000,3,fixed,none,0,1,0.5,0.01,5,0.1\n"
    "p2000,done,p,5,2000,3,fixed,none,0,1,0.4,0.01,4,0.1\n";

const char* kFits =
    "shear_rate,pressure,size_ratio,motion,rotation,angular_velocity_scaled,lift_max_scaled,"
    "lift_max_scaled_sem,zero_crossing_slip_scaled,zero_crossing_slip_scaled_sem\n"
    "5,1000,3,fixed,none,0,1.1,0.05,3.1,0.1\n"
    "5,500,3,fixed,none,0,0.7,0.05,2.9,0.1\n";

const char* kClaims = R"(
[[claim]]
id = "pass-value"
figure = "fig2"
paper_figure = "2"
statement = "peak"
group = "g"
where = ["flow.slip_velocity_scaled = 1"]
quantity = "scaled.lift"
paper = 1
tolerance = 0.3
justification = "j"

[[claim]]
id = "fail-value"
figure = "fig2"
statement = "too high"
group = "g"
where = ["flow.slip_velocity_scaled = 1"]
quantity = "scaled.lift"
band = [2, 3]
justification = "j"

[[claim]]
id = "notrun-case"
figure = "fig2"
statement = "needs the pending case"
group = "g"
where = ["flow.slip_velocity_scaled >= 3"]
quantity = "scaled.lift"
below = 0
justification = "j"

[[claim]]
id = "notrun-column"
figure = "fig6"
statement = "needs a column"
group = "g"
where = ["flow.slip_velocity_scaled = 1"]
quantity = "drag_law.drag_coefficient * drag_law.reynolds"
band = [8, 24]
justification = "j"

[[claim]]
id = "pass-antisymmetry"
figure = "fig2"
statement = "antisymmetric"
kind = "paired"
group = "g"
where = ["flow.slip_velocity_scaled < 0"]
quantity = "scaled.lift"
against = { group = "g", where = ["flow.slip_velocity_scaled = 1"] }
match = ["flow.slip_velocity_scaled"]
mirror = true
combine = "sum"
band = [0, 0]
justification = "j"

[[claim]]
id = "fail-monotonic"
figure = "fig4"
statement = "lift rises with P0"
kind = "monotonic"
group = "p"
quantity = "measure.lift.mean"
along = "flow.pressure"
above = 0
justification = "j"

[[claim]]
id = "pass-fits"
figure = "fig5"
statement = "peak from fits"
source = "fits"
group = "g2"
quantity = "lift_max_scaled"
paper = 1
tolerance = 0.3
justification = "j"

[[claim]]
id = "fail-spread"
figure = "fig5"
statement = "collapse"
kind = "spread"
group = "p"
quantity = "scaled.lift"
match = ["flow.slip_velocity_scaled"]
band = [0, 0.3]
justification = "j"

[[claim]]
id = "notrun-fluid"
figure = "fig11c"
statement = "fluid"
source = "fluid"
quantity = "lift"
below = 0
justification = "j"

[[claim]]
id = "later"
figure = "fig9"
statement = "void"
kind = "not_measurable_yet"
missing = "a trailing-side packing fraction"
)";

class SyntheticStudy : public ::testing::Test {
 protected:
  void SetUp() override {
    char t[] = "/tmp/granlift-report-test-XXXXXX";
    ASSERT_NE(::mkdtemp(t), nullptr);
    dir = t;
    write(dir / "results.csv", kResults);
    write(dir / "fits.csv", kFits);
    claims = parse_claims(kClaims, "synthetic.toml");
    data = load_study_data(dir);
    results = evaluate(claims, data);
  }
  void TearDown() override { fs::remove_all(dir); }
  const ClaimResult& get(const std::string& id) {
    for (const auto& r : results)
      if (r.claim->id == id) return r;
    throw std::runtime_error("no claim " + id);
  }
  static bool any_reason(const ClaimResult& r, const std::string& s) {
    for (const auto& w : r.reasons)
      if (w.find(s) != std::string::npos) return true;
    return false;
  }
  fs::path dir;
  ClaimsFile claims;
  StudyData data;
  std::vector<ClaimResult> results;
};

TEST_F(SyntheticStudy, Verdicts) {
  EXPECT_EQ(get("pass-value").verdict, Verdict::Pass);
  ASSERT_TRUE(get("pass-value").value);
  EXPECT_DOUBLE_EQ(get("pass-value").value->value, 1.0);
  EXPECT_DOUBLE_EQ(get("pass-value").value->se, 0.1);
  EXPECT_EQ(get("fail-value").verdict, Verdict::Fail);
  EXPECT_EQ(get("pass-antisymmetry").verdict, Verdict::Pass);
  EXPECT_NEAR(get("pass-antisymmetry").value->value, 0.1, 1e-12);
  EXPECT_NEAR(get("pass-antisymmetry").value->se, std::hypot(0.1, 0.1), 1e-12);
  // 0.3 -> 0.5 -> 0.4: the second step falls.
  EXPECT_EQ(get("fail-monotonic").verdict, Verdict::Fail);
  EXPECT_NEAR(get("fail-monotonic").value->value, -0.1, 1e-12);
  EXPECT_EQ(get("fail-spread").verdict, Verdict::Fail);
  EXPECT_NEAR(get("fail-spread").value->value, 2.0, 1e-12);
  EXPECT_EQ(get("later").verdict, Verdict::NotMeasurableYet);
}

TEST_F(SyntheticStudy, FitsRowsFollowTheGroupsDataSet) {
  const auto& r = get("pass-fits");
  EXPECT_EQ(r.verdict, Verdict::Pass);
  ASSERT_EQ(r.items.size(), 1u);  // the P0 = 500 data set is not in group g2
  EXPECT_DOUBLE_EQ(r.value->value, 1.1);
  EXPECT_DOUBLE_EQ(r.value->se, 0.05);
}

TEST_F(SyntheticStudy, NotRunSaysWhatIsMissing) {
  const auto& c = get("notrun-case");
  EXPECT_EQ(c.verdict, Verdict::NotRun);
  ASSERT_EQ(c.missing.size(), 1u);
  EXPECT_EQ(c.missing[0].name, "u5");
  EXPECT_EQ(c.missing[0].status, "pending");
  EXPECT_EQ(c.needed, 2);
  EXPECT_TRUE(c.partial);  // u3 is there
  const auto& col = get("notrun-column");
  EXPECT_EQ(col.verdict, Verdict::NotRun);
  EXPECT_TRUE(any_reason(col, "no column 'drag_law.drag_coefficient', 'drag_law.reynolds'"));
  const auto& fl = get("notrun-fluid");
  EXPECT_EQ(fl.verdict, Verdict::NotRun);
  EXPECT_TRUE(any_reason(fl, "no fluid/fluid.csv"));
}

TEST_F(SyntheticStudy, StudyGivesMissingCasesWithParticleSteps) {
  write(dir / "s.toml", "[[axis]]\nkey = \"flow.slip_velocity_scaled\"\nvalues = [0, 1]\n");
  const auto d = load_study_data(dir, dir / "s.toml");
  ASSERT_TRUE(d.study);
  const auto f = parse_claims(R"([[claim]]
id = "x"
figure = "fig2"
statement = "s"
where = ["flow.slip_velocity_scaled = 1"]
quantity = "scaled.lift"
above = 0
justification = "j"
)", "x.toml");
  const auto r = evaluate(f, d);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].verdict, Verdict::NotRun);
  ASSERT_EQ(r[0].missing.size(), 1u);
  EXPECT_EQ(r[0].missing[0].status, "absent");
  EXPECT_GT(r[0].missing[0].particle_steps, 1e9);  // the paper box: ~1e11
  EXPECT_DOUBLE_EQ(r[0].missing_particle_steps, r[0].missing[0].particle_steps);
}

TEST_F(SyntheticStudy, PairedAgainstTheFluidMatchesOnTheSlipVelocity) {
  // Two granular cases (u_s = 0.1, 0.3 m/s) against the fluid solution at
  // the same u_s; the fluid row at 0.2 m/s has no granular partner.
  write(dir / "results.csv",
        "name,status,groups,case.intruder.size_ratio,case.flow.slip_velocity,"
        "neighbourhood.abs_tau_z\n"
        "a,done,r3,3,0.1,0.02\n"
        "b,done,r3,3,0.30000000000000004,0.06\n");
  write(dir / "fluid" / "fluid.csv",
        "slip_velocity,slip_scaled,abs_tau_z\n0.1,1,0.1\n0.2,2,0.2\n0.3,3,0.2\n");
  const auto d = load_study_data(dir);
  const auto f = parse_claims(R"([[claim]]
id = "ratio"
figure = "fig14"
statement = "s"
kind = "paired"
group = "r3"
quantity = "neighbourhood.abs_tau_z"
against = { source = "fluid", quantity = "abs_tau_z" }
match = ["flow.slip_velocity"]
combine = "ratio"
over = "min"
band = [0.1, 0.25]
justification = "j"
)", "x.toml");
  const auto r = evaluate(f, d);
  ASSERT_EQ(r.size(), 1u);
  ASSERT_EQ(r[0].items.size(), 2u);
  EXPECT_NEAR(r[0].items[0].m.value, 0.2, 1e-12);  // 0.02 / 0.1
  EXPECT_NEAR(r[0].items[1].m.value, 0.3, 1e-12);  // 0.06 / 0.2
  EXPECT_NEAR(r[0].value->value, 0.2, 1e-12);      // the smaller
  EXPECT_EQ(r[0].verdict, Verdict::Pass);
  // No fluid table: not run, saying which table.
  fs::remove(dir / "fluid" / "fluid.csv");
  const auto r2 = evaluate(f, load_study_data(dir));
  EXPECT_EQ(r2[0].verdict, Verdict::NotRun);
  EXPECT_TRUE(any_reason(r2[0], "no fluid/fluid.csv"));
  // A group for the fluid side is refused.
  EXPECT_THROW(parse_claims(R"([[claim]]
id = "x"
figure = "f"
statement = "s"
kind = "paired"
quantity = "q"
against = { source = "fluid", group = "g" }
band = [0, 1]
justification = "j"
)", "x.toml"), ClaimsError);
}

TEST_F(SyntheticStudy, ShiftRatioCombinesThreeSets) {
  // F(+1) = 1.3, F(0) = 1.0, F(-1) = 0.9 at u*_s = 3: (1.3 - 1) / (1 - 0.9) = 3.
  write(dir / "results.csv",
        "name,status,groups,case.intruder.angular_velocity_scaled,case.flow.slip_velocity_scaled,"
        "scaled.lift,scaled.lift_sem\n"
        "p,done,rot,1,3,1.3,0.01\n"
        "m,done,rot,-1,3,0.9,0.01\n"
        "z,done,base,0,3,1.0,0.02\n");
  const auto d = load_study_data(dir);
  const auto f = parse_claims(R"([[claim]]
id = "asym"
figure = "fig12a"
statement = "s"
kind = "paired"
group = "rot"
where = ["intruder.angular_velocity_scaled = 1"]
quantity = "scaled.lift"
against = { group = "base" }
also = { group = "rot", where = ["intruder.angular_velocity_scaled = -1"] }
match = ["flow.slip_velocity_scaled"]
combine = "shift_ratio"
band = [2, 3]
justification = "j"
)", "x.toml");
  const auto r = evaluate(f, d);
  ASSERT_EQ(r[0].items.size(), 1u);
  EXPECT_NEAR(r[0].value->value, 3.0, 1e-9);
  // d/da = 1/t, d/db = -(a - c)/t^2, d/dc = s/t^2 with s = 0.3, t = 0.1.
  EXPECT_NEAR(r[0].value->se, std::sqrt(std::pow(0.01 / 0.1, 2) + std::pow(0.02 * 0.4 / 0.01, 2) +
                                        std::pow(0.01 * 0.3 / 0.01, 2)),
              1e-9);
  EXPECT_EQ(r[0].verdict, Verdict::Pass);
  const char* head = "[[claim]]\nid = \"x\"\nfigure = \"f\"\nstatement = \"s\"\nkind = \"paired\"\n"
                     "quantity = \"q\"\nagainst = { group = \"g\" }\nband = [0, 1]\njustification = \"j\"\n";
  EXPECT_THROW(parse_claims(std::string(head) + "combine = \"shift_ratio\"\n", "x.toml"), ClaimsError);
  EXPECT_THROW(parse_claims(std::string(head) + "also = { group = \"h\" }\n", "x.toml"), ClaimsError);
}

TEST_F(SyntheticStudy, MalformedTableIsAnError) {
  write(dir / "fits.csv", "a,b\n1,2,3\n");
  try {
    load_study_data(dir);
    FAIL() << "no error";
  } catch (const TableError& e) {
    EXPECT_NE(std::string(e.what()).find("fits.csv:2: 3 fields, but the header has 2"), std::string::npos)
        << e.what();
  }
}

PageInputs page(const ClaimsFile& c, const StudyData& d, const std::vector<ClaimResult>& r,
                const fs::path& figdir) {
  PageInputs in;
  in.claims = &c;
  in.data = &d;
  in.results = &r;
  in.figures = find_figures(figdir);
  in.figures_note = "test figures";
  return in;
}

TEST_F(SyntheticStudy, HtmlIsSelfContained) {
  write(dir / "figs" / "fig2_lift_vs_slip.png",
        std::string(reinterpret_cast<const char*>(kPng), sizeof kPng));
  const std::string html = render_html(page(claims, data, results, dir / "figs"));
  EXPECT_NE(html.find("data:image/png;base64,"), std::string::npos);
  EXPECT_NE(html.find("pass-value"), std::string::npos);
  EXPECT_NE(html.find("not measurable yet"), std::string::npos);
  EXPECT_NE(html.find("<code>u5</code>"), std::string::npos);  // the case to run
  // Every src is embedded data and every href a fragment of this page.
  const std::regex attr(R"re((src|href)\s*=\s*"([^"]*)")re", std::regex::icase);
  int n = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), attr); it != std::sregex_iterator(); ++it) {
    const std::string kind = (*it)[1], v = (*it)[2];
    ++n;
    if (kind == "src") EXPECT_EQ(v.rfind("data:", 0), 0u) << v;
    else EXPECT_EQ(v.rfind("#", 0), 0u) << v;
  }
  EXPECT_GT(n, 5);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("@import"), std::string::npos);
  const std::string md = render_markdown(page(claims, data, results, dir / "figs"), dir, true);
  EXPECT_NE(md.find("| pass-value | 2 | peak |"), std::string::npos) << md.substr(0, 2000);
  EXPECT_NE(md.find("](figs/fig2_lift_vs_slip.png)"), std::string::npos);
}

TEST_F(SyntheticStudy, PagesCarryTheirStamp) {
  auto in = page(claims, data, results, dir / "figs");
  in.stamp = "Made 2026-12-21 by granlift 9.9 with `granlift report x`.";
  EXPECT_NE(render_markdown(in, dir, false).find(in.stamp), std::string::npos);
  EXPECT_NE(render_html(in).find("granlift 9.9 with `granlift report x`"), std::string::npos);
}

TEST(Base64, KnownValues) {
  EXPECT_EQ(base64(""), "");
  EXPECT_EQ(base64("f"), "Zg==");
  EXPECT_EQ(base64("fo"), "Zm8=");
  EXPECT_EQ(base64("foo"), "Zm9v");
  EXPECT_EQ(base64("foobar"), "Zm9vYmFy");
}

// The page in a real browser: chromium's screenshot of the report must be
// much larger than its screenshot of an empty page (a blank PNG compresses
// to almost nothing). tests/report/setup_chromium.sh installs chromium.
std::string find_chromium() {
  if (const char* c = std::getenv("GRANLIFT_CHROMIUM"); c && *c) return c;
  for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser"})
    if (::access(p, X_OK) == 0) return p;
  return {};
}

std::uintmax_t screenshot(const std::string& chromium, const fs::path& html, const fs::path& png,
                          const fs::path& dir) {
  const fs::path profile = dir / ("profile-" + png.stem().string());
  const std::string cmd =
      "timeout 180 " + chromium +
      " --headless --no-sandbox --disable-gpu --disable-background-networking "
      "--disable-component-update --disable-sync --no-first-run --user-data-dir=" +
      profile.string() + " --screenshot=" + png.string() + " --window-size=1200,2000 file://" +
      html.string() + " >" + (dir / "chromium.log").string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(rc, 0) << cmd << "\n" << slurp(dir / "chromium.log");
  std::error_code ec;
  return fs::exists(png, ec) ? fs::file_size(png, ec) : 0;
}

TEST_F(SyntheticStudy, HtmlInBrowser) {
  const std::string chromium = find_chromium();
  if (chromium.empty())
    GTEST_SKIP() << "chromium not installed (run tests/report/setup_chromium.sh, or set "
                    "GRANLIFT_CHROMIUM): the browser check of report.html is skipped";
  write(dir / "figs" / "fig2_lift_vs_slip.png",
        std::string(reinterpret_cast<const char*>(kPng), sizeof kPng));
  write(dir / "report.html", render_html(page(claims, data, results, dir / "figs")));
  write(dir / "blank.html", "<!DOCTYPE html><html><body></body></html>\n");
  const auto blank = screenshot(chromium, dir / "blank.html", dir / "blank.png", dir);
  const auto full = screenshot(chromium, dir / "report.html", dir / "report.png", dir);
  ASSERT_GT(blank, 0u) << "no screenshot of the blank page";
  ASSERT_GT(full, 0u) << "no screenshot of the report";
  EXPECT_GT(full, 3 * blank) << "report screenshot " << full << " bytes vs blank " << blank
                             << " bytes: the page looks empty";
}

}  // namespace
}  // namespace granlift::report

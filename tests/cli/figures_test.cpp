// `granlift figures`: runs the real binary on a synthetic study written here
// and checks every figure file; also runs the python unit tests
// (python/tests). Skipped when no python3 with matplotlib is installed.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "../common/cli_support.hpp"

namespace fs = std::filesystem;

namespace {

struct Result {
  int rc = -1;
  std::string out;
};

// Runs a shell command, stdout+stderr captured.
Result run(const std::string& cmd) {
  const auto c = ::granlift::test_support::capture(cmd);
  return {c.rc, c.out};
}

bool have_matplotlib() {
  for (const char* py : {"/usr/bin/python3", "python3"}) {
    if (run(std::string(py) + " -c 'import matplotlib, numpy'").rc == 0) return true;
  }
  return false;
}

std::string python_with_matplotlib() {
  for (const char* py : {"/usr/bin/python3", "python3"}) {
    if (run(std::string(py) + " -c 'import matplotlib, numpy'").rc == 0) return py;
  }
  return {};
}

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

class TempDir {
 public:
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "granlift_figtest_XXXXXX").string();
    path_ = mkdtemp(tmpl.data());
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// A synthetic study in the shape of the paper: F*_L = C u(1 - u/3) e^{-u/2}
// (maximum 1 at u* = 1, zero at u* = 3), Stokes-like drag, free_z
// trajectories, spring and rotating sets.
class Synth {
 public:
  explicit Synth(fs::path dir) : dir_(std::move(dir)) { fs::create_directories(dir_); }

  void add(const std::string& name, double R, double P0, double g, double uss,
           const std::string& motion = "fixed", const std::string& rotation = "none",
           double w0 = 0.0) {
    const double d = 0.005, rho = 2500, di = R * d;
    const double vs = g * (di + d), fs_ = P0 * (di + d) * (di + d) / 4;
    const double us = uss * vs;
    const double I = g * d / std::sqrt(P0 / rho);
    const double mu = 0.36 + 0.55 / (0.73 / I + 1);
    const double eta = mu * P0 / g;
    double fstar = 2.4730 * uss * (1 - uss / 3) * std::exp(-uss / 2);
    if (rotation == "imposed") fstar += 0.35 * w0;
    const double F = fstar * fs_;
    const double Fd = -2.0 * M_PI * eta * di * us;
    const double omega = rotation == "free" ? 0.5 * g * (1 - uss) : w0 * g;
    const double k = 200.0;
    const double z = motion == "spring_z" ? F / k : 0.0;
    const double Fe = 0.03 * fs_, Fde = 0.02 * std::abs(Fd) + 1e-4;
    // The summary's derived columns, as granlift run defines them (paper
    // Sec. 3.1-3.2); empty where undefined (u_s = 0).
    const double cd = us != 0 ? 8.0 / (rho * M_PI * di * di * us * us) : NAN;
    auto num = [](double v) {
      std::ostringstream o;
      o.precision(10);
      if (std::isfinite(v)) o << v;
      return o.str();
    };
    std::ostringstream r;
    r.precision(10);
    r << name << ",ok," << d << ",2500," << R << "," << motion << "," << k << "," << rotation
      << "," << w0 << "," << P0 << "," << g << "," << us << "," << F << "," << Fe << "," << Fd
      << "," << Fde << "," << omega << "," << 0.02 * g << "," << z << "," << 1e-5 << ","
      << (motion == "spring_z" ? num(k * z) + "," + num(k * 1e-5) : std::string(",")) << ","
      << fstar << ",0.03," << uss << "," << omega / g << ","
      << num(Fd != 0 ? -F / Fd : NAN) << ","
      << num(Fd != 0 ? std::hypot(Fe / Fd, F * Fde / (Fd * Fd)) : NAN) << "," << I << "," << di
      << "," << vs << "," << fs_ << "," << num(rho * di * std::abs(us) / eta) << ","
      << num(cd * std::abs(Fd)) << "," << num(cd * Fde) << ",20000\n";
    if (motion == "fixed" && rotation == "none") {
      // F*_L has its maximum 2.4730 * 1 * (2/3) e^{-1/2} = 1.0000 at u* = 1
      // and its zero at u* = 3: the fits the C++ gather would write.
      auto& f = fits_[{g, P0, R}];
      f.I = I;
      f.vs = vs;
      f.fs = fs_;
      ++f.points;
    }
    rows_ += r.str();
    if (motion == "free_z") write_trajectory(name, uss, di + d);
  }

  void write() const {
    std::ofstream f(dir_ / "results.csv");
    f << "name,status,case.bed.diameter,case.bed.density,case.intruder.size_ratio,"
         "case.intruder.motion,case.intruder.spring_stiffness,case.intruder.rotation,"
         "case.intruder.angular_velocity_scaled,case.flow.pressure,case.flow.shear_rate,"
         "case.flow.slip_velocity,measure.lift.mean,measure.lift.sem,measure.drag.mean,"
         "measure.drag.sem,measure.angular_velocity.mean,measure.angular_velocity.sem,"
         "measure.intruder_z.mean,measure.intruder_z.sem,measure.spring_lift.mean,"
         "measure.spring_lift.sem,scaled.lift,scaled.lift_sem,scaled.slip,"
         "scaled.angular_velocity,scaled.lift_to_drag,scaled.lift_to_drag_sem,"
         "derived.inertial_number,derived.intruder_diameter,derived.slip_scale,"
         "derived.lift_scale,drag_law.reynolds,drag_law.drag_coefficient,"
         "drag_law.drag_coefficient_sem,particles.total\n"
      << rows_;
    std::ofstream ft(dir_ / "fits.csv");
    ft << "set,shear_rate,pressure,size_ratio,motion,rotation,angular_velocity_scaled,"
          "inertial_number,points,lift_max_scaled,lift_max_scaled_sem,slip_at_lift_max_scaled,"
          "slip_at_lift_max_scaled_sem,zero_crossing_slip_scaled,zero_crossing_slip_scaled_sem,"
          "lift_max,lift_max_sem,zero_crossing_slip,zero_crossing_slip_sem,fit_note\n";
    ft.precision(10);
    int n = 0;
    for (const auto& [key, f] : fits_)
      ft << "set" << n++ << "," << key[0] << "," << key[1] << "," << key[2] << ",fixed,none,0,"
         << f.I << "," << f.points << ",1,0.02,1,0.05,3,0.04," << f.fs << "," << 0.02 * f.fs << ","
         << 3 * f.vs << "," << 0.04 * f.vs << ",\n";
  }

  void write_fluid() const {
    fs::create_directories(dir_ / "fluid");
    std::ofstream f(dir_ / "fluid" / "fluid.csv");
    f << "slip_velocity,slip_scaled,lift,drag,torque_y,lift_leading_hemisphere,"
         "lift_positive_pressure\n";
    for (double u : {0.0, 0.1, 0.2, 0.3, 0.5}) {
      f << u << "," << u / 0.1 << "," << -0.26 * u / (1 + 1.3 * u) << "," << -10.98 * u
        << ",0.002,0.0687," << 0.0858 * (1 - std::exp(-u / 0.12)) << "\n";
    }
  }

 private:
  void write_trajectory(const std::string& name, double uss, double scale) const {
    fs::create_directories(dir_ / "cases" / name);
    std::ofstream f(dir_ / "cases" / name / "timeseries.csv");
    f << "time,phase,intruder_fx,intruder_fy,intruder_fz,intruder_ty,intruder_z,intruder_wy\n";
    for (int i = 0; i <= 400; ++i) {
      const double t = 0.02 * i;
      const char* phase = t < 2 ? "pressure" : (t < 4 ? "settle" : "measure");
      const double s = std::max(0.0, t - 4);
      const double zs = uss <= 3 ? uss * (1 - std::exp(-s / 0.8)) : -1.5 * (uss - 2.5) * s * s;
      f << t << "," << phase << ",-0.5,0,0.01,0," << zs * scale << ",0\n";
    }
  }

  struct Fit {
    double I = 0, vs = 0, fs = 0;
    int points = 0;
  };
  fs::path dir_;
  std::string rows_;
  std::map<std::array<double, 3>, Fit> fits_;  // (gamma0, P0, R) of the fixed sets
};

void full_study(const fs::path& dir) {
  Synth s(dir);
  const std::vector<double> us = {0, 0.1, 0.2, 0.5, 0.75, 1, 1.5, 2, 2.5, 3, 3.5, 4, 5};
  const std::vector<std::array<double, 3>> sets = {
      {3, 1000, 5}, {3, 1000, 2.5}, {3, 1000, 10}, {3, 250, 5}, {3, 2000, 5}, {2, 1000, 5},
      {4, 1000, 5}};
  int n = 0;
  for (const auto& p : sets)
    for (double u : us) s.add("s" + std::to_string(n++), p[0], p[1], p[2], u);
  for (double u : {0.0, 1.0, 2.0, 3.0, 5.0}) {
    s.add("rp" + std::to_string(n++), 3, 1000, 5, u, "fixed", "imposed", 1.0);
    s.add("rm" + std::to_string(n++), 3, 1000, 5, u, "fixed", "imposed", -1.0);
    s.add("rf" + std::to_string(n++), 3, 1000, 5, u, "fixed", "free");
    s.add("k" + std::to_string(n++), 3, 1000, 5, u, "spring_z");
  }
  for (double u : {0.0, 1.0, 2.0, 3.0, 4.0, 5.0})
    s.add("fz" + std::to_string(n++), 3, 1000, 5, u, "free_z");
  s.write();
  s.write_fluid();
}

const std::vector<std::string> kFigures = {"fig2", "fig3",   "fig4",   "fig5", "fig6",
                                           "fig7", "fig11c", "fig12a", "figA1"};

std::string granlift_bin() { return GRANLIFT_BINARY; }

}  // namespace

TEST(FiguresCommand, RendersEveryFigureAsPngAndPdf) {
  if (!have_matplotlib()) GTEST_SKIP() << "no python3 with matplotlib";
  TempDir tmp;
  full_study(tmp.path() / "study");
  const auto out = tmp.path() / "figs";
  const auto r = run(granlift_bin() + " figures " + q(tmp.path() / "study") + " --out " + q(out) +
                     " --format png,pdf");
  ASSERT_EQ(r.rc, 0) << r.out;
  for (const auto& name : kFigures) {
    const std::regex line("(^|\\n)" + name + ": wrote ([^\\n]*)");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(r.out, m, line)) << name << "\n" << r.out;
    const std::string paths = m[2];
    int png = 0, pdf = 0;
    std::stringstream ss(paths);
    std::string p;
    while (std::getline(ss, p, ',')) {
      if (p.front() == ' ') p.erase(0, 1);
      ASSERT_TRUE(fs::is_regular_file(p)) << p;
      ASSERT_EQ(fs::path(p).parent_path(), out) << p;
      std::ifstream f(p, std::ios::binary);
      std::string head(8, '\0');
      f.read(head.data(), 8);
      if (fs::path(p).extension() == ".png") {
        ++png;
        EXPECT_EQ(head, std::string("\x89PNG\r\n\x1a\n", 8)) << p;
        EXPECT_GT(fs::file_size(p), 15000u) << p;
      } else {
        ++pdf;
        EXPECT_EQ(head.substr(0, 5), "%PDF-") << p;
        EXPECT_GT(fs::file_size(p), 5000u) << p;
      }
    }
    EXPECT_EQ(png, 1) << name;
    EXPECT_EQ(pdf, 1) << name;
  }
  // The nine results-table figures are drawn; the microstructure figures
  // (9, 10, 11a, 12bg, 13, 14) and the fluid maps (11b, 15) need per-case
  // surface/field files and fluid_surface_<u>.csv this study lacks and are
  // skipped (their rendering is tested in python/tests).
  EXPECT_NE(r.out.find("9 written, 8 skipped, 0 failed"), std::string::npos) << r.out;
}

TEST(FiguresCommand, EmptyTableSkipsWithReasonsAndExitsZero) {
  if (!have_matplotlib()) GTEST_SKIP() << "no python3 with matplotlib";
  TempDir tmp;
  Synth s(tmp.path());
  s.write();  // header only
  const auto r = run(granlift_bin() + " figures " + q(tmp.path()) + " --format png");
  ASSERT_EQ(r.rc, 0) << r.out;
  for (const auto& name : kFigures) {
    EXPECT_NE(r.out.find(name + ": skipped, "), std::string::npos) << name << "\n" << r.out;
  }
  EXPECT_NE(r.out.find("fig6: skipped, no rows with"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::is_directory(tmp.path() / "figures"));
}

TEST(FiguresCommand, MissingResultsIsExit2) {
  TempDir tmp;
  const auto r = run(granlift_bin() + " figures " + q(tmp.path()));
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("results.csv"), std::string::npos) << r.out;
  const auto r2 = run(granlift_bin() + " figures " + q(tmp.path() / "nope"));
  EXPECT_EQ(r2.rc, 2) << r2.out;
  EXPECT_NE(r2.out.find("not a directory"), std::string::npos) << r2.out;
}

TEST(FiguresCommand, BadFormatNamesTheFlag) {
  TempDir tmp;
  const auto r = run(granlift_bin() + " figures " + q(tmp.path()) + " --format png,gif");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("--format"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("gif"), std::string::npos) << r.out;
  const auto r2 = run(granlift_bin() + " figures");
  EXPECT_EQ(r2.rc, 2) << r2.out;
  EXPECT_NE(r2.out.find("DIR"), std::string::npos) << r2.out;
}

TEST(FiguresCommand, MissingPythonScriptIsAClearError) {
  TempDir tmp;
  Synth s(tmp.path());
  s.write();
  const auto r = run("GRANLIFT_PYTHON_DIR=" + q(tmp.path()) + " " + granlift_bin() + " figures " +
                     q(tmp.path()));
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("plotting package not found"), std::string::npos) << r.out;
}

TEST(FiguresCommand, PythonWithoutMatplotlibSaysWhatToInstall) {
  TempDir tmp;
  Synth s(tmp.path());
  s.write();
  const auto fake = tmp.path() / "python3";
  {
    std::ofstream f(fake);
    f << "#!/bin/sh\nexit 1\n";
  }
  fs::permissions(fake, fs::perms::owner_all);
  const auto r = run("GRANLIFT_PYTHON=" + q(fake) + " " + granlift_bin() + " figures " + q(tmp.path()));
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("apt-get install python3-matplotlib"), std::string::npos) << r.out;
}

TEST(FiguresPython, UnitTests) {
  const auto py = python_with_matplotlib();
  if (py.empty()) GTEST_SKIP() << "no python3 with matplotlib";
  const fs::path src = GRANLIFT_TEST_SOURCE_DIR;
  const auto r = run(py + " -m unittest discover -s " + q(src / "python" / "tests"));
  EXPECT_EQ(r.rc, 0) << r.out;
}

// A run's outputs that other tools read, end to end on a tiny cell:
// --version and provenance, LAMMPS dumps, `granlift export` (run by LAMMPS
// and LIGGGHTS when installed) and `granlift plot` on a finished, an
// unfinished (killed) and a resumed run; `granlift info`'s timed stretch.
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "../common/cli_support.hpp"
#include "../common/tiny_case.hpp"

namespace fs = std::filesystem;
using namespace granlift;
using test_support::capture;
using test_support::slurp;

namespace {

std::string bin() { return std::string(GRANLIFT_BINARY); }
std::string q(const fs::path& p) { return "'" + p.string() + "'"; }
bool have(const char* exe) { return capture(std::string("command -v ") + exe).rc == 0; }
bool have_matplotlib() { return capture("/usr/bin/python3 -c 'import matplotlib, numpy'").rc == 0; }

// The tiny cell, sampled every 2 ms so that the plot's stats stay quick,
// with a dump every 0.05 s and uncompressed ParaView files.
std::string tiny_case() {
  std::string c = test_support::tiny_case_toml(0.15, 0.02, 0.2) +
                  "dump_interval = 0.05\nvtk_compression = \"none\"\n";
  c.replace(c.find("threads = 1\n"), 12, "threads = 1\nsample_interval = 0.002\n");
  return c;
}

}  // namespace

TEST(VersionCli, PrintsVersionCommitCompilerAndFlags) {
  const auto r = capture(bin() + " --version");
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find(std::string("granlift ") + GRANLIFT_VERSION), std::string::npos) << r.out;
  EXPECT_TRUE(std::regex_search(r.out, std::regex("commit +([0-9a-f]{40} \\((clean|dirty)|unknown)")))
      << r.out;
  EXPECT_NE(r.out.find("compiler "), std::string::npos);
  EXPECT_NE(r.out.find("-std=c++20"), std::string::npos) << r.out;
}

TEST(ExportCli, RunWithDumpsThenExportForLammpsAndLiggghts) {
  const auto d = test_support::scratch("export");
  std::ofstream(d / "case.toml") << tiny_case();
  const fs::path run = d / "run";
  ASSERT_EQ(test_support::run_granlift("run " + q(d / "case.toml") + " --quiet --out " + q(run)), 0);

  // Provenance: summary.json and provenance.json name this build and command.
  const auto j = nlohmann::json::parse(slurp(run / "summary.json"));
  const auto& p = j.at("provenance");
  EXPECT_EQ(p["version"], GRANLIFT_VERSION);
  EXPECT_NE(p["command_line"].get<std::string>().find(" run "), std::string::npos);
  EXPECT_TRUE(std::regex_match(p["date"].get<std::string>(),
                               std::regex("\\d{4}-\\d\\d-\\d\\dT\\d\\d:\\d\\d:\\d\\dZ")));
  EXPECT_EQ(p["openmp_threads"].get<int>(), 1);
  EXPECT_FALSE(p["compiler"].get<std::string>().empty());
  const auto sessions = nlohmann::json::parse(slurp(run / "provenance.json"))["sessions"];
  ASSERT_EQ(sessions.size(), 1u);
  EXPECT_EQ(sessions[0]["git_commit"], p["git_commit"]);

  // Dumps at t = 0, 0.05, ... 0.35 s (0.37 s run): id type x y z vx vy vz radius fx fy fz.
  std::vector<fs::path> dumps;
  for (const auto& e : fs::directory_iterator(run / "dumps")) dumps.push_back(e.path());
  std::sort(dumps.begin(), dumps.end());
  ASSERT_EQ(dumps.size(), 8u);
  EXPECT_EQ(dumps[1].filename(), "dump.0000005000.lammpstrj");
  const std::string dump = slurp(dumps[1]);
  EXPECT_EQ(dump.rfind("ITEM: TIMESTEP\n5000\nITEM: NUMBER OF ATOMS\n", 0), 0u) << dump.substr(0, 80);
  EXPECT_NE(dump.find("ITEM: BOX BOUNDS pp pp ff\n"), std::string::npos);
  const auto atoms = dump.find("ITEM: ATOMS id type x y z vx vy vz radius fx fy fz\n");
  ASSERT_NE(atoms, std::string::npos);
  const auto n = j["particles"]["total"].get<long>();
  EXPECT_EQ(std::count(dump.begin() + atoms, dump.end(), '\n'), n + 1);
  {
    std::istringstream first(dump.substr(dump.find('\n', atoms) + 1));
    std::string line;
    std::getline(first, line);
    std::istringstream f(line);
    int fields = 0;
    for (std::string w; f >> w;) ++fields;
    EXPECT_EQ(fields, 12) << line;
  }

  // The uncompressed ParaView files read back in VTK's own reader.
  const auto vtk = capture("/usr/bin/python3 " +
                           q(fs::path(GRANLIFT_TEST_SOURCE_DIR) / "tests/cli/read_vtk.py") + " " +
                           q(run / "field_xz.vti") + " " + q(run / "cell.vtp"));
  if (vtk.rc == 3) {
    std::cout << "[ SKIPPED ] VTK read-back: no python3 vtk module (apt-get install python3-vtk9)\n";
  } else {
    ASSERT_EQ(vtk.rc, 0) << vtk.out;
    EXPECT_EQ(slurp(run / "field_xz.vti").find("vtkZLibDataCompressor"), std::string::npos);
    const auto v = nlohmann::json::parse(vtk.out);
    EXPECT_GT(v[(run / "field_xz.vti").string()]["arrays"]["cell:packing_fraction"]["max"].get<double>(), 0.3);
    EXPECT_EQ(v[(run / "cell.vtp").string()]["provenance"]["git_commit"], p["git_commit"]);
  }

  // Export: refused before the checkpoint, written at it and later.
  const auto early = capture(bin() + " export " + q(run) + " --at 0.01 --format liggghts --out " + q(d / "x"));
  EXPECT_EQ(early.rc, 2) << early.out;
  EXPECT_NE(early.out.find("--at"), std::string::npos) << early.out;
  const auto bad = capture(bin() + " export " + q(run) + " --format vtk --out " + q(d / "x"));
  EXPECT_EQ(bad.rc, 2);
  EXPECT_NE(bad.out.find("--format"), std::string::npos) << bad.out;
  const auto none = capture(bin() + " export " + q(d) + " --format liggghts --out " + q(d / "x"));
  EXPECT_EQ(none.rc, 2);
  EXPECT_NE(none.out.find("checkpoint.bin"), std::string::npos) << none.out;
  const auto lmp = capture(bin() + " export " + q(run) + " --at 0.36 --steps 50 --format lammps-data --out " +
                           q(d / "lmp"));
  ASSERT_EQ(lmp.rc, 0) << lmp.out;
  EXPECT_NE(lmp.out.find("t = 0.36 s"), std::string::npos) << lmp.out;
  const auto lig = capture(bin() + " export " + q(run) + " --steps 50 --format liggghts --out " + q(d / "lig"));
  ASSERT_EQ(lig.rc, 0) << lig.out;
  const std::string data = slurp(d / "lmp" / "data.lmp");
  EXPECT_NE(data.find(std::to_string(n) + " atoms\n4 atom types"), std::string::npos);
  EXPECT_NE(data.find("t = 0.36"), std::string::npos);
  EXPECT_NE(slurp(d / "lmp" / "in.lammps").find("pair_style granular"), std::string::npos);
  EXPECT_NE(slurp(d / "lig" / "in.liggghts").find("hertz tangential history"), std::string::npos);

  // Both codes run the exported state (50 steps) and keep every atom.
  const std::string atoms_line = std::to_string(n);
  if (have("lmp")) {
    const auto r = capture("cd " + q(d / "lmp") + " && OMP_NUM_THREADS=1 lmp -in in.lammps -log none");
    EXPECT_EQ(r.rc, 0) << r.out.substr(r.out.size() > 3000 ? r.out.size() - 3000 : 0);
    EXPECT_NE(r.out.find("Loop time"), std::string::npos) << r.out.substr(0, 3000);
    EXPECT_EQ(r.out.find("ERROR"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("Lost atoms"), std::string::npos);
  } else {
    std::cout << "[ SKIPPED ] LAMMPS (lmp) not installed: apt-get install lammps\n";
  }
  if (have("liggghts")) {
    const auto r = capture("cd " + q(d / "lig") + " && liggghts -in in.liggghts -log none");
    EXPECT_EQ(r.rc, 0) << r.out.substr(r.out.size() > 3000 ? r.out.size() - 3000 : 0);
    EXPECT_NE(r.out.find("Loop time"), std::string::npos) << r.out.substr(0, 3000);
    EXPECT_EQ(r.out.find("ERROR"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("Lost atoms"), std::string::npos);
  } else {
    std::cout << "[ SKIPPED ] LIGGGHTS not installed: apt-get install liggghts\n";
  }
  fs::remove_all(d);
}

TEST(PlotCli, FinishedUnfinishedAndResumedRuns) {
  if (!have_matplotlib()) GTEST_SKIP() << "no /usr/bin/python3 with matplotlib and numpy";
  const auto d = test_support::scratch("plot");
  std::ofstream(d / "case.toml") << tiny_case();
  const std::string c = q(d / "case.toml");
  const fs::path b = d / "b";
  // Start the run, kill it (SIGKILL) after a checkpoint in the measure phase.
  const std::string kill_script =
      "bash -c '" + bin() + " run " + c + " --quiet --out " + q(b) +
      " >/dev/null 2>&1 & pid=$!; for i in $(seq 1 6000); do "
      "if [ -f " + (b / "checkpoint.bin").string() + " ] && [ $(grep -c . " + (b / "timeseries.csv").string() +
      " 2>/dev/null || echo 0) -gt 95 ]; then break; fi; sleep 0.01; done; kill -9 $pid; wait $pid 2>/dev/null; true'";
  ASSERT_EQ(std::system(kill_script.c_str()), 0);
  ASSERT_FALSE(fs::exists(b / "summary.json")) << "the run finished before it could be killed";
  const auto unfinished = capture(bin() + " plot " + q(b) + " --format png --out " + q(d / "u"));
  ASSERT_EQ(unfinished.rc, 0) << unfinished.out;
  EXPECT_TRUE(fs::exists(d / "u" / "run.png"));
  ASSERT_EQ(test_support::run_granlift("run " + c + " --quiet --resume --out " + q(b)), 0);
  const auto resumed = capture(bin() + " plot " + q(b));
  ASSERT_EQ(resumed.rc, 0) << resumed.out;
  EXPECT_NE(resumed.out.find("wrote " + (b / "run.png").string()), std::string::npos) << resumed.out;
  EXPECT_TRUE(fs::exists(b / "run.pdf"));
  // The verdict line comes from granlift stats' halves check.
  EXPECT_TRUE(resumed.out.find("Steady: measure-phase halves agree") != std::string::npos ||
              resumed.out.find("NOT steady: halves differ") != std::string::npos)
      << resumed.out;
  EXPECT_EQ(nlohmann::json::parse(slurp(b / "provenance.json"))["sessions"].size(), 2u);
  // Provenance in the PNG's text chunks and the PDF's info.
  const std::string png = slurp(b / "run.png");
  EXPECT_NE(png.find("tEXt"), std::string::npos);
  EXPECT_NE(png.find("git_commit"), std::string::npos);
  EXPECT_NE(slurp(b / "run.pdf").find("git_commit"), std::string::npos);
  // Not a run directory: exit 2, named.
  const auto bad = capture(bin() + " plot " + q(d / "nowhere"));
  EXPECT_EQ(bad.rc, 2);
  EXPECT_NE(bad.out.find("nowhere"), std::string::npos) << bad.out;
  fs::remove_all(d);
}

TEST(InfoCli, TimesACompactedShearedBedAndSaysWhat) {
  const auto d = test_support::scratch("info");
  std::ofstream(d / "case.toml") << test_support::tiny_case_toml();
  const auto r = capture(bin() + " info " + q(d / "case.toml") + " --timing-steps 200");
  ASSERT_EQ(r.rc, 0) << r.out;
  // Warmed up (untimed) until the bed holds 3 touching contacts per particle.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex("timed +200 steps, t = ([0-9.]+) to ([0-9.]+) s \\(phase [123]"))) << r.out;
  EXPECT_GT(std::stod(m[1]), 0.0);
  EXPECT_NEAR(std::stod(m[2]) - std::stod(m[1]), 200 * 1e-5, 1e-9);
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex("; ([0-9.]+) -> ([0-9.]+) touching contacts per particle \\(compacted\\)")))
      << r.out;
  EXPECT_GE(std::stod(m[1]), 3.0);
  EXPECT_TRUE(std::regex_search(r.out, std::regex("estimated run time (\\d+h )?(\\d+m )?\\d+s \\(")))
      << r.out;
  // A bed not warmed up is said to be so.
  const auto cold = capture(bin() + " info " + q(d / "case.toml") + " --timing-steps 10 --warmup-steps 0");
  EXPECT_NE(cold.out.find("not yet compacted"), std::string::npos) << cold.out;
  fs::remove_all(d);
}

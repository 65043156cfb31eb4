// Table reading for `granlift stats`: CSV and LIGGGHTS thermo logs.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "stats/table.hpp"

namespace gs = granlift::stats;

namespace {
std::string what_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const gs::TableError& e) {
    return e.what();
  }
  return "(no TableError)";
}
bool contains(const std::string& s, const std::string& sub) { return s.find(sub) != std::string::npos; }

const char* kCsv =
    "# granlift timeseries\n"
    "time, lift_force ,\"drag_force\"\n"
    "0.0,0.10,-1\n"
    "# comment in the middle\n"
    "0.5,0.20,-2\r\n"
    "\n"
    "1.0,0.30,-3\n"
    "1.5,0.40,-4\n";
}  // namespace

TEST(CsvColumn, ReadsTrimmedAndQuotedHeaders) {
  const auto d = gs::read_csv_column(kCsv, "t.csv", {"lift_force", std::nullopt});
  ASSERT_EQ(d.values.size(), 4u);
  EXPECT_DOUBLE_EQ(d.values[0], 0.10);
  EXPECT_DOUBLE_EQ(d.values[3], 0.40);
  const auto e = gs::read_csv_column(kCsv, "t.csv", {"drag_force", std::nullopt});
  EXPECT_DOUBLE_EQ(e.values[1], -2.0);
  EXPECT_EQ(e.header.size(), 3u);
}

TEST(CsvColumn, IgnoresByteOrderMark) {
  const auto d = gs::read_csv_column("\xEF\xBB\xBFtime,x\n0,1\n1,2\n", "bom.csv", {"time", 0.5});
  EXPECT_EQ(d.header.front(), "time");
  EXPECT_EQ(d.values, (std::vector<double>{1.0}));
}

TEST(CsvColumn, SkipUntilUsesFirstColumn) {
  const auto d = gs::read_csv_column(kCsv, "t.csv", {"lift_force", 1.0});
  ASSERT_EQ(d.values.size(), 2u);  // t = 1.0 kept (only t < T dropped)
  EXPECT_DOUBLE_EQ(d.values[0], 0.30);
  EXPECT_EQ(d.rows_skipped, 2u);
}

TEST(CsvColumn, Errors) {
  auto m = what_of([] { gs::read_csv_column(kCsv, "t.csv", {"lift", std::nullopt}); });
  EXPECT_TRUE(contains(m, "no column 'lift'")) << m;
  EXPECT_TRUE(contains(m, "'time', 'lift_force', 'drag_force'")) << m;
  m = what_of([] { gs::read_csv_column("a,b\n1,x\n", "bad.csv", {"b", std::nullopt}); });
  EXPECT_TRUE(contains(m, "bad.csv:2: column 'b' value 'x' is not a finite number")) << m;
  // a non-numeric column that is not asked for is fine
  EXPECT_EQ(gs::read_csv_column("a,b\n1,x\n", "ok.csv", {"a", std::nullopt}).values.size(), 1u);
  m = what_of([] { gs::read_csv_column("a,b\n1,2,3\n", "w.csv", {"a", std::nullopt}); });
  EXPECT_TRUE(contains(m, "w.csv:2: 3 fields, but the header (line 1) has 2")) << m;
  m = what_of([] { gs::read_csv_column("# only\n\n", "e.csv", {"a", std::nullopt}); });
  EXPECT_TRUE(contains(m, "no header row")) << m;
  m = what_of([] { gs::read_csv_column("t,a\nx,1\n", "s.csv", {"a", 0.5}); });
  EXPECT_TRUE(contains(m, "column 't' value 'x'")) << m;
  m = what_of([] { gs::read_csv_column("a\nnan\n", "n.csv", {"a", std::nullopt}); });
  EXPECT_TRUE(contains(m, "'nan' is not a finite number")) << m;
}

namespace {
// Shaped like a LIGGGHTS 3.x log.liggghts: two runs, warning lines, the
// repeated boundary step, "Loop time" terminators.
const char* kLog =
    "LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0)\n"
    "thermo_style custom step atoms ke f_lift[3]\n"
    "Setting up run ...\n"
    "Memory usage per processor = 10.5 Mbytes\n"
    "    Step    Atoms         KinEng      f_lift[3] \n"
    "       0     1000              0          0.5 \n"
    "     100     1000      1.5e-05          0.7 \n"
    "WARNING: Particle velocity high (../fix.cpp:12)\n"
    "     200     1000      1.6e-05          0.9 \n"
    "Loop time of 1.23 on 2 procs for 200 steps with 1000 atoms\n"
    "\n"
    "run 200\n"
    "    Step    Atoms         KinEng      f_lift[3] \n"
    "     200     1000      1.6e-05          0.9 \n"
    "     300     1000      1.7e-05          1.1 \n"
    "     400     1000      1.8e-05          1.3 \n"
    "Loop time of 1.20 on 2 procs for 200 steps with 1000 atoms\n";
}  // namespace

TEST(ThermoLog, DetectsAndConcatenatesRuns) {
  EXPECT_TRUE(gs::looks_like_thermo_log(kLog));
  EXPECT_FALSE(gs::looks_like_thermo_log(kCsv));
  const auto d = gs::read_thermo_column(kLog, "log.liggghts", {"f_lift[3]", std::nullopt});
  const std::vector<double> expect = {0.5, 0.7, 0.9, 1.1, 1.3};
  EXPECT_EQ(d.values, expect);
  EXPECT_EQ(d.format, gs::TableFormat::ThermoLog);
  const auto s = gs::read_thermo_column(kLog, "log.liggghts", {"KinEng", 250.0});
  EXPECT_EQ(s.values, (std::vector<double>{1.7e-05, 1.8e-05}));
  EXPECT_EQ(s.rows_skipped, 3u);  // steps 0, 100, 200; the repeated 200 is not a row
}

TEST(ThermoLog, Errors) {
  auto m = what_of([] { gs::read_thermo_column(kLog, "log", {"Press", std::nullopt}); });
  EXPECT_TRUE(contains(m, "no thermo column 'Press'")) << m;
  EXPECT_TRUE(contains(m, "'Step', 'Atoms', 'KinEng', 'f_lift[3]'")) << m;
  m = what_of([] { gs::read_thermo_column("nothing here\n", "log", {"Step", std::nullopt}); });
  EXPECT_TRUE(contains(m, "no thermo table")) << m;
}

TEST(ReadColumn, FilesAndAutoDetection) {
  const auto dir = std::filesystem::temp_directory_path() / "granlift_test_table";
  std::filesystem::create_directories(dir);
  const auto csv = (dir / "ts.csv").string(), log = (dir / "log.liggghts").string();
  std::ofstream(csv) << kCsv;
  std::ofstream(log) << kLog;
  EXPECT_EQ(gs::read_column(csv, {"lift_force", std::nullopt}).values.size(), 4u);
  EXPECT_EQ(gs::read_column(log, {"f_lift[3]", std::nullopt}).values.size(), 5u);
  // Forcing CSV on the log fails on the column, naming the file.
  auto m = what_of([&] {
    gs::read_column(log, {"f_lift[3]", std::nullopt, gs::TableFormat::Csv});
  });
  EXPECT_TRUE(contains(m, log)) << m;
  m = what_of([&] { gs::read_column((dir / "missing.csv").string(), {"a", std::nullopt}); });
  EXPECT_TRUE(contains(m, "missing.csv': no such file")) << m;
  m = what_of([&] { gs::read_column(dir.string(), {"a", std::nullopt}); });
  EXPECT_TRUE(contains(m, "it is a directory")) << m;
  std::filesystem::remove_all(dir);
}

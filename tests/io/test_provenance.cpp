// Provenance: the build's commit and flags, this process's date, threads
// and command line, and the run's record of sessions.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "io/provenance.hpp"

namespace fs = std::filesystem;
namespace io = granlift::io;

TEST(Provenance, BuildInfoNamesVersionCommitCompilerAndFlags) {
  const auto b = io::build_info();
  EXPECT_EQ(b.version, GRANLIFT_VERSION);
  if (b.git_known) EXPECT_TRUE(std::regex_match(b.git_commit, std::regex("[0-9a-f]{40}"))) << b.git_commit;
  else EXPECT_EQ(b.git_commit, "unknown");
  EXPECT_FALSE(b.compiler.empty());
  EXPECT_NE(b.flags.find("-std=c++20"), std::string::npos) << b.flags;
  const auto text = io::version_text();
  EXPECT_NE(text.find(b.git_commit), std::string::npos);
  EXPECT_NE(text.find(b.flags), std::string::npos);
  EXPECT_EQ(io::version_label(b).rfind(b.version + " (", 0), 0u);
}

TEST(Provenance, ThisProcessDateThreadsAndCommandLine) {
  const auto p = io::collect_provenance();
  EXPECT_GT(p.threads, 0);
  EXPECT_FALSE(p.host.empty());
  EXPECT_TRUE(std::regex_match(p.date, std::regex("\\d{4}-\\d\\d-\\d\\dT\\d\\d:\\d\\d:\\d\\dZ"))) << p.date;
  EXPECT_NE(p.command_line.find("test_io"), std::string::npos) << p.command_line;
  const auto j = io::provenance_json(p);
  for (const char* k : {"version", "git_commit", "git_dirty", "compiler", "flags", "build_type",
                        "openmp_threads", "host", "date", "command_line"})
    EXPECT_TRUE(j.contains(k)) << k;
}

TEST(Provenance, RunSessionsAppendOnResumeAndResetOnAFreshStart) {
  const fs::path d = fs::temp_directory_path() / ("granlift-prov-" + std::to_string(::getpid()));
  fs::create_directories(d);
  const auto path = (d / "provenance.json").string();
  auto p = io::collect_provenance();
  io::record_run_session(path, p, true);
  p.command_line = "granlift run x --resume";
  io::record_run_session(path, p, false);
  auto read = [&] {
    std::ifstream f(path);
    return nlohmann::json::parse(f);
  };
  ASSERT_EQ(read()["sessions"].size(), 2u);
  EXPECT_EQ(read()["sessions"][1]["command_line"], "granlift run x --resume");
  io::record_run_session(path, p, true);
  EXPECT_EQ(read()["sessions"].size(), 1u);
  // A damaged record is replaced, not trusted.
  std::ofstream(path) << "{not json";
  io::record_run_session(path, p, false);
  EXPECT_EQ(read()["sessions"].size(), 1u);
  fs::remove_all(d);
}

// The fault corpus of `granlift run` (the hardening's reproductions): bad
// and absurd inputs refused before a step with exit 2 and a message naming
// the number; blow-ups run anyway (--allow-implausible) stopped by the
// health checks with exit 3 and no summary; damaged checkpoints refused;
// output directories locked and owned; a full disk leaving no half-written
// or temporary files (a small tmpfs, when this process may mount one).
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../common/cli_support.hpp"
#include "../common/tiny_case.hpp"

namespace fs = std::filesystem;
using namespace granlift;
using test_support::capture;
using test_support::slurp;

namespace {

// The fault corpus's tiny cell (tests/data/tiny-fault-case.toml).
const std::string kTiny = test_support::test_data("tiny-fault-case.toml");

struct Dir {
  explicit Dir(const std::string& name) : path(test_support::scratch("fault-" + name)) {
    std::ofstream(path / "tiny.toml") << kTiny;
  }
  std::string tiny() const { return (path / "tiny.toml").string(); }
  std::string out(const std::string& n = "out") const { return (path / n).string(); }
  fs::path path;
};

test_support::CommandResult cli_run(const std::string& args) {
  return capture("OMP_WAIT_POLICY=passive timeout 300 " + std::string(GRANLIFT_BINARY) + " " + args);
}

#define EXPECT_HAS(text, part) EXPECT_NE((text).find(part), std::string::npos) << (text)

}  // namespace

TEST(FaultCorpusCli, BadAndAbsurdInputsAreRefusedBeforeAStepNamingTheNumber) {
  Dir d("inputs");
  ::mkfifo((d.path / "fifo.toml").c_str(), 0644);
  std::ofstream(d.path / "big.toml") << std::string(2u << 20, '#');
  struct Bad {
    std::string args, says;
  };
  const std::string run = "run " + d.tiny() + " --quiet --out " + d.out() + " ";
  const std::vector<Bad> bad = {
      {run + "--set flow.pressure=1e300", "expected contact overlap"},
      {run + "--set flow.pressure=1e9", "flow.pressure = 1e+09 Pa"},
      {run + "--set flow.slip_velocity=1e3", "times the walls' speed"},
      {run + "--set flow.shear_rate=1e5", "inertial number"},
      {run + "--set material.youngs_modulus=1 --set flow.pressure=1e4", "material.youngs_modulus = 1 Pa"},
      {run + "--set run.time_step=1.5e-5 --set flow.slip_velocity=30", "steps, fewer than 10"},
      {run + "--set domain.length=1e4 --set domain.width=1e4", "GB of memory"},
      {run + "--set domain.length=1e300", "domain.length = 1e+300"},
      {run + "--set flow.pressure=nan", "flow.pressure"},
      {run + "--set flow.pressure=-inf", "must be a finite number"},
      {run + "--set run.threads=-1", "run.threads"},
      {run + "--set run.seed=-5", "run.seed"},
      {run + "--set intruder.motion=\"x\"", "must be one of"},
      {"run /dev/zero --out " + d.out(), "not a regular file"},
      {"run " + (d.path / "fifo.toml").string() + " --out " + d.out(), "not a regular file"},
      {"run " + (d.path / "big.toml").string() + " --out " + d.out(), "more than the limit of"},
      {"sweep /dev/zero --out " + d.out("s"), "cannot read study file '/dev/zero': not a regular file"},
      {"run " + d.path.string() + " --out " + d.out(), "is a directory"},
      {"runn", "did you mean 'run'"},
      {"reprot", "did you mean 'report'"},
      {"xyzzy", "unknown command 'xyzzy'"},
  };
  int refused = 0;
  for (const auto& b : bad) {
    const auto r = cli_run(b.args);
    EXPECT_EQ(r.rc, 2) << b.args << "\n" << r.out;
    EXPECT_HAS(r.out, b.says);
    EXPECT_EQ(r.out.find("bad_alloc"), std::string::npos) << r.out;
    refused += r.rc == 2;
  }
  EXPECT_FALSE(fs::exists(d.path / "out" / "summary.json"));
  std::cout << "bad inputs: " << bad.size() << " tried, " << refused << " refused\n";
  // Help of a subcommand is its own.
  const auto h = cli_run("report --help");
  EXPECT_EQ(h.rc, 0);
  EXPECT_HAS(h.out, "report [OPTIONS] STUDY_DIR");
}

TEST(FaultCorpusCli, BlowUpsRunAnywayAreStoppedByTheHealthChecks) {
  Dir d("blowups");
  const std::vector<std::string> sets = {
      "--set flow.pressure=1e300",
      "--set flow.pressure=1e9",
      "--set material.youngs_modulus=1 --set flow.pressure=1e4",
  };
  int k = 0;
  for (const auto& s : sets) {
    const std::string out = d.out("b" + std::to_string(k++));
    const auto r = cli_run("run " + d.tiny() + " --quiet --allow-implausible " + s + " --out " + out);
    EXPECT_EQ(r.rc, 3) << s << "\n" << r.out;
    EXPECT_HAS(r.out, "health check '");
    EXPECT_HAS(r.out, "failed at step ");
    EXPECT_FALSE(fs::exists(fs::path(out) / "summary.json")) << s;
    // A checkpoint left behind is of a healthy state: it reads.
    if (fs::exists(fs::path(out) / "checkpoint.bin")) {
      const auto again = cli_run("run " + d.tiny() + " --quiet --allow-implausible " + s +
                                  " --resume --out " + out);
      EXPECT_EQ(again.rc, 3) << again.out;
    }
  }
}

TEST(FaultCorpusCli, ADamagedCheckpointIsRefusedAndTheRunLeftAsItWas) {
  Dir d("ckpt");
  ASSERT_EQ(cli_run("run " + d.tiny() + " --quiet --out " + d.out()).rc, 0);
  const fs::path out = d.out();
  const std::string summary = slurp(out / "summary.json");
  std::string b = slurp(out / "checkpoint.bin");
  std::memset(b.data() + b.size() / 2, 0, 800);
  std::ofstream(out / "checkpoint.bin", std::ios::binary | std::ios::trunc) << b;
  const auto r = cli_run("run " + d.tiny() + " --quiet --resume --out " + d.out());
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_HAS(r.out, "checkpoint.bin' is damaged");
  EXPECT_EQ(slurp(out / "summary.json"), summary);  // a refused resume leaves the run untouched
  // Another case's resume is refused the same way, the summary kept.
  const auto other = cli_run("run " + d.tiny() + " --quiet --resume --set flow.shear_rate=7 --out " + d.out());
  EXPECT_EQ(other.rc, 2);
  EXPECT_EQ(slurp(out / "summary.json"), summary);
}

TEST(FaultCorpusCli, ResumeOnAnotherThreadCountNeedsTheFlagAndIsThenMarked) {
  Dir d("threads");
  // Stop after the first checkpoint: a run whose phase 3 is cut short.
  ASSERT_EQ(cli_run("run " + d.tiny() + " --quiet --out " + d.out()).rc, 0);
  const auto refused = cli_run("run " + d.tiny() + " --quiet --resume --set run.threads=2 --out " + d.out());
  EXPECT_EQ(refused.rc, 2) << refused.out;
  EXPECT_HAS(refused.out, "--allow-thread-change");
  const auto allowed = cli_run("run " + d.tiny() +
                                " --quiet --resume --allow-thread-change --set run.threads=2 --out " + d.out());
  ASSERT_EQ(allowed.rc, 0) << allowed.out;
  const auto j = nlohmann::json::parse(slurp(fs::path(d.out()) / "summary.json"));
  bool marked = false;
  for (const auto& w : j["warnings"]) marked |= w["code"] == "not_bitwise_reproducible";
  EXPECT_TRUE(marked) << j["warnings"].dump();
  EXPECT_EQ(j["performance"]["threads"], 2);
}

TEST(FaultCorpusCli, AnOutDirIsLockedWhileARunHoldsItAndOwnedByItsCase) {
  Dir d("owned");
  fs::create_directories(d.out());
  {
    // Another run holds the lock (flock, as granlift takes it).
    const int fd = ::open((fs::path(d.out()) / ".granlift.lock").c_str(), O_RDWR | O_CREAT, 0644);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::write(fd, "4242\n", 5), 5);
    ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
    const auto r = cli_run("run " + d.tiny() + " --quiet --out " + d.out());
    EXPECT_EQ(r.rc, 2) << r.out;
    EXPECT_HAS(r.out, "another granlift run is running in it (pid 4242");
    ::close(fd);
  }
  ASSERT_EQ(cli_run("run " + d.tiny() + " --quiet --out " + d.out()).rc, 0);
  std::ofstream(fs::path(d.out()) / "notes.txt") << "mine";
  const std::string summary = slurp(fs::path(d.out()) / "summary.json");
  // Another case into it: refused, nothing touched.
  const auto other = cli_run("run " + d.tiny() + " --quiet --set run.seed=2 --out " + d.out());
  EXPECT_EQ(other.rc, 2) << other.out;
  EXPECT_HAS(other.out, "run.seed = 1 there, 2 here");
  EXPECT_EQ(slurp(fs::path(d.out()) / "summary.json"), summary);
  // With --clean the old run's files go (snapshots included), others stay.
  fs::create_directories(fs::path(d.out()) / "snapshots");
  std::ofstream(fs::path(d.out()) / "snapshots" / "snap_000009.vtp") << "old";
  const auto clean = cli_run("run " + d.tiny() + " --quiet --clean --set run.seed=2 --out " + d.out());
  EXPECT_EQ(clean.rc, 0) << clean.out;
  EXPECT_FALSE(fs::exists(fs::path(d.out()) / "snapshots" / "snap_000009.vtp"));
  EXPECT_EQ(slurp(fs::path(d.out()) / "notes.txt"), "mine");
  const auto j = nlohmann::json::parse(slurp(fs::path(d.out()) / "summary.json"));
  EXPECT_EQ(j["case"]["run"]["seed"], 2);
}

TEST(FaultCorpusCli, AFullDiskLeavesNoTemporaryOrEmptyFiles) {
  // A 64 kB tmpfs holds the case file but not a run's outputs. Mounting
  // needs root (CAP_SYS_ADMIN); elsewhere the test is skipped, saying so.
  Dir d("disk");
  const fs::path mnt = d.path / "small";
  fs::create_directories(mnt);
  if (::geteuid() != 0 || ::mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=64k") != 0)
    GTEST_SKIP() << "cannot mount a small tmpfs here (needs root with CAP_SYS_ADMIN): full-disk "
                    "case not exercised";
  const auto r = cli_run("run " + d.tiny() + " --quiet --out " + (mnt / "out").string());
  std::vector<std::pair<std::string, std::uintmax_t>> files;
  for (const auto& e : fs::recursive_directory_iterator(mnt / "out"))
    if (e.is_regular_file()) files.emplace_back(e.path().filename().string(), e.file_size());
  ::umount(mnt.c_str());
  EXPECT_NE(r.rc, 0) << r.out;
  EXPECT_HAS(r.out, "cannot write");
  for (const auto& [name, size] : files) {
    EXPECT_EQ(name.find(".tmp"), std::string::npos) << name;
    EXPECT_NE(name, "summary.json");
    if (name == "case.resolved.toml") {
      EXPECT_GT(size, 0u);
    }
  }
}

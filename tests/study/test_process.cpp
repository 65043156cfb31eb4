// The process launcher: exit codes and signals, output to a log or
// /dev/null, the environment, $PATH lookup, and a program that cannot run.
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "../common/cli_support.hpp"
#include "study/process.hpp"

namespace fs = std::filesystem;
namespace st = granlift::study;

namespace {

fs::path fresh_dir(const std::string& name) { return granlift::test_support::scratch("process-" + name); }
using granlift::test_support::slurp;

st::ProcessSpec sh(const std::string& script) {
  st::ProcessSpec p;
  p.argv = {"/bin/sh", "-c", script};
  return p;
}

}  // namespace

TEST(Process, ExitCodesAndSignals) {
  const auto ok = st::run_process(sh("exit 0"));
  EXPECT_TRUE(ok.succeeded());
  EXPECT_EQ(ok.text(), "exit 0");
  const auto three = st::run_process(sh("exit 3"));
  EXPECT_FALSE(three.succeeded());
  EXPECT_EQ(three.how, st::ProcessExit::How::Exited);
  EXPECT_EQ(three.shell_status(), 3);
  EXPECT_EQ(three.text(), "exit 3");
  const auto killed = st::run_process(sh("kill -9 $$"));
  EXPECT_EQ(killed.how, st::ProcessExit::How::Killed);
  EXPECT_EQ(killed.signal, SIGKILL);
  EXPECT_EQ(killed.shell_status(), 128 + SIGKILL);
  EXPECT_EQ(killed.text().rfind("killed by signal 9 (", 0), 0u) << killed.text();
}

TEST(Process, PollReportsNothingWhileRunning) {
  const pid_t pid = st::start_process(sh("sleep 0.3; exit 4"));
  EXPECT_FALSE(st::poll_process(pid).has_value());
  std::optional<st::ProcessExit> e;
  for (int i = 0; i < 500 && !e; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    e = st::poll_process(pid);
  }
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->code, 4);
  // Reaped: a second look has lost it.
  const auto again = st::poll_process(pid);
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(again->how, st::ProcessExit::How::Lost);
}

TEST(Process, OutputIsAppendedToTheLogWithTheGivenEnvironment) {
  const auto dir = fresh_dir("log");
  const auto log = dir / "log.txt";
  std::ofstream(log) << "before\n";
  ::setenv("GRANLIFT_PROCESS_TEST", "parent", 1);
  auto p = sh("echo out $GRANLIFT_PROCESS_TEST $OTHER; echo err >&2; read x || echo no-stdin");
  p.log = log;
  p.stdin_from_null = true;
  p.env = {{"GRANLIFT_PROCESS_TEST", "child"}, {"OTHER", "2"}};
  EXPECT_TRUE(st::run_process(p).succeeded());
  EXPECT_EQ(slurp(log), "before\nout child 2\nerr\nno-stdin\n");
  EXPECT_STREQ(std::getenv("GRANLIFT_PROCESS_TEST"), "parent");  // the parent's is unchanged
  ::unsetenv("GRANLIFT_PROCESS_TEST");
}

TEST(Process, BareNamesAreFoundOnPath) {
  auto p = sh("");
  p.argv = {"sh", "-c", "exit 5"};
  p.discard_output = true;
  EXPECT_EQ(st::run_process(p).code, 5);
}

TEST(Process, AProgramThatCannotRunIsAnErrorNamingIt) {
  const auto dir = fresh_dir("norun");
  st::ProcessSpec missing;
  missing.argv = {"granlift-no-such-program-xyz"};
  try {
    st::start_process(missing);
    ADD_FAILURE() << "no error";
  } catch (const st::ProcessError& e) {
    EXPECT_NE(std::string(e.what()).find("granlift-no-such-program-xyz"), std::string::npos) << e.what();
  }
  const auto not_exec = dir / "plain.txt";
  std::ofstream(not_exec) << "not a program\n";
  st::ProcessSpec plain;
  plain.argv = {not_exec.string()};
  try {
    st::start_process(plain);
    ADD_FAILURE() << "no error";
  } catch (const st::ProcessError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("cannot execute '" + not_exec.string() + "'"), std::string::npos) << m;
    EXPECT_NE(m.find("ermission denied"), std::string::npos) << m;
  }
}

TEST(Process, SelfExecutableIsThisTest) {
  EXPECT_EQ(st::self_executable().filename().string().rfind("test_study", 0), 0u)
      << st::self_executable();
}

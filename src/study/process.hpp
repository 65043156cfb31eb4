#pragma once
// Starting and waiting for child processes (POSIX fork/exec; Linux for
// PR_SET_PDEATHSIG and /proc/self/exe): the sweep's `granlift run` cases
// and the python interpreter of `granlift figures`.
#include <sys/types.h>

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace granlift::study {

// A process could not be started; names the program and the reason.
struct ProcessError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct ProcessSpec {
  // argv[0] is the program: a path, or a bare name looked up on $PATH.
  std::vector<std::string> argv;
  // Where stdout and stderr go: appended to `log` when it is set, else
  // /dev/null when `discard_output`, else inherited.
  std::filesystem::path log;
  bool discard_output = false;
  bool stdin_from_null = false;
  // Set (or replace) in the child's environment: {"OMP_NUM_THREADS", "2"}.
  std::vector<std::pair<std::string, std::string>> env;
  // SIGTERM the child when this process dies, even by SIGKILL, so that a
  // restarted parent never races an orphan.
  bool die_with_parent = false;
};

// How a child ended.
struct ProcessExit {
  enum class How { Exited, Killed, Lost } how = How::Lost;
  int code = 0;    // exit status (Exited)
  int signal = 0;  // the signal (Killed)
  bool succeeded() const { return how == How::Exited && code == 0; }
  // The exit status a shell would show: code, 128 + signal, or -1 (Lost).
  int shell_status() const;
  // "exit 3", "killed by signal 9 (Killed)", "lost track of the process".
  std::string text() const;
};

// Starts the process and returns its pid once the program runs. Throws
// ProcessError (with strerror) if the log cannot be opened or the program
// cannot be executed (not found, not executable).
pid_t start_process(const ProcessSpec& spec);
// The exit of `pid` if it has ended, nothing while it runs.
std::optional<ProcessExit> poll_process(pid_t pid);
// Waits for `pid` to end.
ProcessExit wait_process(pid_t pid);
// start_process then wait_process.
ProcessExit run_process(const ProcessSpec& spec);

// The running executable (/proc/self/exe); empty if it cannot be read.
std::filesystem::path self_executable();

}  // namespace granlift::study

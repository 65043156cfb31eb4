#include "study/process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string_view>

#include <fmt/format.h>

extern char** environ;

namespace granlift::study {
namespace {

namespace fs = std::filesystem;

bool is_executable_file(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(p.c_str(), X_OK) == 0;
}

// argv[0] as execve needs it: unchanged when it holds a '/', else the first
// executable of that name on $PATH (as execvp would pick), found before fork
// because execvp is not async-signal-safe.
std::string resolve_program(const std::string& name) {
  if (name.empty()) throw ProcessError("cannot start a process: no program given");
  if (name.find('/') != std::string::npos) return name;
  const char* path = std::getenv("PATH");
  std::string_view dirs = path && *path ? path : "/usr/local/bin:/usr/bin:/bin";
  while (true) {
    const auto colon = dirs.find(':');
    const std::string_view dir = dirs.substr(0, colon);
    const std::string candidate = fmt::format("{}/{}", dir.empty() ? "." : dir, name);
    if (is_executable_file(candidate)) return candidate;
    if (colon == std::string_view::npos) break;
    dirs.remove_prefix(colon + 1);
  }
  throw ProcessError(fmt::format("cannot execute '{}': not found on PATH", name));
}

ProcessExit exit_of(int status) {
  ProcessExit e;
  if (WIFEXITED(status)) {
    e.how = ProcessExit::How::Exited;
    e.code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    e.how = ProcessExit::How::Killed;
    e.signal = WTERMSIG(status);
  }
  return e;
}

void close_if_open(int fd) {
  if (fd >= 0) ::close(fd);
}

}  // namespace

int ProcessExit::shell_status() const {
  switch (how) {
    case How::Exited: return code;
    case How::Killed: return 128 + signal;
    case How::Lost: break;
  }
  return -1;
}

std::string ProcessExit::text() const {
  switch (how) {
    case How::Exited: return fmt::format("exit {}", code);
    case How::Killed: return fmt::format("killed by signal {} ({})", signal, ::strsignal(signal));
    case How::Lost: break;
  }
  return "lost track of the process";
}

pid_t start_process(const ProcessSpec& spec) {
  // Everything the child needs is prepared before fork(): between fork and
  // exec only async-signal-safe calls are allowed.
  if (spec.argv.empty()) throw ProcessError("cannot start a process: no program given");
  const std::string program = resolve_program(spec.argv.front());
  std::vector<std::string> argv_s = spec.argv;
  std::vector<char*> argv;
  for (auto& s : argv_s) argv.push_back(s.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_s;
  for (char** e = environ; e && *e; ++e) {
    const std::string_view entry(*e);
    bool replaced = false;
    for (const auto& [k, v] : spec.env)
      replaced = replaced || (entry.size() > k.size() && entry.substr(0, k.size()) == k &&
                              entry[k.size()] == '=');
    if (!replaced) env_s.emplace_back(entry);
  }
  for (const auto& [k, v] : spec.env) env_s.push_back(k + "=" + v);
  std::vector<char*> envp;
  for (auto& s : env_s) envp.push_back(s.data());
  envp.push_back(nullptr);

  int out_fd = -1;
  if (!spec.log.empty()) {
    out_fd = ::open(spec.log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (out_fd < 0)
      throw ProcessError(fmt::format("cannot open log '{}': {}", spec.log.string(), std::strerror(errno)));
  } else if (spec.discard_output) {
    out_fd = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
  }
  const int in_fd = spec.stdin_from_null ? ::open("/dev/null", O_RDONLY | O_CLOEXEC) : -1;
  // The child reports a failed exec through this pipe; a successful exec
  // closes it (O_CLOEXEC), so the parent reads end-of-file.
  int report[2];
  if (::pipe2(report, O_CLOEXEC) != 0) {
    const int e = errno;
    close_if_open(out_fd);
    close_if_open(in_fd);
    throw ProcessError(fmt::format("cannot start '{}': {}", program, std::strerror(e)));
  }
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int e = errno;
    close_if_open(out_fd);
    close_if_open(in_fd);
    ::close(report[0]);
    ::close(report[1]);
    throw ProcessError(fmt::format("cannot start '{}': {}", program, std::strerror(e)));
  }
  if (pid == 0) {
    if (spec.die_with_parent) {
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (::getppid() != parent) ::_exit(127);  // the parent died before prctl
    }
    if (out_fd >= 0) {
      ::dup2(out_fd, STDOUT_FILENO);
      ::dup2(out_fd, STDERR_FILENO);
    }
    if (in_fd >= 0) ::dup2(in_fd, STDIN_FILENO);
    ::execve(program.c_str(), argv.data(), envp.data());
    const int e = errno;
    [[maybe_unused]] auto n = ::write(report[1], &e, sizeof e);
    ::_exit(127);
  }
  close_if_open(out_fd);
  close_if_open(in_fd);
  ::close(report[1]);
  int child_errno = 0;
  ssize_t n;
  do {
    n = ::read(report[0], &child_errno, sizeof child_errno);
  } while (n < 0 && errno == EINTR);
  ::close(report[0]);
  if (n == static_cast<ssize_t>(sizeof child_errno)) {
    wait_process(pid);
    throw ProcessError(fmt::format("cannot execute '{}': {}", program, std::strerror(child_errno)));
  }
  return pid;
}

std::optional<ProcessExit> poll_process(pid_t pid) {
  int status = 0;
  const pid_t r = ::waitpid(pid, &status, WNOHANG);
  if (r == 0 || (r < 0 && errno == EINTR)) return std::nullopt;
  if (r < 0) return ProcessExit{};
  return exit_of(status);
}

ProcessExit wait_process(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return ProcessExit{};
  return exit_of(status);
}

ProcessExit run_process(const ProcessSpec& spec) { return wait_process(start_process(spec)); }

fs::path self_executable() {
  std::error_code ec;
  auto p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path{} : p;
}

}  // namespace granlift::study

#include "io/provenance.hpp"

#include <omp.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <ctime>
#include <fstream>
#include <iterator>

#include <fmt/format.h>

#include "io/atomic_file.hpp"

namespace granlift::io {

namespace {

// One argument as a POSIX shell reads it back: bare when it holds only
// safe characters, else in single quotes ('\'' for a quote).
std::string shell_quote(const std::string& a) {
  if (!a.empty() && a.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                        "0123456789_-+=/.,:@%") == std::string::npos)
    return a;
  std::string q = "'";
  for (char c : a) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// argv of this process from /proc/self/cmdline (NUL-separated); empty where
// there is no /proc.
std::string command_line() {
  std::ifstream f("/proc/self/cmdline", std::ios::binary);
  if (!f) return {};
  const std::string raw((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  std::string out, arg;
  for (char c : raw) {
    if (c != '\0') {
      arg += c;
      continue;
    }
    out += (out.empty() ? "" : " ") + shell_quote(arg);
    arg.clear();
  }
  if (!arg.empty()) out += (out.empty() ? "" : " ") + shell_quote(arg);
  return out;
}

std::string utc_now() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::array<char, 32> buf{};
  std::strftime(buf.data(), buf.size(), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf.data();
}

std::string host_name() {
  std::array<char, 256> buf{};
  if (gethostname(buf.data(), buf.size() - 1) != 0) return "unknown";
  return buf.data();
}

}  // namespace

Provenance collect_provenance() {
  Provenance p;
  p.build = build_info();
  p.threads = omp_get_max_threads();
  p.host = host_name();
  p.date = utc_now();
  p.command_line = command_line();
  return p;
}

nlohmann::json provenance_json(const Provenance& p) {
  const auto& b = p.build;
  return {{"version", b.version},
          {"git_commit", b.git_commit},
          {"git_dirty", b.git_known ? nlohmann::json(b.git_dirty) : nlohmann::json(nullptr)},
          {"compiler", b.compiler},
          {"flags", b.flags},
          {"build_type", b.build_type},
          {"openmp_threads", p.threads},
          {"host", p.host},
          {"date", p.date},
          {"command_line", p.command_line}};
}

void record_run_session(const std::string& path, const Provenance& p, bool fresh) {
  nlohmann::json doc = {{"about", "the processes that ran this run, oldest first (granlift run; "
                                  "--resume adds one)"},
                        {"sessions", nlohmann::json::array()}};
  if (!fresh) {
    std::ifstream in(path);
    // An unreadable earlier record is replaced rather than trusted.
    const auto old = nlohmann::json::parse(in, nullptr, false);
    if (in && old.is_object() && old.contains("sessions") && old["sessions"].is_array())
      doc["sessions"] = old["sessions"];
  }
  doc["sessions"].push_back(provenance_json(p));
  write_file_atomically(path, doc.dump(2) + "\n");
}

std::string version_label(const BuildInfo& b) {
  if (!b.git_known) return b.version + " (commit unknown)";
  return fmt::format("{} ({}{})", b.version, b.git_commit.substr(0, 12), b.git_dirty ? ", dirty" : "");
}

std::string version_text() {
  const BuildInfo b = build_info();
  return fmt::format("granlift {}\ncommit   {}{}\ncompiler {}\nflags    {}\nbuild    {}", b.version,
                     b.git_commit,
                     b.git_known ? (b.git_dirty ? " (dirty: uncommitted changes at build time)" : " (clean)")
                                 : " (no git at build time)",
                     b.compiler, b.flags, b.build_type);
}

}  // namespace granlift::io

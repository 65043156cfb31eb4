#include "io/out_dir.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

namespace granlift::io {

namespace fs = std::filesystem;

namespace {

// What run_case and the measurements write (cell/run_case.cpp,
// measure/microstructure.cpp).
constexpr const char* kOutputs[] = {"checkpoint.bin",  "summary.json",  "timeseries.csv",
                                    "case.resolved.toml", "velocity_profile.csv", "surface.csv",
                                    "surface.vtp",     "field_xz.csv",  "pathlines.csv",
                                    "snapshots"};

bool is_run_output(const std::string& name) {
  for (const char* o : kOutputs) {
    const std::string s = o;
    if (name == s || name == s + ".tmp") return true;
    const auto dot = s.rfind('.');
    if (dot != std::string::npos && name == s.substr(0, dot) + ".units.json") return true;
  }
  return false;
}

std::string read_text(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace

OutDirLock::OutDirLock(const std::string& dir, const std::string& lock_name, const std::string& holder) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw OutDirError(fmt::format("cannot create output directory '{}': {}", dir, ec.message()));
  const std::string path = (fs::path(dir) / lock_name).string();
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw OutDirError(fmt::format("cannot lock output directory '{}': {}", dir, std::strerror(errno)));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    char buf[32] = {};
    const auto got = ::pread(fd_, buf, sizeof buf - 1, 0);
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK) {
      const std::string pid = got > 0 ? std::string(buf, static_cast<std::size_t>(got)) : "?";
      throw OutDirError(fmt::format(
          "'{}' is locked: another {} is running in it (pid {}, it holds {}): give another --out, "
          "or wait until it ends",
          dir, holder, pid.substr(0, pid.find('\n')), path));
    }
    throw OutDirError(fmt::format("cannot lock output directory '{}': {}", dir, std::strerror(err)));
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) == 0) {
    [[maybe_unused]] const auto wrote = ::pwrite(fd_, pid.data(), pid.size(), 0);
  }
}

OutDirLock::~OutDirLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock
}

std::vector<fs::path> run_outputs(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (is_run_output(e.path().filename().string())) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

void claim_for_new_run(const fs::path& dir, const CaseSpec& c, bool clean) {
  const auto outputs = run_outputs(dir);
  if (outputs.empty()) return;
  if (!clean) {
    const fs::path owner = dir / "case.resolved.toml";
    std::string why;
    std::error_code ec;
    if (!fs::exists(owner, ec)) {
      why = "files of a run whose case is unknown (no case.resolved.toml)";
    } else {
      try {
        const CaseSpec prior = parse_case(read_text(owner), owner.string());
        const auto a = case_to_json(prior), b = case_to_json(c);
        for (const auto& [section, keys] : b.items()) {
          for (const auto& [key, value] : keys.items()) {
            if (section == "run" && key == "threads") continue;  // the same physics
            const bool same = a.contains(section) && a[section].contains(key) && a[section][key] == value;
            if (same) continue;
            why = fmt::format("the files of another case ({}.{} = {} there, {} here)", section, key,
                              a.contains(section) && a[section].contains(key) ? a[section][key].dump()
                                                                              : "unset",
                              value.dump());
            break;
          }
          if (!why.empty()) break;
        }
      } catch (const CaseError& e) {
        why = fmt::format("the files of a run whose case.resolved.toml does not read ({})", e.what());
      }
    }
    if (!why.empty()) {
      std::string names;
      for (const auto& p : outputs) names += (names.empty() ? "" : ", ") + p.filename().string();
      throw OutDirError(fmt::format(
          "output directory '{}' holds {}: {}; give another --out, continue that run with "
          "--resume, or remove its files with --clean",
          dir.string(), why, names));
    }
  }
  for (const auto& p : outputs) {
    std::error_code ec;
    fs::remove_all(p, ec);
    if (ec) throw OutDirError(fmt::format("cannot remove '{}': {}", p.string(), ec.message()));
  }
}

}  // namespace granlift::io

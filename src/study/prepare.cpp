// Preparing a study for Slurm or GNU parallel: the case files, the case
// list and the scripts that run one case each (docs/cluster.md).
#include "study/prepare.hpp"

#include <unistd.h>

#include <fmt/format.h>

#include "io/atomic_file.hpp"
#include "study/sweep.hpp"

namespace granlift::study {
namespace {

namespace fs = std::filesystem;

// One word for bash: single-quoted, a ' inside as '\''.
std::string sh_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// #SBATCH lines take no quoting and --output expands '%': a directory
// named with these characters cannot be given to Slurm.
void check_slurm_path(const fs::path& dir) {
  const std::string s = dir.string();
  for (char c : s)
    if (c == ' ' || c == '\t' || c == '\n' || c == '%' || c == '\'' || c == '"' || c == '\\')
      throw StudyError(fmt::format(
          "--prepare {}: the directory's path holds {}; Slurm's #SBATCH lines need a path "
          "without whitespace, quotes, '%' or '\\'",
          s, c == '\n' ? std::string("a line break") : fmt::format("'{}'", c)));
}

void write_script(const fs::path& p, const std::string& text) {
  io::write_file_atomically(p.string(), text);
  fs::permissions(p, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                         fs::perms::others_read | fs::perms::others_exec);
}

}  // namespace

std::string case_script(const fs::path& runner, int ranks, int threads) {
  // Open MPI binds each rank to one core unless told the rank's width;
  // `slot:PE=T` gives each rank T cores for its threads.
  std::string launch;
  if (ranks > 1)
    launch = fmt::format("mpirun -np {} -x OMP_NUM_THREADS{} ", ranks,
                         threads > 1 ? fmt::format(" --map-by slot:PE={}", threads) : "");
  return fmt::format(
      R"sh(#!/bin/bash
# One case of the study prepared in this directory by `granlift sweep --prepare`
# (docs/cluster.md), {ranks} MPI rank(s) of {threads} thread(s):
#   bash run_case.sh NAME        (NAME: a line of cases.txt)
# The sweep's rules: a case with {summary} is finished and skipped; one with
# {checkpoint} continues from it (--resume); any other starts fresh. The run's
# output is appended to cases/NAME/{log}; a failed run leaves
# cases/NAME/{failed} and a non-zero exit. $GRANLIFT_RUNNER, when set, replaces
# the granlift binary named below.
set -u
here=$(cd "$(dirname "${{BASH_SOURCE[0]}}")" && pwd)
name=${{1:?usage: bash run_case.sh NAME (a line of cases.txt)}}
dir=$here/cases/$name
if [ ! -f "$dir/{case}" ]; then
  echo "run_case.sh: no case '$name' here: $dir/{case} is missing (the names are in $here/cases.txt)" >&2
  exit 2
fi
if [ -e "$dir/{summary}" ]; then
  echo "$name: finished already ($dir/{summary}), skipped"
  exit 0
fi
# One run of a case at a time, even when the array is submitted twice or a
# local granlift sweep runs in this directory (it takes the same lock).
exec 9>>"$dir/{lock}"
if ! flock -n 9; then
  echo "$name: another run holds $dir/{lock}" >&2
  exit 1
fi
granlift=${{GRANLIFT_RUNNER:-{runner}}}
cmd=({launch}"$granlift" run "$dir/{case}" --out "$dir")
[ -e "$dir/{checkpoint}" ] && cmd+=(--resume)
rm -f "$dir/{failed}"
job=${{SLURM_ARRAY_JOB_ID:+ (slurm job ${{SLURM_ARRAY_JOB_ID}}_${{SLURM_ARRAY_TASK_ID}})}}
echo "$name: ${{cmd[*]}}"
echo "=== granlift sweep task $(date -u '+%Y-%m-%d %H:%M:%S UTC')$job: ${{cmd[*]}}" >> "$dir/{log}"
OMP_NUM_THREADS={threads} "${{cmd[@]}}" >> "$dir/{log}" 2>&1 < /dev/null
rc=$?
why=""
if [ $rc -ne 0 ]; then
  why="exit $rc"
elif [ ! -e "$dir/{summary}" ]; then
  why="exit 0 but wrote no {summary}"
  rc=1
fi
if [ -n "$why" ]; then
  printf '%s\n%s: %s (log: %s)\n' "$(date -u '+%Y-%m-%d %H:%M:%S UTC')" "$name" "$why" \
    "$dir/{log}" > "$dir/{failed}"
  echo "$name: FAILED: $why (log: $dir/{log})" >&2
  exit $rc
fi
echo "$name: done"
)sh",
      fmt::arg("ranks", ranks), fmt::arg("threads", threads), fmt::arg("launch", launch),
      fmt::arg("runner", sh_quote(runner.string())), fmt::arg("case", kCaseFile),
      fmt::arg("summary", kSummaryFile), fmt::arg("checkpoint", kCheckpointFile),
      fmt::arg("log", kLogFile), fmt::arg("failed", kFailedFile), fmt::arg("lock", kRunLockFile));
}

std::string sbatch_script(const Study& study, const fs::path& dir, int ranks, int threads) {
  const std::string d = dir.string();
  const std::size_t n = study.cases.size();
  return fmt::format(
      R"sh(#!/bin/bash
# The study {source}{title} as a Slurm job array: one task per case
# ({n} cases), {ranks} MPI rank(s) of {threads} thread(s) each. Written by
# `granlift sweep --prepare` (docs/cluster.md).
#   sbatch {d}/sweep.sbatch
# Submit it again to continue: finished cases are skipped and interrupted ones
# resume from their checkpoints. Options given to sbatch override the lines
# below (sbatch --array=0-{last}%16 --partition=P --time=4:00:00 ...).
# Array task i runs line i+1 of cases.txt; then
#   granlift sweep {source} --out {d} --gather-only
#SBATCH --job-name=granlift-sweep
#SBATCH --array=0-{last}
#SBATCH --ntasks={ranks}
#SBATCH --cpus-per-task={threads}
#SBATCH --output={d}/slurm/%A_%a.out
set -u
name=$(sed -n "$((SLURM_ARRAY_TASK_ID + 1))p" {qcases})
if [ -z "$name" ]; then
  echo "sweep.sbatch: array task $SLURM_ARRAY_TASK_ID has no line in {d}/cases.txt ({n} cases: 0-{last})" >&2
  exit 2
fi
exec bash {qscript} "$name"
)sh",
      fmt::arg("source", study.source.string()),
      fmt::arg("title", study.title.empty() ? "" : " (" + study.title + ")"), fmt::arg("n", n),
      fmt::arg("ranks", ranks), fmt::arg("threads", threads), fmt::arg("d", d),
      fmt::arg("qcases", sh_quote((dir / "cases.txt").string())),
      fmt::arg("qscript", sh_quote((dir / "run_case.sh").string())), fmt::arg("last", n == 0 ? 0 : n - 1));
}

PrepareReport prepare_study(const Study& study, const PrepareOptions& opt) {
  if (opt.ranks < 1) throw StudyError(fmt::format("--ranks = {}: must be >= 1", opt.ranks));
  if (opt.threads < 1) throw StudyError(fmt::format("--threads = {}: must be >= 1", opt.threads));
  if (study.cases.empty()) throw StudyError("the study has no cases");
  const fs::path dir = fs::absolute(opt.out).lexically_normal();
  check_slurm_path(dir);
  const fs::path runner = fs::absolute(opt.runner.empty() ? default_runner() : opt.runner);
  if (::access(runner.c_str(), X_OK) != 0)
    throw StudyError(fmt::format("the runner '{}' is not an executable file", runner.string()));
  std::error_code ec;
  fs::create_directories(dir / "cases", ec);
  if (!ec) fs::create_directories(dir / "slurm", ec);  // sbatch does not create --output's folder
  if (ec) throw StudyError(fmt::format("cannot create '{}': {}", dir.string(), ec.message()));
  const auto lock = lock_study_dir(dir);
  write_study_json(study, dir);

  PrepareReport rep;
  rep.total = static_cast<int>(study.cases.size());
  std::string names, commands;
  for (const auto& sc : study.cases) {
    const fs::path cd = dir / "cases" / sc.name;
    names += sc.name + "\n";
    commands += fmt::format("bash {} {}\n", sh_quote((dir / "run_case.sh").string()), sh_quote(sc.name));
    fs::create_directories(cd, ec);
    if (ec) throw StudyError(fmt::format("cannot create '{}': {}", cd.string(), ec.message()));
    if (fs::exists(cd / kSummaryFile)) {
      ++rep.finished;
      continue;
    }
    if (fs::exists(cd / kCheckpointFile)) {
      ++rep.to_resume;
      if (const auto kept = checkpointed_threads(cd)) {
        if (*kept != opt.threads) rep.kept_threads.push_back(fmt::format("{} ({} threads)", sc.name, *kept));
        continue;
      }
    } else {
      ++rep.to_start;
    }
    io::write_file_atomically((cd / kCaseFile).string(), case_file_text(study, sc, opt.threads));
  }
  io::write_file_atomically((dir / "cases.txt").string(), names);
  io::write_file_atomically((dir / "commands.txt").string(), commands);
  write_script(dir / "run_case.sh", case_script(runner, opt.ranks, opt.threads));
  write_script(dir / "sweep.sbatch", sbatch_script(study, dir, opt.ranks, opt.threads));
  return rep;
}

}  // namespace granlift::study

// `granlift sweep STUDY.toml --out DIR`: expands a study into cases and runs
// each as its own `granlift run` process (see docs/studies.md); with
// `--prepare DIR` it writes them for Slurm or GNU parallel instead
// (docs/cluster.md).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "cell/wall_pressure_check.hpp"
#include "cli/commands.hpp"
#include "io/atomic_file.hpp"
#include "measure/pathlines.hpp"
#include "study/cost.hpp"
#include "study/dry_run.hpp"
#include "study/gather.hpp"
#include "study/prepare.hpp"
#include "study/study.hpp"
#include "study/sweep.hpp"

namespace granlift::cli {

namespace {
struct SweepArgs {
  std::string study;
  std::string out;
  int jobs = 1;
  bool dry_run = false;
  bool gather_only = false;
  bool refresh_checks = false;
  double rate = study::kDefaultRate;
  std::string prepare;
  int ranks = 1;
  int threads = 1;
  std::vector<std::string> groups;
};

// The cases of the named groups, group by group in the order given (a case
// two groups share comes once, with the first). Unknown names are refused
// with the study's group names.
study::Study only_groups(const study::Study& s, const std::vector<std::string>& names) {
  std::vector<std::string> known;
  for (const auto& c : s.cases)
    for (const auto& g : c.groups)
      if (std::find(known.begin(), known.end(), g) == known.end()) known.push_back(g);
  study::Study out = s;
  out.cases.clear();
  for (const auto& n : names) {
    if (std::find(known.begin(), known.end(), n) == known.end())
      throw study::StudyError(fmt::format("--groups: no group \"{}\" in {}; its groups are: {}",
                                          n, s.source.string(), fmt::join(known, ", ")));
    for (const auto& c : s.cases) {
      const bool in = std::find(c.groups.begin(), c.groups.end(), n) != c.groups.end();
      const bool taken = std::any_of(out.cases.begin(), out.cases.end(),
                                     [&](const study::StudyCase& o) { return o.name == c.name; });
      if (in && !taken) out.cases.push_back(c);
    }
  }
  return out;
}

// --refresh-checks: DIR/cases/*/summary.json of earlier builds get the
// current wall-pressure check (cell::refresh_wall_pressure_check) and, from
// the case's pathlines.csv, the blocking indicator (measure::passes_over_top).
void refresh_checks(const std::string& dir) {
  namespace fs = std::filesystem;
  const fs::path cases = fs::path(dir) / "cases";
  if (!fs::is_directory(cases)) return;
  int refreshed = 0;
  for (const auto& e : fs::directory_iterator(cases)) {
    const auto path = e.path() / "summary.json";
    if (!fs::is_regular_file(path)) continue;
    try {
      std::ifstream f(path);
      auto j = nlohmann::json::parse(f);
      bool changed = cell::refresh_wall_pressure_check(j);
      // The blocking indicator, from the run's pathlines.
      const auto lines = e.path() / "pathlines.csv";
      if (j.contains("neighbourhood") && j["neighbourhood"].is_object() &&
          !j["neighbourhood"].contains("passes_over_top") && fs::is_regular_file(lines)) {
        const double v = measure::passes_over_top(measure::read_pathlines(lines.string()),
                                                  j.at("case").at("flow").at("slip_velocity").get<double>());
        j["neighbourhood"]["passes_over_top"] = std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
        changed = true;
      }
      if (!changed) continue;
      io::write_file_atomically(path.string(), j.dump(2) + "\n");
      ++refreshed;
    } catch (const std::exception& x) {  // a summary without the keys, an unreadable pathlines.csv
      std::cerr << "granlift sweep: warning: " << path.string() << ": not refreshed (" << x.what()
                << ")\n";
    }
  }
  std::cerr << fmt::format("[sweep] refreshed {} summaries (wall-pressure check, blocking indicator)\n",
                           refreshed);
}

void print_prepared(const study::Study& s, const SweepArgs& a, const study::PrepareReport& r) {
  const auto dir = std::filesystem::absolute(a.prepare).lexically_normal().string();
  std::cerr << fmt::format("[sweep] prepared {} cases in {}: {} finished already, {} to resume, "
                           "{} to start; {} rank(s) of {} thread(s) per case\n",
                           r.total, dir, r.finished, r.to_resume, r.to_start, a.ranks, a.threads);
  for (const auto& k : r.kept_threads)
    std::cerr << fmt::format("granlift sweep: warning: {}: kept its case.toml, whose checkpoint "
                             "was written with that thread count (a checkpoint resumes only its "
                             "own case)\n", k);
  std::cerr << fmt::format("[sweep] Slurm:        sbatch {}/sweep.sbatch   (array 0-{}; task "
                           "output in {}/slurm/)\n", dir, r.total - 1, dir)
            << fmt::format("[sweep] GNU parallel: parallel --jobs N < {}/commands.txt\n", dir)
            << fmt::format("[sweep] afterwards:   granlift sweep {} --out {} --gather-only\n",
                           s.source.string(), dir);
}
}  // namespace

void add_sweep_command(CLI::App& app, CommandContext& ctx) {
  auto a = std::make_shared<SweepArgs>();
  auto* cmd = app.add_subcommand(
      "sweep",
      "Run a study: every case of STUDY.toml as a separate `granlift run` in DIR/cases/<name>/, "
      "then gather DIR/results.csv and DIR/fits.csv");
  cmd->add_option("study", a->study, "study file (TOML; see docs/studies.md)")->required();
  auto* out = cmd->add_option("--out", a->out,
                              "output directory DIR (required unless --dry-run or --prepare)");
  auto* jobs = cmd->add_option("--jobs", a->jobs, "cases run at once (each gets cores/jobs threads)")
      ->check(CLI::Range(1, 4096).description("an integer in [1, 4096]"));
  auto* dry = cmd->add_flag("--dry-run", a->dry_run,
                            "list the cases with their estimated cost; run nothing");
  auto* gat = cmd->add_flag("--gather-only", a->gather_only,
                            "only (re)write DIR/results.csv and DIR/fits.csv from "
                            "DIR/cases/*/summary.json");
  dry->excludes(gat);
  cmd->add_flag("--refresh-checks", a->refresh_checks,
                "with --gather-only: first give every summary.json written by an earlier "
                "build the current wall-pressure check (measure.wall_pressure_check; "
                "docs/shear-cell.md) and the blocking indicator from its pathlines.csv "
                "(neighbourhood.passes_over_top), rewriting it in place")
      ->needs(gat);
  auto* prep = cmd->add_option("--prepare", a->prepare,
                               "write every case and a Slurm array script (DIR/sweep.sbatch) "
                               "and a GNU parallel command list (DIR/commands.txt) into DIR; "
                               "run nothing (docs/cluster.md)");
  auto* ranks = cmd->add_option("--ranks", a->ranks, "with --prepare: MPI ranks per case "
                                                     "(mpirun -np R when R > 1; default 1)")
                    ->check(CLI::Range(1, 1 << 20).description("an integer in [1, 1048576]"));
  auto* threads = cmd->add_option("--threads", a->threads,
                                  "with --prepare: OpenMP threads per rank (default 1)")
                      ->check(CLI::Range(1, 4096).description("an integer in [1, 4096]"));
  prep->excludes(out)->excludes(jobs)->excludes(dry)->excludes(gat);
  ranks->needs(prep);
  threads->needs(prep);
  cmd->add_option("--groups", a->groups,
                  "run (or list, or prepare) only these groups' cases, in this order; the "
                  "gather still reads every case of the study found in DIR")
      ->delimiter(',')
      ->excludes(gat);
  cmd->add_option("--rate", a->rate,
                  "nominal speed for cost estimates, particle-steps/s per run (default 2e6)")
      ->check(CLI::PositiveNumber.description("a number > 0"));
  cmd->callback([a, &ctx]() {
    if (a->out.empty() && !a->dry_run && a->prepare.empty())
      throw CLI::RequiredError("--out DIR is required (except with --dry-run or --prepare DIR)");
    study::Study s, chosen;
    try {
      s = study::load_study(a->study);
      chosen = a->groups.empty() ? s : only_groups(s, a->groups);
    } catch (const study::StudyError& e) {
      std::cerr << "granlift sweep: error: " << e.what() << "\n";
      ctx.exit_code = 2;  // bad input, like a bad flag
      return;
    }
    if (a->dry_run) {
      study::print_dry_run(chosen, a->rate, std::cout, a->out);
      return;
    }
    if (!a->prepare.empty()) {
      try {
        study::PrepareOptions opt;
        opt.out = a->prepare;
        opt.ranks = a->ranks;
        opt.threads = a->threads;
        print_prepared(s, *a, study::prepare_study(chosen, opt));
        ctx.exit_code = 0;
      } catch (const std::exception& e) {  // StudyError, or a file that cannot be written
        std::cerr << "granlift sweep: error: " << e.what() << "\n";
        ctx.exit_code = 1;
      }
      return;
    }
    try {
      int failed = 0;
      if (!a->gather_only) {
        study::SweepOptions opt;
        opt.out = a->out;
        opt.jobs = a->jobs;
        opt.rate = a->rate;
        failed = static_cast<int>(study::run_sweep(chosen, opt, std::cerr).failed.size());
      }
      if (a->refresh_checks) refresh_checks(a->out);
      const auto g = study::gather(a->out, &s);
      for (const auto& p : g.problems) std::cerr << "granlift sweep: warning: " << p << "\n";
      std::cerr << fmt::format("[sweep] wrote {}/results.csv: {} rows, {} with results\n", a->out,
                               g.rows, g.done);
      std::cerr << fmt::format("[sweep] wrote {}/fits.csv: {} data sets{}\n", a->out, g.fit_sets,
                               g.fit_left_out > 0
                                   ? fmt::format(" ({} finished runs without scaled lift and "
                                                 "slip left out)", g.fit_left_out)
                                   : std::string());
      ctx.exit_code = failed > 0 ? 1 : 0;
    } catch (const std::exception& e) {  // StudyError, or a file that cannot be written
      std::cerr << "granlift sweep: error: " << e.what() << "\n";
      ctx.exit_code = 1;
    }
  });
}

}  // namespace granlift::cli

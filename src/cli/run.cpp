// `granlift run CASE --out DIR [--set section.key=value]... [--resume]
// [--decomposition NX,NY,NZ]`, also under mpirun (docs/parallel.md).
#include <unistd.h>

#include <cstdlib>
#include <iostream>
#include <memory>

#include "cell/checkpoint.hpp"
#include "cell/health.hpp"
#include "cell/run_case.hpp"
#include "io/case_plausibility.hpp"
#include "io/out_dir.hpp"
#include "cli/inputs.hpp"
#include "cli/commands.hpp"

#include <fmt/format.h>

#ifdef GRANLIFT_HAVE_MPI
#include "parallel/domain.hpp"
#include "parallel/mpi_session.hpp"
#endif

namespace granlift::cli {

namespace {
// The number of processes an MPI launcher started this one among (Open
// MPI's mpirun, a PMI launcher such as Slurm's srun), 1 if none did.
int launched_ranks() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
    if (const char* s = std::getenv(v)) return std::max(1, std::atoi(s));
  return 1;
}

std::string fmt_summary(const nlohmann::json& j) {
  const auto& m = j["measure"];
  auto pm = [&](const char* q) {
    const auto& e = m[q];
    return e["sem"].is_null() ? fmt::format("{:.5g}", e["mean"].get<double>())
                              : fmt::format("{:.5g} +- {:.2g}", e["mean"].get<double>(),
                                            e["sem"].get<double>());
  };
  std::string s = "measure phase (mean +- standard error):\n";
  s += fmt::format("  lift F_L            {} N   (F*_L = {:.4g}, u*_s = {:.4g})\n", pm("lift"),
                   j["scaled"]["lift"].get<double>(), j["scaled"]["slip"].get<double>());
  if (m.contains("lift_normal") && !m["lift_normal"].is_null())
    s += fmt::format("    of which normal   {} N, frictional {} N\n", pm("lift_normal"),
                     pm("lift_tangential"));
  s += fmt::format("  drag F_D            {} N\n", pm("drag"));
  s += fmt::format("  wall pressure       {} Pa\n", pm("wall_pressure"));
  s += fmt::format("  packing fraction    {}\n", pm("packing_fraction"));
  s += fmt::format("  wall tau/P          {}\n", pm("friction_coefficient"));
  s += fmt::format("  intruder omega_y    {} rad/s\n", pm("angular_velocity"));
  s += fmt::format("  intruder z          {} m\n", pm("intruder_z"));
  s += fmt::format("  {} particles, {:.3g} particle-steps/s on {} threads, {:.1f} s wall\n",
                   j["particles"]["total"].get<std::size_t>(),
                   j["performance"]["particle_steps_per_second"].get<double>(),
                   j["performance"]["threads"].get<int>(), j["performance"]["wall_seconds"].get<double>());
  for (const auto& w : j["warnings"]) s += "  warning: " + w["text"].get<std::string>() + "\n";
  return s;
}
}  // namespace

void add_run_command(CLI::App& app, CommandContext& ctx) {
  struct Opts {
    std::string case_path, out;
    std::vector<std::string> sets;
    bool resume = false, quiet = false, clean = false, allow_thread_change = false,
         allow_implausible = false;
    std::vector<int> decomposition{1, 1, 0};
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = app.add_subcommand("run", "Run the shear-cell simulation of a case file");
  cmd->add_option("CASE", o->case_path, "case file (TOML)")->required();
  cmd->add_option("--out", o->out, "output directory (timeseries.csv, summary.json, checkpoint.bin)")
      ->required();
  cmd->add_option("--set", o->sets, "override a case key: section.key=value (repeatable)");
  cmd->add_flag("--resume", o->resume, "continue from DIR/checkpoint.bin if it exists (same case; only run.measure_time may differ)");
  cmd->add_flag("--quiet", o->quiet, "no progress line");
  cmd->add_option("--decomposition", o->decomposition,
                  "under mpirun: subdomains along x,y,z (0 = the rest of the ranks; default 1,1,0: "
                  "slabs along z)")
      ->delimiter(',')
      ->expected(3)
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--clean", o->clean,
                "remove the run outputs of another case from DIR first (else such a DIR is refused)");
  cmd->add_flag("--allow-thread-change", o->allow_thread_change,
                "with --resume, accept a checkpoint written on another thread count (the result is "
                "then not bitwise reproducible; the summary says so)");
  cmd->add_flag("--allow-implausible", o->allow_implausible,
                "run a case that fails the physical plausibility check (its summary lists the "
                "findings as warnings)");
  cmd->callback([o, &ctx]() {
    const auto loaded = load_case_or_report("run", o->case_path, o->sets, ctx);
    if (!loaded) return;
    const io::CaseSpec& c = *loaded;
    cell::RunOptions options;
    options.resume = o->resume;
    options.clean = o->clean;
    options.allow_thread_change = o->allow_thread_change;
    const auto findings = io::plausibility_findings(c);
    if (!findings.empty() && !o->allow_implausible) {
      try {
        io::check_plausibility(c);
      } catch (const io::CaseError& e) {
        std::cerr << "granlift run: " << e.what() << "\n";
      }
      ctx.exit_code = 2;
      return;
    }
    for (const auto& f : findings) {
      std::cerr << "granlift run: warning: " << f.message << "\n";
      options.implausible.push_back(f.message);
    }
    const bool tty = isatty(2);
    auto progress = [tty](const std::string& line) {
      if (tty) std::cerr << "\r" << line << "\x1b[K" << std::flush;
      else std::cerr << line << "\n";
    };
    const auto report = o->quiet ? std::function<void(const std::string&)>() : progress;
    nlohmann::json j;
    // The exit status of a failed run: 3 when its health checks stopped
    // it (no summary; the last checkpoint is healthy), 2 for bad input
    // found late (the directory, the case, the checkpoint to resume).
    auto failure = [&](const std::exception& e) -> int {
      if (tty && !o->quiet) std::cerr << "\n";
      if (dynamic_cast<const cell::HealthError*>(&e)) {
        std::cerr << "granlift run: the run failed: " << e.what()
                  << "\nno summary written; the last checkpoint (if any) in " << o->out
                  << " is of the last healthy state\n";
        return 3;
      }
      if (dynamic_cast<const cell::CheckpointError*>(&e))
        std::cerr << "granlift run: --resume: " << e.what() << "\n";
      else
        std::cerr << "granlift run: " << e.what() << "\n";
      return dynamic_cast<const io::OutDirError*>(&e) || dynamic_cast<const io::CaseError*>(&e) ||
                     dynamic_cast<const cell::CheckpointError*>(&e)
                 ? 2
                 : 1;
    };
#ifdef GRANLIFT_HAVE_MPI
    const bool under_mpi = launched_ranks() > 1 || std::getenv("OMPI_COMM_WORLD_SIZE");
#else
    const bool under_mpi = launched_ranks() > 1;
#endif
    if (under_mpi) {
#ifdef GRANLIFT_HAVE_MPI
      parallel::MpiSession mpi;
      std::unique_ptr<parallel::Domain> domain;
      try {
        const auto grid = parallel::rank_grid(
            mpi.size(), {o->decomposition[0], o->decomposition[1], o->decomposition[2]});
        domain = std::make_unique<parallel::Domain>(MPI_COMM_WORLD, grid);
      } catch (const std::invalid_argument& e) {
        if (mpi.rank() == 0)
          std::cerr << "granlift run: error: --decomposition: " << e.what() << "\n";
        ctx.exit_code = 2;
        return;
      }
      try {
        j = cell::run_case(c, o->out, options, mpi.rank() == 0 ? report : nullptr, domain.get());
      } catch (const std::exception& e) {
        // One rank's failure ends them all: the others wait in collectives.
        std::cerr << "(rank " << mpi.rank() << " of " << mpi.size() << ") ";
        mpi.abort(failure(e));
      }
      if (mpi.rank() != 0) {
        ctx.exit_code = 0;
        return;
      }
#else
      std::cerr << "granlift run: error: started by mpirun with " << launched_ranks()
                << " ranks, but this granlift was built without MPI (GRANLIFT_MPI=OFF): "
                   "rebuild with libopenmpi-dev installed, or run it without mpirun\n";
      ctx.exit_code = 2;
      return;
#endif
    } else {
      try {
        j = cell::run_case(c, o->out, options, report);
      } catch (const std::exception& e) {  // failure() gives each kind its exit status
        ctx.exit_code = failure(e);
        return;
      }
    }
    if (tty && !o->quiet) std::cerr << "\n";
    std::cerr << fmt_summary(j) << "results: " << o->out << "/summary.json, " << o->out
              << "/timeseries.csv\n";
    ctx.exit_code = 0;
  });
}

}  // namespace granlift::cli

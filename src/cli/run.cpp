// `granlift run CASE --out DIR [--set section.key=value]... [--resume]
// [--decomposition NX,NY,NZ]`, also under mpirun (docs/parallel.md).
#include <unistd.h>

#include <cstdlib>
#include <iostream>
#include <memory>

#include "cell/run_case.hpp"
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
  const auto& parts = j["particles"];
  if (parts.contains("bed_beyond_walls") && parts["bed_beyond_walls"].get<std::size_t>() > 0)
    s += fmt::format("  warning: {} bed particle(s) leaked through the rough walls by the end "
                     "(particles.bed_beyond_walls in summary.json)\n",
                     parts["bed_beyond_walls"].get<std::size_t>());
  const auto& check = j["measure"]["wall_pressure_check"];
  if (check.is_object() && !check["within"].get<bool>())
    s += fmt::format("  warning: the fixed-volume wall pressure is {:+.1f} % off P0, beyond "
                     "max(1 %, 2 SE) = {:.1f} % (SE of the measure phase and of the gap selection): its forces scaled by P0 and by the measured "
                     "pressure differ (scaled.lift_by_wall_pressure); phases shorter than the bed's "
                     "compaction (about 1 s) leave it low (docs/shear-cell.md)\n",
                     100.0 * check["relative_deviation"].get<double>(),
                     100.0 * check["tolerance"].get<double>());
  return s;
}
}  // namespace

void add_run_command(CLI::App& app, CommandContext& ctx) {
  struct Opts {
    std::string case_path, out;
    std::vector<std::string> sets;
    bool resume = false, quiet = false;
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
  cmd->callback([o, &ctx]() {
    const auto loaded = load_case_or_report("run", o->case_path, o->sets, ctx);
    if (!loaded) return;
    const io::CaseSpec& c = *loaded;
    const bool tty = isatty(2);
    auto progress = [tty](const std::string& line) {
      if (tty) std::cerr << "\r" << line << "\x1b[K" << std::flush;
      else std::cerr << line << "\n";
    };
    const auto report = o->quiet ? std::function<void(const std::string&)>() : progress;
    nlohmann::json j;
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
        j = cell::run_case(c, o->out, o->resume, mpi.rank() == 0 ? report : nullptr, domain.get());
      } catch (const std::exception& e) {
        std::cerr << "granlift run (rank " << mpi.rank() << " of " << mpi.size() << "): error: "
                  << e.what() << "\n";
        mpi.abort(1);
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
      j = cell::run_case(c, o->out, o->resume, report);
    }
    if (tty && !o->quiet) std::cerr << "\n";
    std::cerr << fmt_summary(j) << "results: " << o->out << "/summary.json, " << o->out
              << "/timeseries.csv\n";
    ctx.exit_code = 0;
  });
}

}  // namespace granlift::cli

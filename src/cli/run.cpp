// `granlift run CASE --out DIR [--set section.key=value]... [--resume]`
#include <unistd.h>

#include <iostream>

#include "cell/checkpoint.hpp"
#include "cell/health.hpp"
#include "cell/run_case.hpp"
#include "io/case_plausibility.hpp"
#include "io/out_dir.hpp"
#include "cli/inputs.hpp"
#include "cli/commands.hpp"

#include <fmt/format.h>

namespace granlift::cli {

namespace {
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
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = app.add_subcommand("run", "Run the shear-cell simulation of a case file");
  cmd->add_option("CASE", o->case_path, "case file (TOML)")->required();
  cmd->add_option("--out", o->out, "output directory (timeseries.csv, summary.json, checkpoint.bin)")
      ->required();
  cmd->add_option("--set", o->sets, "override a case key: section.key=value (repeatable)");
  cmd->add_flag("--resume", o->resume, "continue from DIR/checkpoint.bin if it exists (same case; only run.measure_time may differ)");
  cmd->add_flag("--quiet", o->quiet, "no progress line");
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
    nlohmann::json j;
    try {
      j = cell::run_case(c, o->out, options,
                         o->quiet ? std::function<void(const std::string&)>() : progress);
    } catch (const cell::HealthError& e) {
      if (tty && !o->quiet) std::cerr << "\n";
      std::cerr << "granlift run: the run failed: " << e.what()
                << "\nno summary written; the last checkpoint (if any) in " << o->out
                << " is of the last healthy state\n";
      ctx.exit_code = 3;
      return;
    } catch (const io::OutDirError& e) {
      std::cerr << "granlift run: " << e.what() << "\n";
      ctx.exit_code = 2;
      return;
    } catch (const io::CaseError& e) {
      std::cerr << "granlift run: " << e.what() << "\n";
      ctx.exit_code = 2;
      return;
    } catch (const cell::CheckpointError& e) {
      std::cerr << "granlift run: --resume: " << e.what() << "\n";
      ctx.exit_code = 2;
      return;
    }
    if (tty && !o->quiet) std::cerr << "\n";
    std::cerr << fmt_summary(j) << "results: " << o->out << "/summary.json, " << o->out
              << "/timeseries.csv\n";
    ctx.exit_code = 0;
  });
}

}  // namespace granlift::cli

#pragma once
// Each granlift subcommand lives in its own src/cli/<name>.cpp and adds
// itself to the application here. A command's callback sets `exit_code`.
#include <CLI/CLI.hpp>

namespace granlift::cli {

struct CommandContext {
  int exit_code = 0;
};

void add_collide_command(CLI::App& app, CommandContext& ctx);
void add_run_command(CLI::App&, CommandContext&);
void add_info_command(CLI::App&, CommandContext&);
void add_bench_command(CLI::App&, CommandContext&);
void add_figures_command(CLI::App&, CommandContext&);
void add_stats_command(CLI::App&, CommandContext&);
void add_theory_command(CLI::App&, CommandContext&);
void add_sweep_command(CLI::App&, CommandContext&);
void add_fluid_command(CLI::App&, CommandContext&);
void add_report_command(CLI::App&, CommandContext&);
void add_plot_command(CLI::App&, CommandContext&);
void add_export_command(CLI::App&, CommandContext&);

}  // namespace granlift::cli

// granlift: DEM lift and drag on an intruder in granular shear flow.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>
#include <exception>
#include <iostream>

#include "cli/commands.hpp"
#include "io/provenance.hpp"
#include "io/case.hpp"
#include "io/suggest.hpp"

int main(int argc, char** argv) {
  CLI::App app{"granlift " GRANLIFT_VERSION
               ": lift and drag on an intruder sphere in granular shear flow "
               "(DEM, statistics, theory, fluid analogue)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", granlift::io::version_text());
  granlift::cli::CommandContext ctx;
  granlift::cli::add_collide_command(app, ctx);
  granlift::cli::add_run_command(app, ctx);
  granlift::cli::add_info_command(app, ctx);
  granlift::cli::add_bench_command(app, ctx);
  granlift::cli::add_figures_command(app, ctx);
  granlift::cli::add_stats_command(app, ctx);
  granlift::cli::add_theory_command(app, ctx);
  granlift::cli::add_sweep_command(app, ctx);
  granlift::cli::add_report_command(app, ctx);
  granlift::cli::add_plot_command(app, ctx);
  granlift::cli::add_export_command(app, ctx);
#ifdef GRANLIFT_HAVE_FLUID
  granlift::cli::add_fluid_command(app, ctx);
#endif
  // An unknown command is named, with the nearest one (CLI11 would only say
  // that a subcommand is required).
  if (argc > 1 && argv[1][0] != '-') {
    const std::string given = argv[1];
    std::vector<std::string> names;
    for (const auto* sub : app.get_subcommands({})) names.push_back(sub->get_name());
    if (std::find(names.begin(), names.end(), given) == names.end()) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      const auto near = granlift::io::closest_match(given, names);
      std::cerr << "granlift: error: unknown command '" << given << "'"
                << (near.empty() ? "" : "; did you mean '" + near + "'?") << " (commands: " << list
                << "; granlift --help)\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // Bad command line: say which flag and what is wrong, exit 2.
    std::cerr << "granlift: error: " << e.what() << "\n";
    return 2;
  } catch (const granlift::io::CaseError& e) {
    // A case refused after it was read (too large for this machine).
    std::cerr << "granlift: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "granlift: error: " << e.what() << "\n";
    return ctx.exit_code != 0 ? ctx.exit_code : 1;
  }
  return ctx.exit_code;
}

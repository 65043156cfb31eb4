// `granlift stats FILE --column NAME [--skip-until T]`: mean and standard
// error of one column of a time series, with the temporal correlation taken
// into account as in the paper's error bars (Zhang 2006, Metrologia 43, S276),
// and Flyvbjerg–Petersen blocking alongside. Prints one JSON object; with
// --running N also the estimate of growing windows, with --halves the first
// and second halves compared (stats/steadiness.hpp), which `granlift plot`
// draws.
// Exit 2 for a bad command line, file, column or value (the message names it).
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "stats/correlated_mean.hpp"
#include "stats/steadiness.hpp"
#include "stats/table.hpp"

namespace granlift::cli {
namespace {

struct StatsOptions {
  std::string file;
  std::string column;
  double skip_until_value = 0.0;
  std::optional<double> skip_until;  // set from skip_until_value if given
  std::string format = "auto";
  std::size_t running = 0;  // window lengths of the running estimate; 0 = none
  bool halves = false;
};

nlohmann::json estimate_json(const stats::MeanEstimate& m) {
  return {{"mean", m.mean}, {"sem", m.sem}, {"n", m.n}, {"n_eff", m.n_eff}};
}

stats::TableFormat parse_format(const std::string& s) {
  if (s == "auto") return stats::TableFormat::Auto;
  if (s == "csv") return stats::TableFormat::Csv;
  if (s == "thermo") return stats::TableFormat::ThermoLog;
  throw CLI::ValidationError("--format", "'" + s + "' is not allowed: use auto, csv or thermo");
}

const char* format_name(stats::TableFormat f) {
  return f == stats::TableFormat::ThermoLog ? "thermo" : "csv";
}

}  // namespace

void add_stats_command(CLI::App& app, CommandContext& ctx) {
  auto opt = std::make_shared<StatsOptions>();
  auto* cmd = app.add_subcommand(
      "stats",
      "Mean and standard error of a time-series column, correcting for temporal correlation "
      "(Zhang 2006) with Flyvbjerg-Petersen blocking as a cross-check; prints JSON");
  cmd->add_option("FILE", opt->file,
                  "CSV file (header row, ',' separated, '#' comments) or LIGGGHTS/LAMMPS log "
                  "with thermo output")
      ->required();
  cmd->add_option("--column,-c", opt->column, "name of the column to average (exact header name)")
      ->required();
  auto* skip = cmd->add_option("--skip-until", opt->skip_until_value,
                               "drop rows whose first column (time, or Step in a thermo log) "
                               "is < T");
  cmd->add_option("--format", opt->format, "input format: auto (default), csv or thermo")
      ->check(CLI::IsMember({"auto", "csv", "thermo"}));
  cmd->add_option("--running", opt->running,
                  "also the estimate of the first n rows for N window lengths up to all rows "
                  "(\"running\": n, time = first column of row n, mean, sem, n_eff)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{100000}));
  cmd->add_flag("--halves", opt->halves,
                "also compare the means of the first and second halves (\"halves\": "
                "difference, its SE, agree = within 2 SE); needs 8 rows");
  cmd->callback([opt, skip, &ctx]() {
    if (skip->count() > 0) opt->skip_until = opt->skip_until_value;
    stats::ColumnRequest req;
    req.column = opt->column;
    req.skip_until = opt->skip_until;
    req.format = parse_format(opt->format);
    stats::ColumnData data;
    try {
      data = stats::read_column(opt->file, req);
    } catch (const stats::TableError& e) {
      ctx.exit_code = 2;  // bad input, like a bad flag
      throw std::runtime_error(e.what());
    }
    if (data.values.size() < 2) {
      ctx.exit_code = 2;
      throw std::runtime_error(
          opt->file + ": column '" + opt->column + "' has " + std::to_string(data.values.size()) +
          " sample(s)" +
          (opt->skip_until ? fmt::format(" after --skip-until {:g}", *opt->skip_until) : "") +
          "; need at least 2");
    }
    const stats::MeanEstimate m = stats::mean_with_error(data.values);
    std::vector<double> times;
    if (opt->running > 0) {
      stats::ColumnRequest treq = req;
      treq.column = data.header.at(0);
      times = stats::read_column(opt->file, treq).values;
    }
    if (opt->halves && data.values.size() < 8) {
      ctx.exit_code = 2;
      throw std::runtime_error(fmt::format("{}: --halves: column '{}' has {} sample(s); need at least 8",
                                           opt->file, opt->column, data.values.size()));
    }
    nlohmann::json j;
    j["file"] = opt->file;
    j["column"] = opt->column;
    j["format"] = format_name(data.format);
    j["mean"] = m.mean;
    j["sem"] = m.sem;
    j["sem_blocking"] = m.sem_blocking;
    j["sem_uncorrelated"] = m.sem_naive;
    j["n"] = m.n;
    j["n_eff"] = m.n_eff;
    j["cutoff_lag"] = m.cutoff_lag;
    j["g"] = m.g;
    j["g_fallback"] = m.g_fallback;
    j["blocking_converged"] = m.blocking_converged;
    j["rows_skipped"] = data.rows_skipped;
    j["skip_until"] = opt->skip_until ? nlohmann::json(*opt->skip_until) : nlohmann::json(nullptr);
    if (opt->running > 0) {
      nlohmann::json r = nlohmann::json::array();
      for (const auto& e : stats::running_estimates(data.values, times, opt->running)) {
        auto x = estimate_json(e.estimate);
        x["time"] = e.time;
        r.push_back(x);
      }
      j["running"] = r;
    }
    if (opt->halves) {
      const auto h = stats::compare_halves(data.values);
      j["halves"] = {{"first", estimate_json(h.first)},
                     {"second", estimate_json(h.second)},
                     {"difference", h.difference},
                     {"difference_sem", h.difference_sem},
                     {"sigmas", std::isfinite(h.sigmas) ? nlohmann::json(h.sigmas) : nlohmann::json(nullptr)},
                     {"agree", h.agree},
                     {"rule", "second half mean - first half mean within 2 x hypot(SE1, SE2)"}};
    }
    j["method"] =
        "Zhang (2006): s/sqrt(n) sqrt(g), g = 1 + (2/n) sum_{k<=n_c} (n-k) r_k, n_c = last lag "
        "before the first |r_k| <= 1.96 sigma_k (Bartlett), n_c <= n/4";
    std::cout << j.dump(2) << "\n";
    ctx.exit_code = 0;
  });
}

}  // namespace granlift::cli

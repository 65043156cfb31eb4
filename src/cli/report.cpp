// `granlift report STUDY_DIR --out report.html`: the paper's claims
// (examples/paper-claims.toml) judged against a study directory, as a
// self-contained HTML page and a Markdown version beside it (docs/report.md).

#include <ctime>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli/commands.hpp"
#include "io/atomic_file.hpp"
#include "report/claims.hpp"
#include "report/evaluate.hpp"
#include "report/render.hpp"
#include "study/process.hpp"
#include "study/study.hpp"

#ifndef GRANLIFT_SOURCE_DIR
#define GRANLIFT_SOURCE_DIR "."
#endif

namespace granlift::cli {
namespace {

namespace fs = std::filesystem;

struct ReportOptions {
  std::string dir;
  std::string claims;
  std::string study;
  std::string out = "report.html";
  std::string figures;
  std::string markdown;  // default: report.md beside `out`
  bool no_figures = false;
};

// "Made <UTC time> by granlift <version> with `granlift report ...`".
std::string report_stamp(const ReportOptions& o) {
  std::string cmd = "granlift report " + o.dir;
  if (!o.claims.empty()) cmd += " --claims " + o.claims;
  if (!o.study.empty()) cmd += " --study " + o.study;
  if (o.no_figures) cmd += " --no-figures";
  const std::time_t now = std::time(nullptr);
  char when[32];
  std::strftime(when, sizeof when, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  return fmt::format("Made {} by granlift {} with `{}`.", when, GRANLIFT_VERSION, cmd);
}

// Runs `granlift figures DIR --out FIGDIR --format png` (output discarded);
// returns its exit status, -1 if it could not start.
int draw_figures(const fs::path& dir, const fs::path& figdir) {
  const auto self = study::self_executable();
  if (self.empty()) return -1;
  study::ProcessSpec spec;
  spec.argv = {self.string(), "figures", dir.string(), "--out", figdir.string(), "--format", "png"};
  spec.discard_output = true;
  try {
    return study::run_process(spec).shell_status();
  } catch (const study::ProcessError&) {
    return -1;
  }
}

int run_report(const ReportOptions& o) {
  const fs::path dir(o.dir);
  if (!fs::is_directory(dir)) {
    std::cerr << "granlift report: error: STUDY_DIR " << o.dir << " is not a directory\n";
    return 2;
  }
  const std::string claims_path =
      o.claims.empty() ? (fs::path(GRANLIFT_SOURCE_DIR) / "examples" / "paper-claims.toml").string()
                       : o.claims;
  report::ClaimsFile claims;
  report::StudyData data;
  try {
    claims = report::load_claims(claims_path);
    data = report::load_study_data(dir, o.study);
  } catch (const report::ClaimsError& e) {
    std::cerr << "granlift report: error: " << e.what() << "\n";
    return 2;
  } catch (const report::TableError& e) {
    std::cerr << "granlift report: error: " << e.what() << "\n";
    return 2;
  } catch (const study::StudyError& e) {
    std::cerr << "granlift report: error: " << e.what() << "\n";
    return 2;
  }
  const auto results = report::evaluate(claims, data);

  // Figures: --figures DIR, else DIR/figures when it holds PNGs, else drawn
  // now into a temporary folder (embedded in the HTML only).
  report::PageInputs in;
  in.claims = &claims;
  in.data = &data;
  in.results = &results;
  bool link = false;
  fs::path tmp;
  if (!o.no_figures) {
    const fs::path given = o.figures.empty() ? dir / "figures" : fs::path(o.figures);
    in.figures = report::find_figures(given);
    if (!in.figures.empty()) {
      link = true;
      in.figures_note = fmt::format("Figures from {}.", given.string());
    } else if (!o.figures.empty()) {
      in.figures_note = fmt::format("No PNG figures in {}.", given.string());
    } else {
      char templ[] = "/tmp/granlift-report-XXXXXX";
      if (::mkdtemp(templ)) {
        tmp = templ;
        const int rc = draw_figures(dir, tmp);
        in.figures = report::find_figures(tmp);
        in.figures_note = rc == 0 ? "Figures drawn by granlift figures for this report."
                                  : fmt::format("granlift figures exited {} (see `granlift figures {}`); "
                                                "{} figure(s) drawn.", rc, dir.string(), in.figures.size());
      } else {
        in.figures_note = "No figures: cannot create a temporary folder.";
      }
    }
  } else {
    in.figures_note = "Figures left out (--no-figures).";
  }
  const fs::path out(o.out);
  const fs::path md = o.markdown.empty() ? out.parent_path() / "report.md" : fs::path(o.markdown);
  in.stamp = report_stamp(o);
  int rc = 0;
  try {
    for (const auto& f : {out, md})
      if (f.has_parent_path()) fs::create_directories(f.parent_path());
    io::write_file_atomically(out.string(), report::render_html(in));
    io::write_file_atomically(md.string(), report::render_markdown(in, fs::absolute(md).parent_path(), link));
  } catch (const std::exception& e) {
    std::cerr << "granlift report: error: " << e.what() << "\n";
    rc = 1;
  }
  if (!tmp.empty()) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
  }
  if (rc != 0) return rc;
  int pass = 0, fail = 0, notrun = 0, notyet = 0;
  for (const auto& r : results) {
    pass += r.verdict == report::Verdict::Pass;
    fail += r.verdict == report::Verdict::Fail;
    notrun += r.verdict == report::Verdict::NotRun;
    notyet += r.verdict == report::Verdict::NotMeasurableYet;
  }
  std::cout << fmt::format("granlift report: {} claims: {} pass, {} fail, {} not run, {} not measurable "
                           "yet; wrote {} and {}\n",
                           results.size(), pass, fail, notrun, notyet, out.string(), md.string());
  return 0;
}

}  // namespace

void add_report_command(CLI::App& app, CommandContext& ctx) {
  auto o = std::make_shared<ReportOptions>();
  auto* cmd = app.add_subcommand(
      "report",
      "Judge the paper's claims against a study directory: HTML page (figures embedded) and "
      "report.md beside it, per claim the paper's value, granlift's value +- SE and pass / fail / "
      "not run (with the cases still to run)");
  cmd->add_option("STUDY_DIR", o->dir, "study directory holding results.csv (and fits.csv, fluid/)")
      ->required();
  cmd->add_option("--claims", o->claims, "claims file (default: the source tree's examples/paper-claims.toml)");
  cmd->add_option("--study", o->study,
                  "study file that made STUDY_DIR (default: the one named in STUDY_DIR/study.json)");
  cmd->add_option("--out", o->out, "HTML file to write; report.md goes beside it")->capture_default_str();
  cmd->add_option("--figures", o->figures, "folder of PNG figures (default STUDY_DIR/figures, else drawn now)");
  cmd->add_option("--markdown", o->markdown, "Markdown file to write (default: report.md beside --out)");
  cmd->add_flag("--no-figures", o->no_figures, "leave the figures out");
  cmd->footer("Exit 0 when the report is written (whatever the verdicts), 1 if it cannot be written, "
              "2 for bad input (the message names the file, key and value). See docs/report.md.");
  cmd->callback([o, &ctx]() { ctx.exit_code = run_report(*o); });
}

}  // namespace granlift::cli

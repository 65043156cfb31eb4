// The dry-run table of a study: cases, their cost and, for an existing
// sweep directory, their status.
#include "study/dry_run.hpp"

#include <algorithm>
#include <ostream>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "study/cost.hpp"
#include "study/sweep.hpp"
#include "theory/fluid_lift.hpp"

namespace granlift::study {

namespace fs = std::filesystem;

void print_dry_run(const Study& study, double rate, std::ostream& out, const fs::path& out_dir) {
  std::error_code ec;
  const bool with_status = !out_dir.empty() && fs::is_directory(out_dir / "cases", ec);
  out << fmt::format("# {} cases from {}{}\n", study.cases.size(), study.source.string(),
                     study.title.empty() ? "" : " (" + study.title + ")");
  out << fmt::format("# cost at {:.3g} particle-steps/s per run; N = phi (V_box - V_i) / "
                     "(pi <d^3>/6) + 2 l_x l_y / d^2 + 1 with phi = {}\n",
                     rate, theory::kDefaultPackingFraction);
  // Overrides shared by every case (the study's [base]) are listed once.
  std::size_t common = study.cases.empty() ? 0 : study.cases.front().overrides.size();
  for (const auto& c : study.cases) {
    const auto& first = study.cases.front().overrides;
    std::size_t k = 0;
    while (k < std::min(common, c.overrides.size()) && c.overrides[k] == first[k]) ++k;
    common = k;
  }
  if (!study.cases.empty()) {
    const auto& f = study.cases.front();
    const std::vector<std::string> shared(f.overrides.begin(), f.overrides.begin() + static_cast<std::ptrdiff_t>(common));
    out << fmt::format("# every case: {}{}\n",
                       f.case_file.empty() ? std::string("paper defaults") : f.case_file.string(),
                       shared.empty() ? std::string() : fmt::format(" --set {}", fmt::join(shared, " --set ")));
  }
  std::size_t w = 4;  // the name column fits the longest name
  for (const auto& c : study.cases) w = std::max(w, c.name.size());
  out << fmt::format("{:<{}} {:>9} {:>9} {:>10} {:>12}  {}{}\n", "name", w, "particles", "steps",
                     "p-steps", "est. time", with_status ? "status      " : "", "groups: overrides");
  double total_ps = 0, total_s = 0, left_s = 0;
  int left = 0;
  for (const auto& c : study.cases) {
    const auto e = estimate_cost(c.spec, rate);
    total_ps += e.particle_steps;
    total_s += e.seconds;
    std::string status;
    if (with_status) {
      status = case_status(out_dir / "cases" / c.name);
      if (status != "done") ++left, left_s += e.seconds;
      status = fmt::format("{:<12}", status);
    }
    out << fmt::format("{:<{}} {:>9.0f} {:>9.0f} {:>10.3g} {:>12}  {}{}: {}\n", c.name, w,
                       e.particles, e.steps, e.particle_steps, format_duration(e.seconds), status,
                       fmt::join(c.groups, ","),
                       c.overrides.size() <= common
                           ? std::string("(base)")
                           : fmt::format("{}", fmt::join(c.overrides.begin() + static_cast<std::ptrdiff_t>(common),
                                                         c.overrides.end(), " ")));
  }
  out << fmt::format("total: {} cases, {:.3g} particle-steps, {} of run time at {:.3g} "
                     "particle-steps/s (divide by --jobs for wall time)\n",
                     study.cases.size(), total_ps, format_duration(total_s), rate);
  if (with_status)
    out << fmt::format("left to run in {}: {} cases, {} of run time\n", out_dir.string(), left,
                       format_duration(left_s));
}

}  // namespace granlift::study

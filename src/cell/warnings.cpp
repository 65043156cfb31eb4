#include "cell/warnings.hpp"

#include <cmath>
#include <string>

#include <fmt/format.h>

#include "io/case_limits.hpp"

namespace granlift::cell {

nlohmann::json run_warnings(const nlohmann::json& j, const RunPerformance& perf) {
  namespace L = io::limits;
  nlohmann::json w = nlohmann::json::array();
  auto add = [&](const char* code, std::string text) { w.push_back({{"code", code}, {"text", text}}); };
  const auto& m = j.at("measure");
  // The fixed-volume pressure outside the check's tolerance max(1 %, 2 SE),
  // its SE counting the gap selection's error (cell/wall_pressure_check.hpp).
  if (m.contains("wall_pressure_check") && !m["wall_pressure_check"].value("within", true)) {
    const auto& c = m["wall_pressure_check"];
    add("wall_pressure",
        fmt::format("the measure phase's wall pressure is {:+.1f} % off P0, outside the check's "
                    "tolerance of {:.1f} % (max(1 %, 2 SE), the SE counting the gap selection's "
                    "error: measure.wall_pressure_check): the forces scaled by P0 carry that "
                    "error, scaled.lift_by_wall_pressure does not; longer phases 1 and 2 narrow "
                    "it (docs/shear-cell.md)",
                    100 * c.at("relative_deviation").get<double>(),
                    100 * c.at("tolerance").get<double>()));
  }
  const double phi = m.at("packing_fraction").at("mean").get<double>();
  if (!(phi >= L::kMinPackingFraction && phi <= L::kMaxPackingFraction))
    add("packing_fraction",
        fmt::format("the measure phase's packing fraction {:.4f} is outside {}-{}, the range of a "
                    "sheared dense bed",
                    phi, L::kMinPackingFraction, L::kMaxPackingFraction));
  const auto& parts = j.at("particles");
  const auto beyond = parts.value("bed_beyond_walls", std::size_t{0});
  if (beyond > 0)
    add("bed_beyond_walls",
        fmt::format("{} bed particle(s) leaked through the rough walls by the end "
                    "(particles.bed_beyond_walls)",
                    beyond));
  const auto& lift = m.at("lift");
  const double n_eff = lift.contains("n_eff") ? lift["n_eff"].get<double>() : 0.0;
  if (!(n_eff >= L::kMinLiftIndependentSamples))
    add("short_measure_phase",
        fmt::format("the measure phase holds about {:.3g} independent lift samples (fewer than {}, "
                    "a few correlation times): its standard error is itself uncertain; lengthen "
                    "run.measure_time",
                    n_eff, L::kMinLiftIndependentSamples));
  if (perf.resumed && perf.checkpoint_threads != 0 && perf.checkpoint_threads != perf.threads)
    add("not_bitwise_reproducible",
        fmt::format("resumed on {} thread(s) from a checkpoint written on {} (--allow-thread-change): "
                    "the result is not bitwise reproducible",
                    perf.threads, perf.checkpoint_threads));
  for (const auto& f : perf.implausible)
    add("implausible_case", "run with --allow-implausible: " + f);
  return w;
}

}  // namespace granlift::cell

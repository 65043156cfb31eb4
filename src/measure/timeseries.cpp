#include "measure/timeseries.hpp"

#include <filesystem>

namespace granlift::measure {

bool write_timeseries(const std::string& path, const std::vector<Sample>& s) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (!f) return false;
  std::fprintf(f, "%s\n%s\n", timeseries_units(), timeseries_header());
  for (const auto& r : s)
    std::fprintf(f, "%.9g,%d,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.6f\n", r.time,
                 r.phase, r.fx, r.fy, r.fz, r.ty, r.intruder_z, r.intruder_wy, r.p_top, r.p_bottom,
                 r.z_top, r.z_bottom, r.wall_shear, r.packing_fraction);
  const bool ok = std::fflush(f) == 0 && std::fclose(f) == 0;
  if (!ok) return false;
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  return !ec;
}

}  // namespace granlift::measure

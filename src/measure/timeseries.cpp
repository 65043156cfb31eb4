#include "measure/timeseries.hpp"

#include <ostream>
#include <stdexcept>

#include <fmt/printf.h>

#include "io/atomic_file.hpp"

namespace granlift::measure {

bool write_timeseries(const std::string& path, const std::vector<Sample>& s) {
  try {
    io::write_units_sidecar(path, kTimeseriesColumns);
  } catch (const std::exception&) {
    return false;
  }
  return io::try_write_file_atomically(path, [&](std::ostream& f) {
    f << io::csv_header(kTimeseriesColumns) << '\n';
    for (const auto& r : s)
      f << fmt::sprintf("%.9g,%d,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.6f,%.9g\n",
                        r.time, r.phase, r.fx, r.fy, r.fz, r.ty, r.intruder_z, r.intruder_wy,
                        r.p_top, r.p_bottom, r.z_top, r.z_bottom, r.wall_shear,
                        r.packing_fraction, r.fz_normal);
  });
}

}  // namespace granlift::measure

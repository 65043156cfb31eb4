#include "measure/timeseries.hpp"

#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>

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
    for (const auto& r : s) {
      const auto v = timeseries_row(r);
      std::string row;
      for (std::size_t k = 0; k < v.size(); ++k) {
        if (k > 0) row += ',';
        const std::string_view name = kTimeseriesColumns[k].name;
        // phase an integer, the packing fraction to 1e-6, the rest to 9 digits
        row += name == "phase"              ? fmt::sprintf("%d", r.phase)
               : name == "packing_fraction" ? fmt::sprintf("%.6f", v[k])
                                            : fmt::sprintf("%.9g", v[k]);
      }
      f << row << '\n';
    }
  });
}

}  // namespace granlift::measure

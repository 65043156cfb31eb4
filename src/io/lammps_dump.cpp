#include "io/lammps_dump.hpp"

#include <algorithm>
#include <numeric>
#include <ostream>
#include <vector>

#include <fmt/format.h>

#include "io/atomic_file.hpp"
#include "io/lammps_export.hpp"

namespace granlift::io {

void write_lammps_dump(const std::string& path, const Particles& p, const Box& box,
                       std::uint64_t step) {
  double zmin = 1e300, zmax = -1e300;
  for (std::size_t i = 0; i < p.size(); ++i) {
    zmin = std::min(zmin, p.z[i] - p.radius[i]);
    zmax = std::max(zmax, p.z[i] + p.radius[i]);
  }
  if (p.size() == 0) zmin = zmax = 0;
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return p.tag[a] < p.tag[b]; });
  write_file_atomically(path, [&](std::ostream& f) {
    f << "ITEM: TIMESTEP\n" << step << "\nITEM: NUMBER OF ATOMS\n" << p.size() << "\n";
    f << "ITEM: BOX BOUNDS pp pp ff\n";
    f << fmt::format("{:.17g} {:.17g}\n{:.17g} {:.17g}\n{:.17g} {:.17g}\n", box.lo[0], box.hi[0],
                     box.lo[1], box.hi[1], zmin, zmax);
    f << "ITEM: ATOMS id type x y z vx vy vz radius fx fy fz\n";
    for (std::size_t i : order)
      f << fmt::format("{} {} {:.10g} {:.10g} {:.10g} {:.10g} {:.10g} {:.10g} {:.10g} {:.10g} {:.10g} "
                       "{:.10g}\n",
                       p.tag[i] + 1, lammps_type(p, i), box.wrap(p.x[i], 0), box.wrap(p.y[i], 1),
                       p.z[i], p.vx[i], p.vy[i], p.vz[i], p.radius[i], p.fx[i], p.fy[i], p.fz[i]);
  });
}

}  // namespace granlift::io

#include "measure/pathlines.hpp"

#include <algorithm>
#include <cmath>
#include <ostream>

#include <fmt/printf.h>

#include "io/atomic_file.hpp"

namespace granlift::measure {

PathlineSeeding fig9_seeding(double d_i, double d, double slip, double shear_rate) {
  PathlineSeeding s;
  s.spacing = 0.25 * d_i;
  s.z_max = std::max(2.5 * d_i, 1.2 * std::abs(slip) / shear_rate + 2.0 * d);
  return s;
}

std::vector<PathPoint> integrate_pathlines(const PlaneVelocity& velocity, const PathlineWindow& window,
                                           const PathlineSeeding& seeding) {
  std::vector<PathPoint> out;
  const double spacing = seeding.spacing, dt = seeding.dt;
  if (!(spacing > 0) || !(dt > 0)) return out;
  const int sub = 4;  // RK4 steps per output point
  const double h = dt / sub;
  int line = 0;
  const int nseed = static_cast<int>(std::floor(seeding.z_max / spacing));
  for (int k = -nseed; k <= nseed; ++k) {
    const double zs = k * spacing;
    double u = 0, w = 0, x = 0;
    const bool at_min = velocity(window.x_min, zs, u, w);
    if (at_min && u > 0) {
      x = window.x_min;
    } else if (window.periodic ? at_min && u < 0 : velocity(window.x_max, zs, u, w) && u < 0) {
      x = window.x_max;
    } else {
      continue;
    }
    double z = zs, t = 0;
    out.push_back({line, t, x, z});
    bool alive = true;
    while (alive && t < seeding.t_max) {
      for (int s = 0; s < sub && alive; ++s) {
        double u1, w1, u2, w2, u3, w3, u4, w4;
        alive = velocity(x, z, u1, w1) && velocity(x + 0.5 * h * u1, z + 0.5 * h * w1, u2, w2) &&
                velocity(x + 0.5 * h * u2, z + 0.5 * h * w2, u3, w3) &&
                velocity(x + h * u3, z + h * w3, u4, w4);
        if (!alive) break;
        x += h / 6 * (u1 + 2 * u2 + 2 * u3 + u4);
        z += h / 6 * (w1 + 2 * w2 + 2 * w3 + w4);
        t += h;
      }
      if (!alive) break;
      out.push_back({line, t, x, z});
      if (x < window.x_min || x > window.x_max) break;  // left the field
    }
    ++line;
  }
  return out;
}

void write_pathlines(const std::string& path, const std::vector<PathPoint>& lines) {
  io::write_units_sidecar(path, kPathlineColumns);
  io::write_file_atomically(path, [&](std::ostream& f) {
    f << io::csv_header(kPathlineColumns) << '\n';
    for (const auto& q : lines) f << fmt::sprintf("%d,%.6g,%.9g,%.9g\n", q.line, q.t, q.x, q.z);
  });
}

}  // namespace granlift::measure

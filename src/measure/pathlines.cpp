#include "measure/pathlines.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>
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

double passes_over_top(const std::vector<PathPoint>& lines, double slip_velocity) {
  if (lines.empty()) return NAN;
  const double lead = slip_velocity >= 0 ? 1.0 : -1.0;  // the side the flow comes from
  for (std::size_t k = 1; k < lines.size(); ++k) {
    const PathPoint& a = lines[k - 1];
    const PathPoint& b = lines[k];
    if (a.line != b.line) continue;
    if (lead * a.x > 0 && lead * b.x <= 0 && lead * 0.5 * (a.z + b.z) > 0) return 1.0;
  }
  return 0.0;
}

void write_pathlines(const std::string& path, const std::vector<PathPoint>& lines) {
  io::write_units_sidecar(path, kPathlineColumns);
  io::write_file_atomically(path, [&](std::ostream& f) {
    f << io::csv_header(kPathlineColumns) << '\n';
    for (const auto& q : lines) f << fmt::sprintf("%d,%.6g,%.9g,%.9g\n", q.line, q.t, q.x, q.z);
  });
}

std::vector<PathPoint> read_pathlines(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::string row;
  if (!std::getline(in, row) || row != "line,t,x,z")
    throw std::runtime_error(path + ": the first line is not the header line,t,x,z");
  std::vector<PathPoint> out;
  for (int n = 2; std::getline(in, row); ++n) {
    std::istringstream ss(row);
    PathPoint p;
    char c1 = 0, c2 = 0, c3 = 0;
    if (!(ss >> p.line >> c1 >> p.t >> c2 >> p.x >> c3 >> p.z) || c1 != ',' || c2 != ',' || c3 != ',')
      throw std::runtime_error(fmt::format("{}:{}: not four numbers line,t,x,z", path, n));
    out.push_back(p);
  }
  return out;
}

}  // namespace granlift::measure

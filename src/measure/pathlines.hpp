#pragma once
// Pathlines of a steady velocity field in the xz plane around the intruder
// (He et al. JFM §3.4, fig 9), the one integrator of granlift: the granular
// field (FlowField, DIR/pathlines.csv) and the fluid analogue's y = 0 plane
// (`granlift fluid`, DIR/fluid_pathlines_<u>.csv) both go through it, with
// the same seeding and time spacing (fig9_seeding).
#include <functional>
#include <string>
#include <vector>

#include "io/csv_table.hpp"

namespace granlift::measure {

struct PathPoint {
  int line = 0;
  double t = 0, x = 0, z = 0;  // s, m, m (relative to the intruder)
};

// The velocity (u, w) relative to the intruder at (x, z); false where the
// field has none (inside the intruder, an empty bin, outside the sampled
// window), which ends a line there.
using PlaneVelocity = std::function<bool(double x, double z, double& u, double& w)>;

// Seeds every `spacing` in z within |z| <= z_max on the upstream edge, at
// most t_max seconds per line, a point every dt (s).
struct PathlineSeeding {
  double spacing = 0.0025, z_max = 0.03, t_max = 20.0, dt = 0.01;
};

// The seeding of fig 9 for an intruder of diameter d_i in a bed of diameter
// d at slip u_s and shear rate gamma0: seeds every d_i/4 up to above the
// zero-velocity plane z = u_s/gamma0 (max(2.5 d_i, 1.2 |u_s|/gamma0 + 2 d)),
// points every 0.01 s so that the figure's dots every 0.05 s (paper, Fig. 9
// caption) fall on points, 20 s per line.
PathlineSeeding fig9_seeding(double d_i, double d, double slip, double shear_rate);

// The x extent of the field: seeds lie on its edges, and a line ends after
// its first point outside [x_min, x_max]. In a periodic field (the granular
// cell) both edges are the same place, and the flow direction at a seed is
// read once, at x_min.
struct PathlineWindow {
  double x_min = 0, x_max = 0;
  bool periodic = false;
};

// RK4 pathlines (4 steps per point) of `velocity`. A seed at height z starts
// on the edge its flow enters by: x_min where u(x_min, z) > 0, else x_max
// where u(x_max, z) < 0 (periodic: where u(x_min, z) < 0), else it gives no
// line; lines are numbered from 0 in the order of increasing seed z. A line
// ends where a velocity evaluation fails (no point there), after its first
// point outside [x_min, x_max], or after t_max.
std::vector<PathPoint> integrate_pathlines(const PlaneVelocity& velocity, const PathlineWindow& window,
                                           const PathlineSeeding& seeding);

// The blocking indicator of Sec. 3.4 (Fig. 9): 1 when some line crosses
// x = 0 over the intruder against the slip (for u_s > 0: from +x to -x at
// z > 0, the flow passing over its top from right to left; mirrored for
// u_s < 0), 0 when none does (blocking: the lines above the intruder
// reverse before x = 0), NaN without lines. At u_s = 0 it reads the u_s > 0
// side.
double passes_over_top(const std::vector<PathPoint>& lines, double slip_velocity);

// The columns of a pathlines CSV: the line's number, the time from its seed
// and the point relative to the intruder centre.
inline constexpr io::CsvColumn kPathlineColumns[] = {{"line", "1"}, {"t", "s"}, {"x", "m"}, {"z", "m"}};

// PATH ("line,t,x,z", one row per point) and its units sidecar, written
// atomically (io::write_file_atomically).
void write_pathlines(const std::string& path, const std::vector<PathPoint>& lines);

// A file write_pathlines wrote; throws std::runtime_error naming the file
// and line when it cannot be read or a row is not four numbers.
std::vector<PathPoint> read_pathlines(const std::string& path);

}  // namespace granlift::measure

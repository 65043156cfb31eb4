#pragma once
// The simulation box: periodic or bounded per axis. Bounded axes have no
// walls of their own: confinement comes from particles (e.g. the shear
// cell's rough walls).
#include <array>
#include <cmath>

namespace granlift {

struct Box {
  std::array<double, 3> lo{0.0, 0.0, 0.0};
  std::array<double, 3> hi{1.0, 1.0, 1.0};
  std::array<bool, 3> periodic{true, true, false};

  double length(int axis) const { return hi[axis] - lo[axis]; }

  // Minimum-image separation along a periodic axis; identity otherwise.
  // Valid for |d| < 1.5 L, which holds because positions are re-wrapped at
  // every neighbour-list build.
  double minimum_image(double d, int axis) const {
    return minimum_image(d, length(axis), periodic[axis]);
  }
  // The same with the axis' length and periodicity given (hot loops hoist them).
  static double minimum_image(double d, double L, bool is_periodic) {
    // d * (1/L): the reciprocal is loop-invariant and hoisted, a division
    // per pair and axis is not.
    return is_periodic ? d - L * std::nearbyint(d * (1.0 / L)) : d;
  }

  // Maps a coordinate into [lo, hi) along a periodic axis.
  double wrap(double c, int axis) const {
    if (!periodic[axis]) return c;
    const double L = length(axis);
    double w = c - L * std::floor((c - lo[axis]) / L);
    if (w >= hi[axis]) w -= L;  // guard round-off at the upper edge
    return w;
  }
};

}  // namespace granlift

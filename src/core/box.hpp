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

// Box::minimum_image for all three axes with the lengths and reciprocals
// computed once, and without a branch: a bounded axis has L = +0 and
// 1/L = -0, for which d - L * nearbyint(d * 1/L) = d exactly, signed zeros
// included (with 1/L = +0, d = -0 would come out +0). Hot pair loops use
// this (a division and a test of the periodic flag per pair and axis were a
// tenth of the contact law's time); the result is bitwise Box::minimum_image's.
struct MinimumImage {
  double L[3] = {0.0, 0.0, 0.0}, inv[3] = {-0.0, -0.0, -0.0};
  explicit MinimumImage(const Box& b) {
    for (int a = 0; a < 3; ++a)
      if (b.periodic[a]) {
        L[a] = b.length(a);
        inv[a] = 1.0 / L[a];
      }
  }
  double operator()(double d, int axis) const {
    return d - L[axis] * std::nearbyint(d * inv[axis]);
  }
};

}  // namespace granlift

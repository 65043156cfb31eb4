#pragma once
// The body-fitted spherical grid of the half domain y >= 0 and the unknowns
// on it (docs/fluid.md, "Grid").
//
// Coordinates: polar axis y, so (z, x, y) = r (sin th cos ph, sin th sin ph,
// cos th) is right-handed in (r, th, ph). Reflections x -> -x (ph -> -ph) and
// z -> -z (ph -> pi - ph) map the grid onto itself when n_phi % 4 == 0, so a
// Stokes solution has zero lift to round-off; y -> -y is the symmetry plane
// th = pi/2, the edge of the half domain.
//
// Unknowns: u'_r on r-faces, u'_th on th-faces, u'_ph on ph-faces and the
// head Pi at cell centres, numbered in that order.
#include <cmath>
#include <vector>

#include "fluid/fluid.hpp"

namespace granlift::fluid {

struct Vec3 {
  double x = 0, y = 0, z = 0;
};
inline double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

// Spherical unit vectors (polar axis y), Cartesian components.
struct Basis {
  Vec3 er, et, ep;
};
inline Basis basis(double th, double ph) {
  const double st = std::sin(th), ct = std::cos(th), sp = std::sin(ph), cp = std::cos(ph);
  return {{st * sp, ct, st * cp}, {ct * sp, -st, ct * cp}, {cp, 0.0, -sp}};
}

struct Grid {
  int nr = 0, nt = 0, np = 0;
  double a = 0, R = 0, dt = 0, dp = 0, dlnr = 0;
  double c_stretch = 1.0;  // first-cell d(ln r) over the mean (Problem::wall_stretch)
  std::vector<double> rn, rc, tn, tc, pn, pc;  // nodes and cell centres
  long n_ur = 0, n_ut = 0, n_up = 0, n_p = 0, n = 0;

  // outer_ur: the outer r-faces r = R_out are unknowns too (Outflow).
  Grid(const GridSize& g, double radius, double outer, double wall_c, bool outer_ur);

  // Local d(ln r) per cell at radius r (inverse of the stretching map).
  double local_dlnr(double r) const;

  int kw(int k) const { return ((k % np) + np) % np; }  // periodic azimuth
  long ur(int i, int j, int k) const { return (static_cast<long>(i - 1) * nt + j) * np + kw(k); }
  long ut(int i, int j, int k) const {
    return n_ur + (static_cast<long>(i) * (nt - 1) + (j - 1)) * np + kw(k);
  }
  long up(int i, int j, int k) const {
    return n_ur + n_ut + (static_cast<long>(i) * nt + j) * np + kw(k);
  }
  long p(int i, int j, int k) const {
    return n_ur + n_ut + n_up + (static_cast<long>(i) * nt + j) * np + kw(k);
  }
};

}  // namespace granlift::fluid

#include "fluid/grid.hpp"

#include <algorithm>
#include <numbers>

#include "fluid/problem_check.hpp"

namespace granlift::fluid {

Grid::Grid(const GridSize& g, double radius, double outer, double wall_c, bool outer_ur) {
  constexpr double kPi = std::numbers::pi;
  nr = g.n_r;
  nt = g.n_theta;
  np = g.n_phi;
  a = radius;
  c_stretch = wall_c;
  R = outer * radius;
  dt = 0.5 * kPi / nt;
  dp = 2.0 * kPi / np;
  dlnr = std::log(R / a) / nr;
  // ln(r/a) = L (c xi + (1 - c) xi^2), xi = i/nr: logarithmic stretching
  // with the first cells c times the mean d(ln r) (the wall pressure and
  // shear need the resolution; the lift region r ~ 14-70 a stays ~uniform).
  for (int i = 0; i <= nr; ++i) {
    const double xi = static_cast<double>(i) / nr;
    rn.push_back(a * std::exp(dlnr * nr * (wall_c * xi + (1.0 - wall_c) * xi * xi)));
  }
  rn.back() = R;
  for (int i = 0; i < nr; ++i) rc.push_back(0.5 * (rn[i] + rn[i + 1]));
  for (int j = 0; j <= nt; ++j) tn.push_back(dt * j);
  for (int j = 0; j < nt; ++j) tc.push_back(dt * (j + 0.5));
  for (int k = 0; k <= np; ++k) pn.push_back(dp * k);
  for (int k = 0; k < np; ++k) pc.push_back(dp * (k + 0.5));
  n_ur = static_cast<long>(nr - 1 + (outer_ur ? 1 : 0)) * nt * np;
  n_ut = static_cast<long>(nr) * (nt - 1) * np;
  n_up = static_cast<long>(nr) * nt * np;
  n_p = static_cast<long>(nr) * nt * np;
  n = n_ur + n_ut + n_up + n_p;
}

double Grid::local_dlnr(double r) const {
  const double L = dlnr * nr, s = std::log(r / a) / L, c = c_stretch;
  const double xi = c >= 1.0 ? s : (-c + std::sqrt(c * c + 4.0 * (1.0 - c) * s)) / (2.0 * (1.0 - c));
  return dlnr * (c + 2.0 * (1.0 - c) * xi);
}

GridSize grid_size(const Problem& p) {
  check_problem(p);
  if (p.grid_size) {
    const GridSize& g = *p.grid_size;
    if (g.n_r < 3 || g.n_theta < 2 || g.n_phi < 8 || g.n_phi % 4 != 0)
      throw FluidError("fluid: grid needs n_r >= 3, n_theta >= 2, n_phi >= 8 and a multiple of 4");
    return g;
  }
  // d(theta) = d(phi), and two radial cells per d(theta) in ln r: the
  // one-sided second-order wall vorticity and wall shear need the radial
  // resolution, and so does the far field r > 100a (docs/fluid.md, "Grid").
  int nt = 8;
  if (p.grid == GridLevel::Medium) nt = 12;
  if (p.grid == GridLevel::Fine) nt = 16;
  const double dth = 0.5 * std::numbers::pi / nt;
  GridSize g;
  g.n_theta = nt;
  g.n_phi = 4 * nt;
  g.n_r = std::max(3, static_cast<int>(std::lround(2.0 * std::log(p.outer_radius) / dth)));
  return g;
}

}  // namespace granlift::fluid

#pragma once
// The discretised problem (docs/fluid.md, "Discretisation"): boundary data,
// the face velocities and edge vorticities as affine expressions in the
// unknowns, the momentum and continuity rows, and their assembly.
//
// Vorticity lives on edges (circulation / dual-face area, Stokes' theorem),
// the viscous term is the face curl of edge vorticity; every momentum row is
// multiplied by its dual volume A_f L*_f so that the Stokes block is
// symmetric.
#include <array>
#include <utility>
#include <vector>

#include "fluid/fluid.hpp"
#include "fluid/grid.hpp"
#include "fluid/sparse_lu.hpp"

namespace granlift::fluid {

// An affine expression sum_i w_i x[idx_i] + c in the unknowns.
struct Lin {
  std::vector<std::pair<long, double>> t;
  double c = 0.0;
  void add(long i, double w) { t.emplace_back(i, w); }
  void axpy(double s, const Lin& o) {
    for (const auto& [i, w] : o.t) t.emplace_back(i, s * w);
    c += s * o.c;
  }
  double eval(const std::vector<double>& x) const {
    double v = c;
    for (const auto& [i, w] : t) v += w * x[static_cast<size_t>(i)];
    return v;
  }
};

class Discretisation {
 public:
  Discretisation(const Problem& pr, const GridSize& gs);

  const Problem& problem() const { return P_; }
  const Grid& grid() const { return g_; }
  bool outflow() const { return P_.outer == OuterBoundary::Outflow; }
  // Outflow part of r = R_out: u_inf leaves the domain (u_inf . e_r > 0).
  // Decided by the far field alone, so the rotation by pi about y (u_s -> -u_s)
  // maps the pattern onto itself and F_L(-u_s) = -F_L(u_s) still holds.
  bool is_out(double th, double ph) const { return outflow() && uinf(g_.R, th, ph)[0] > 0.0; }

  // Far field u_inf = (gamma z - u_s, 0, 0) at a point, spherical components.
  std::array<double, 3> uinf(double r, double th, double ph) const {
    const Basis b = basis(th, ph);
    const Vec3 u{P_.shear_rate * r * b.er.z - P_.slip_velocity, 0.0, 0.0};
    return {dot(u, b.er), dot(u, b.et), dot(u, b.ep)};
  }
  // Outer boundary value of u' at r = R_out (spherical components).
  std::array<double, 3> outer_value(double th, double ph) const;

  // Face velocities u' (boundary values as constants). UR: r-face i (0..nr)
  // at cell (j, k). UT: th-face j (0..nt) at cell (i, k); the pole face j = 0
  // has no area and no unknown, and where a value is needed there (face
  // averages of the inertia terms and of the post-processing) it is the
  // linear extrapolation 2 u(tn_1) - u(tn_2) along the meridian (second
  // order); j = nt is the symmetry plane, u_th = 0. UP: ph-face k at (i, j).
  Lin UR(int i, int j, int k) const;
  Lin UT(int i, int j, int k) const;
  Lin UP(int i, int j, int k) const;

  // Free slip on r = a: zero tangential stress with u_r = 0 means
  // d(u_t/r)/dr = 0, so f = u_t/r = f_w + B (r - a)^2 near the wall and
  // f_w = w0 f(rc0) + w1 f(rc1); then omega_t = +-2 f_w (total velocity).
  std::pair<double, double> free_slip_weights() const {
    const double h0 = g_.rc[0] - g_.a, h1 = g_.rc[1] - g_.a;
    const double den = h1 * h1 - h0 * h0;
    return {h1 * h1 / den, -h0 * h0 / den};
  }

  // One momentum row: the linear part (viscous + pressure + linearised
  // inertia) and the four factors of the nonlinear term rho V (wa ua - wb ub).
  struct Row {
    long row = -1;
    Lin lin;
    Lin wa, ua, wb, ub;
    double scale = 0;  // rho * dual volume
  };
  Row row_ur(int i, int j, int k) const;
  Row row_ut(int i, int j, int k) const;
  Row row_up(int i, int j, int k) const;
  // -div u' (outward fluxes) of cell (i, j, k).
  Lin continuity(int i, int j, int k) const;

  template <class F>
  void for_each_row(F&& f) const {
    const Grid& g = g_;
    for (int i = 1; i < g.nr + (outflow() ? 1 : 0); ++i)
      for (int j = 0; j < g.nt; ++j)
        for (int k = 0; k < g.np; ++k) f(row_ur(i, j, k));
    for (int i = 0; i < g.nr; ++i)
      for (int j = 1; j < g.nt; ++j)
        for (int k = 0; k < g.np; ++k) f(row_ut(i, j, k));
    for (int i = 0; i < g.nr; ++i)
      for (int j = 0; j < g.nt; ++j)
        for (int k = 0; k < g.np; ++k) f(row_up(i, j, k));
  }

 private:
  // d f/dr at r = a from the quadratic through (a, f_w), (rc0, f0), (rc1, f1):
  // weights of f_w, f0, f1.
  std::array<double, 3> wall_derivative_weights() const;
  double rlo(int i) const { return i == 0 ? g_.a : g_.rc[i - 1]; }
  double rhi(int i) const { return i == g_.nr ? g_.R : g_.rc[i]; }
  // Edge vorticities omega' (Stokes' theorem on the dual face).
  Lin EP(int i, int j, int k) const;
  Lin ET(int i, int j, int k) const;
  Lin ER(int i, int j, int k) const;
  double mu_edge(double r, double th, double ph) const;
  void set_inertia(Row& R, int c, double V, double th, const std::array<double, 3>& u_inf, Lin w_a, Lin u_b,
                   Lin w_b, Lin u_a) const;

  Problem P_;
  Grid g_;
};

// The linear system: momentum rows, continuity rows (one cell pinned to
// Pi = 0 unless there is an outflow part), and the right-hand side without
// the nonlinear term.
struct LinearSystem {
  Triplets A;
  std::vector<double> b;
};
LinearSystem assemble(const Discretisation& d);

}  // namespace granlift::fluid

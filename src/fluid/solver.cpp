// Staggered spherical-grid Navier-Stokes solver for the fluid analogue.
// See fluid.hpp for the formulation and docs/fluid.md for the derivation.
//
// Coordinates: polar axis y, so (z, x, y) = r (sin th cos ph, sin th sin ph,
// cos th) is right-handed in (r, th, ph). Reflections x -> -x (ph -> -ph) and
// z -> -z (ph -> pi - ph) map the grid onto itself when n_phi % 4 == 0, so a
// Stokes solution has zero lift to round-off; y -> -y is the symmetry plane
// th = pi/2, the edge of the half domain.
//
// Unknowns: u'_r on r-faces, u'_th on th-faces, u'_ph on ph-faces and the
// head Pi = p' + rho (|u|^2 - |u_inf|^2)/2 at cell centres. Vorticity lives
// on edges (circulation / dual-face area, Stokes theorem), the viscous term is
// the face curl of edge vorticity; every momentum row is multiplied by its
// dual volume A_f L*_f so that the Stokes block is symmetric.
#include <umfpack.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <sstream>
#include <utility>

#include "fluid/fluid.hpp"

namespace granlift::fluid {
namespace {

constexpr double kPi = std::numbers::pi;

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct Vec3 {
  double x = 0, y = 0, z = 0;
};

// Spherical unit vectors (polar axis y), Cartesian components.
struct Basis {
  Vec3 er, et, ep;
};
Basis basis(double th, double ph) {
  const double st = std::sin(th), ct = std::cos(th), sp = std::sin(ph), cp = std::cos(ph);
  return {{st * sp, ct, st * cp}, {ct * sp, -st, ct * cp}, {cp, 0.0, -sp}};
}
double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

// int n dA over the sphere patch r = a, th in [t0, t1], ph in [p0, p1] (exact).
Vec3 vector_area(double a, double t0, double t1, double p0, double p1) {
  const double iss = 0.5 * (t1 - t0) - 0.25 * (std::sin(2.0 * t1) - std::sin(2.0 * t0));  // int sin^2
  const double isc = 0.5 * (std::sin(t1) * std::sin(t1) - std::sin(t0) * std::sin(t0));   // int sin cos
  return {a * a * iss * (std::cos(p0) - std::cos(p1)), a * a * isc * (p1 - p0),
          a * a * iss * (std::sin(p1) - std::sin(p0))};
}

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
Lin constant(double c) {
  Lin l;
  l.c = c;
  return l;
}

struct Grid {
  int nr = 0, nt = 0, np = 0;
  double a = 0, R = 0, dt = 0, dp = 0, dlnr = 0;
  std::vector<double> rn, rc, tn, tc, pn, pc;
  long n_ur = 0, n_ut = 0, n_up = 0, n_p = 0, n = 0;

  // outer_ur: the outer r-faces r = R_out are unknowns too (Outflow).
  Grid(const GridSize& g, double radius, double outer, double wall_c, bool outer_ur = false) {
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
  double c_stretch = 1.0;
  // Local d(ln r) per cell at radius r (inverse of the stretching map).
  double local_dlnr(double r) const {
    const double L = dlnr * nr, s = std::log(r / a) / L, c = c_stretch;
    const double xi = c >= 1.0 ? s : (-c + std::sqrt(c * c + 4.0 * (1.0 - c) * s)) / (2.0 * (1.0 - c));
    return dlnr * (c + 2.0 * (1.0 - c) * xi);
  }
  int kw(int k) const { return ((k % np) + np) % np; }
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

// The discretised problem: boundary data, stencils and assembly.
class Discretisation {
 public:
  Discretisation(const Problem& pr, const GridSize& gs)
      : P_(pr),
        g_(gs, pr.radius, pr.outer_radius, pr.wall_stretch, pr.outer == OuterBoundary::Outflow) {}

  bool outflow() const { return P_.outer == OuterBoundary::Outflow; }
  // Outflow part of r = R_out: u_inf leaves the domain (u_inf . e_r > 0).
  // Decided by the far field alone, so the rotation by pi about y (u_s -> -u_s)
  // maps the pattern onto itself and F_L(-u_s) = -F_L(u_s) still holds.
  bool is_out(double th, double ph) const { return outflow() && uinf(g_.R, th, ph)[0] > 0.0; }

  const Grid& grid() const { return g_; }

  // Far field u_inf = (gamma z - u_s, 0, 0) at a point, spherical components.
  std::array<double, 3> uinf(double r, double th, double ph) const {
    const Basis b = basis(th, ph);
    const Vec3 u{P_.shear_rate * r * b.er.z - P_.slip_velocity, 0.0, 0.0};
    return {dot(u, b.er), dot(u, b.et), dot(u, b.ep)};
  }
  // Outer boundary value of u' (spherical components).
  std::array<double, 3> outer_value(double th, double ph) const {
    if (P_.outer != OuterBoundary::Stokes) return {0.0, 0.0, 0.0};
    const Basis b = basis(th, ph);
    const double r = g_.R;
    StokesValue s;
    if (P_.wall == Wall::NoSlip) {
      s = stokes_disturbance(P_, r * b.er.x, r * b.er.y, r * b.er.z);
    } else {
      // Free-slip (bubble) sphere in uniform flow U = -u_s e_x: a Stokeslet of
      // 2/3 strength, u' = -(a/2)(U/r + x (U.x)/r^3); rigid rotation needs no
      // disturbance; the strain part is not imposed (documented).
      const double U = -P_.slip_velocity, x = r * b.er.x;
      const double ux = -(P_.radius / 2.0) * (U / r + x * (U * x) / (r * r * r));
      const double uy = -(P_.radius / 2.0) * (r * b.er.y * (U * x) / (r * r * r));
      const double uz = -(P_.radius / 2.0) * (r * b.er.z * (U * x) / (r * r * r));
      s = {ux, uy, uz, 0.0};
    }
    const Vec3 u{s.u, s.v, s.w};
    return {dot(u, b.er), dot(u, b.et), dot(u, b.ep)};
  }

  // ---- velocity accessors (Lin in the unknowns, boundary values as constants)
  // u'_r on r-face i (0..nr), at cell (j, k).
  Lin UR(int i, int j, int k) const {
    k = g_.kw(k);
    if (i == 0) return constant(-uinf(g_.a, g_.tc[j], g_.pc[k])[0]);
    if (i == g_.nr && !outflow()) return constant(outer_value(g_.tc[j], g_.pc[k])[0]);
    Lin l;
    l.add(g_.ur(i, j, k), 1.0);
    return l;
  }
  // u'_th on th-face j (0..nt), at cell (i, k). The pole face j = 0 has no
  // area and no unknown; where a value is needed there (face averages of
  // the inertia terms and of the post-processing) it is the linear
  // extrapolation 2 u(tn_1) - u(tn_2) along the meridian (second order).
  // j = nt is the symmetry plane: u_th = 0.
  Lin UT(int i, int j, int k) const {
    if (j >= g_.nt) return {};
    Lin l;
    if (j == 0) {
      l.axpy(2.0, UT(i, 1, k));
      l.axpy(-1.0, UT(i, 2, k));
      return l;
    }
    l.add(g_.ut(i, j, k), 1.0);
    return l;
  }
  Lin UP(int i, int j, int k) const {
    Lin l;
    l.add(g_.up(i, j, k), 1.0);
    return l;
  }

  // Free slip on r = a: zero tangential stress with u_r = 0 means
  // d(u_t/r)/dr = 0, so f = u_t/r = f_w + B (r - a)^2 near the wall and
  // f_w = w0 f(rc0) + w1 f(rc1); then omega_t = +-2 f_w (total velocity).
  std::pair<double, double> free_slip_weights() const {
    const double h0 = g_.rc[0] - g_.a, h1 = g_.rc[1] - g_.a;
    const double den = h1 * h1 - h0 * h0;
    return {h1 * h1 / den, -h0 * h0 / den};
  }

  bool wall_order2() const { return P_.wall == Wall::NoSlip; }
  // d f/dr at r = a from the quadratic through (a, f_w), (rc0, f0), (rc1, f1):
  // weights of f_w, f0, f1.
  std::array<double, 3> wall_derivative_weights() const {
    const double h1 = g_.rc[0] - g_.a, h2 = g_.rc[1] - g_.a;
    return {-(h1 + h2) / (h1 * h2), h2 / (h1 * (h2 - h1)), -h1 / (h2 * (h2 - h1))};
  }

  // ---- edge vorticity omega' (Stokes theorem on the dual face)
  double rlo(int i) const { return i == 0 ? g_.a : g_.rc[i - 1]; }
  double rhi(int i) const { return i == g_.nr ? g_.R : g_.rc[i]; }

  // omega'_ph on the edge (rn_i, tn_j, pc_k), j in 1..nt-1 (0 on j = nt).
  Lin EP(int i, int j, int k) const {
    if (j <= 0 || j >= g_.nt) return {};
    k = g_.kw(k);
    if (i == g_.nr && is_out(g_.tn[j], g_.pc[k])) return {};  // natural: n x omega' = 0
    const double lo = rlo(i), hi = rhi(i), dt = g_.dt;
    if (i == 0 && P_.wall == Wall::FreeSlip) {
      // Zero tangential stress on u_r = 0: d(u_th)/dr = u_th/r, so
      // omega_ph = 2 u_th/a, with u_th(a) = u_th(rc0) a/rc0 (total velocity).
      // f = u_th/r has zero slope at the wall; f(a) from the even quadratic
      // through the first two cell centres (second order).
      const auto [w0, w1] = free_slip_weights();
      Lin l;
      l.axpy(2.0 * w0 / g_.rc[0], UT(0, j, k));
      l.axpy(2.0 * w1 / g_.rc[1], UT(1, j, k));
      l.c += 2.0 * (w0 / g_.rc[0] * uinf(g_.rc[0], g_.tn[j], g_.pc[k])[1] +
                    w1 / g_.rc[1] * uinf(g_.rc[1], g_.tn[j], g_.pc[k])[1]);
      return l;  // omega_inf has no ph component
    }
    if (i == 0 && wall_order2()) {
      // No-slip wall edge: omega_ph = (1/a)[d(r u_th)/dr - du_r/dth] at r = a,
      // d/dr one-sided through a, rc0, rc1 (second order at the wall).
      const auto c = wall_derivative_weights();
      Lin l;
      l.c += c[0] * g_.a * (-uinf(g_.a, g_.tn[j], g_.pc[k])[1]) / g_.a;
      l.axpy(c[1] * g_.rc[0] / g_.a, UT(0, j, k));
      l.axpy(c[2] * g_.rc[1] / g_.a, UT(1, j, k));
      l.axpy(-1.0 / (g_.a * dt), UR(0, j, k));
      l.axpy(1.0 / (g_.a * dt), UR(0, j - 1, k));
      return l;
    }
    Lin circ;
    circ.axpy(hi - lo, UR(i, j - 1, k));
    circ.axpy(-(hi - lo), UR(i, j, k));
    // th-integrals at r = hi (cell i) and r = lo (cell i-1).
    if (i < g_.nr) {
      circ.axpy(dt * hi, UT(i, j, k));
    } else {
      circ.c += dt * hi * outer_value(g_.tn[j], g_.pc[k])[1];
    }
    if (i > 0) {
      circ.axpy(-dt * lo, UT(i - 1, j, k));
    } else {
      circ.c += -dt * lo * (-uinf(g_.a, g_.tn[j], g_.pc[k])[1]);
    }
    const double area = dt * (hi * hi - lo * lo) / 2.0;
    Lin l;
    l.axpy(1.0 / area, circ);
    return l;
  }
  // omega'_th on the edge (rn_i, tc_j, pn_k).
  Lin ET(int i, int j, int k) const {
    k = g_.kw(k);
    if (i == g_.nr && is_out(g_.tc[j], g_.pn[k])) return {};  // natural: n x omega' = 0
    const double lo = rlo(i), hi = rhi(i), st = std::sin(g_.tc[j]), dp = g_.dp;
    if (i == 0 && P_.wall == Wall::FreeSlip) {
      // omega_th = -2 u_ph/a on a free-slip wall; omega_inf,th = -gamma sin th.
      const auto [w0, w1] = free_slip_weights();
      Lin l;
      l.axpy(-2.0 * w0 / g_.rc[0], UP(0, j, k));
      l.axpy(-2.0 * w1 / g_.rc[1], UP(1, j, k));
      l.c += -2.0 * (w0 / g_.rc[0] * uinf(g_.rc[0], g_.tc[j], g_.pn[k])[2] +
                     w1 / g_.rc[1] * uinf(g_.rc[1], g_.tc[j], g_.pn[k])[2]) +
             P_.shear_rate * st;
      return l;
    }
    if (i == 0 && wall_order2()) {
      // No-slip wall edge: omega_th = (1/a)[-d(r u_ph)/dr + du_r/(sin th dph)].
      const auto c = wall_derivative_weights();
      Lin l;
      l.c += -c[0] * g_.a * (-uinf(g_.a, g_.tc[j], g_.pn[k])[2]) / g_.a;
      l.axpy(-c[1] * g_.rc[0] / g_.a, UP(0, j, k));
      l.axpy(-c[2] * g_.rc[1] / g_.a, UP(1, j, k));
      l.axpy(1.0 / (g_.a * st * dp), UR(0, j, k));
      l.axpy(-1.0 / (g_.a * st * dp), UR(0, j, k - 1));
      return l;
    }
    Lin circ;
    if (i > 0) {
      circ.axpy(st * dp * lo, UP(i - 1, j, k));
    } else {
      circ.c += st * dp * lo * (-uinf(g_.a, g_.tc[j], g_.pn[k])[2]);
    }
    if (i < g_.nr) {
      circ.axpy(-st * dp * hi, UP(i, j, k));
    } else {
      circ.c += -st * dp * hi * outer_value(g_.tc[j], g_.pn[k])[2];
    }
    circ.axpy(hi - lo, UR(i, j, k));
    circ.axpy(-(hi - lo), UR(i, j, k - 1));
    const double area = st * dp * (hi * hi - lo * lo) / 2.0;
    Lin l;
    l.axpy(1.0 / area, circ);
    return l;
  }
  // omega'_r on the edge (rc_i, tn_j, pn_k); j = 0 is the polar axis (one
  // edge per i, the cap theta < tc_0 as dual face); 0 on j = nt.
  Lin ER(int i, int j, int k) const {
    if (j >= g_.nt) return {};
    const double r = g_.rc[i], dt = g_.dt, dp = g_.dp;
    Lin circ;
    double area = 0;
    if (j == 0) {
      const double s0 = std::sin(g_.tc[0]);
      for (int kk = 0; kk < g_.np; ++kk) circ.axpy(r * dp * s0, UP(i, 0, kk));
      area = r * r * 2.0 * kPi * (1.0 - std::cos(g_.tc[0]));
    } else {
      circ.axpy(r * dt, UT(i, j, k - 1));
      circ.axpy(-r * dt, UT(i, j, k));
      circ.axpy(r * dp * std::sin(g_.tc[j]), UP(i, j, k));
      circ.axpy(-r * dp * std::sin(g_.tc[j - 1]), UP(i, j - 1, k));
      area = r * r * dp * (std::cos(g_.tc[j - 1]) - std::cos(g_.tc[j]));
    }
    Lin l;
    l.axpy(1.0 / area, circ);
    return l;
  }

  // Effective viscosity on an edge: eta, raised to rho |u_inf| h / 2 where the
  // cell Peclet number Pe = rho |u_inf| h / eta exceeds 2 (hybrid upwinding:
  // central differences for Pe < 2, first-order upwind diffusion beyond), and
  // limited to upwind_limit * eta. The limit matters: with |u_inf| ~ gamma r and
  // h ~ r d(theta) the unlimited value grows like r^2, so the local shear
  // length sqrt(nu_eff/gamma) ~ 0.3 r never falls behind r and the inertial
  // screening of the Stokeslet (Saffman's outer region) is lost; the lift then
  // grows like ln R_out (+16 % per doubling at u_s = 0.5, docs/fluid.md).
  double mu_edge(double r, double th, double ph) const {
    const double mu = P_.viscosity;
    if (!P_.upwind || P_.density <= 0.0) return mu;
    const auto u = uinf(r, th, ph);
    const double speed = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    const double h = r * std::max({g_.dt, std::sin(th) * g_.dp, g_.local_dlnr(r)});
    const double m = std::max(mu, 0.5 * P_.density * speed * h);
    return P_.upwind_limit > 0.0 ? std::min(m, P_.upwind_limit * mu) : m;
  }

  // One momentum row: the linear part (viscous + pressure + linearised
  // inertia) and the four factors of the nonlinear term rho V (wa ua - wb ub).
  struct Row {
    long row = -1;
    Lin lin;
    Lin wa, ua, wb, ub;
    double scale = 0;  // rho * dual volume
  };

  // Inertia of the momentum row for component c (0 r, 1 th, 2 ph) with
  // a = c+1, b = c+2 (cyclic): (omega x u)_c = omega_a u_b - omega_b u_a.
  // The four factors are face averages of edge vorticities and face
  // velocities (u'). The linear part rho V (omega_inf x u' + omega' x u_inf)
  // goes into R.lin with omega_inf = gamma e_y = gamma (cos th, -sin th, 0)
  // and u_inf at the face; the rest, rho V omega' x u', is kept as the four
  // factors for the defect correction.
  void set_inertia(Row& R, int c, double V, double th, const std::array<double, 3>& u_inf, Lin w_a, Lin u_b,
                   Lin w_b, Lin u_a) const {
    const int a = (c + 1) % 3, b = (c + 2) % 3;
    const std::array<double, 3> w_inf{P_.shear_rate * std::cos(th), -P_.shear_rate * std::sin(th), 0.0};
    R.scale = P_.density * V;
    if (P_.density > 0) {
      R.lin.axpy(R.scale * w_inf[a], u_b);
      R.lin.axpy(R.scale * u_inf[b], w_a);
      R.lin.axpy(-R.scale * w_inf[b], u_a);
      R.lin.axpy(-R.scale * u_inf[a], w_b);
    }
    R.wa = std::move(w_a);
    R.ua = std::move(u_b);
    R.wb = std::move(w_b);
    R.ub = std::move(u_a);
  }

  Row row_ur(int i, int j, int k) const {
    const Grid& g = g_;
    Row R;
    R.row = g.ur(i, j, k);
    const bool outer = i == g.nr;  // Outflow only: the outer r-face is an unknown
    if (outer && !is_out(g.tc[j], g.pc[k])) {
      // Inflow part: u'_r = 0 (scaled like a viscous row).
      R.lin.add(R.row, P_.viscosity * g.R);
      return R;
    }
    // Outer face: dual cell [rc_{nr-1}, R] (half cell), head Pi = 0 outside.
    const double Ls = outer ? g.R - g.rc[i - 1] : g.rc[i] - g.rc[i - 1];
    const double A = g.rn[i] * g.rn[i] * g.dp * (std::cos(g.tn[j]) - std::cos(g.tn[j + 1]));
    const double V = A * Ls;
    const double r = g.rn[i];
    // Viscous: L* sum(+- mu_e omega_e L_e) over the face's boundary edges.
    auto visc = [&](double coef, const Lin& w, double mue) { R.lin.axpy(coef * Ls * mue, w); };
    const double Lth = r * g.dt;
    visc(Lth, ET(i, j, k), mu_edge(r, g.tc[j], g.pn[k]));
    visc(-Lth, ET(i, j, k + 1), mu_edge(r, g.tc[j], g.pn[k + 1]));
    if (j + 1 < g.nt)
      visc(r * std::sin(g.tn[j + 1]) * g.dp, EP(i, j + 1, k), mu_edge(r, g.tn[j + 1], g.pc[k]));
    if (j > 0) visc(-r * std::sin(g.tn[j]) * g.dp, EP(i, j, k), mu_edge(r, g.tn[j], g.pc[k]));
    if (!outer) R.lin.add(g.p(i, j, k), A);
    R.lin.add(g.p(i - 1, j, k), -A);
    // Inertia (on the outer face the tangential velocities of the last cell
    // layer, zero-gradient).
    Lin upavg;
    for (int ii : {i - 1, i})
      for (int kk : {k, k + 1}) upavg.axpy(0.25, UP(outer ? i - 1 : ii, j, kk));
    Lin utavg;
    for (int ii : {i - 1, i})
      for (int jj : {j, j + 1}) utavg.axpy(0.25, UT(outer ? i - 1 : ii, jj, k));
    Lin wth;
    wth.axpy(0.5, ET(i, j, k));
    wth.axpy(0.5, ET(i, j, k + 1));
    Lin wph;
    if (j == 0) {  // omega_ph at the pole edge: linear extrapolation (as UT)
      wph.axpy(1.5, EP(i, 1, k));
      wph.axpy(-0.5, EP(i, 2, k));
    } else {
      wph.axpy(0.5, EP(i, j, k));
      wph.axpy(0.5, EP(i, j + 1, k));
    }
    set_inertia(R, 0, V, g.tc[j], uinf(r, g.tc[j], g.pc[k]), std::move(wth), std::move(upavg), std::move(wph),
                std::move(utavg));
    return R;
  }

  Row row_ut(int i, int j, int k) const {
    const Grid& g = g_;
    Row R;
    R.row = g.ut(i, j, k);
    const double rc = g.rc[i];
    const double Ls = rc * g.dt;
    const double dr = g.rn[i + 1] - g.rn[i];
    const double A = std::sin(g.tn[j]) * g.dp * (g.rn[i + 1] * g.rn[i + 1] - g.rn[i] * g.rn[i]) / 2.0;
    const double V = A * Ls;
    const double st = std::sin(g.tn[j]);
    auto visc = [&](double coef, const Lin& w, double mue) { R.lin.axpy(coef * Ls * mue, w); };
    visc(g.rn[i] * st * g.dp, EP(i, j, k), mu_edge(g.rn[i], g.tn[j], g.pc[k]));
    visc(-g.rn[i + 1] * st * g.dp, EP(i + 1, j, k), mu_edge(g.rn[i + 1], g.tn[j], g.pc[k]));
    visc(dr, ER(i, j, k + 1), mu_edge(rc, g.tn[j], g.pn[k + 1]));
    visc(-dr, ER(i, j, k), mu_edge(rc, g.tn[j], g.pn[k]));
    R.lin.add(g.p(i, j, k), A);
    R.lin.add(g.p(i, j - 1, k), -A);
    Lin upavg;
    for (int jj : {j - 1, j})
      for (int kk : {k, k + 1}) upavg.axpy(0.25, UP(i, jj, kk));
    Lin uravg;
    for (int ii : {i, i + 1})
      for (int jj : {j - 1, j}) uravg.axpy(0.25, UR(ii, jj, k));
    Lin wph;
    wph.axpy(0.5, EP(i, j, k));
    wph.axpy(0.5, EP(i + 1, j, k));
    Lin wr;
    wr.axpy(0.5, ER(i, j, k));
    wr.axpy(0.5, ER(i, j, k + 1));
    set_inertia(R, 1, V, g.tn[j], uinf(rc, g.tn[j], g.pc[k]), std::move(wph), std::move(uravg), std::move(wr),
                std::move(upavg));
    return R;
  }

  Row row_up(int i, int j, int k) const {
    const Grid& g = g_;
    Row R;
    R.row = g.up(i, j, k);
    const double rc = g.rc[i];
    const double Ls = rc * std::sin(g.tc[j]) * g.dp;
    const double dr = g.rn[i + 1] - g.rn[i];
    const double A = g.dt * (g.rn[i + 1] * g.rn[i + 1] - g.rn[i] * g.rn[i]) / 2.0;
    const double V = A * Ls;
    auto visc = [&](double coef, const Lin& w, double mue) { R.lin.axpy(coef * Ls * mue, w); };
    visc(dr, ER(i, j, k), mu_edge(rc, g.tn[j], g.pn[k]));
    if (j + 1 < g.nt) visc(-dr, ER(i, j + 1, k), mu_edge(rc, g.tn[j + 1], g.pn[k]));
    visc(g.rn[i + 1] * g.dt, ET(i + 1, j, k), mu_edge(g.rn[i + 1], g.tc[j], g.pn[k]));
    visc(-g.rn[i] * g.dt, ET(i, j, k), mu_edge(g.rn[i], g.tc[j], g.pn[k]));
    R.lin.add(g.p(i, j, k), A);
    R.lin.add(g.p(i, j, k - 1), -A);
    Lin utavg;
    for (int jj : {j, j + 1})
      for (int kk : {k - 1, k}) utavg.axpy(0.25, UT(i, jj, kk));
    Lin uravg;
    for (int ii : {i, i + 1})
      for (int kk : {k - 1, k}) uravg.axpy(0.25, UR(ii, j, kk));
    Lin wr;
    wr.axpy(0.5, ER(i, j, k));
    wr.axpy(0.5, ER(i, j + 1, k));
    Lin wth;
    wth.axpy(0.5, ET(i, j, k));
    wth.axpy(0.5, ET(i + 1, j, k));
    set_inertia(R, 2, V, g.tc[j], uinf(rc, g.tc[j], g.pn[k]), std::move(wr), std::move(utavg), std::move(wth),
                std::move(uravg));
    return R;
  }

  // -div u' (outward fluxes) of cell (i, j, k); the pinned cell gets Pi = 0.
  Lin continuity(int i, int j, int k) const {
    const Grid& g = g_;
    Lin l;
    const double cth0 = std::cos(g.tn[j]), cth1 = std::cos(g.tn[j + 1]);
    const double Ar0 = g.rn[i] * g.rn[i] * g.dp * (cth0 - cth1);
    const double Ar1 = g.rn[i + 1] * g.rn[i + 1] * g.dp * (cth0 - cth1);
    const double ring = (g.rn[i + 1] * g.rn[i + 1] - g.rn[i] * g.rn[i]) / 2.0;
    l.axpy(-Ar1, UR(i + 1, j, k));
    l.axpy(Ar0, UR(i, j, k));
    if (j + 1 < g.nt) l.axpy(-std::sin(g.tn[j + 1]) * g.dp * ring, UT(i, j + 1, k));
    if (j > 0) l.axpy(std::sin(g.tn[j]) * g.dp * ring, UT(i, j, k));
    l.axpy(-g.dt * ring, UP(i, j, k + 1));
    l.axpy(g.dt * ring, UP(i, j, k));
    return l;
  }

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

  const Problem& problem() const { return P_; }

 private:
  Problem P_;
  Grid g_;
};

// Compressed-column matrix for UMFPACK.
struct Csc {
  long n = 0;
  std::vector<long> Ap, Ai;
  std::vector<double> Ax;
};

struct Assembled {
  Csc A;
  std::vector<double> b;  // right-hand side without the nonlinear term
};

Assembled assemble(const Discretisation& d) {
  const Grid& g = d.grid();
  std::vector<long> Ti, Tj;
  std::vector<double> Tx;
  const size_t guess = static_cast<size_t>(g.n) * 24;
  Ti.reserve(guess);
  Tj.reserve(guess);
  Tx.reserve(guess);
  std::vector<double> b(static_cast<size_t>(g.n), 0.0);
  auto emit = [&](long row, const Lin& l) {
    for (const auto& [c, w] : l.t) {
      if (w == 0.0) continue;
      Ti.push_back(row);
      Tj.push_back(c);
      Tx.push_back(w);
    }
    b[static_cast<size_t>(row)] += -l.c;
  };
  d.for_each_row([&](const Discretisation::Row& R) { emit(R.row, R.lin); });
  // Continuity; the last outer cell of the polar row is replaced by Pi = 0
  // (the system fixes Pi up to a constant; the far-field mean is set later).
  // With an outflow part Pi = 0 there fixes the constant: nothing is pinned.
  const int pi = d.outflow() ? -1 : g.nr - 1, pj = 0, pk = 0;
  for (int i = 0; i < g.nr; ++i)
    for (int j = 0; j < g.nt; ++j)
      for (int k = 0; k < g.np; ++k) {
        const long row = g.p(i, j, k);
        if (i == pi && j == pj && k == pk) {
          const double s = g.dt * (g.rn[i + 1] * g.rn[i + 1] - g.rn[i] * g.rn[i]) / 2.0;
          Ti.push_back(row);
          Tj.push_back(row);
          Tx.push_back(s);
          continue;
        }
        emit(row, d.continuity(i, j, k));
      }
  Assembled out;
  out.b = std::move(b);
  Csc& A = out.A;
  A.n = g.n;
  const long nz = static_cast<long>(Tx.size());
  A.Ap.assign(static_cast<size_t>(g.n + 1), 0);
  A.Ai.resize(static_cast<size_t>(nz));
  A.Ax.resize(static_cast<size_t>(nz));
  const long st = umfpack_dl_triplet_to_col(g.n, g.n, nz, Ti.data(), Tj.data(), Tx.data(),
                                            A.Ap.data(), A.Ai.data(), A.Ax.data(), nullptr);
  if (st != UMFPACK_OK) throw FluidError("fluid: UMFPACK triplet_to_col failed, status " + std::to_string(st));
  const long nnz = A.Ap.back();
  A.Ai.resize(static_cast<size_t>(nnz));
  A.Ax.resize(static_cast<size_t>(nnz));
  return out;
}

// RAII for the UMFPACK objects.
struct Umf {
  void* symbolic = nullptr;
  void* numeric = nullptr;
  double control[UMFPACK_CONTROL];
  double info[UMFPACK_INFO];
  explicit Umf(Ordering ord) {
    umfpack_dl_defaults(control);
    control[UMFPACK_ORDERING] = ord == Ordering::Metis ? UMFPACK_ORDERING_METIS : UMFPACK_ORDERING_AMD;
    // Measured on 2k-17k unknowns: the unsymmetric strategy (column
    // ordering of A) needs 2-4x fewer flops than the symmetric one (A + A',
    // diagonal pivots), whose zero pressure diagonal forces delayed pivots.
    control[UMFPACK_STRATEGY] = UMFPACK_STRATEGY_UNSYMMETRIC;
  }
  ~Umf() {
    if (numeric) umfpack_dl_free_numeric(&numeric);
    if (symbolic) umfpack_dl_free_symbolic(&symbolic);
  }
  Umf(const Umf&) = delete;
  Umf& operator=(const Umf&) = delete;
};

// Effective rate against UMFPACK's symbolic flop estimate (an upper bound),
// calibrated on the coarse level (26.5k unknowns: estimate 9.5e10 flops,
// 16 s CPU per solve incl. 6-8 defect-correction iterations, reference
// BLAS, 2026-12-13). Used only for the ETA.
constexpr double kFlopRate = 5.0e9;

void check_problem(const Problem& p) {
  auto bad = [](const std::string& m) { throw FluidError("fluid: " + m); };
  if (!(p.radius > 0)) bad("radius must be > 0");
  if (!(p.viscosity > 0)) bad("viscosity must be > 0");
  if (!(p.density >= 0)) bad("density must be >= 0");
  if (!(p.outer_radius > 2.0)) bad("outer radius must be > 2 (in units of a)");
  if (!std::isfinite(p.slip_velocity) || !std::isfinite(p.shear_rate)) bad("non-finite flow");
  if (!(p.memory_limit > 0)) bad("memory limit must be > 0");
  if (!(p.wall_stretch > 0.0 && p.wall_stretch <= 1.0)) bad("wall_stretch must be in (0, 1]");
  if (!(p.upwind_limit == 0.0 || p.upwind_limit >= 1.0)) bad("upwind_limit must be 0 (none) or >= 1");
}

Estimate symbolic_estimate(const Assembled& as, const GridSize& gs, Umf& umf) {
  const long st = umfpack_dl_symbolic(as.A.n, as.A.n, as.A.Ap.data(), as.A.Ai.data(), as.A.Ax.data(),
                                      &umf.symbolic, umf.control, umf.info);
  if (st != UMFPACK_OK) throw FluidError("fluid: UMFPACK symbolic analysis failed, status " + std::to_string(st));
  Estimate e;
  e.grid = gs;
  e.unknowns = as.A.n;
  e.nonzeros = as.A.Ap.back();
  const double unit = umf.info[UMFPACK_SIZE_OF_UNIT];
  const double matrix = static_cast<double>(e.nonzeros) * (8.0 + 8.0) * 2.5;  // A, triplets
  e.memory_bytes = umf.info[UMFPACK_PEAK_MEMORY_ESTIMATE] * unit + matrix +
                   static_cast<double>(e.unknowns) * 8.0 * 10.0;
  e.flops = umf.info[UMFPACK_FLOPS_ESTIMATE];
  e.seconds = e.flops / kFlopRate;
  return e;
}

std::string gb(double bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f GB", bytes / 1e9);
  return buf;
}

}  // namespace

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
  // resolution (drag -3.6 % at one cell per d(theta), n_theta = 8, against
  // -1.4 % at two), and the far field r > 100a needs it too (docs/fluid.md).
  int nt = 8;
  if (p.grid == GridLevel::Medium) nt = 12;
  if (p.grid == GridLevel::Fine) nt = 16;
  const double dth = 0.5 * kPi / nt;
  GridSize g;
  g.n_theta = nt;
  g.n_phi = 4 * nt;
  g.n_r = std::max(3, static_cast<int>(std::lround(2.0 * std::log(p.outer_radius) / dth)));
  return g;
}

StokesValue stokes_disturbance(const Problem& p, double x, double y, double z) {
  // physics-methods Sec. 5 with U = -u_s e_x, E = (gamma/2)(ex ez + ez ex),
  // Omega = (0, gamma/2, 0); returns u - u_inf and p - P0.
  const double a = p.radius, mu = p.viscosity, gam = p.shear_rate;
  const double U = -p.slip_velocity;
  const double r2 = x * x + y * y + z * z, r = std::sqrt(r2);
  const double a_r = a / r, a3 = a_r * a_r * a_r, a5 = a3 * a_r * a_r;
  const double Ux = U * x;  // U . x
  const double dip = (0.75 * a_r - 0.75 * a3) / r2;
  double u = U * (-0.75 * a_r - 0.25 * a3) - x * Ux * dip;
  double v = -y * Ux * dip;
  double w = -z * Ux * dip;
  // Strain: E.x = (gamma/2)(z, 0, x), x.E.x = gamma x z.
  const double xEx = gam * x * z;
  u += -(0.5 * gam * z) * a5 - 2.5 * x * xEx / r2 * (a3 - a5);
  v += -2.5 * y * xEx / r2 * (a3 - a5);
  w += -(0.5 * gam * x) * a5 - 2.5 * z * xEx / r2 * (a3 - a5);
  // Rotation: Omega x x = (gamma/2)(z, 0, -x).
  u += -(0.5 * gam * z) * a3;
  w += (0.5 * gam * x) * a3;
  const double pp = -1.5 * mu * a * Ux / (r2 * r) - 5.0 * mu * a * a * a * xEx / (r2 * r2 * r);
  return {u, v, w, pp};
}

Estimate estimate(const Problem& p) {
  const GridSize gs = grid_size(p);
  Discretisation d(p, gs);
  const Assembled as = assemble(d);
  Umf umf(p.ordering);
  return symbolic_estimate(as, gs, umf);
}

Result solve(const Problem& p, const Progress& progress) {
  const auto t0 = Clock::now();
  auto report = [&](std::string_view stage, double frac, double eta) {
    if (progress) progress(stage, frac, eta);
  };
  const GridSize gs = grid_size(p);
  Discretisation d(p, gs);
  const Grid& g = d.grid();
  report("assemble", 0.0, -1.0);
  const Assembled as = assemble(d);
  Umf umf(p.ordering);
  Result res;
  res.estimate = symbolic_estimate(as, gs, umf);
  if (res.estimate.memory_bytes > p.memory_limit) {
    throw FluidError("fluid: grid " + std::to_string(gs.n_r) + "x" + std::to_string(gs.n_theta) + "x" +
                     std::to_string(gs.n_phi) + " needs an estimated " + gb(res.estimate.memory_bytes) +
                     ", over the memory limit of " + gb(p.memory_limit) +
                     "; use a coarser grid or a higher limit");
  }
  report("factorise", 0.05, res.estimate.seconds);
  const auto tf = Clock::now();
  long st = umfpack_dl_numeric(as.A.Ap.data(), as.A.Ai.data(), as.A.Ax.data(), umf.symbolic, &umf.numeric,
                               umf.control, umf.info);
  if (st != UMFPACK_OK)
    throw FluidError("fluid: UMFPACK factorisation failed (status " + std::to_string(st) +
                     (st == UMFPACK_WARNING_singular_matrix ? ", singular matrix" : "") + ")");
  const double t_fact = seconds_since(tf);

  std::vector<double> x(static_cast<size_t>(g.n), 0.0), rhs = as.b, xn(x.size());
  auto lin_solve = [&](const std::vector<double>& bb, std::vector<double>& out) {
    const long s = umfpack_dl_solve(UMFPACK_A, as.A.Ap.data(), as.A.Ai.data(), as.A.Ax.data(), out.data(),
                                    bb.data(), umf.numeric, umf.control, umf.info);
    if (s != UMFPACK_OK) throw FluidError("fluid: UMFPACK solve failed, status " + std::to_string(s));
  };
  const auto ts = Clock::now();
  lin_solve(rhs, x);
  const double t_solve = seconds_since(ts);
  res.iterations = 1;
  const bool iterate = p.nonlinear && p.density > 0.0;
  if (iterate) {
    // Defect correction: A x_{n+1} = b - N(x_n), N = rho V (omega' x u')_f.
    for (int it = 1; it < p.max_iterations; ++it) {
      rhs = as.b;
      d.for_each_row([&](const Discretisation::Row& R) {
        const double nl = R.scale * (R.wa.eval(x) * R.ua.eval(x) - R.wb.eval(x) * R.ub.eval(x));
        rhs[static_cast<size_t>(R.row)] -= nl;
      });
      lin_solve(rhs, xn);
      double dmax = 0, xmax = 0;
      for (size_t q = 0; q < x.size(); ++q) {
        dmax = std::max(dmax, std::abs(xn[q] - x[q]));
        xmax = std::max(xmax, std::abs(xn[q]));
      }
      x.swap(xn);
      res.iterations = it + 1;
      res.last_change = xmax > 0 ? dmax / xmax : 0.0;
      report("iterate", 0.9, t_solve * 2.0);
      if (res.last_change < p.tolerance) break;
      if (it + 1 == p.max_iterations)
        throw FluidError("fluid: nonlinear iteration did not converge (relative change " +
                         std::to_string(res.last_change) + ")");
    }
  }
  (void)t_fact;

  // ---- post-processing
  const double rho = p.density, mu = p.viscosity, a = g.a;
  auto ev = [&](const Lin& l) { return l.eval(x); };
  // Static p' from the head at cell centre (i, j, k).
  auto cell_u = [&](int i, int j, int k) {
    const double ur = 0.5 * (ev(d.UR(i, j, k)) + ev(d.UR(i + 1, j, k)));
    const double ut = 0.5 * (ev(d.UT(i, j, k)) + ev(d.UT(i, j + 1, k)));
    const double uph = 0.5 * (ev(d.UP(i, j, k)) + ev(d.UP(i, j, k + 1)));
    return std::array<double, 3>{ur, ut, uph};
  };
  // Total velocity at cell centre (i, j, k), formed face by face: u' + u_inf
  // at each face's own position and direction, then averaged. Near the wall
  // u' ~ -u_inf; averaging u' first would leave an O(dphi^2 u_s) direction
  // error that the wall-slope fit divides by the wall distance.
  auto cell_u_total = [&](int i, int j, int k) {
    const double ur = 0.5 * (ev(d.UR(i, j, k)) + d.uinf(g.rn[i], g.tc[j], g.pc[k])[0] +
                             ev(d.UR(i + 1, j, k)) + d.uinf(g.rn[i + 1], g.tc[j], g.pc[k])[0]);
    auto ut_face = [&](int jj) {
      if (jj >= g.nt) return 0.0;  // symmetry plane: u_th = 0 (u_inf,th = 0 there too)
      return ev(d.UT(i, jj, k)) + d.uinf(g.rc[i], g.tn[jj], g.pc[k])[1];
    };
    // Pole cells: the total u_th at tc_0 by the same linear extrapolation
    // through tn_1 and tn_2 for u' and u_inf alike (UT's pole rule applied to
    // u' alone, with u_inf averaged otherwise, would leave an O(dt^2 u_s)
    // mismatch that the wall-slope fit divides by the wall distance).
    const double ut = j == 0 ? 1.5 * ut_face(1) - 0.5 * ut_face(2) : 0.5 * (ut_face(j) + ut_face(j + 1));
    const double uph = 0.5 * (ev(d.UP(i, j, k)) + d.uinf(g.rc[i], g.tc[j], g.pn[k])[2] +
                              ev(d.UP(i, j, k + 1)) + d.uinf(g.rc[i], g.tc[j], g.pn[k + 1])[2]);
    return std::array<double, 3>{ur, ut, uph};
  };
  auto pstatic = [&](int i, int j, int k) {
    const auto u = cell_u(i, j, k);
    const auto ui = d.uinf(g.rc[i], g.tc[j], g.pc[k]);
    const double udot = u[0] * ui[0] + u[1] * ui[1] + u[2] * ui[2];
    const double u2 = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
    return x[static_cast<size_t>(g.p(i, j, k))] - rho * (udot + 0.5 * u2);
  };
  // Far-field mean of p' over the outermost cell layer set to zero (P = P0).
  double psum = 0, asum = 0;
  for (int j = 0; j < g.nt; ++j)
    for (int k = 0; k < g.np; ++k) {
      const double w = std::cos(g.tn[j]) - std::cos(g.tn[j + 1]);
      psum += w * pstatic(g.nr - 1, j, k);
      asum += w;
    }
  const double shift = -psum / asum;

  // Lagrange quadratic through (rc0, f0), (rc1, f1), (rc2, f2) evaluated at a.
  auto extrapolate_wall = [&](auto f) {
    const double x0 = g.rc[0], x1 = g.rc[1], x2 = g.rc[2];
    const double l0 = (a - x1) * (a - x2) / ((x0 - x1) * (x0 - x2));
    const double l1 = (a - x0) * (a - x2) / ((x1 - x0) * (x1 - x2));
    const double l2 = (a - x0) * (a - x1) / ((x2 - x0) * (x2 - x1));
    return l0 * f(0) + l1 * f(1) + l2 * f(2);
  };
  // d f/dr at the wall from a quadratic through (0, f0=0), (h1, f1), (h2, f2).
  auto wall_slope = [](double h1, double f1, double h2, double f2) {
    return (f1 * h2 * h2 - f2 * h1 * h1) / (h1 * h2 * (h2 - h1));
  };
  double Fx = 0, Fz = 0, Ty = 0, Flh = 0, Fpp = 0;
  res.surface.reserve(static_cast<size_t>(2 * g.nt * g.np));
  std::vector<SurfaceCell> mirror;
  mirror.reserve(static_cast<size_t>(g.nt * g.np));
  const double rc0 = g.rc[0], rc1 = g.rc[1];
  for (int j = 0; j < g.nt; ++j)
    for (int k = 0; k < g.np; ++k) {
      const double th = g.tc[j], ph = g.pc[k];
      const Basis B = basis(th, ph);
      // Head extrapolated linearly to r = a (second order).
      // Head extrapolated to r = a by the quadratic through the first three
      // cell centres (the Stokes pressure varies like r^-2 and r^-3, so a
      // linear extrapolation would leave an O(h^2/a^2) error of ~10%).
      const double Pi_w = extrapolate_wall([&](int i) { return x[static_cast<size_t>(g.p(i, j, k))]; });
      // Total tangential velocity at the first two cell centres.
      const auto u0 = cell_u_total(0, j, k), u1 = cell_u_total(1, j, k);
      const auto iw = d.uinf(a, th, ph);
      double tau_t = 0, tau_p = 0, uw_t = 0, uw_p = 0;
      if (p.wall == Wall::NoSlip) {
        tau_t = mu * wall_slope(rc0 - a, u0[1], rc1 - a, u1[1]);
        tau_p = mu * wall_slope(rc0 - a, u0[2], rc1 - a, u1[2]);
      } else {
        const auto [w0, w1] = d.free_slip_weights();
        uw_t = a * (w0 * u0[1] / rc0 + w1 * u1[1] / rc1);
        uw_p = a * (w0 * u0[2] / rc0 + w1 * u1[2] / rc1);
      }
      // Normal viscous stress 2 mu du_r/dr from the r-faces (total u_r = 0 at a).
      const double ur1 = ev(d.UR(1, j, k)) + d.uinf(g.rn[1], th, ph)[0];
      const double ur2 = ev(d.UR(2, j, k)) + d.uinf(g.rn[2], th, ph)[0];
      // On a no-slip wall du_r/dr = 0 exactly (continuity with vanishing
      // tangential derivatives); the term only matters for free slip.
      const double tau_n =
          p.wall == Wall::NoSlip ? 0.0 : 2.0 * mu * wall_slope(g.rn[1] - a, ur1, g.rn[2] - a, ur2);
      const double uw2 = uw_t * uw_t + uw_p * uw_p;
      const double ui2 = iw[0] * iw[0] + iw[1] * iw[1] + iw[2] * iw[2];
      const double P = p.pressure + shift + Pi_w - 0.5 * rho * (uw2 - ui2);
      // Viscous traction (Cartesian) and total traction t = -P n + viscous.
      const Vec3 vis{tau_n * B.er.x + tau_t * B.et.x + tau_p * B.ep.x,
                     tau_n * B.er.y + tau_t * B.et.y + tau_p * B.ep.y,
                     tau_n * B.er.z + tau_t * B.et.z + tau_p * B.ep.z};
      const double area = a * a * g.dp * (std::cos(g.tn[j]) - std::cos(g.tn[j + 1]));
      // Exact vector area S = int n dA of the cell. The cell pressure acts on
      // S (the finite-volume force), and the reported normal is S/|S|, the
      // direction of the cell's area centroid: the pressure unknown is a cell
      // average, i.e. the value at the centroid to second order. In the pole
      // cells the centroid lies at 2 dt/3, not at tc_0 = dt/2; comparing P
      // with the exact value at n(tc_0) left a first-order error there
      // (docs/fluid.md, "Surface pressure order").
      const Vec3 S = vector_area(a, g.tn[j], g.tn[j + 1], g.pn[k], g.pn[k + 1]);
      const double Sn = std::sqrt(dot(S, S));
      const Vec3 t{-P * S.x / area + vis.x, -P * S.y / area + vis.y, -P * S.z / area + vis.z};
      SurfaceCell c;
      c.theta = th;
      c.phi = ph;
      c.nx = S.x / Sn;
      c.ny = S.y / Sn;
      c.nz = S.z / Sn;
      c.area = area;
      c.pressure = P;
      c.shear_x = vis.x;
      c.shear_y = vis.y;
      c.shear_z = vis.z;
      c.P_z = -P * S.z / area;  // cell average of -P n_z
      c.tau_z = vis.z;
      c.sigma_z = c.P_z + c.tau_z;
      res.surface.push_back(c);
      // Mirror cell y -> -y: theta -> pi - theta, n_y and t_y flip.
      SurfaceCell m = c;
      m.theta = kPi - th;
      m.ny = -c.ny;
      m.shear_y = -c.shear_y;
      mirror.push_back(m);
      // Both halves: x and z components double, y cancels.
      Fx += 2.0 * t.x * area;
      Fz += 2.0 * t.z * area;
      // Torque: the pressure on a sphere has none (r parallel to n).
      Ty += 2.0 * a * (B.er.z * vis.x - B.er.x * vis.z) * area;
      if (c.nx > 0) Flh += 2.0 * t.z * area;
      if (P > 0) Fpp += -2.0 * P * S.z;
    }
  res.surface.insert(res.surface.end(), mirror.begin(), mirror.end());
  res.drag = Fx;
  res.lift = Fz;
  res.torque_y = Ty;
  res.lift_leading_hemisphere = Flh;
  res.lift_positive_pressure = Fpp;

  // ---- y = 0 plane (the symmetry plane th = pi/2): the last th-row of cells
  // is at pi/2 - dt/2 and u_r, u_ph, p are even in y, so its values are the
  // plane values to O(dt^2); u_th = 0 there.
  const int jl = g.nt - 1;
  auto lin_in = [](const std::vector<double>& xs, double v, int& i0) {
    // index with xs[i0] <= v < xs[i0+1], clamped; returns weight of i0+1.
    const auto it = std::upper_bound(xs.begin(), xs.end(), v);
    int i = static_cast<int>(it - xs.begin()) - 1;
    i = std::clamp(i, 0, static_cast<int>(xs.size()) - 2);
    i0 = i;
    return std::clamp((v - xs[i]) / (xs[i + 1] - xs[i]), 0.0, 1.0);
  };
  // Radial node lists including boundary points for face- and cell-centred data.
  std::vector<double> rcb;  // a, rc..., R
  rcb.push_back(a);
  rcb.insert(rcb.end(), g.rc.begin(), g.rc.end());
  rcb.push_back(g.R);
  const int nf = std::max(2, p.field_points);
  const double hw = p.field_half_width * a;
  res.field.reserve(static_cast<size_t>(nf * nf));
  for (int iz = 0; iz < nf; ++iz)
    for (int ix = 0; ix < nf; ++ix) {
      const double X = -hw + 2.0 * hw * ix / (nf - 1), Z = -hw + 2.0 * hw * iz / (nf - 1);
      const double r = std::hypot(X, Z);
      if (r < a) continue;  // inside the intruder: not sampled
      FieldPoint fp;
      fp.x = X;
      fp.z = Z;
      if (r >= g.R) {
        fp.u = p.shear_rate * Z - p.slip_velocity;
        fp.w = 0;
        fp.p = p.pressure;
        res.field.push_back(fp);
        continue;
      }
      double ph = std::atan2(X, Z);
      if (ph < 0) ph += 2.0 * kPi;
      // Azimuthal weights between cell centres (periodic) and between nodes.
      auto az = [&](double off, int& k0) {
        double s = (ph - off) / g.dp;
        const double fl = std::floor(s);
        k0 = static_cast<int>(fl);
        return s - fl;
      };
      int kc = 0, kn = 0;
      const double wc = az(0.5 * g.dp, kc);
      const double wn = az(0.0, kn);
      // u'_r on r-faces (rn, pc).
      int ir = 0;
      const double wr = lin_in(g.rn, r, ir);
      auto urv = [&](int i, int k) { return ev(d.UR(i, jl, k)); };
      const double ur = (1 - wr) * ((1 - wc) * urv(ir, kc) + wc * urv(ir, kc + 1)) +
                        wr * ((1 - wc) * urv(ir + 1, kc) + wc * urv(ir + 1, kc + 1));
      // u'_ph on ph-faces (rc, pn) and Pi at (rc, pc), radial nodes rcb.
      int ic = 0;
      const double wrc = lin_in(rcb, r, ic);  // between rcb[ic] and rcb[ic+1]
      auto upv = [&](int ib, int k) {  // ib indexes rcb
        const double phk = g.pn[g.kw(k)];
        if (ib == 0) {
          if (p.wall == Wall::NoSlip) return -d.uinf(a, g.tc[jl], phk)[2];
          const auto [w0, w1] = d.free_slip_weights();
          const double tot = a * (w0 * (ev(d.UP(0, jl, k)) + d.uinf(rc0, g.tc[jl], phk)[2]) / rc0 +
                                  w1 * (ev(d.UP(1, jl, k)) + d.uinf(rc1, g.tc[jl], phk)[2]) / rc1);
          return tot - d.uinf(a, g.tc[jl], phk)[2];
        }
        if (ib == g.nr + 1) return d.outer_value(g.tc[jl], phk)[2];
        return ev(d.UP(ib - 1, jl, k));
      };
      auto pv = [&](int ib, int k) {
        k = g.kw(k);
        if (ib == 0) return extrapolate_wall([&](int i) { return pstatic(i, jl, k); });
        if (ib == g.nr + 1) return pstatic(g.nr - 1, jl, k);
        return pstatic(ib - 1, jl, k);
      };
      const double uph = (1 - wrc) * ((1 - wn) * upv(ic, kn) + wn * upv(ic, kn + 1)) +
                         wrc * ((1 - wn) * upv(ic + 1, kn) + wn * upv(ic + 1, kn + 1));
      const double pp = (1 - wrc) * ((1 - wc) * pv(ic, kc) + wc * pv(ic, kc + 1)) +
                        wrc * ((1 - wc) * pv(ic + 1, kc) + wc * pv(ic + 1, kc + 1));
      // Plane basis: e_r = (sin ph, 0, cos ph), e_ph = (cos ph, 0, -sin ph).
      fp.u = ur * std::sin(ph) + uph * std::cos(ph) + p.shear_rate * Z - p.slip_velocity;
      fp.w = ur * std::cos(ph) - uph * std::sin(ph);
      fp.p = p.pressure + shift + pp;
      res.field.push_back(fp);
    }
  res.seconds = seconds_since(t0);
  report("done", 1.0, 0.0);
  return res;
}

void write_surface_csv(const std::string& path, const std::vector<SurfaceCell>& s) {
  std::ofstream f(path);
  if (!f) throw FluidError("fluid: cannot write " + path);
  f.precision(10);
  f << "theta,phi,nx,ny,nz,area,pressure,shear_x,shear_y,shear_z,P_z,tau_z,sigma_z\n";
  for (const auto& c : s)
    f << c.theta << ',' << c.phi << ',' << c.nx << ',' << c.ny << ',' << c.nz << ',' << c.area << ','
      << c.pressure << ',' << c.shear_x << ',' << c.shear_y << ',' << c.shear_z << ',' << c.P_z << ','
      << c.tau_z << ',' << c.sigma_z << '\n';
}

void write_field_csv(const std::string& path, const std::vector<FieldPoint>& fpts) {
  std::ofstream f(path);
  if (!f) throw FluidError("fluid: cannot write " + path);
  f.precision(10);
  f << "x,z,u,w,p\n";
  for (const auto& q : fpts) f << q.x << ',' << q.z << ',' << q.u << ',' << q.w << ',' << q.p << '\n';
}

}  // namespace granlift::fluid

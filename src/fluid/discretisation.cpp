#include "fluid/discretisation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "theory/stokes_sphere.hpp"

namespace granlift::fluid {
namespace {

Lin constant(double c) {
  Lin l;
  l.c = c;
  return l;
}

}  // namespace

Discretisation::Discretisation(const Problem& pr, const GridSize& gs)
    : P_(pr), g_(gs, pr.radius, pr.outer_radius, pr.wall_stretch, pr.outer == OuterBoundary::Outflow) {}

std::array<double, 3> Discretisation::outer_value(double th, double ph) const {
  if (P_.outer != OuterBoundary::Stokes) return {0.0, 0.0, 0.0};
  const theory::StokesShearFlow flow{P_.viscosity, P_.radius, P_.shear_rate, P_.slip_velocity, P_.pressure};
  const Basis b = basis(th, ph);
  const double r = g_.R;
  const theory::Vec3 x{r * b.er.x, r * b.er.y, r * b.er.z};
  const theory::Vec3 s = P_.wall == Wall::NoSlip ? theory::stokes_disturbance_velocity(flow, x)
                                                 : theory::free_slip_disturbance_velocity(flow, x);
  const Vec3 u{s[0], s[1], s[2]};
  return {dot(u, b.er), dot(u, b.et), dot(u, b.ep)};
}

Lin Discretisation::UR(int i, int j, int k) const {
  k = g_.kw(k);
  if (i == 0) return constant(-uinf(g_.a, g_.tc[j], g_.pc[k])[0]);
  if (i == g_.nr && !outflow()) return constant(outer_value(g_.tc[j], g_.pc[k])[0]);
  Lin l;
  l.add(g_.ur(i, j, k), 1.0);
  return l;
}

Lin Discretisation::UT(int i, int j, int k) const {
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

Lin Discretisation::UP(int i, int j, int k) const {
  Lin l;
  l.add(g_.up(i, j, k), 1.0);
  return l;
}

std::array<double, 3> Discretisation::wall_derivative_weights() const {
  const double h1 = g_.rc[0] - g_.a, h2 = g_.rc[1] - g_.a;
  return {-(h1 + h2) / (h1 * h2), h2 / (h1 * (h2 - h1)), -h1 / (h2 * (h2 - h1))};
}

// omega'_ph on the edge (rn_i, tn_j, pc_k), j in 1..nt-1 (0 on j = nt).
Lin Discretisation::EP(int i, int j, int k) const {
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
  if (i == 0) {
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
  // th-integrals at r = hi (cell i) and r = lo (cell i-1); i >= 1 here.
  if (i < g_.nr) {
    circ.axpy(dt * hi, UT(i, j, k));
  } else {
    circ.c += dt * hi * outer_value(g_.tn[j], g_.pc[k])[1];
  }
  circ.axpy(-dt * lo, UT(i - 1, j, k));
  const double area = dt * (hi * hi - lo * lo) / 2.0;
  Lin l;
  l.axpy(1.0 / area, circ);
  return l;
}

// omega'_th on the edge (rn_i, tc_j, pn_k).
Lin Discretisation::ET(int i, int j, int k) const {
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
  if (i == 0) {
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
  circ.axpy(st * dp * lo, UP(i - 1, j, k));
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
Lin Discretisation::ER(int i, int j, int k) const {
  if (j >= g_.nt) return {};
  const double r = g_.rc[i], dt = g_.dt, dp = g_.dp;
  Lin circ;
  double area = 0;
  if (j == 0) {
    const double s0 = std::sin(g_.tc[0]);
    for (int kk = 0; kk < g_.np; ++kk) circ.axpy(r * dp * s0, UP(i, 0, kk));
    area = r * r * 2.0 * std::numbers::pi * (1.0 - std::cos(g_.tc[0]));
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
// h ~ r d(theta) an unlimited value would grow like r^2, the local shear
// length sqrt(nu_eff/gamma) ~ 0.3 r would never fall behind r and the
// inertial screening of the Stokeslet (Saffman's outer region) would be
// lost; the lift would then grow like ln R_out (docs/fluid.md, "Far field").
double Discretisation::mu_edge(double r, double th, double ph) const {
  const double mu = P_.viscosity;
  if (!P_.upwind || P_.density <= 0.0) return mu;
  const auto u = uinf(r, th, ph);
  const double speed = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  const double h = r * std::max({g_.dt, std::sin(th) * g_.dp, g_.local_dlnr(r)});
  const double m = std::max(mu, 0.5 * P_.density * speed * h);
  return std::min(m, P_.upwind_limit * mu);
}

// Inertia of the momentum row for component c (0 r, 1 th, 2 ph) with
// a = c+1, b = c+2 (cyclic): (omega x u)_c = omega_a u_b - omega_b u_a.
// The four factors are face averages of edge vorticities and face
// velocities (u'). The linear part rho V (omega_inf x u' + omega' x u_inf)
// goes into R.lin with omega_inf = gamma e_y = gamma (cos th, -sin th, 0)
// and u_inf at the face; the rest, rho V omega' x u', is kept as the four
// factors for the defect correction.
void Discretisation::set_inertia(Row& R, int c, double V, double th, const std::array<double, 3>& u_inf,
                                 Lin w_a, Lin u_b, Lin w_b, Lin u_a) const {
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

Discretisation::Row Discretisation::row_ur(int i, int j, int k) const {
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

Discretisation::Row Discretisation::row_ut(int i, int j, int k) const {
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

Discretisation::Row Discretisation::row_up(int i, int j, int k) const {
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

Lin Discretisation::continuity(int i, int j, int k) const {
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
LinearSystem assemble(const Discretisation& d) {
  const Grid& g = d.grid();
  LinearSystem out;
  Triplets& T = out.A;
  T.n = g.n;
  const size_t guess = static_cast<size_t>(g.n) * 24;
  T.row.reserve(guess);
  T.col.reserve(guess);
  T.value.reserve(guess);
  out.b.assign(static_cast<size_t>(g.n), 0.0);
  auto emit = [&](long row, const Lin& l) {
    for (const auto& [c, w] : l.t) {
      if (w == 0.0) continue;
      T.row.push_back(row);
      T.col.push_back(c);
      T.value.push_back(w);
    }
    out.b[static_cast<size_t>(row)] += -l.c;
  };
  d.for_each_row([&](const Discretisation::Row& R) { emit(R.row, R.lin); });
  // Continuity; the last outer cell of the polar row is replaced by Pi = 0
  // (the system fixes Pi up to a constant; the far-field mean is set in the
  // post-processing). With an outflow part Pi = 0 there fixes the constant:
  // nothing is pinned.
  const int pi = d.outflow() ? -1 : g.nr - 1, pj = 0, pk = 0;
  for (int i = 0; i < g.nr; ++i)
    for (int j = 0; j < g.nt; ++j)
      for (int k = 0; k < g.np; ++k) {
        const long row = g.p(i, j, k);
        if (i == pi && j == pj && k == pk) {
          const double s = g.dt * (g.rn[i + 1] * g.rn[i + 1] - g.rn[i] * g.rn[i]) / 2.0;
          T.row.push_back(row);
          T.col.push_back(row);
          T.value.push_back(s);
          continue;
        }
        emit(row, d.continuity(i, j, k));
      }
  return out;
}

}  // namespace granlift::fluid

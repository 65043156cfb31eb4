#include "fluid/post_processing.hpp"

#include "fluid/discretisation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <numbers>
#include <string>

#include "io/csv_table.hpp"
#include "measure/surface_columns.hpp"

namespace granlift::fluid {
namespace {

constexpr double kPi = std::numbers::pi;

// int n dA over the sphere patch r = a, th in [t0, t1], ph in [p0, p1] (exact).
Vec3 vector_area(double a, double t0, double t1, double p0, double p1) {
  const double iss = 0.5 * (t1 - t0) - 0.25 * (std::sin(2.0 * t1) - std::sin(2.0 * t0));  // int sin^2
  const double isc = 0.5 * (std::sin(t1) * std::sin(t1) - std::sin(t0) * std::sin(t0));   // int sin cos
  return {a * a * iss * (std::cos(p0) - std::cos(p1)), a * a * isc * (p1 - p0),
          a * a * iss * (std::sin(p1) - std::sin(p0))};
}

// d f/dr at the wall from a quadratic through (0, f0=0), (h1, f1), (h2, f2).
double wall_slope(double h1, double f1, double h2, double f2) {
  return (f1 * h2 * h2 - f2 * h1 * h1) / (h1 * h2 * (h2 - h1));
}

// The solution with the cell-centre values that the surface map and the
// plane field both read, and the far-field pressure normalisation.
struct Solution {
  const Discretisation& d;
  const Grid& g;
  const Problem& p;
  const std::vector<double>& x;
  double shift = 0.0;  // added to p' so that its far-field mean is zero (P = P0)

  Solution(const Discretisation& disc, const std::vector<double>& sol)
      : d(disc), g(disc.grid()), p(disc.problem()), x(sol) {
    // Area-weighted mean of p' over the outermost cell layer.
    double psum = 0, asum = 0;
    for (int j = 0; j < g.nt; ++j)
      for (int k = 0; k < g.np; ++k) {
        const double w = std::cos(g.tn[j]) - std::cos(g.tn[j + 1]);
        psum += w * pstatic(g.nr - 1, j, k);
        asum += w;
      }
    shift = -psum / asum;
  }

  double ev(const Lin& l) const { return l.eval(x); }
  double head(int i, int j, int k) const { return x[static_cast<size_t>(g.p(i, j, k))]; }

  // u' at cell centre (i, j, k), face averages.
  std::array<double, 3> cell_u(int i, int j, int k) const {
    const double ur = 0.5 * (ev(d.UR(i, j, k)) + ev(d.UR(i + 1, j, k)));
    const double ut = 0.5 * (ev(d.UT(i, j, k)) + ev(d.UT(i, j + 1, k)));
    const double uph = 0.5 * (ev(d.UP(i, j, k)) + ev(d.UP(i, j, k + 1)));
    return {ur, ut, uph};
  }
  // Total velocity at cell centre (i, j, k), formed face by face: u' + u_inf
  // at each face's own position and direction, then averaged. Near the wall
  // u' ~ -u_inf; averaging u' first would leave an O(dphi^2 u_s) direction
  // error that the wall-slope fit divides by the wall distance.
  std::array<double, 3> cell_u_total(int i, int j, int k) const {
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
    return {ur, ut, uph};
  }
  // Static p' at cell centre (i, j, k) from the head.
  double pstatic(int i, int j, int k) const {
    const auto u = cell_u(i, j, k);
    const auto ui = d.uinf(g.rc[i], g.tc[j], g.pc[k]);
    const double udot = u[0] * ui[0] + u[1] * ui[1] + u[2] * ui[2];
    const double u2 = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
    return head(i, j, k) - p.density * (udot + 0.5 * u2);
  }
  // Lagrange quadratic through (rc0, f0), (rc1, f1), (rc2, f2) evaluated at a.
  template <class F>
  double extrapolate_wall(F f) const {
    const double a = g.a, x0 = g.rc[0], x1 = g.rc[1], x2 = g.rc[2];
    const double l0 = (a - x1) * (a - x2) / ((x0 - x1) * (x0 - x2));
    const double l1 = (a - x0) * (a - x2) / ((x1 - x0) * (x1 - x2));
    const double l2 = (a - x0) * (a - x1) / ((x2 - x0) * (x2 - x1));
    return l0 * f(0) + l1 * f(1) + l2 * f(2);
  }
};

// Surface traction of every wall cell (both halves), forces, torque and the
// modified lifts.
void surface_and_forces(const Solution& s, Result& res) {
  const Discretisation& d = s.d;
  const Grid& g = s.g;
  const Problem& p = s.p;
  const double rho = p.density, mu = p.viscosity, a = g.a;
  double Fx = 0, Fz = 0, Ty = 0, Flh = 0, Fpp = 0;
  res.surface.reserve(static_cast<size_t>(2 * g.nt * g.np));
  std::vector<SurfaceCell> mirror;
  mirror.reserve(static_cast<size_t>(g.nt * g.np));
  const double rc0 = g.rc[0], rc1 = g.rc[1];
  for (int j = 0; j < g.nt; ++j)
    for (int k = 0; k < g.np; ++k) {
      const double th = g.tc[j], ph = g.pc[k];
      const Basis B = basis(th, ph);
      // Head extrapolated to r = a by the quadratic through the first three
      // cell centres (the Stokes pressure varies like r^-2 and r^-3, so a
      // linear extrapolation would leave an O(h^2/a^2) error of ~10%).
      const double Pi_w = s.extrapolate_wall([&](int i) { return s.head(i, j, k); });
      // Total tangential velocity at the first two cell centres.
      const auto u0 = s.cell_u_total(0, j, k), u1 = s.cell_u_total(1, j, k);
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
      const double ur1 = s.ev(d.UR(1, j, k)) + d.uinf(g.rn[1], th, ph)[0];
      const double ur2 = s.ev(d.UR(2, j, k)) + d.uinf(g.rn[2], th, ph)[0];
      // On a no-slip wall du_r/dr = 0 exactly (continuity with vanishing
      // tangential derivatives); the term only matters for free slip.
      const double tau_n =
          p.wall == Wall::NoSlip ? 0.0 : 2.0 * mu * wall_slope(g.rn[1] - a, ur1, g.rn[2] - a, ur2);
      const double uw2 = uw_t * uw_t + uw_p * uw_p;
      const double ui2 = iw[0] * iw[0] + iw[1] * iw[1] + iw[2] * iw[2];
      const double P = p.pressure + s.shift + Pi_w - 0.5 * rho * (uw2 - ui2);
      // Viscous traction (Cartesian) and total traction t = -P n + viscous.
      const Vec3 vis{tau_n * B.er.x + tau_t * B.et.x + tau_p * B.ep.x,
                     tau_n * B.er.y + tau_t * B.et.y + tau_p * B.ep.y,
                     tau_n * B.er.z + tau_t * B.et.z + tau_p * B.ep.z};
      const double area = a * a * g.dp * (std::cos(g.tn[j]) - std::cos(g.tn[j + 1]));
      // Exact vector area S = int n dA of the cell. The cell pressure acts on
      // S (the finite-volume force), and the reported normal is S/|S|, the
      // direction of the cell's area centroid: the pressure unknown is a cell
      // average, i.e. the value at the centroid to second order. In the pole
      // cells the centroid lies at 2 dt/3, not at tc_0 = dt/2
      // (docs/fluid.md, "Forces and surface map").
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
}

// The y = 0 plane (the symmetry plane th = pi/2) on a regular grid of
// field_points^2 points over |x|, |z| <= field_half_width a: the last th-row
// of cells is at pi/2 - dt/2 and u_r, u_ph, p are even in y, so its values
// are the plane values to O(dt^2); u_th = 0 there.
void plane_field(const Solution& s, Result& res) {
  const Discretisation& d = s.d;
  const Grid& g = s.g;
  const Problem& p = s.p;
  const double a = g.a, rc0 = g.rc[0], rc1 = g.rc[1];
  auto ev = [&](const Lin& l) { return s.ev(l); };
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
        if (ib == 0) return s.extrapolate_wall([&](int i) { return s.pstatic(i, jl, k); });
        if (ib == g.nr + 1) return s.pstatic(g.nr - 1, jl, k);
        return s.pstatic(ib - 1, jl, k);
      };
      const double uph = (1 - wrc) * ((1 - wn) * upv(ic, kn) + wn * upv(ic, kn + 1)) +
                         wrc * ((1 - wn) * upv(ic + 1, kn) + wn * upv(ic + 1, kn + 1));
      const double pp = (1 - wrc) * ((1 - wc) * pv(ic, kc) + wc * pv(ic, kc + 1)) +
                        wrc * ((1 - wc) * pv(ic + 1, kc) + wc * pv(ic + 1, kc + 1));
      // Plane basis: e_r = (sin ph, 0, cos ph), e_ph = (cos ph, 0, -sin ph).
      fp.u = ur * std::sin(ph) + uph * std::cos(ph) + p.shear_rate * Z - p.slip_velocity;
      fp.w = ur * std::cos(ph) - uph * std::sin(ph);
      fp.p = p.pressure + s.shift + pp;
      res.field.push_back(fp);
    }
}

}  // namespace

void post_process(const Discretisation& d, const std::vector<double>& x, Result& res) {
  const Solution s(d, x);
  surface_and_forces(s, res);
  plane_field(s, res);
}

PlaneFieldVelocity::PlaneFieldVelocity(const std::vector<FieldPoint>& field, double radius) : radius_(radius) {
  if (field.empty()) throw FluidError("fluid: pathlines need the y = 0 plane field, which is empty");
  double x1 = field.front().x, z1 = field.front().z;
  x0_ = x1;
  z0_ = z1;
  for (const auto& q : field) {
    x0_ = std::min(x0_, q.x);
    x1 = std::max(x1, q.x);
    z0_ = std::min(z0_, q.z);
    z1 = std::max(z1, q.z);
  }
  // The first row (z = z0, outside the intruder) holds every x of the grid.
  for (const auto& q : field) n_ += q.z == z0_ ? 1 : 0;
  if (n_ < 2) throw FluidError("fluid: the y = 0 plane field has fewer than 2 points per row");
  h_ = (x1 - x0_) / (n_ - 1);
  if (std::abs((z1 - z0_) - (x1 - x0_)) > 1e-9 * (x1 - x0_))
    throw FluidError("fluid: the y = 0 plane field is not a square grid");
  u_.assign(static_cast<size_t>(n_) * n_, 0.0);  // points left out: at rest
  w_.assign(u_.size(), 0.0);
  for (const auto& q : field) {
    const long ix = std::lround((q.x - x0_) / h_), iz = std::lround((q.z - z0_) / h_);
    if (ix < 0 || iz < 0 || ix >= n_ || iz >= n_ || std::abs(q.x - (x0_ + ix * h_)) > 1e-6 * h_ ||
        std::abs(q.z - (z0_ + iz * h_)) > 1e-6 * h_)
      throw FluidError("fluid: the y = 0 plane field is not a regular grid");
    u_[static_cast<size_t>(iz * n_ + ix)] = q.u;
    w_[static_cast<size_t>(iz * n_ + ix)] = q.w;
  }
}

bool PlaneFieldVelocity::operator()(double x, double z, double& u, double& w) const {
  if (x * x + z * z < radius_ * radius_) return false;
  const double fx = (x - x0_) / h_, fz = (z - z0_) / h_;
  const double eps = 1e-9;  // the grid's own edges, whatever the rounding
  if (!(fx >= -eps && fx <= n_ - 1 + eps && fz >= -eps && fz <= n_ - 1 + eps)) return false;
  const int i = std::clamp(static_cast<int>(std::floor(fx)), 0, n_ - 2);
  const int k = std::clamp(static_cast<int>(std::floor(fz)), 0, n_ - 2);
  const double tx = std::clamp(fx - i, 0.0, 1.0), tz = std::clamp(fz - k, 0.0, 1.0);
  const size_t b = static_cast<size_t>(k * n_ + i), n = static_cast<size_t>(n_);
  auto lerp = [&](const std::vector<double>& g) {
    return (1 - tz) * ((1 - tx) * g[b] + tx * g[b + 1]) + tz * ((1 - tx) * g[b + n] + tx * g[b + n + 1]);
  };
  u = lerp(u_);
  w = lerp(w_);
  return true;
}

void write_surface_csv(const std::string& path, const std::vector<SurfaceCell>& s) {
  std::ofstream f(path);
  if (!f) throw FluidError("fluid: cannot write " + path);
  f.precision(10);
  io::write_units_sidecar(path, measure::kSurfaceColumns);
  f << io::csv_header(measure::kSurfaceColumns) << '\n';
  for (const auto& c : s)
    f << c.theta << ',' << c.phi << ',' << c.nx << ',' << c.ny << ',' << c.nz << ',' << c.area << ','
      << c.pressure << ',' << c.shear_x << ',' << c.shear_y << ',' << c.shear_z << ',' << c.P_z << ','
      << c.tau_z << ',' << c.sigma_z << '\n';
}

void write_field_csv(const std::string& path, const std::vector<FieldPoint>& fpts) {
  std::ofstream f(path);
  if (!f) throw FluidError("fluid: cannot write " + path);
  f.precision(10);
  // Total velocity in the intruder frame, absolute pressure (P0 included).
  static constexpr io::CsvColumn kColumns[] = {
      {"x", "m"}, {"z", "m"}, {"u", "m/s"}, {"w", "m/s"}, {"p", "Pa"}};
  io::write_units_sidecar(path, kColumns);
  f << io::csv_header(kColumns) << '\n';
  for (const auto& q : fpts) f << q.x << ',' << q.z << ',' << q.u << ',' << q.w << ',' << q.p << '\n';
}

}  // namespace granlift::fluid


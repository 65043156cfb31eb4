#include "theory/stokes_sphere.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace granlift::theory {
namespace {

constexpr double kPi = std::numbers::pi;

// Gauss–Legendre nodes/weights on [-1, 1] by Newton iteration on P_m.
struct GaussRule {
  std::vector<double> x, w;
};
GaussRule gauss_legendre(std::size_t m) {
  GaussRule r;
  r.x.resize(m);
  r.w.resize(m);
  for (std::size_t i = 0; i < m; ++i) {
    double z = std::cos(kPi * (static_cast<double>(i) + 0.75) / (static_cast<double>(m) + 0.5));
    double dp = 1.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = z;
      for (std::size_t k = 2; k <= m; ++k) {
        const double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / static_cast<double>(k);
        p0 = p1;
        p1 = p2;
      }
      dp = static_cast<double>(m) * (z * p1 - p0) / (z * z - 1.0);
      const double dz = p1 / dp;
      z -= dz;
      if (std::abs(dz) < 1e-16) break;
    }
    r.x[i] = z;
    r.w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
  }
  return r;
}

// Composite Gauss–Legendre on [lo, hi] with `panels` equal panels.
template <class F>
double composite_gauss(F&& f, double lo, double hi, std::size_t panels, const GaussRule& g) {
  const double h = (hi - lo) / static_cast<double>(panels);
  double sum = 0.0;
  for (std::size_t p = 0; p < panels; ++p) {
    const double c = lo + (static_cast<double>(p) + 0.5) * h;
    for (std::size_t i = 0; i < g.x.size(); ++i) sum += g.w[i] * f(c + 0.5 * h * g.x[i]);
  }
  return 0.5 * h * sum;
}

Vec3 unit(const Vec3& n) {
  const double l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (!(l > 0.0)) throw std::invalid_argument("surface normal must be non-zero");
  return {n[0] / l, n[1] / l, n[2] / l};
}

// Surface pressure as P0 + A n_x - B n_x n_z.
struct PressureCoeffs {
  double P0, A, B;
};
PressureCoeffs pressure_coeffs(const StokesShearFlow& f) {
  return {f.pressure, 1.5 * f.viscosity * f.slip_velocity / f.radius,
          5.0 * f.viscosity * f.shear_rate};
}

}  // namespace

void validate(const StokesShearFlow& f) {
  auto pos = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw std::invalid_argument(std::string(name) + " = " + std::to_string(v) +
                                  " must be positive and finite");
    }
  };
  pos(f.viscosity, "viscosity eta");
  pos(f.radius, "radius a");
  if (!std::isfinite(f.shear_rate)) throw std::invalid_argument("shear rate must be finite");
  if (!std::isfinite(f.slip_velocity)) throw std::invalid_argument("slip velocity must be finite");
  if (!std::isfinite(f.pressure)) throw std::invalid_argument("pressure P0 must be finite");
}

Vec3 stokes_disturbance_velocity(const StokesShearFlow& f, const Vec3& pos) {
  // Uniform stream U = -u_s e_x, strain E = (gamma/2)(e_x e_z + e_z e_x) and
  // rotation Omega = (0, gamma/2, 0), each disturbance cancelling its part
  // of u_inf on r = a.
  const double x = pos[0], y = pos[1], z = pos[2];
  const double a = f.radius, gam = f.shear_rate, U = -f.slip_velocity;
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
  return {u, v, w};
}

Vec3 shear_flow_velocity(const StokesShearFlow& f, const Vec3& x) {
  return {f.shear_rate * x[2] - f.slip_velocity, 0.0, 0.0};
}

Vec3 stokes_velocity(const StokesShearFlow& f, const Vec3& x) {
  const Vec3 far = shear_flow_velocity(f, x), d = stokes_disturbance_velocity(f, x);
  return {far[0] + d[0], far[1] + d[1], far[2] + d[2]};
}

Vec3 free_slip_disturbance_velocity(const StokesShearFlow& f, const Vec3& x) {
  const double a = f.radius, U = -f.slip_velocity;
  const double r = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]), r3 = r * r * r;
  const double Ux = U * x[0];
  return {-(a / 2.0) * (U / r + x[0] * Ux / r3), -(a / 2.0) * (x[1] * Ux / r3), -(a / 2.0) * (x[2] * Ux / r3)};
}

double free_slip_drag(const StokesShearFlow& f) {
  return -4.0 * kPi * f.viscosity * f.radius * f.slip_velocity;
}

double stokes_pressure(const StokesShearFlow& f, const Vec3& x) {
  const double a = f.radius, mu = f.viscosity, g = f.shear_rate;
  const double r2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
  const double r = std::sqrt(r2);
  const double r3 = r2 * r, r5 = r3 * r2;
  const double Ux = -f.slip_velocity * x[0];
  const double xEx = g * x[0] * x[2];
  return f.pressure - 1.5 * mu * a * Ux / r3 - 5.0 * mu * a * a * a * xEx / r5;
}

SurfaceStress surface_stress(const StokesShearFlow& f, const Vec3& n_in) {
  const Vec3 n = unit(n_in);
  const auto [P0, A, B] = pressure_coeffs(f);
  const double mu = f.viscosity, g = f.shear_rate, a = f.radius, us = f.slip_velocity;
  SurfaceStress s;
  s.pressure = P0 + A * n[0] - B * n[0] * n[2];
  // t = -P0 n + mu[(-3 u_s/2a + 4 gamma n_z) e_x + gamma n_x e_z]
  s.traction = {-P0 * n[0] + mu * (-1.5 * us / a + 4.0 * g * n[2]), -P0 * n[1],
                -P0 * n[2] + mu * g * n[0]};
  s.normal_stress = s.traction[0] * n[0] + s.traction[1] * n[1] + s.traction[2] * n[2];
  for (int i = 0; i < 3; ++i) s.shear[i] = s.traction[i] - s.normal_stress * n[i];
  return s;
}

LiftComponents lift_components(const StokesShearFlow& f, const Vec3& n_in) {
  const Vec3 n = unit(n_in);
  const SurfaceStress s = surface_stress(f, n);
  LiftComponents c;
  c.sigma_z = s.traction[2];
  c.pressure_z = -s.pressure * n[2];
  c.shear_z = c.sigma_z - c.pressure_z;
  return c;
}

double stokes_drag(const StokesShearFlow& f) {
  return -6.0 * kPi * f.viscosity * f.radius * f.slip_velocity;
}

double stokes_torque(const StokesShearFlow& f) {
  return 4.0 * kPi * f.viscosity * f.radius * f.radius * f.radius * f.shear_rate;
}

double free_rotation_rate(double shear_rate) { return 0.5 * shear_rate; }

double blocking_slip_velocity(double shear_rate, double intruder_diameter) {
  return 4.0 * shear_rate * intruder_diameter / 3.0;
}

double leading_hemisphere_lift(const StokesShearFlow& f) {
  // n_x > 0 gives +pi eta gamma a^2; the whole sphere gives 0, so the other
  // half (leading when u_s < 0) gives the opposite.
  const double F = kPi * f.viscosity * f.shear_rate * f.radius * f.radius;
  return f.slip_velocity < 0.0 ? -F : F;
}

double positive_pressure_lift_limit(const StokesShearFlow& f) {
  return 1.25 * kPi * f.viscosity * f.shear_rate * f.radius * f.radius;
}

double integrate_surface(double radius, const std::function<double(const Vec3&)>& g,
                         SurfaceRegion region, std::size_t panels) {
  if (panels == 0) throw std::invalid_argument("integrate_surface: panels must be >= 1");
  static const GaussRule rule = gauss_legendre(8);
  // Polar axis along x: n = (c, rho cos phi, rho sin phi), rho = sqrt(1-c^2),
  // dS = a^2 dc dphi. The leading hemisphere n_x > 0 is then c in [0, 1]
  // and, for a polynomial g, the full-period phi integral leaves only even
  // powers of rho, i.e. a polynomial in c: Gauss–Legendre is exact.
  const double lo = region == SurfaceRegion::Whole ? -1.0 : 0.0;
  auto over_phi = [&](double c) {
    const double rho = std::sqrt(std::max(0.0, 1.0 - c * c));
    return composite_gauss(
        [&](double phi) { return g(Vec3{c, rho * std::cos(phi), rho * std::sin(phi)}); }, 0.0,
        2.0 * kPi, panels, rule);
  };
  return radius * radius * composite_gauss(over_phi, lo, 1.0, panels, rule);
}

ForceTorque integrate_traction(const StokesShearFlow& f, SurfaceRegion region,
                               std::size_t panels) {
  validate(f);
  ForceTorque ft;
  const double a = f.radius;
  for (int i = 0; i < 3; ++i) {
    ft.force[i] = integrate_surface(
        a, [&](const Vec3& n) { return surface_stress(f, n).traction[i]; }, region, panels);
    // (x cross t)_i with x = a n.
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    ft.torque[i] = integrate_surface(
        a,
        [&](const Vec3& n) {
          const Vec3 t = surface_stress(f, n).traction;
          return a * (n[j] * t[k] - n[k] * t[j]);
        },
        region, panels);
  }
  return ft;
}

double positive_pressure_lift(const StokesShearFlow& f, std::size_t panels) {
  validate(f);
  if (panels == 0) throw std::invalid_argument("positive_pressure_lift: panels must be >= 1");
  static const GaussRule rule = gauss_legendre(8);
  const auto [P0, A, B] = pressure_coeffs(f);
  const double a = f.radius;
  // On the ring of constant s: P(psi) = P0 + A rho cos psi - B rho^2 cos psi sin psi,
  // -P n_z = -P rho sin psi, whose antiderivative in psi is
  //   F(psi) = P0 rho cos psi - A rho^2 sin^2 psi / 2 + B rho^3 sin^3 psi / 3.
  auto ring = [&](double s) {
    const double rho = std::sqrt(std::max(0.0, 1.0 - s * s));
    auto P = [&](double psi) {
      return P0 + A * rho * std::cos(psi) - B * rho * rho * std::cos(psi) * std::sin(psi);
    };
    auto F = [&](double psi) {
      const double sn = std::sin(psi);
      return P0 * rho * std::cos(psi) - 0.5 * A * rho * rho * sn * sn +
             B * rho * rho * rho * sn * sn * sn / 3.0;
    };
    // P is a trigonometric polynomial of degree 2: at most 4 roots per
    // period, separated enough for a 1024-point bracket except at tangency,
    // where the missed sliver carries P ~ 0 and contributes nothing.
    constexpr int kScan = 1024;
    std::vector<double> roots;
    double prev_psi = 0.0, prev_P = P(0.0);
    for (int k = 1; k <= kScan; ++k) {
      const double psi = 2.0 * kPi * k / kScan;
      const double Pk = P(psi);
      if ((prev_P > 0.0) != (Pk > 0.0)) {
        double lo = prev_psi, hi = psi;
        const bool lo_pos = prev_P > 0.0;
        for (int it = 0; it < 60; ++it) {
          const double mid = 0.5 * (lo + hi);
          if ((P(mid) > 0.0) == lo_pos) lo = mid; else hi = mid;
        }
        roots.push_back(0.5 * (lo + hi));
      }
      prev_psi = psi;
      prev_P = Pk;
    }
    if (roots.empty()) {
      // P of one sign all round: the closed ring integrates to zero anyway.
      return 0.0;
    }
    // Walk the intervals between consecutive roots (cyclically) and add
    // those where P > 0.
    double sum = 0.0;
    for (std::size_t i = 0; i < roots.size(); ++i) {
      const double r0 = roots[i];
      double r1 = i + 1 < roots.size() ? roots[i + 1] : roots[0] + 2.0 * kPi;
      if (P(0.5 * (r0 + r1)) > 0.0) sum += F(r1) - F(r0);
    }
    return sum;
  };
  return a * a * composite_gauss(ring, -1.0, 1.0, panels, rule);
}

double min_surface_pressure(const StokesShearFlow& f) {
  validate(f);
  const auto [P0, A, B] = pressure_coeffs(f);
  // For fixed psi in the x-z plane, P - P0 = alpha rho + beta rho^2 with
  // alpha = A cos psi, beta = -B cos psi sin psi, rho in [0, 1]: minimise in
  // rho in closed form, then over psi by scan + golden-section refinement.
  auto best_over_rho = [&](double psi) {
    const double al = A * std::cos(psi), be = -B * std::cos(psi) * std::sin(psi);
    double m = std::min(0.0, al + be);
    if (be > 0.0) {
      const double rs = -al / (2.0 * be);
      if (rs > 0.0 && rs < 1.0) m = std::min(m, al * rs + be * rs * rs);
    }
    return m;
  };
  constexpr int kScan = 4096;
  int kbest = 0;
  double vbest = best_over_rho(0.0);
  for (int k = 1; k < kScan; ++k) {
    const double v = best_over_rho(2.0 * kPi * k / kScan);
    if (v < vbest) vbest = v, kbest = k;
  }
  double lo = 2.0 * kPi * (kbest - 1) / kScan, hi = 2.0 * kPi * (kbest + 1) / kScan;
  const double gr = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int it = 0; it < 100; ++it) {
    const double c = hi - gr * (hi - lo), d = lo + gr * (hi - lo);
    if (best_over_rho(c) < best_over_rho(d)) hi = d; else lo = c;
  }
  return P0 + std::min(vbest, best_over_rho(0.5 * (lo + hi)));
}

}  // namespace granlift::theory

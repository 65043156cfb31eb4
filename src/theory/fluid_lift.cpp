#include "theory/fluid_lift.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace granlift::theory {
namespace {

void require_positive(double v, const char* name) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    throw std::invalid_argument(std::string(name) + " = " + std::to_string(v) +
                                " must be positive and finite");
  }
}

// rho_f F_L / eta^2 -> F_L.
double force_scale(const FluidAnalogue& f) { return f.viscosity * f.viscosity / f.density; }

}  // namespace

FluidAnalogue granular_fluid_analogue(double bed_diameter, double intruder_diameter,
                                      double particle_density, double pressure,
                                      double shear_rate, double packing_fraction,
                                      const MuIParameters& mu) {
  require_positive(bed_diameter, "bed diameter");
  require_positive(intruder_diameter, "intruder diameter");
  require_positive(particle_density, "particle density");
  require_positive(pressure, "pressure P0");
  require_positive(shear_rate, "shear rate gamma0");
  if (!(packing_fraction > 0.0 && packing_fraction <= 1.0)) {
    throw std::invalid_argument("packing fraction = " + std::to_string(packing_fraction) +
                                " must be in (0, 1]");
  }
  const double I = inertial_number(shear_rate, bed_diameter, pressure, particle_density);
  FluidAnalogue f;
  f.density = particle_density * packing_fraction;
  f.viscosity = granular_viscosity(mu_of_I(I, mu), pressure, shear_rate);
  f.radius = 0.5 * intruder_diameter;
  f.shear_rate = shear_rate;
  f.pressure = pressure;
  return f;
}

void validate(const FluidAnalogue& f) {
  require_positive(f.density, "fluid density rho_f");
  require_positive(f.viscosity, "fluid viscosity eta");
  require_positive(f.radius, "intruder radius a");
  require_positive(f.shear_rate, "shear rate gamma0");
  if (!std::isfinite(f.pressure)) throw std::invalid_argument("pressure P0 must be finite");
}

double slip_reynolds(const FluidAnalogue& f, double slip) {
  return f.density * slip * f.radius / f.viscosity;
}

double shear_reynolds(const FluidAnalogue& f) {
  return f.density * f.shear_rate * f.radius * f.radius / f.viscosity;
}

double saffman_epsilon(const FluidAnalogue& f, double slip) {
  const double re_s = std::abs(slip_reynolds(f, slip));
  if (re_s == 0.0) return std::numeric_limits<double>::infinity();
  return std::sqrt(shear_reynolds(f)) / re_s;
}

double mclaughlin_j(double eps, double A) {
  if (eps <= 0.23) {
    // Quartic branch of eq. C.3; negative below its root eps = 0.2229.
    return eps * (-0.04 + eps * (2.05 + eps * (-32.2 + eps * 106.8)));
  }
  return A * std::pow(1.0 + 0.02304 / (eps * eps), -12.77);
}

double saffman_lift(const FluidAnalogue& f, double slip) {
  validate(f);
  const double re_s = slip_reynolds(f, slip);
  const double re_g = shear_reynolds(f);
  const double rhs = -9.0 / std::numbers::pi * kSaffmanJInf * std::sqrt(re_g) * re_s +
                     11.0 * std::numbers::pi / 8.0 * re_g * re_s;
  return force_scale(f) * rhs;
}

double shi_rzehak_lift(const FluidAnalogue& f, double slip) {
  validate(f);
  const double re_s = slip_reynolds(f, slip);
  if (re_s == 0.0) return 0.0;
  const double re_g = shear_reynolds(f);
  const double J = mclaughlin_j(saffman_epsilon(f, slip));
  // |Re_s| in the decay keeps F_L(-u_s) = -F_L(u_s) (paper Sec. 3.1).
  const double rhs = -9.0 / std::numbers::pi * J * std::sqrt(re_g) * re_s +
                     11.0 * std::numbers::pi / 8.0 * re_g * re_s * std::exp(-std::abs(re_s));
  return force_scale(f) * rhs;
}

double rotation_lift(const FluidAnalogue& f, double omega, double slip) {
  validate(f);
  return -std::numbers::pi * f.density * omega * slip * f.radius * f.radius * f.radius;
}

double saffman_lift_scaled(double mu, double packing_fraction, double inertial_number,
                           double size_ratio, double slip_scaled) {
  return -9.0 / std::numbers::pi * kSaffmanJInf * std::sqrt(mu * packing_fraction) *
         inertial_number * size_ratio * size_ratio / (size_ratio + 1.0) * slip_scaled;
}

}  // namespace granlift::theory

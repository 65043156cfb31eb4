#pragma once
// Granular scales and the mu(I) rheology used throughout granlift.
// One source of truth: every module that needs I, mu(I), eta, K_s or the
// paper's scaled lift/slip calls these functions.
#include <cmath>
#include <numbers>

namespace granlift::theory {

// Inertial number I = gamma0 d / sqrt(P0/rho) (paper, Methods).
inline double inertial_number(double shear_rate, double d, double pressure, double rho) {
  return shear_rate * d / std::sqrt(pressure / rho);
}

// mu(I) = mu_s + (mu_2 - mu_s)/(I_c/I + 1), simple shear (Jing et al. 2022;
// paper Sec. 3.2): mu_s = 0.36, mu_2 = 0.91, I_c = 0.73.
struct MuIParameters {
  double mu_s = 0.36;
  double mu_2 = 0.91;
  double I_c = 0.73;
};
inline double mu_of_I(double I, const MuIParameters& p = {}) {
  return p.mu_s + (p.mu_2 - p.mu_s) / (p.I_c / I + 1.0);
}

// Granular viscosity eta = mu(I) P0 / gamma0 (paper, Sec. 3.2).
inline double granular_viscosity(double mu, double pressure, double shear_rate) {
  return mu * pressure / shear_rate;
}

// Stabilising-force gain K_s = K~_s P0 d I^{1/4} / gamma0 (paper, Methods;
// Jing et al. 2022), units kg/s.
inline double controller_gain(double gain_scaled, double pressure, double d, double I,
                              double shear_rate) {
  return gain_scaled * pressure * d * std::pow(I, 0.25) / shear_rate;
}

// Force scale P0 (d_i + d)^2 / 4 of F*_L (paper, Sec. 3.1.2).
inline double lift_force_scale(double pressure, double d_i, double d) {
  return pressure * (d_i + d) * (d_i + d) / 4.0;
}

// Velocity scale gamma0 (d_i + d) of u*_s (paper, Sec. 3.1.1).
inline double slip_velocity_scale(double shear_rate, double d_i, double d) {
  return shear_rate * (d_i + d);
}

// Drag coefficient C_D = 8|F_D| / (rho pi d_i^2 u_s^2) (paper, Sec. 3.2).
inline double drag_coefficient(double drag, double rho, double d_i, double slip) {
  return 8.0 * std::abs(drag) / (rho * std::numbers::pi * d_i * d_i * slip * slip);
}

// Intruder Reynolds number Re_i = rho d_i u_s / eta (paper, Sec. 3.2).
inline double intruder_reynolds(double rho, double d_i, double slip, double eta) {
  return rho * d_i * std::abs(slip) / eta;
}

}  // namespace granlift::theory

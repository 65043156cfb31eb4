#pragma once
// The Newtonian-fluid analogue of the granular shear flow and the fluid
// lift-force theories it is compared with (paper Appendix C). Frame: the
// intruder is at rest at z = 0, the far field is u = (gamma0 z - u_s) e_x,
// lift is along +z. For u_s > 0 the fluid (Saffman) lift is towards -z:
// F_L < 0 (the sign of the leading term of eq. C.1).
#include "theory/granular_scaling.hpp"

namespace granlift::theory {

// A Newtonian fluid standing in for the sheared bed (paper Sec. 3.3 and
// eqs. C.4-C.5): rho_f = rho phi, eta = mu(I) P0 / gamma0.
struct FluidAnalogue {
  double density = 0.0;     // rho_f, kg/m3
  double viscosity = 0.0;   // eta, Pa s (dynamic)
  double radius = 0.0;      // a = d_i / 2, m
  double shear_rate = 0.0;  // gamma0, 1/s
  double pressure = 0.0;    // P0, Pa (background pressure; only the
                            // (P>0, tau=0) modification depends on it)
  double kinematic_viscosity() const { return viscosity / density; }  // nu
};

// Default packing fraction of the bed, phi = 0.58 (paper Sec. 3.3).
inline constexpr double kDefaultPackingFraction = 0.58;

// Builds the analogue from granular parameters: I = gamma0 d / sqrt(P0/rho),
// eta = mu(I) P0 / gamma0, rho_f = rho phi, a = d_i / 2. Throws
// std::invalid_argument naming the parameter if one is not positive and
// finite (phi must be in (0, 1]).
FluidAnalogue granular_fluid_analogue(double bed_diameter, double intruder_diameter,
                                      double particle_density, double pressure,
                                      double shear_rate,
                                      double packing_fraction = kDefaultPackingFraction,
                                      const MuIParameters& mu = {});

// Checks a hand-made analogue (all fields positive and finite, P0 finite);
// throws std::invalid_argument naming the field.
void validate(const FluidAnalogue& f);

// Re_s = rho_f u_s a / eta (signed with u_s), Re_gamma = rho_f gamma0 a^2 /
// eta, eps = sqrt(Re_gamma) / |Re_s| = sqrt(gamma0 nu) / |u_s| (paper
// Appendix C, with r_i = a). eps is +inf at u_s = 0.
double slip_reynolds(const FluidAnalogue& f, double slip);
double shear_reynolds(const FluidAnalogue& f);
double saffman_epsilon(const FluidAnalogue& f, double slip);

// J_inf = 2.255 (Saffman 1965 with the 1968 corrigendum; paper eq. C.1).
inline constexpr double kSaffmanJInf = 2.255;

// McLaughlin (1991) J(eps) as fitted in paper eq. C.3: the quartic for
// eps <= 0.23, A (1 + 0.02304/eps^2)^-12.77 above, A = J_inf = 2.255 (so
// that J(inf) = J_inf, as the paper states below eq. C.2). eps = +inf gives A.
double mclaughlin_j(double eps, double A = kSaffmanJInf);

// Saffman (1965) lift, paper eq. C.1:
//   rho_f F_L / eta^2 = -(9/pi) J_inf sqrt(Re_gamma) Re_s + (11 pi/8) Re_gamma Re_s.
double saffman_lift(const FluidAnalogue& f, double slip);
// Shi & Rzehak (2019) correlation, paper eq. C.2:
//   rho_f F_L / eta^2 = -(9/pi) J(eps) sqrt(Re_gamma) Re_s
//                       + (11 pi/8) Re_gamma Re_s exp(-|Re_s|).
double shi_rzehak_lift(const FluidAnalogue& f, double slip);
// Lift from intruder rotation at omega about +y (Rubinow & Keller 1961 as
// quoted in Appendix C): -pi rho_f omega u_s a^3.
double rotation_lift(const FluidAnalogue& f, double omega, double slip);
// Eq. C.5: Saffman's leading term in the paper's scaling,
//   F*_L = -(9/pi) J_inf sqrt(mu phi) I R^2/(R+1) u*_s,
// with F*_L = F_L / (P0 (d_i+d)^2/4) and u*_s = u_s / (gamma0 (d_i+d)).
double saffman_lift_scaled(double mu, double packing_fraction, double inertial_number,
                           double size_ratio, double slip_scaled);

}  // namespace granlift::theory

#pragma once
// The contact law: Hertz normal force, Mindlin tangential spring with
// history, viscous damping from the restitution coefficient, Coulomb
// friction -- term by term as LIGGGHTS 3.8 `pair_style gran model hertz
// tangential history` computes it (normal_model_hertz.h,
// tangential_model_history.h, surface_model_default.h).
//
// This one inline function is the single source of truth for the pair
// force: the reference O(N^2) routine, the fast neighbour-list driver and
// the collision tool all call it.
#include <cmath>

#include "contact/material.hpp"

namespace granlift::contact {

struct PairState {
  // Inputs: i minus j, minimum image.
  double dx, dy, dz;
  double ri, rj;
  double vx, vy, vz;     // v_i - v_j
  double wix, wiy, wiz;  // omega_i
  double wjx, wjy, wjz;  // omega_j
  double inv_mass_sum;   // 1/m_i + 1/m_j with 0 for prescribed bodies
};

struct PairForce {
  double fx = 0, fy = 0, fz = 0;     // total force on i (on j: the negative)
  double tix = 0, tiy = 0, tiz = 0;  // torque on i
  double tjx = 0, tjy = 0, tjz = 0;  // torque on j
  double fn = 0;                     // signed normal force magnitude (> 0 repulsive)
  double overlap = 0;                // delta
  double ft_spring = 0;              // |F_t| of the spring after the Coulomb limit
  bool sliding = false;
};

// The spheres overlap: centre distance below the sum of the radii.
inline bool in_contact(const PairState& s) {
  const double rsq = s.dx * s.dx + s.dy * s.dy + s.dz * s.dz;
  const double radsum = s.ri + s.rj;
  return rsq < radsum * radsum;
}

// The law for spheres that touch (in_contact(s)). `shear` is the
// tangential displacement xi of this pair, seen from i.
inline void hertz_mindlin_touching(const PairState& s, const PairCoefficients& c, double dt,
                                   double* shear, PairForce& out) {
  const double rsq = s.dx * s.dx + s.dy * s.dy + s.dz * s.dz;
  const double radsum = s.ri + s.rj;
  const double r = std::sqrt(rsq);
  // 1/r, R* = r_i r_j / (r_i + r_j) and m* = 1/(1/m_i + 1/m_j) from one
  // division: the divisions and square roots are what the vectorised law
  // spends its time on.
  const double ims = s.inv_mass_sum;
  const double rec = 1.0 / (r * radsum * ims);
  const double rinv = radsum * ims * rec;
  const double enx = s.dx * rinv, eny = s.dy * rinv, enz = s.dz * rinv;
  const double deltan = radsum - r;

  // Relative velocity: normal part, tangential part, and the contact-point
  // correction w x dx with w = (c_i omega_i + c_j omega_j)/r, c = r - delta/2.
  const double vn = s.vx * enx + s.vy * eny + s.vz * enz;
  const double vtx = s.vx - vn * enx, vty = s.vy - vn * eny, vtz = s.vz - vn * enz;
  const double cri = s.ri - 0.5 * deltan;
  const double crj = s.rj - 0.5 * deltan;
  const double wrx = (cri * s.wix + crj * s.wjx) * rinv;
  const double wry = (cri * s.wiy + crj * s.wjy) * rinv;
  const double wrz = (cri * s.wiz + crj * s.wjz) * rinv;
  const double vtrx = vtx - (s.dz * wry - s.dy * wrz);
  const double vtry = vty - (s.dx * wrz - s.dz * wrx);
  const double vtrz = vtz - (s.dy * wrx - s.dx * wry);

  // Hertz stiffnesses and Tsuji-type damping (normal_model_hertz.h).
  const double reff = s.ri * s.rj * r * ims * rec;
  const double meff = r * radsum * rec;
  const double sqrtval = std::sqrt(reff * deltan);
  const double Sn = 2.0 * c.youngs_eff * sqrtval;
  const double St = 8.0 * c.shear_eff * sqrtval;
  const double kn = (4.0 / 3.0) * c.youngs_eff * sqrtval;
  const double kt = St;
  const double gamman = c.damping_factor * std::sqrt(Sn * meff);
  const double gammat = gamman * c.tangential_damping_ratio;  // = damping_factor sqrt(St m*)
  const double Fn = kn * deltan - gamman * vn;  // tension allowed (limitForce off)

  // Tangential history: accumulate, then project onto the tangent plane
  // (plain projection, magnitude not restored).
  shear[0] += vtrx * dt;
  shear[1] += vtry * dt;
  shear[2] += vtrz * dt;
  const double rsht = shear[0] * enx + shear[1] * eny + shear[2] * enz;
  shear[0] -= rsht * enx;
  shear[1] -= rsht * eny;
  shear[2] -= rsht * enz;
  const double shrmag = std::sqrt(shear[0] * shear[0] + shear[1] * shear[1] + shear[2] * shear[2]);

  double Ftx = -kt * shear[0], Fty = -kt * shear[1], Ftz = -kt * shear[2];
  const double Ft_shear = kt * shrmag;
  const double Ft_friction = c.friction * std::fabs(Fn);
  out.sliding = Ft_shear > Ft_friction;
  out.ft_spring = out.sliding ? (shrmag != 0.0 ? Ft_friction : 0.0) : Ft_shear;
  if (out.sliding) {
    // Coulomb limit: rescale the spring, no tangential damping while sliding.
    if (shrmag != 0.0) {
      const double ratio = Ft_friction / Ft_shear;
      Ftx *= ratio; Fty *= ratio; Ftz *= ratio;
      // = -F_t / k_t (LIGGGHTS' form), without three divisions
      shear[0] *= ratio; shear[1] *= ratio; shear[2] *= ratio;
    } else {
      Ftx = Fty = Ftz = 0.0;
    }
  } else {
    Ftx -= gammat * vtrx;
    Fty -= gammat * vtry;
    Ftz -= gammat * vtrz;
  }

  out.fx = Fn * enx + Ftx;
  out.fy = Fn * eny + Fty;
  out.fz = Fn * enz + Ftz;
  // Torque on i: -c_i (en x Ft); on j: -c_j (en x Ft).
  const double t1 = eny * Ftz - enz * Fty;
  const double t2 = enz * Ftx - enx * Ftz;
  const double t3 = enx * Fty - eny * Ftx;
  out.tix = -cri * t1; out.tiy = -cri * t2; out.tiz = -cri * t3;
  out.tjx = -crj * t1; out.tjy = -crj * t2; out.tjz = -crj * t3;
  out.fn = Fn;
  out.overlap = deltan;
}

// Returns false (and zeroes the history) when the spheres do not touch.
// `shear` is the tangential displacement xi of this pair, seen from i.
inline bool hertz_mindlin(const PairState& s, const PairCoefficients& c, double dt,
                          double* shear, PairForce& out) {
  if (!in_contact(s)) {
    shear[0] = shear[1] = shear[2] = 0.0;  // history ends when the contact opens
    return false;
  }
  hertz_mindlin_touching(s, c, dt, shear, out);
  return true;
}

// Elastic Hertz impact of two spheres at normal approach speed v (no
// damping): F = (4/3) Y* sqrt(R*) delta^{3/2}. Contact duration and maximum
// overlap (e.g. Johnson, Contact Mechanics, §11.4).
inline double hertz_max_overlap(double youngs_eff, double reff, double meff, double v) {
  return std::pow(15.0 * meff * v * v / (16.0 * youngs_eff * std::sqrt(reff)), 0.4);
}
inline double hertz_contact_time(double youngs_eff, double reff, double meff, double v) {
  // t_c = 2 (delta_max/v) \int_0^1 dx / sqrt(1 - x^{5/2}) = 2 (2/5) B(2/5, 1/2) delta_max/v
  const double integral = 0.4 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
  return 2.0 * integral * hertz_max_overlap(youngs_eff, reff, meff, v) / v;
}

}  // namespace granlift::contact

#pragma once
// A two-sphere impact integrated with the full engine (contact law,
// neighbour list, velocity Verlet): what `granlift collide` reports and
// what the contact-law tests check against Hertz theory.
#include <optional>

#include "contact/material.hpp"

namespace granlift::integrate {

// Defaults: the paper's material (contact::Material) and bed diameter.
struct CollisionSetup {
  double d1 = 0.005, d2 = 0.005;  // m
  double density = contact::kDefaultDensity;                     // kg/m3
  double youngs_modulus = contact::Material{}.youngs_modulus;    // Pa
  double poisson_ratio = contact::Material{}.poisson_ratio;
  double restitution = contact::Material{}.restitution;
  double friction = contact::Material{}.friction;
  double speed = 0.1;      // m/s, relative approach speed
  double angle_deg = 0.0;  // between relative velocity and line of centres
  double spin = 0.0;       // rad/s, of sphere 1 about y
  double time_step = 0.0;  // s; 0 = Hertz contact time / 2000
};

struct CollisionResult {
  double restitution = 0.0;  // -v_n(after)/v_n(before)
  // -v_t,c(after).t / |v_t,c(before)| of the contact point; absent when the
  // impact has no tangential slip (head-on, no spin)
  std::optional<double> tangential_restitution;
  double contact_time = 0.0;      // s
  double max_overlap = 0.0;       // m
  double max_normal_force = 0.0;  // N
  double max_tangential_ratio = 0.0;  // max over steps of |F_t spring| / (mu |F_n|)
  double theory_contact_time = 0.0;   // elastic Hertz, s
  double theory_max_overlap = 0.0;    // elastic Hertz, m
  double time_step = 0.0;
  long steps = 0;
};

// Throws std::invalid_argument naming the bad parameter.
CollisionResult simulate_collision(const CollisionSetup& s);

}  // namespace granlift::integrate

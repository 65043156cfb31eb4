#pragma once
// A two-sphere impact integrated with the full engine (contact law,
// neighbour list, velocity Verlet): what `granlift collide` reports and
// what the contact-law tests check against Hertz theory.
#include <optional>

namespace granlift::integrate {

struct CollisionSetup {
  double d1 = 0.005, d2 = 0.005;  // m
  double density = 2500.0;        // kg/m3
  double youngs_modulus = 5e7;    // Pa
  double poisson_ratio = 0.4;
  double restitution = 0.8;
  double friction = 0.5;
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

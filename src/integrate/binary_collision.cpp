#include "integrate/binary_collision.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "contact/hertz_mindlin.hpp"
#include "integrate/simulation.hpp"

namespace granlift::integrate {

namespace {
void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}
}  // namespace

CollisionResult simulate_collision(const CollisionSetup& s) {
  require(s.d1 > 0 && std::isfinite(s.d1), "d1 must be > 0 (m)");
  require(s.d2 > 0 && std::isfinite(s.d2), "d2 must be > 0 (m)");
  require(s.density > 0, "density must be > 0 (kg/m3)");
  require(s.youngs_modulus > 0, "youngs-modulus must be > 0 (Pa)");
  require(s.poisson_ratio >= 0 && s.poisson_ratio < 0.5, "poisson-ratio must be in [0, 0.5)");
  require(s.restitution > 0 && s.restitution <= 1, "restitution must be in (0, 1]");
  require(s.friction >= 0, "friction must be >= 0");
  require(s.speed > 0 && std::isfinite(s.speed), "speed must be > 0 (m/s)");
  require(s.angle_deg >= 0 && s.angle_deg < 90, "angle must be in [0, 90) degrees");
  require(std::isfinite(s.spin), "spin must be finite (rad/s)");
  require(s.time_step >= 0, "time step must be >= 0 (s)");

  // Two spheres: threads would only add synchronisation.
  struct OneThread {
    int saved = omp_get_max_threads();
    OneThread() { omp_set_num_threads(1); }
    ~OneThread() { omp_set_num_threads(saved); }
  } one_thread;
  Simulation sim;
  const auto m = sim.materials.add({.youngs_modulus = s.youngs_modulus,
                                    .poisson_ratio = s.poisson_ratio,
                                    .restitution = s.restitution,
                                    .friction = s.friction});
  const double r1 = 0.5 * s.d1, r2 = 0.5 * s.d2;
  const double m1 = sphere_mass(r1, s.density), m2 = sphere_mass(r2, s.density);
  const double meff = m1 * m2 / (m1 + m2), reff = r1 * r2 / (r1 + r2);
  const auto& pc = sim.materials.pair(m, m);

  CollisionResult res;
  res.theory_max_overlap = contact::hertz_max_overlap(pc.youngs_eff, reff, meff, s.speed);
  res.theory_contact_time = contact::hertz_contact_time(pc.youngs_eff, reff, meff, s.speed);
  const double dt = s.time_step > 0 ? s.time_step : res.theory_contact_time / 2000.0;
  res.time_step = dt;

  // Line of centres along x (sphere 1 at -x); relative velocity at `angle`
  // to it in the xz-plane; centre-of-mass frame.
  const double th = s.angle_deg * std::numbers::pi / 180.0;
  const Vec3 vrel{s.speed * std::cos(th), 0.0, s.speed * std::sin(th)};
  const double gap = 0.5 * s.speed * dt;
  sim.box.periodic = {false, false, false};
  const std::size_t i1 = sim.particles.add(Kind::Bed, m, r1, s.density, {-(r1 + 0.5 * gap), 0, 0},
                                           vrel * (m2 / (m1 + m2)), {0, s.spin, 0});
  // Sphere 2 is tagged as an intruder so that each step's contact is
  // recorded with its exact normal and spring forces.
  const std::size_t i2 = sim.particles.add(Kind::Intruder, m, r2, s.density, {r2 + 0.5 * gap, 0, 0},
                                           vrel * (-m1 / (m1 + m2)), {0, 0, 0});
  sim.neighbors = neighbor::VerletList({.skin = 0.1 * std::min(r1, r2), .spatial_sort = false});
  sim.dt = dt;

  // en points from 2 to 1 (i - j), i.e. -x; contact-point slip velocity of 1
  // relative to 2 with lever arms r (zero overlap).
  auto slip = [&](const Particles& p) {
    const Vec3 en{-1, 0, 0};
    const Vec3 v = p.velocity(i1) - p.velocity(i2);
    const Vec3 vt = v - en * dot(v, en);
    const Vec3 w = (p.angular_velocity(i1) * r1 + p.angular_velocity(i2) * r2);
    return vt - cross(w, en);
  };
  auto vnormal = [&](const Particles& p) {
    return dot(p.velocity(i1) - p.velocity(i2), Vec3{1, 0, 0});  // > 0 approaching
  };
  const double vn0 = vnormal(sim.particles);
  const Vec3 vt0 = slip(sim.particles);
  const double vt0mag = norm(vt0);

  sim.record_intruder_contacts = true;
  sim.setup();
  bool touched = false;
  double t_start = 0.0, t_end = 0.0, prev_overlap = -gap;
  const long max_steps = static_cast<long>(50.0 * res.theory_contact_time / dt) + 1000;
  long n = 0;
  for (; n < max_steps; ++n) {
    sim.step();
    const auto& p = sim.particles;
    const double dist = std::sqrt(std::pow(p.x[i1] - p.x[i2], 2) + std::pow(p.y[i1] - p.y[i2], 2) +
                                  std::pow(p.z[i1] - p.z[i2], 2));
    const double overlap = r1 + r2 - dist;
    if (overlap > 0) {
      if (!touched) {
        touched = true;
        // linear interpolation of the moment of first touch
        t_start = sim.time - dt * overlap / (overlap - prev_overlap);
      }
      res.max_overlap = std::max(res.max_overlap, overlap);
      for (const auto& c : sim.intruder_contacts) {
        res.max_normal_force = std::max(res.max_normal_force, std::abs(c.fn));
        if (s.friction > 0 && c.fn != 0)
          res.max_tangential_ratio =
              std::max(res.max_tangential_ratio, c.ft_spring / (s.friction * std::abs(c.fn)));
      }
    } else if (touched) {
      t_end = sim.time - dt * (-overlap) / (prev_overlap - overlap);
      break;
    }
    prev_overlap = overlap;
  }
  if (!touched || t_end == 0.0)
    throw std::runtime_error("collision did not complete within " + std::to_string(max_steps) +
                             " steps");
  res.steps = n + 1;
  res.contact_time = t_end - t_start;
  res.restitution = -vnormal(sim.particles) / vn0;
  if (vt0mag > 1e-12 * s.speed) {
    const Vec3 vt1 = slip(sim.particles);
    res.tangential_restitution = -dot(vt1, vt0) / (vt0mag * vt0mag);
  }
  return res;
}

}  // namespace granlift::integrate

#pragma once
// A random dense packing for engine tests: polydisperse spheres on a
// jittered lattice in a box periodic in x and y, optionally with a large
// fixed intruder and frozen, moving wall particles at the bottom and top.
#include <cmath>
#include <cstdint>
#include <random>

#include "integrate/simulation.hpp"

namespace granlift::test_support {

struct PackingOptions {
  int nx = 14, ny = 14, nz = 12;
  double d = 0.005;
  double polydispersity = 0.1;
  double spacing = 1.03;        // lattice constant in units of the mean diameter
  double youngs_modulus = 5e6;  // Pa: soft, so the initial overlaps stay gentle
  double speed = 0.3;           // m/s, random velocity scale
  double spin = 50.0;           // rad/s, random angular velocity scale
  bool intruder = true;         // a fixed sphere of diameter 3d in the middle
  bool walls = true;            // frozen bottom and top layers, moving in x
  double wall_speed = 0.5;      // m/s, top +, bottom -
  bool two_materials = true;    // a second, harder material for the intruder and every 5th sphere
  std::uint32_t seed = 7;
};

inline void make_packing(integrate::Simulation& sim, const PackingOptions& o) {
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  contact::Material bed{o.youngs_modulus, 0.4, 0.8, 0.5};
  contact::Material hard{1e8, 0.3, 0.7, 0.4};  // a second material, to test mixing
  const auto mb = sim.materials.add(bed);
  // One material takes the contact driver's uniform-coefficient path, two its general one.
  const auto mh = o.two_materials ? sim.materials.add(hard) : mb;
  const double a = o.spacing * o.d;
  sim.box.lo = {0.0, 0.0, 0.0};
  sim.box.hi = {o.nx * a, o.ny * a, o.nz * a};
  sim.box.periodic = {true, true, false};
  const double cx = 0.5 * o.nx * a, cy = 0.5 * o.ny * a, cz = 0.5 * o.nz * a;
  const double Ri = 1.5 * o.d;
  if (o.intruder) {
    const auto i = sim.particles.add(Kind::Intruder, mh, Ri, 2500.0, {cx, cy, cz}, {}, {}, kDofNone);
    (void)i;
  }
  if (o.intruder) {
    // A shell of bed particles touching the intruder (Fibonacci points).
    const int shell = 40;
    for (int q = 0; q < shell; ++q) {
      const double zc = 1.0 - 2.0 * (q + 0.5) / shell;
      const double ph = q * 2.399963229728653;
      const double s = std::sqrt(1.0 - zc * zc);
      const double r = 0.5 * o.d * (1.0 + 0.5 * o.polydispersity * u(rng));
      const double dist = Ri + r - 0.003 * o.d;
      sim.particles.add(Kind::Bed, mb, r, 2500.0,
                        {cx + dist * s * std::cos(ph), cy + dist * s * std::sin(ph), cz + dist * zc},
                        {o.speed * u(rng), o.speed * u(rng), o.speed * u(rng)},
                        {o.spin * u(rng), o.spin * u(rng), o.spin * u(rng)});
    }
  }
  for (int k = 0; k < o.nz; ++k)
    for (int j = 0; j < o.ny; ++j)
      for (int i = 0; i < o.nx; ++i) {
        const Vec3 pos{(i + 0.5) * a + 0.02 * a * u(rng), (j + 0.5) * a + 0.02 * a * u(rng),
                       (k + 0.5) * a + 0.02 * a * u(rng)};
        const double r = 0.5 * o.d * (1.0 + o.polydispersity * u(rng));
        if (o.intruder && norm(pos - Vec3{cx, cy, cz}) < Ri + 1.6 * o.d) continue;
        const bool wall = o.walls && (k == 0 || k == o.nz - 1);
        if (wall) {
          const double vw = k == 0 ? -o.wall_speed : o.wall_speed;
          sim.particles.add(Kind::Wall, mb, r, 2500.0, pos, {vw, 0, 0}, {}, kDofNone);
        } else {
          sim.particles.add(Kind::Bed, (i + j + k) % 5 == 0 ? mh : mb, r, 2500.0, pos,
                            {o.speed * u(rng), o.speed * u(rng), o.speed * u(rng)},
                            {o.spin * u(rng), o.spin * u(rng), o.spin * u(rng)});
        }
      }
}

}  // namespace granlift::test_support

#pragma once
// The streamwise stabilising force of the paper's Methods (after Jing et al.
// 2022): F_x = K_s (gamma0 z_p + u0 - u_p) on every bed particle whose centre
// is farther than r_excl from the intruder centre (minimum image). The paper
// prints gamma0 z_p - u_p; with u0 != 0 the target must include u0
// (physics-methods §2), otherwise the bed would be driven towards u0 = 0.
#include <cstdint>

#include "core/box.hpp"
#include "core/particles.hpp"

namespace granlift::control {

struct StreamwiseController {
  double gain = 0.0;           // K_s, kg/s
  double shear_rate = 0.0;     // gamma0
  double offset_velocity = 0;  // u0
  double exclusion_radius = 0; // m
  Vec3 centre;                 // intruder centre

  void apply(Particles& p, const Box& box) const {
    const double r2 = exclusion_radius * exclusion_radius;
    const std::size_t n = p.size();
#pragma omp parallel for schedule(static) if (n > 4096)
    for (std::size_t i = 0; i < n; ++i) {
      if (p.kind[i] != static_cast<std::uint8_t>(Kind::Bed)) continue;
      const double dx = box.minimum_image(p.x[i] - centre.x, 0);
      const double dy = box.minimum_image(p.y[i] - centre.y, 1);
      const double dz = p.z[i] - centre.z;
      if (dx * dx + dy * dy + dz * dz <= r2) continue;
      p.fx[i] += gain * (shear_rate * p.z[i] + offset_velocity - p.vx[i]);
    }
  }
};

}  // namespace granlift::control

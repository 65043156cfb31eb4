#pragma once
// The streamwise stabilising force of the paper's Methods (after Jing et al.
// 2022): F_x = K_s (gamma0 z_p + u0 - u_p) on every bed particle whose centre
// is farther than r_excl from the intruder centre (minimum image). The paper
// prints gamma0 z_p - u_p; with u0 != 0 the target must include u0,
// otherwise the bed would be driven towards u0 = 0.
#include <cmath>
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

  // All particles.
  void apply(Particles& p, const Box& box) const {
    apply_range(p, box, 0, static_cast<std::uint32_t>(p.size()));
  }
  // Particles [lo, hi) only, on the calling thread: the force sweep hands
  // over each range as its contact forces are complete.
  void apply_range(Particles& p, const Box& box, std::uint32_t lo, std::uint32_t hi) const {
    drive(lo, hi, box, p.kind.data(), p.x.data(), p.y.data(), p.z.data(), p.vx.data(),
          p.fx.data());
  }

 private:
  // Raw restrict pointers and selects instead of branches: the loop
  // vectorises. Both tests are evaluated (`&`, not `&&`) and the minimum
  // image is MinimumImage's, whose non-periodic axis leaves d as it is
  // without a branch. no-trapping-math (no trap is enabled, so no result
  // changes) lets GCC inline nearbyint as a vector rounding: under the
  // default -ftrapping-math it is a call, and the loop stays scalar.
  __attribute__((optimize("no-trapping-math"))) void drive(std::uint32_t lo, std::uint32_t hi, const Box& box,
             const std::uint8_t* __restrict kind, const double* __restrict x,
             const double* __restrict y, const double* __restrict z,
             const double* __restrict vx, double* __restrict fx) const {
    const double r2 = exclusion_radius * exclusion_radius;
    const MinimumImage image(box);
    const double Lx = image.L[0], ix = image.inv[0], Ly = image.L[1], iy = image.inv[1];
    const double cx = centre.x, cy = centre.y, cz = centre.z;
    const double k = gain, g = shear_rate, u0 = offset_velocity;
#pragma omp simd
    for (std::uint32_t i = lo; i < hi; ++i) {
      // MinimumImage's arithmetic, written out: no call to inline here
      // (GCC does not inline across the differing optimize setting).
      const double ux = x[i] - cx, uy = y[i] - cy;
      const double dx = ux - Lx * std::nearbyint(ux * ix);
      const double dy = uy - Ly * std::nearbyint(uy * iy);
      const double dz = z[i] - cz;
      const bool driven = (kind[i] == static_cast<std::uint8_t>(Kind::Bed)) &
                          (dx * dx + dy * dy + dz * dz > r2);
      const double f = fx[i] + k * (g * z[i] + u0 - vx[i]);
      fx[i] = driven ? f : fx[i];
    }
  }
};

}  // namespace granlift::control

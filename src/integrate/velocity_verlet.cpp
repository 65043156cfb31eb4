#include "integrate/velocity_verlet.hpp"

#include "core/threads.hpp"

namespace granlift::integrate {

namespace {
inline void kick(Particles& p, std::size_t i, double half) {
  const std::uint8_t d = p.dof[i];
  if (d == kDofAll) {
    const double a = half / p.mass[i];
    p.vx[i] += a * p.fx[i]; p.vy[i] += a * p.fy[i]; p.vz[i] += a * p.fz[i];
    const double b = half / p.inertia[i];
    p.wx[i] += b * p.tx[i]; p.wy[i] += b * p.ty[i]; p.wz[i] += b * p.tz[i];
    return;
  }
  if (d == kDofNone) return;
  const double a = half / p.mass[i];
  const double b = half / p.inertia[i];
  if (d & kDofTx) p.vx[i] += a * p.fx[i];
  if (d & kDofTy) p.vy[i] += a * p.fy[i];
  if (d & kDofTz) p.vz[i] += a * p.fz[i];
  if (d & kDofRx) p.wx[i] += b * p.tx[i];
  if (d & kDofRy) p.wy[i] += b * p.ty[i];
  if (d & kDofRz) p.wz[i] += b * p.tz[i];
}
}  // namespace

void initial_integrate(Particles& p, double dt) {
  const std::size_t n = p.size();
  const double half = 0.5 * dt;
#pragma omp parallel for schedule(static) num_threads(threads_for(n))
  for (std::size_t i = 0; i < n; ++i) {
    kick(p, i, half);
    p.x[i] += dt * p.vx[i];
    p.y[i] += dt * p.vy[i];
    p.z[i] += dt * p.vz[i];
  }
}

void final_integrate(Particles& p, double dt) {
  const std::size_t n = p.size();
  const double half = 0.5 * dt;
#pragma omp parallel for schedule(static) num_threads(threads_for(n))
  for (std::size_t i = 0; i < n; ++i) kick(p, i, half);
}

}  // namespace granlift::integrate

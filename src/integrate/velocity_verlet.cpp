#include "integrate/velocity_verlet.hpp"

#include "core/threads.hpp"

namespace granlift::integrate {

namespace {
// Half kick of the integrated degrees of freedom (and, with drift, the
// position update and the clearing of the force sums for the coming force
// evaluation: one pass over memory instead of two); prescribed ones keep
// their velocity. Raw restrict pointers and selects instead of branches, so
// that the loop vectorises.
void kick_and_drift(std::size_t n, int threads, double half, double dt, bool drift,
                    const std::uint8_t* __restrict dof, const double* __restrict mass,
                    const double* __restrict inertia, double* __restrict vx,
                    double* __restrict vy, double* __restrict vz, double* __restrict wx,
                    double* __restrict wy, double* __restrict wz, double* __restrict fx,
                    double* __restrict fy, double* __restrict fz,
                    double* __restrict tx, double* __restrict ty,
                    double* __restrict tz, double* __restrict x, double* __restrict y,
                    double* __restrict z) {
#pragma omp parallel for simd schedule(static) num_threads(threads)
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned d = dof[i];
    const double a = half / mass[i];
    const double b = half / inertia[i];
    const double ux = (d & kDofTx) ? vx[i] + a * fx[i] : vx[i];
    const double uy = (d & kDofTy) ? vy[i] + a * fy[i] : vy[i];
    const double uz = (d & kDofTz) ? vz[i] + a * fz[i] : vz[i];
    vx[i] = ux; vy[i] = uy; vz[i] = uz;
    wx[i] = (d & kDofRx) ? wx[i] + b * tx[i] : wx[i];
    wy[i] = (d & kDofRy) ? wy[i] + b * ty[i] : wy[i];
    wz[i] = (d & kDofRz) ? wz[i] + b * tz[i] : wz[i];
    if (drift) {
      x[i] += dt * ux;
      y[i] += dt * uy;
      z[i] += dt * uz;
      fx[i] = fy[i] = fz[i] = 0.0;
      tx[i] = ty[i] = tz[i] = 0.0;
    }
  }
}

void step_half(Particles& p, double dt, bool drift) {
  const std::size_t n = p.size();
  kick_and_drift(n, threads_for(n), 0.5 * dt, dt, drift, p.dof.data(), p.mass.data(),
                 p.inertia.data(), p.vx.data(), p.vy.data(), p.vz.data(), p.wx.data(),
                 p.wy.data(), p.wz.data(), p.fx.data(), p.fy.data(), p.fz.data(), p.tx.data(),
                 p.ty.data(), p.tz.data(), p.x.data(), p.y.data(), p.z.data());
}
}  // namespace

void initial_integrate(Particles& p, double dt) { step_half(p, dt, true); }

void final_integrate(Particles& p, double dt) { step_half(p, dt, false); }

}  // namespace granlift::integrate

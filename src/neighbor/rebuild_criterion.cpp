#include "neighbor/rebuild_criterion.hpp"

#include <omp.h>

#include <cmath>

#include "core/threads.hpp"

namespace granlift::neighbor {

Top2 largest_displacements(const Particles& p, const std::vector<double>& x0v,
                           const std::vector<double>& y0v, const std::vector<double>& z0v,
                           const NeighborSettings& s, double dt,
                           const std::vector<std::uint32_t>& skip) {
  const std::size_t n = p.size();
  const double g = s.affine_shear_rate;
  const double u0 = s.affine_offset_velocity;
  Top2 m{0.0, 0.0};  // squared
  const double* x = p.x.data(); const double* y = p.y.data(); const double* z = p.z.data();
  const double* x0 = x0v.data(); const double* y0 = y0v.data(); const double* z0 = z0v.data();
  const auto disp2 = [=](std::size_t k) {
    return streaming_displacement2(x[k], y[k], z[k], x0[k], y0[k], z0[k], g, u0, dt);
  };
#pragma omp parallel num_threads(threads_for(n))
  {
    // The top two, kept per vector lane without branches (a2 = max(a2,
    // min(a1, d)), a1 = max(a1, d) is exact, ties included), so that the
    // loop vectorises; the lanes and threads are then merged exactly.
    constexpr int kLanes = 8;
    double a1[kLanes] = {}, a2[kLanes] = {};
    const auto fold = [&](int l, double d2) {
      a2[l] = std::max(a2[l], std::min(a1[l], d2));
      a1[l] = std::max(a1[l], d2);
    };
    const int T = omp_get_num_threads(), t = omp_get_thread_num();
    const std::size_t lo = n * t / T, hi = n * (t + 1) / T;
    // The skipped particles split the range into stretches, each a plain
    // vector loop (a test per particle would keep the loop from vectorising).
    const auto stretch = [&](std::size_t a, std::size_t b) {
      std::size_t i = a;
      for (; i + kLanes <= b; i += kLanes)
#pragma omp simd
        for (int l = 0; l < kLanes; ++l) fold(l, disp2(i + l));
      for (; i < b; ++i) fold(0, disp2(i));
    };
    std::size_t from = lo;
    for (const std::uint32_t k : skip)
      if (k >= from && k < hi) {
        stretch(from, k);
        from = k + 1;
      }
    stretch(from, hi);
#pragma omp critical
    for (int l = 0; l < kLanes; ++l) m = merge(m, {a1[l], a2[l]});
  }
  return {std::sqrt(m.a1), std::sqrt(m.a2)};
}

Top2 displacements_of(const Particles& p, const std::vector<std::uint32_t>& which,
                      const std::vector<double>& x0, const std::vector<double>& y0,
                      const std::vector<double>& z0, const NeighborSettings& s, double dt) {
  const double g = s.affine_shear_rate, u0 = s.affine_offset_velocity;
  Top2 m{0.0, 0.0};
  for (const std::uint32_t t : which)
    m = merge(m, {std::sqrt(streaming_displacement2(p.x[t], p.y[t], p.z[t], x0[t], y0[t], z0[t],
                                                    g, u0, dt)),
                  0.0});
  return m;
}

bool VerletList::needs_rebuild(const Particles& p, double time) const {
  if (x0_.size() != p.size()) return true;
  if (!two_level()) {
    const double since_build = time - build_time_;
    return closes(largest_displacements(p, x0_, y0_, z0_, settings_, since_build, {}), settings_,
                  since_build, max_pair_cutoff_, settings_.skin);
  }
  // The contact list holds bulk pairs only: its criterion leaves the
  // intruders out. An intruder's motion relative to the streaming flow (the
  // slip u_s) is often the largest of all, and would otherwise set how
  // often the list is selected.
  const double since_select = time - select_time_;
  const Top2 bulk = largest_displacements(p, x1_, y1_, z1_, settings_, since_select, intruders_);
  if (closes(bulk, settings_, since_select, bulk_pair_cutoff_, settings_.contact_skin)) return true;
  if (intruders_.empty()) return false;
  // The intruders' pairs come from the cell search (full skin). Since then
  // no bulk particle has moved further than select_outer_max_ (to the last
  // selection; a little more relative to the streaming flow it has since
  // crossed) plus bulk.a1 (since the selection): a bound on their pairs
  // without another pass. The intruders' own displacements are exact.
  const double since_build = time - build_time_;
  const double g = settings_.affine_shear_rate;
  const Top2 in = displacements_of(p, intruders_, x0_, y0_, z0_, settings_, since_build);
  const double bulk_max = select_outer_max_ * (1.0 + std::abs(g) * since_select) + bulk.a1;
  const double partner = std::max(bulk_max, in.a2);
  return closes({in.a1, partner}, settings_, since_build, max_pair_cutoff_, settings_.skin);
}

}  // namespace granlift::neighbor

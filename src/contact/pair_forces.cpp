#include "contact/pair_forces.hpp"

#include <omp.h>

#include "core/threads.hpp"

#include <algorithm>
#include <array>

namespace granlift::contact {

namespace {

inline void add_pair(double* bi, double* bj, const PairForce& f) {
  bi[0] += f.fx; bi[1] += f.fy; bi[2] += f.fz;
  bi[3] += f.tix; bi[4] += f.tiy; bi[5] += f.tiz;
  bj[0] -= f.fx; bj[1] -= f.fy; bj[2] -= f.fz;
  bj[3] += f.tjx; bj[4] += f.tjy; bj[5] += f.tjz;
}

}  // namespace

void ContactForces::compute(Particles& p, const Box& box, neighbor::VerletList& list,
                            const MaterialTable& materials, double dt,
                            std::vector<IntruderContact>* contacts) {
  const std::size_t n = p.size();
  const int nthreads = threads_for(n);
  if (nthreads == 1) {
    // One thread: accumulate straight into the particle arrays.
    PairForce f;
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t k0 = list.first[i], k1 = list.first[i + 1];
      for (std::uint32_t k = k0; k < k1; ++k) {
        const std::uint32_t j = list.partner[k];
        const PairState s = pair_state(p, box, i, j);
        if (!hertz_mindlin(s, materials.pair(p.material[i], p.material[j]), dt,
                           &list.history[3 * k], f))
          continue;
        p.fx[i] += f.fx; p.fy[i] += f.fy; p.fz[i] += f.fz;
        p.tx[i] += f.tix; p.ty[i] += f.tiy; p.tz[i] += f.tiz;
        p.fx[j] -= f.fx; p.fy[j] -= f.fy; p.fz[j] -= f.fz;
        p.tx[j] += f.tjx; p.ty[j] += f.tjy; p.tz[j] += f.tjz;
      }
    }
  } else {
    if (static_cast<int>(buffers_.size()) != nthreads) buffers_.assign(nthreads, {});
#pragma omp parallel num_threads(nthreads)
    {
      const int t = omp_get_thread_num();
      const int T = omp_get_num_threads();
      auto& buf = buffers_[t];
      buf.assign(6 * n, 0.0);
      const std::size_t lo = n * t / T, hi = n * (t + 1) / T;
      PairForce f;
      for (std::size_t i = lo; i < hi; ++i) {
        const std::uint32_t k0 = list.first[i], k1 = list.first[i + 1];
        for (std::uint32_t k = k0; k < k1; ++k) {
          const std::uint32_t j = list.partner[k];
          const PairState s = pair_state(p, box, i, j);
          if (hertz_mindlin(s, materials.pair(p.material[i], p.material[j]), dt,
                            &list.history[3 * k], f))
            add_pair(&buf[6 * i], &buf[6 * j], f);
        }
      }
#pragma omp barrier
      // Fixed-order reduction over thread buffers.
#pragma omp for schedule(static)
      for (std::size_t i = 0; i < n; ++i) {
        double a[6] = {0, 0, 0, 0, 0, 0};
        for (int q = 0; q < T; ++q)
          for (int c = 0; c < 6; ++c) a[c] += buffers_[q][6 * i + c];
        p.fx[i] += a[0]; p.fy[i] += a[1]; p.fz[i] += a[2];
        p.tx[i] += a[3]; p.ty[i] += a[4]; p.tz[i] += a[5];
      }
    }
  }

  // Intruder pairs: few, serial, recorded one by one.
  PairForce f;
  for (std::size_t k = 0; k < list.tracked_i.size(); ++k) {
    const std::uint32_t i = list.tracked_i[k], j = list.tracked_j[k];
    const PairState s = pair_state(p, box, i, j);
    if (!hertz_mindlin(s, materials.pair(p.material[i], p.material[j]), dt,
                       &list.tracked_history[3 * k], f))
      continue;
    p.fx[i] += f.fx; p.fy[i] += f.fy; p.fz[i] += f.fz;
    p.tx[i] += f.tix; p.ty[i] += f.tiy; p.tz[i] += f.tiz;
    p.fx[j] -= f.fx; p.fy[j] -= f.fy; p.fz[j] -= f.fz;
    p.tx[j] += f.tjx; p.ty[j] += f.tjy; p.tz[j] += f.tjz;
    if (contacts) {
      const double r = std::sqrt(s.dx * s.dx + s.dy * s.dy + s.dz * s.dz);
      contacts->push_back({p.tag[i], p.tag[j], s.dx / r, s.dy / r, s.dz / r, f.fx, f.fy, f.fz,
                           f.fn, f.overlap, f.ft_spring});
    }
  }
}

void ReferenceForces::compute(Particles& p, const Box& box, const MaterialTable& materials,
                              double dt) {
  const std::size_t n = p.size();
  std::vector<std::pair<Key, std::array<double, 3>>> next;
  PairForce f;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      if (p.tag[i] >= p.tag[j]) continue;  // each pair once, i = lower tag
      if (p.inv_mass_contact[i] == 0.0 && p.inv_mass_contact[j] == 0.0) continue;
      const PairState s = pair_state(p, box, i, j);
      const double reach = s.ri + s.rj;
      if (s.dx * s.dx + s.dy * s.dy + s.dz * s.dz >= reach * reach) continue;  // history stays 0
      const Key key{p.tag[i], p.tag[j]};
      auto it = std::lower_bound(history_.begin(), history_.end(), key,
                                 [](const auto& e, const Key& k) { return e.first < k; });
      std::array<double, 3> xi{0.0, 0.0, 0.0};
      if (it != history_.end() && !(key < it->first) && !(it->first < key)) xi = it->second;
      if (!hertz_mindlin(s, materials.pair(p.material[i], p.material[j]), dt, xi.data(), f))
        continue;
      p.fx[i] += f.fx; p.fy[i] += f.fy; p.fz[i] += f.fz;
      p.tx[i] += f.tix; p.ty[i] += f.tiy; p.tz[i] += f.tiz;
      p.fx[j] -= f.fx; p.fy[j] -= f.fy; p.fz[j] -= f.fz;
      p.tx[j] += f.tjx; p.ty[j] += f.tjy; p.tz[j] += f.tjz;
      next.push_back({key, xi});
    }
  std::sort(next.begin(), next.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  history_.swap(next);
}

std::size_t ReferenceForces::contacts() const { return history_.size(); }

}  // namespace granlift::contact

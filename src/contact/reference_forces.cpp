#include "contact/reference_forces.hpp"

#include "contact/hertz_mindlin.hpp"
#include "contact/pair_state.hpp"

namespace granlift::contact {

void ReferenceForces::compute(Particles& p, const Box& box, const MaterialTable& materials,
                              double dt) {
  const std::size_t n = p.size();
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::array<double, 3>> next;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      if (p.tag[i] >= p.tag[j]) continue;  // each pair once, i the lower tag
      // Two prescribed bodies do not interact.
      if (p.inv_mass_contact[i] == 0.0 && p.inv_mass_contact[j] == 0.0) continue;
      const PairState s = pair_state(p, box, i, j);
      if (!in_contact(s)) continue;  // no force, and the pair's history ends
      const std::pair key{p.tag[i], p.tag[j]};
      std::array<double, 3> xi{0.0, 0.0, 0.0};
      if (const auto it = history_.find(key); it != history_.end()) xi = it->second;
      PairForce f;
      hertz_mindlin(s, materials.pair(p.material[i], p.material[j]), dt, xi.data(), f);
      p.fx[i] += f.fx; p.fy[i] += f.fy; p.fz[i] += f.fz;
      p.tx[i] += f.tix; p.ty[i] += f.tiy; p.tz[i] += f.tiz;
      p.fx[j] -= f.fx; p.fy[j] -= f.fy; p.fz[j] -= f.fz;
      p.tx[j] += f.tjx; p.ty[j] += f.tjy; p.tz[j] += f.tjz;
      next[key] = xi;
    }
  history_.swap(next);
}

}  // namespace granlift::contact

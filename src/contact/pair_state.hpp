#pragma once
// The contact law's input for the pair (i, j) of a particle set: the one
// place that turns SoA state into a PairState (minimum image included; hot
// loops pass the box's MinimumImage, hoisted). In two halves: the geometry
// (all a contact test needs) and the motion (read only for pairs that touch).
#include <cstddef>

#include "contact/hertz_mindlin.hpp"
#include "core/box.hpp"
#include "core/particles.hpp"

namespace granlift::contact {

inline void fill_pair_geometry(const Particles& p, const MinimumImage& image, std::size_t i,
                               std::size_t j, PairState& s) {
  s.dx = image(p.x[i] - p.x[j], 0);
  s.dy = image(p.y[i] - p.y[j], 1);
  s.dz = image(p.z[i] - p.z[j], 2);
  s.ri = p.radius[i];
  s.rj = p.radius[j];
}
inline void fill_pair_motion(const Particles& p, std::size_t i, std::size_t j, PairState& s) {
  s.vx = p.vx[i] - p.vx[j];
  s.vy = p.vy[i] - p.vy[j];
  s.vz = p.vz[i] - p.vz[j];
  s.wix = p.wx[i]; s.wiy = p.wy[i]; s.wiz = p.wz[i];
  s.wjx = p.wx[j]; s.wjy = p.wy[j]; s.wjz = p.wz[j];
  s.inv_mass_sum = p.inv_mass_contact[i] + p.inv_mass_contact[j];
}
inline void fill_pair_state(const Particles& p, const MinimumImage& image, std::size_t i,
                            std::size_t j, PairState& s) {
  fill_pair_geometry(p, image, i, j, s);
  fill_pair_motion(p, i, j, s);
}
inline void fill_pair_state(const Particles& p, const Box& box, std::size_t i, std::size_t j,
                            PairState& s) {
  fill_pair_state(p, MinimumImage(box), i, j, s);
}
inline PairState pair_state(const Particles& p, const Box& box, std::size_t i, std::size_t j) {
  PairState s;
  fill_pair_state(p, box, i, j, s);
  return s;
}

}  // namespace granlift::contact

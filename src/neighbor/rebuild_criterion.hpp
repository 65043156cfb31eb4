#pragma once
// The Verlet list's rebuild criterion: could the displacements since the
// list was made have brought an unlisted pair into contact? Displacements
// are taken relative to the streaming flow u = g z + u0 (g the settings'
// affine_shear_rate, u0 their affine_offset_velocity), so that a steady
// shear does not by itself force rebuilds.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/particles.hpp"
#include "neighbor/verlet_list.hpp"

namespace granlift::neighbor {

// The two largest of a set of displacements, a1 >= a2 (m).
struct Top2 {
  double a1, a2;
};

// The two largest of {a1, a2, b1, b2}.
inline Top2 merge(Top2 a, Top2 b) {
  if (a.a1 >= b.a1) return {a.a1, std::max(a.a2, b.a1)};
  return {b.a1, std::max(b.a2, a.a1)};
}

// Squared displacement from (x0, y0, z0), taken dt seconds ago, relative to
// the streaming flow u = g z + u0 (at the reference height): the one
// formula of the criterion.
inline double streaming_displacement2(double x, double y, double z, double x0, double y0,
                                      double z0, double g, double u0, double dt) {
  const double dx = x - x0 - (g * z0 + u0) * dt;
  const double dy = y - y0, dz = z - z0;
  return dx * dx + dy * dy + dz * dz;
}

// The top two displacements of all particles but those in `skip`
// (ascending indices) since the reference positions (x0, y0, z0), taken
// `dt` seconds ago.
Top2 largest_displacements(const Particles& p, const std::vector<double>& x0,
                           const std::vector<double>& y0, const std::vector<double>& z0,
                           const NeighborSettings& s, double dt,
                           const std::vector<std::uint32_t>& skip);
// The same over the particles `which` only.
Top2 displacements_of(const Particles& p, const std::vector<std::uint32_t>& which,
                      const std::vector<double>& x0, const std::vector<double>& y0,
                      const std::vector<double>& z0, const NeighborSettings& s, double dt);

// Could some pair of separation up to `cutoff` have closed by `margin` in
// `dt`, given the top two displacements m? Any pair's relative
// displacement is at most M = a1 + a2; the streaming velocity difference
// across a pair that can reach contact adds g dt (cutoff + M).
inline bool closes(Top2 m, const NeighborSettings& s, double dt, double cutoff, double margin) {
  const double M = m.a1 + m.a2;
  return M + std::abs(s.affine_shear_rate) * dt * (cutoff + M) >= margin;
}

}  // namespace granlift::neighbor

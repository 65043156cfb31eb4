#pragma once
// The grid of subdomains a run is cut into: n[a] slabs along each axis a,
// their product one per MPI rank. Periodic axes are cut evenly over the
// box; bounded axes (the shear cell's z, between its walls) at quantiles
// of the particles' coordinates, so that each slab holds about as many
// particles, its two end slabs reaching to infinity. Plain geometry, no
// MPI: the ranks all compute the same grid from the same particles.
#include <array>
#include <vector>

#include "core/box.hpp"
#include "core/particles.hpp"

namespace granlift::parallel {

struct SubdomainGrid {
  std::array<int, 3> n{1, 1, 1};
  // Interior cuts of each axis, ascending (n[a] - 1 of them): slab k of
  // axis a is [cuts[a][k-1], cuts[a][k]), the box's ends closing periodic
  // axes and infinity the bounded ones.
  std::array<std::vector<double>, 3> cuts;
  Box box;

  int ranks() const { return n[0] * n[1] * n[2]; }
  // Slab along `axis` holding coordinate c (wrapped into the box on periodic axes).
  int slab(int axis, double c) const;
  // The rank whose subdomain holds the point: slabs (i, j, k) -> i + n0 (j + n1 k).
  int owner(double x, double y, double z) const;
  // Whether the point lies within `reach` of rank r's subdomain along every
  // axis (periodic axes by the nearest image): a superset of the points
  // within that distance, what a ghost layer of thickness `reach` needs.
  bool near(int r, double x, double y, double z, double reach) const;

  // The grid for `n` slabs per axis over `box`, the bounded axes cut at the
  // quantiles of `all` (every particle of the run).
  static SubdomainGrid make(const std::array<int, 3>& n, const Box& box, const Particles& all);
};

// A rank grid for `ranks` ranks: all along z (the shear cell's tall axis)
// unless `requested` (x, y, z counts, 0 = free) says otherwise; throws
// std::invalid_argument naming the counts if they do not multiply to `ranks`.
std::array<int, 3> rank_grid(int ranks, const std::array<int, 3>& requested = {1, 1, 0});

}  // namespace granlift::parallel

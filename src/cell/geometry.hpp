#pragma once
// The shear cell's particles at t = 0 (paper, Methods): the intruder at the
// origin, the bed on a lattice at the sheared packing fraction, and two
// rough walls of frozen random particles.
#include <cstddef>

#include "cell/scales.hpp"
#include "core/box.hpp"
#include "core/particles.hpp"
#include "io/case.hpp"

namespace granlift::cell {

struct CellCounts {
  std::size_t bed = 0, wall = 0, total = 0;
};

struct CellGeometry {
  std::size_t intruder = 0;  // index of the intruder
  CellCounts counts;
  double half_gap = 0;   // initial h = z_t = -z_b of the walls' inner planes, m
  double area = 0;       // l_x l_y, m2
  double wall_mass = 0;  // of one wall's random layers (its inertia under pressure control), kg
};

// Adds the intruder, the bed and the walls of case `c` to `p` (empty), in
// the periodic box `box`. Deterministic for the case's seed.
CellGeometry build_bed_and_walls(const io::CaseSpec& c, const CellScales& scales, const Box& box,
                                 Particles& p);

}  // namespace granlift::cell

#pragma once
// Binning for the neighbour search: a uniform cell grid over the box
// (periodic axes) or the particles' extent (bounded axes), and the
// particles listed cell by cell.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/box.hpp"
#include "core/particles.hpp"

namespace granlift::neighbor {

// Cells at least `min_cell` wide (setup); a position outside the grid
// belongs to the nearest edge cell.
struct CellGrid {
  int n[3] = {1, 1, 1};
  double lo[3] = {0, 0, 0};
  double width[3] = {1, 1, 1};
  bool periodic[3] = {false, false, false};

  void setup(const Particles& p, const Box& box, double min_cell);
  std::size_t count() const { return static_cast<std::size_t>(n[0]) * n[1] * n[2]; }
  int coord(double v, int a) const {
    const int c = static_cast<int>(std::floor((v - lo[a]) / width[a]));
    return std::clamp(c, 0, n[a] - 1);
  }
  std::size_t index(int cx, int cy, int cz) const {
    return (static_cast<std::size_t>(cz) * n[1] + cy) * n[0] + cx;
  }
  std::size_t cell_of(double x, double y, double z) const {
    return index(coord(x, 0), coord(y, 1), coord(z, 2));
  }
  // Cells within `reach` cells of (cx, cy, cz), each once (periodic images
  // of small grids would otherwise repeat cells), in ascending order.
  void stencil(int cx, int cy, int cz, int reach, std::vector<std::size_t>& out) const;
};

// The particles by cell: cell c holds order[cell_start[c] .. cell_start[c+1]),
// in ascending index.
struct CellBins {
  std::vector<std::uint32_t> cell_start, order;
  void fill(const Particles& p, const CellGrid& grid);
  // True if order[k] == k for all k: the particles are in cell order.
  bool in_index_order() const;
};

}  // namespace granlift::neighbor

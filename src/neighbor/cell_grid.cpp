#include "neighbor/cell_grid.hpp"

#include <limits>

namespace granlift::neighbor {

void CellGrid::setup(const Particles& p, const Box& box, double min_cell) {
  for (int a = 0; a < 3; ++a) {
    periodic[a] = box.periodic[a];
    double lo_a, span;
    if (periodic[a]) {
      lo_a = box.lo[a];
      span = box.length(a);
    } else {
      const auto& c = a == 0 ? p.x : a == 1 ? p.y : p.z;
      double mn = std::numeric_limits<double>::max(), mx = -mn;
      for (double v : c) { mn = std::min(mn, v); mx = std::max(mx, v); }
      if (c.empty()) { mn = 0.0; mx = 1.0; }
      span = (mx - mn) * (1.0 + 1e-9) + 1e-12;
      lo_a = mn - 1e-12;
    }
    n[a] = std::max(1, static_cast<int>(std::floor(span / min_cell)));
    // Keep the grid modest for very dilute bounded systems.
    n[a] = std::min(n[a], 1 << 10);
    lo[a] = lo_a;
    width[a] = span / n[a];
  }
}

void CellGrid::stencil(int cx, int cy, int cz, int reach, std::vector<std::size_t>& out) const {
  out.clear();
  const int c[3] = {cx, cy, cz};
  bool interior = true;  // no wrap, no clipping, no repeats: plain offsets
  for (int a = 0; a < 3; ++a) interior = interior && c[a] >= reach && c[a] + reach < n[a];
  if (interior) {
    // The list build asks for this stencil once per cell: the general path
    // below (wrap, sort, unique) is too slow to take every time.
    for (int dz = -reach; dz <= reach; ++dz)
      for (int dy = -reach; dy <= reach; ++dy)
        for (int dx = -reach; dx <= reach; ++dx) out.push_back(index(cx + dx, cy + dy, cz + dz));
    return;
  }
  int r[3] = {reach, reach, reach};
  for (int a = 0; a < 3; ++a)
    if (periodic[a] && 2 * r[a] + 1 > n[a]) r[a] = (n[a] - 1) / 2 + ((n[a] - 1) % 2);
  for (int dz = -r[2]; dz <= r[2]; ++dz)
    for (int dy = -r[1]; dy <= r[1]; ++dy)
      for (int dx = -r[0]; dx <= r[0]; ++dx) {
        int q[3] = {c[0] + dx, c[1] + dy, c[2] + dz};
        bool ok = true;
        for (int a = 0; a < 3; ++a) {
          if (periodic[a]) q[a] = ((q[a] % n[a]) + n[a]) % n[a];
          else if (q[a] < 0 || q[a] >= n[a]) ok = false;
        }
        if (ok) out.push_back(index(q[0], q[1], q[2]));
      }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

void CellBins::fill(const Particles& p, const CellGrid& grid) {
  const std::size_t n = p.size();
  std::vector<std::uint32_t> cell_of(n);
  for (std::size_t i = 0; i < n; ++i)
    cell_of[i] = static_cast<std::uint32_t>(grid.cell_of(p.x[i], p.y[i], p.z[i]));
  const std::size_t ncell = grid.count();
  cell_start.assign(ncell + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++cell_start[cell_of[i] + 1];
  for (std::size_t c = 0; c < ncell; ++c) cell_start[c + 1] += cell_start[c];
  order.resize(n);
  std::vector<std::uint32_t> fillp(cell_start.begin(), cell_start.end() - 1);
  for (std::size_t i = 0; i < n; ++i) order[fillp[cell_of[i]]++] = static_cast<std::uint32_t>(i);
}

bool CellBins::in_index_order() const {
  for (std::size_t k = 0; k < order.size(); ++k)
    if (order[k] != k) return false;
  return true;
}

}  // namespace granlift::neighbor

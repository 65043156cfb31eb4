// The cell grid's stencils and the binning, alone: every cell within reach
// once, in ascending order, with periodic images of small grids folded.
#include <gtest/gtest.h>

#include <set>

#include "neighbor/cell_grid.hpp"

using namespace granlift;
using neighbor::CellGrid;

namespace {

// Brute force: the cells (wrapped on periodic axes, clipped elsewhere)
// within `reach` of c.
std::set<std::size_t> cells_within(const CellGrid& g, const int c[3], int reach) {
  std::set<std::size_t> s;
  for (int dz = -reach; dz <= reach; ++dz)
    for (int dy = -reach; dy <= reach; ++dy)
      for (int dx = -reach; dx <= reach; ++dx) {
        int q[3] = {c[0] + dx, c[1] + dy, c[2] + dz};
        bool ok = true;
        for (int a = 0; a < 3; ++a) {
          if (g.periodic[a]) q[a] = ((q[a] % g.n[a]) + g.n[a]) % g.n[a];
          else ok = ok && q[a] >= 0 && q[a] < g.n[a];
        }
        if (ok) s.insert(g.index(q[0], q[1], q[2]));
      }
  return s;
}

CellGrid grid(int nx, int ny, int nz) {
  CellGrid g;
  g.n[0] = nx; g.n[1] = ny; g.n[2] = nz;
  g.periodic[0] = g.periodic[1] = true;
  return g;
}

}  // namespace

TEST(CellGrid, StencilListsEachCellWithinReachOnceInOrder) {
  // Interior cells (the plain path), edge cells of periodic and bounded
  // axes, and grids of two and three cells across, whose images repeat.
  for (const CellGrid& g : {grid(6, 7, 8), grid(2, 3, 4), grid(1, 2, 5)})
    for (int reach : {1, 2})
      for (int cz = 0; cz < g.n[2]; ++cz)
        for (int cy = 0; cy < g.n[1]; ++cy)
          for (int cx = 0; cx < g.n[0]; ++cx) {
            SCOPED_TRACE(testing::Message() << g.n[0] << "x" << g.n[1] << "x" << g.n[2] << " cell ("
                                            << cx << "," << cy << "," << cz << ") reach " << reach);
            const int c[3] = {cx, cy, cz};
            std::vector<std::size_t> out;
            g.stencil(cx, cy, cz, reach, out);
            const auto expected = cells_within(g, c, reach);
            EXPECT_EQ(std::vector<std::size_t>(expected.begin(), expected.end()), out);
          }
}

TEST(CellGrid, BinsHoldEachParticleOnceByCell) {
  Box box;
  box.hi = {0.03, 0.02, 0.05};
  Particles p;
  for (int k = 0; k < 200; ++k)
    p.add(Kind::Bed, 0, 0.001, 2500.0,
          {0.03 * ((k * 37) % 101) / 101.0, 0.02 * ((k * 53) % 97) / 97.0, 0.05 * k / 200.0});
  CellGrid g;
  g.setup(p, box, 0.005);
  EXPECT_EQ(g.n[0], 6);
  EXPECT_EQ(g.n[1], 4);
  neighbor::CellBins bins;
  bins.fill(p, g);
  ASSERT_EQ(bins.cell_start.size(), g.count() + 1);
  ASSERT_EQ(bins.cell_start.back(), p.size());
  std::set<std::uint32_t> seen;
  for (std::size_t c = 0; c < g.count(); ++c)
    for (std::uint32_t k = bins.cell_start[c]; k < bins.cell_start[c + 1]; ++k) {
      const std::uint32_t i = bins.order[k];
      EXPECT_EQ(g.cell_of(p.x[i], p.y[i], p.z[i]), c);
      if (k > bins.cell_start[c]) {
        EXPECT_LT(bins.order[k - 1], i) << "ascending within a cell";
      }
      EXPECT_TRUE(seen.insert(i).second);
    }
  EXPECT_EQ(seen.size(), p.size());
  EXPECT_FALSE(bins.in_index_order());  // the particles are not sorted by cell yet
  p.permute(bins.order);
  bins.fill(p, g);
  EXPECT_TRUE(bins.in_index_order());
}

// The shear cell's wall-leak diagnostic: bed particles in the rough walls'
// pockets and beyond both wall layers are counted (summary.json
// particles.bed_in_walls / bed_beyond_walls).
#include <gtest/gtest.h>

#include <cmath>

#include "cell/shear_cell.hpp"
#include "io/case.hpp"
#include "../common/tiny_case.hpp"

using namespace granlift;

namespace {
// A fresh cell of the tiny case: its geometry is all these tests read.
io::CaseSpec small_case() { return io::parse_case(test_support::tiny_case_toml(), "test"); }
}  // namespace

TEST(WallLeaks, NoneInAFreshCellThenCountedByWhereTheyAre) {
  const io::CaseSpec c = small_case();
  cell::ShearCell cell(c);
  auto w = cell.wall_leaks();
  EXPECT_EQ(w.in_walls, 0u);
  EXPECT_EQ(w.beyond, 0u);
  auto& p = cell.sim().particles;
  const double h = cell.sample().z_top, d = c.bed.diameter;
  std::size_t moved = 0;
  for (std::size_t i = 0; i < p.size() && moved < 3; ++i) {
    if (p.kind[i] != static_cast<std::uint8_t>(Kind::Bed)) continue;
    p.z[i] = moved == 0 ? h + 0.5 * d : moved == 1 ? -(h + 3.0 * d) : h + 2.5 * d;
    ++moved;
  }
  w = cell.wall_leaks();
  EXPECT_EQ(w.in_walls, 1u);
  EXPECT_EQ(w.beyond, 2u);
}

TEST(WallLeaks, OuterWallLayerHasNoHoleASmallBedParticleFitsThrough) {
  // A bed sphere crosses the outer layer's plane only through a hole where a
  // disk of its radius fits between the wall discs (2D distance >= r + r_w
  // to all): none may exist for the smallest bed radius, 0.45 d.
  const io::CaseSpec c = small_case();
  cell::ShearCell cell(c);
  const auto& p = cell.sim().particles;
  const auto& box = cell.sim().box;
  const double d = c.bed.diameter, h = cell.sample().z_top, r = 0.45 * d;
  for (int side : {+1, -1}) {
    std::vector<std::size_t> outer;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.kind[i] == static_cast<std::uint8_t>(Kind::Wall) && side * p.z[i] > h + 0.45 * d)
        outer.push_back(i);
    ASSERT_GT(outer.size(), 10u);
    const double Lx = box.length(0), Ly = box.length(1), step = 0.02 * d;
    int holes = 0;
    for (double x = box.lo[0]; x < box.hi[0]; x += step)
      for (double y = box.lo[1]; y < box.hi[1]; y += step) {
        bool free = true;
        for (std::size_t q = 0; q < outer.size() && free; ++q) {
          const std::size_t i = outer[q];
          const double dx = box.minimum_image(x - p.x[i], 0), dy = box.minimum_image(y - p.y[i], 1);
          free = dx * dx + dy * dy >= (r + p.radius[i]) * (r + p.radius[i]);
        }
        holes += free;
      }
    EXPECT_EQ(holes, 0) << "side " << side << ", box " << Lx << " x " << Ly;
  }
}

// The shear cell's wall-leak diagnostic: bed particles in the rough walls'
// pockets and beyond both wall layers are counted (summary.json
// particles.bed_in_walls / bed_beyond_walls).
#include <gtest/gtest.h>

#include <cmath>

#include "cell/shear_cell.hpp"
#include "io/case.hpp"

using namespace granlift;

namespace {
const char* kSmallCase = R"(
[intruder]
size_ratio = 1
[domain]
length = 4
width = 4
height = 16
[controller]
exclusion_radius = 1
[run]
threads = 1
)";
}  // namespace

TEST(WallLeaks, NoneInAFreshCellThenCountedByWhereTheyAre) {
  const io::CaseSpec c = io::parse_case(kSmallCase, "test");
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

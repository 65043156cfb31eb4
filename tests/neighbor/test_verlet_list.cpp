// The Verlet list against a brute-force search: exactly the pairs closer than
// r_i + r_j + skin (minimum image), each once, neither an intruder, not both
// prescribed; with and without the spatial sort, on grids with interior
// cells (the build's fast stencil and half stencil) and on a grid so small
// that periodic images of a cell repeat.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <map>
#include <random>
#include <set>
#include <utility>

#include "neighbor/verlet_list.hpp"

using namespace granlift;

namespace {

struct Setup {
  double lx, ly, lz;
  int n;
  double intruder_radius = 0.0075;
};

Particles random_particles(const Setup& s, Box& box, std::uint32_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  box.lo = {0.0, 0.0, 0.0};
  box.hi = {s.lx, s.ly, s.lz};
  box.periodic = {true, true, false};
  Particles p;
  for (int k = 0; k < s.n; ++k) {
    const double r = 0.0025 * (0.9 + 0.2 * u(rng));
    const Vec3 pos{s.lx * u(rng), s.ly * u(rng), s.lz * u(rng)};
    // Every 7th is frozen (a wall particle), one is an intruder.
    const Kind kind = k == 0 ? Kind::Intruder : (k % 7 == 0 ? Kind::Wall : Kind::Bed);
    const std::uint8_t dof = kind == Kind::Bed ? kDofAll : kDofNone;
    p.add(kind, 0, kind == Kind::Intruder ? s.intruder_radius : r, 2500.0, pos, {}, {}, dof);
  }
  return p;
}

using PairSet = std::set<std::pair<std::uint32_t, std::uint32_t>>;  // by tag, (low, high)

PairSet brute_force(const Particles& p, const Box& box, double skin, bool tracked) {
  PairSet s;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const bool ti = p.kind[i] == static_cast<std::uint8_t>(Kind::Intruder);
      const bool tj = p.kind[j] == static_cast<std::uint8_t>(Kind::Intruder);
      if ((ti || tj) != tracked) continue;
      if (p.inv_mass_contact[i] == 0.0 && p.inv_mass_contact[j] == 0.0) continue;
      const double dx = box.minimum_image(p.x[i] - p.x[j], 0);
      const double dy = box.minimum_image(p.y[i] - p.y[j], 1);
      const double dz = box.minimum_image(p.z[i] - p.z[j], 2);
      const double cut = p.radius[i] + p.radius[j] + skin;
      if (dx * dx + dy * dy + dz * dz < cut * cut)
        s.insert(std::minmax(p.tag[i], p.tag[j]));
    }
  return s;
}

void expect_exact(const Setup& s, double skin, bool sort) {
  SCOPED_TRACE(testing::Message() << "box " << s.lx << " x " << s.ly << " x " << s.lz << ", skin "
                                  << skin << ", spatial sort " << sort);
  Box box;
  Particles p = random_particles(s, box, 11);
  neighbor::VerletList list({.skin = skin, .spatial_sort = sort});
  list.build(p, box, 0.0);
  PairSet bulk;
  for (std::size_t i = 0; i + 1 < list.first.size(); ++i)
    for (std::uint32_t k = list.first[i]; k < list.first[i + 1]; ++k) {
      const std::uint32_t j = list.partner[k];
      ASSERT_GT(j, i) << "half list: partners come later";
      ASSERT_EQ(list.owner[k], i);
      EXPECT_TRUE(bulk.insert(std::minmax(p.tag[i], p.tag[j])).second) << "pair listed twice";
    }
  const PairSet expected = brute_force(p, box, skin, false);
  EXPECT_GT(expected.size(), 100u);
  EXPECT_EQ(bulk, expected);
  PairSet tracked;
  for (std::size_t k = 0; k < list.tracked_i.size(); ++k)
    tracked.insert(std::minmax(p.tag[list.tracked_i[k]], p.tag[list.tracked_j[k]]));
  EXPECT_EQ(tracked, brute_force(p, box, skin, true));
}

}  // namespace

TEST(VerletList, EqualsBruteForceWithInteriorCells) {
  // About 7 x 6 x 12 cells: most cells interior (fast, half stencil).
  for (bool sort : {true, false})
    for (double skin : {2.5e-4, 1e-3}) expect_exact({0.042, 0.036, 0.07, 2500}, skin, sort);
}

TEST(VerletList, EqualsBruteForceOnGridsWithRepeatedImages) {
  // Two cells across x and y: the -1 and +1 neighbours are the same cell.
  for (bool sort : {true, false}) expect_exact({0.0125, 0.0125, 0.05, 300, 0.003}, 2.5e-4, sort);
}

namespace {

// Contact history of every listed pair, by tag: (tag of the owner, tag of
// the partner) -> xi seen from the owner.
using HistoryMap = std::map<std::pair<std::uint32_t, std::uint32_t>, std::array<double, 3>>;
HistoryMap history_by_tag(const Particles& p, const neighbor::VerletList& l) {
  HistoryMap h;
  for (std::size_t i = 0; i + 1 < l.first.size(); ++i)
    for (std::uint32_t k = l.first[i]; k < l.first[i + 1]; ++k)
      h[{p.tag[i], p.tag[l.partner[k]]}] = {l.history[3 * k], l.history[3 * k + 1], l.history[3 * k + 2]};
  for (std::size_t k = 0; k < l.tracked_i.size(); ++k)
    h[{p.tag[l.tracked_i[k]], p.tag[l.tracked_j[k]]}] = {
        l.tracked_history[3 * k], l.tracked_history[3 * k + 1], l.tracked_history[3 * k + 2]};
  return h;
}

// Moves the particles, rebuilds (the sort permutes them), and checks that
// each pair listed before and after kept its history exactly, negated where
// its owner changed; new pairs start from zero. `shuffle` permutes the
// particles behind the list's back first: the history then goes by tag.
void expect_history_carried(bool shuffle) {
  SCOPED_TRACE(shuffle ? "carried by tag" : "carried by index");
  Box box;
  Setup s{0.042, 0.036, 0.07, 2500};
  Particles p = random_particles(s, box, 5);
  // A second intruder, beside the first: an intruder-intruder pair.
  p.add(Kind::Intruder, 0, s.intruder_radius, 2500.0,
        {p.x[0] + 2.0 * s.intruder_radius + 1e-4, p.y[0], p.z[0]}, {}, {}, kDofAll);
  neighbor::VerletList list({.skin = 1e-3, .spatial_sort = true});
  list.build(p, box, 0.0);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double& v : list.history) v = u(rng);
  for (double& v : list.tracked_history) v = u(rng);
  const HistoryMap before = history_by_tag(p, list);
  bool intruder_pair = false;
  for (std::size_t k = 0; k < list.tracked_i.size(); ++k)
    intruder_pair |= p.kind[list.tracked_j[k]] == static_cast<std::uint8_t>(Kind::Intruder);
  EXPECT_TRUE(intruder_pair);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.x[i] += 4e-4 * u(rng);
    p.y[i] += 4e-4 * u(rng);
    p.z[i] += 4e-4 * u(rng);
  }
  if (shuffle) {
    std::vector<std::uint32_t> order(p.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = static_cast<std::uint32_t>(order.size() - 1 - k);
    p.permute(order);
  }
  EXPECT_TRUE(list.build(p, box, 1.0)) << "the moved particles are re-sorted";
  std::size_t kept = 0, flipped = 0, fresh = 0;
  for (const auto& [key, xi] : history_by_tag(p, list)) {
    const auto same = before.find(key);
    const auto swapped = before.find({key.second, key.first});
    if (same != before.end()) {
      EXPECT_EQ(xi, same->second);
      ++kept;
    } else if (swapped != before.end()) {
      for (int c = 0; c < 3; ++c) EXPECT_EQ(xi[c], -swapped->second[c]);
      ++flipped;
    } else {
      EXPECT_EQ(xi, (std::array<double, 3>{0.0, 0.0, 0.0}));
      ++fresh;
    }
  }
  EXPECT_GT(kept, 1000u);
  EXPECT_GT(flipped, 10u);
  EXPECT_GT(fresh, 10u);
}

}  // namespace

TEST(VerletList, HistorySurvivesRebuildsAndReordering) {
  expect_history_carried(false);
  expect_history_carried(true);
}

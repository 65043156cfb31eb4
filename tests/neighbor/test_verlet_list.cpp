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

// The list's bulk pairs by tag, checked to be a half list in CSR order.
void listed_pairs(const Particles& p, const neighbor::VerletList& list, PairSet& out) {
  out.clear();
  for (std::size_t i = 0; i + 1 < list.first.size(); ++i)
    for (std::uint32_t k = list.first[i]; k < list.first[i + 1]; ++k) {
      const std::uint32_t j = list.partner[k];
      ASSERT_GT(j, i) << "half list: partners come later";
      ASSERT_EQ(list.owner[k], i);
      EXPECT_TRUE(out.insert(std::minmax(p.tag[i], p.tag[j])).second) << "pair listed twice";
    }
}

PairSet tracked_pairs(const Particles& p, const neighbor::VerletList& list) {
  PairSet s;
  for (std::size_t k = 0; k < list.tracked_i.size(); ++k)
    s.insert(std::minmax(p.tag[list.tracked_i[k]], p.tag[list.tracked_j[k]]));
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
  ASSERT_NO_FATAL_FAILURE(listed_pairs(p, list, bulk));
  const PairSet expected = brute_force(p, box, skin, false);
  EXPECT_GT(expected.size(), 100u);
  EXPECT_EQ(bulk, expected);
  EXPECT_EQ(tracked_pairs(p, list), brute_force(p, box, skin, true));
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

// Two-level list: the cell search lists candidates within `skin`, the force
// sweep's list is the pairs within `contact_skin`, selected again from the
// candidates as particles move.
TEST(VerletList, TwoLevelListsEqualBruteForce) {
  Box box;
  const ::Setup s{0.042, 0.036, 0.07, 2500};
  Particles p = random_particles(s, box, 11);
  neighbor::VerletList list({.skin = 1e-3, .contact_skin = 2.5e-4});
  ASSERT_TRUE(list.two_level());
  list.build(p, box, 0.0);
  PairSet contact;
  ASSERT_NO_FATAL_FAILURE(listed_pairs(p, list, contact));
  EXPECT_EQ(contact, brute_force(p, box, 2.5e-4, false));
  EXPECT_EQ(list.candidate_pair_count(), brute_force(p, box, 1e-3, false).size());
  EXPECT_LT(list.pair_count(), list.candidate_pair_count());
  // The intruder's pairs come from the cell search, with the full skin.
  EXPECT_EQ(tracked_pairs(p, list), brute_force(p, box, 1e-3, true));
}

TEST(VerletList, TwoLevelListStaysCompleteAndKeepsHistoryAsParticlesMove) {
  // Particles stream with a shear flow u = g z plus random motion; each
  // step the list is refreshed when it says so, as Simulation::step does.
  // Every touching pair must be listed at every step, the contact list must
  // be selected more often than the cells are searched, and a pair kept by
  // a selection keeps its history exactly (a new one starts from zero).
  Box box;
  const ::Setup s{0.042, 0.036, 0.07, 2500};
  Particles p = random_particles(s, box, 7);
  const double g = 20.0;  // 1/s
  neighbor::VerletList list({.skin = 1e-3, .affine_shear_rate = g, .contact_skin = 2e-4});
  list.build(p, box, 0.0);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> vx(p.size()), vy(p.size()), vz(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    vx[i] = 0.05 * u(rng); vy[i] = 0.05 * u(rng); vz[i] = 0.05 * u(rng);  // m/s
  }
  const double dt = 4e-5;
  std::size_t kept = 0, fresh = 0;
  for (int step = 1; step <= 200; ++step) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.x[i] += (vx[i] + g * p.z[i]) * dt;
      p.y[i] += vy[i] * dt;
      p.z[i] += vz[i] * dt;
    }
    const double t = step * dt;
    if (list.needs_rebuild(p, t)) {
      // Mark every listed pair's history, refresh, and check the carry.
      std::uniform_real_distribution<double> h(0.5, 1.5);
      for (double& v : list.history) v = h(rng);
      const HistoryMap before = history_by_tag(p, list);
      const std::size_t builds = list.builds();
      list.refresh(p, box, t);
      if (list.builds() == builds)
        for (const auto& [key, xi] : history_by_tag(p, list)) {
          const auto was = before.find(key);
          if (was != before.end()) {
            EXPECT_EQ(xi, was->second);
            ++kept;
          } else {
            EXPECT_EQ(xi, (std::array<double, 3>{0.0, 0.0, 0.0}));
            ++fresh;
          }
        }
    }
    if (step % 4) continue;  // the brute-force check is the test's cost
    PairSet listed;
    ASSERT_NO_FATAL_FAILURE(listed_pairs(p, list, listed));
    for (const auto& pair : brute_force(p, box, 0.0, false))
      ASSERT_TRUE(listed.count(pair)) << "touching pair not listed at step " << step;
  }
  EXPECT_GE(list.builds(), 3u) << "the test must cross cell searches";
  EXPECT_GE(list.selections(), 2 * list.builds()) << "and selections between them";
  EXPECT_GT(kept, 1000u);
  EXPECT_GT(fresh, 10u);
}

TEST(VerletList, TwoLevelListCatchesAHeadOnApproach) {
  // The displacement bound is tight for two spheres flying at each other:
  // starting just further apart than the skin (not even candidates), they must
  // be in the contact list from the step they touch on. This fails if the
  // cell search waits too long (a margin above skin - contact_skin) or the
  // selection does.
  // Start gaps in steps of 7 um: some selection then finds the pair just
  // outside contact_skin, or a cell search just outside the skin.
  for (int offset = 0; offset < 40; ++offset) {
    for (double v : {0.02, 2.0}) {  // m/s each
      SCOPED_TRACE(testing::Message() << "speed " << v << ", offset " << offset);
      Box box;
      box.lo = {0.0, 0.0, 0.0};
      box.hi = {0.05, 0.05, 0.05};
      box.periodic = {true, true, false};
      Particles p;
      const double r = 0.0025, skin = 1e-3;
      const double half_gap = 0.5 * skin + 1e-6 + 3.5e-6 * offset;
      p.add(Kind::Bed, 0, r, 2500.0, {0.025 - r - half_gap, 0.025, 0.025});
      p.add(Kind::Bed, 0, r, 2500.0, {0.025 + r + half_gap, 0.025, 0.025});
      p.add(Kind::Bed, 0, r, 2500.0, {0.005, 0.005, 0.005});
      neighbor::VerletList list({.skin = skin, .contact_skin = 1e-4});
      list.build(p, box, 0.0);
      ASSERT_EQ(list.candidate_pair_count(), 0u);
      const double dt = 2e-6 / v;  // 2 um per step each
      bool touched = false;
      for (int step = 1; step <= 1000 && !touched; ++step) {
        // By tag: a build may re-sort the particles.
        const std::size_t a = p.find_tag(0), b = p.find_tag(1);
        p.x[a] += v * dt;
        p.x[b] -= v * dt;
        if (list.needs_rebuild(p, step * dt)) list.refresh(p, box, step * dt);
        touched = std::abs(p.x[p.find_tag(1)] - p.x[p.find_tag(0)]) < 2.0 * r;
        if (touched) {
          ASSERT_EQ(list.pair_count(), 1u) << "touching at step " << step << " but not listed";
          EXPECT_EQ(p.tag[list.owner[0]] + p.tag[list.partner[0]], 1u);
        }
      }
      EXPECT_TRUE(touched);
      EXPECT_GE(list.builds(), 2u);
      EXPECT_GE(list.selections(), list.builds() + 5);
    }
  }
}

TEST(VerletList, IntruderSlipDoesNotSetTheSelectionRateButItsPairsStayListed) {
  // A bed at rest in the streaming frame (u = g z + u0) and an intruder at
  // rest in the lab, slipping through it at |u0|: the contact list of bulk
  // pairs does not need selecting for the intruder's sake, but its own
  // pairs (from the cell search) must hold every pair it touches at every
  // step, which takes cell searches as it moves about a skin.
  Box box;
  const ::Setup s{0.042, 0.036, 0.07, 2500};
  Particles p = random_particles(s, box, 5);
  const double g = 5.0, u0 = -0.5;  // 1/s, m/s
  const std::size_t t0 = p.find_tag(0);
  ASSERT_EQ(p.kind[t0], static_cast<std::uint8_t>(Kind::Intruder));
  p.z[t0] = 0.035;  // mid-height, away from the bounded faces
  neighbor::VerletList list(
      {.skin = 1e-3, .affine_shear_rate = g, .affine_offset_velocity = u0, .contact_skin = 2e-4});
  list.build(p, box, 0.0);
  const double dt = 1e-5;
  const int steps = 600;  // the intruder slips 3 mm, three skins
  for (int step = 1; step <= steps; ++step) {
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.kind[i] != static_cast<std::uint8_t>(Kind::Intruder)) p.x[i] += (g * p.z[i] + u0) * dt;
    const double t = step * dt;
    if (list.needs_rebuild(p, t)) list.refresh(p, box, t);
    const PairSet touching = brute_force(p, box, 0.0, true);
    const PairSet listed = tracked_pairs(p, list);
    for (const auto& pair : touching)
      ASSERT_TRUE(listed.count(pair)) << "intruder pair not listed at step " << step;
    if (step % 50) continue;
    PairSet bulk;
    ASSERT_NO_FATAL_FAILURE(listed_pairs(p, list, bulk));
    for (const auto& pair : brute_force(p, box, 0.0, false))
      ASSERT_TRUE(bulk.count(pair)) << "touching pair not listed at step " << step;
  }
  EXPECT_GE(list.builds(), 3u) << "the intruder's slip needs cell searches";
  // Moving 5 um per step against a contact skin of 200 um, the intruder
  // would force a selection every 40 steps if the contact list counted it;
  // with a still bed only the cell searches select it.
  EXPECT_LE(list.selections(), list.builds() + 2);
}

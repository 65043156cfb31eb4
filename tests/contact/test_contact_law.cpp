// The contact law alone: Hertz force-overlap, damping, material mixing and
// defaults, the Rayleigh time, the Coulomb limit and the i <-> j
// antisymmetry the half list relies on.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "contact/hertz_mindlin.hpp"
#include "contact/material.hpp"

using namespace granlift::contact;

namespace {
PairState at_rest(double overlap, double ri, double rj) {
  PairState s{};
  s.dx = ri + rj - overlap;  // i on +x of j
  s.ri = ri;
  s.rj = rj;
  s.inv_mass_sum = 1.0;
  return s;
}
}  // namespace

TEST(Material, MixingMatchesLiggghtsValues) {
  // LIGGGHTS global_properties.cpp: Y = 5e7 Pa, nu = 0.4 -> Y* = 2.976e7 Pa, G* = 5.580e6 Pa.
  Material m{5e7, 0.4, 0.8, 0.5};
  const auto c = mix(m, m, 0.8, 0.5);
  EXPECT_NEAR(c.youngs_eff, 2.976e7, 0.001e7);
  EXPECT_NEAR(c.shear_eff, 5.580e6, 0.001e6);
  const double l = std::log(0.8);
  EXPECT_DOUBLE_EQ(c.beta, l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi));
  EXPECT_LT(c.beta, 0.0);
}

TEST(Material, UnlikeMaterialsMix) {
  Material a{5e7, 0.4, 0.8, 0.5}, b{1e9, 0.25, 0.6, 0.3};
  MaterialTable t;
  const auto ia = t.add(a), ib = t.add(b);
  const auto& c = t.pair(ia, ib);
  EXPECT_DOUBLE_EQ(c.youngs_eff, 1.0 / ((1 - 0.16) / 5e7 + (1 - 0.0625) / 1e9));
  EXPECT_DOUBLE_EQ(c.shear_eff, 1.0 / (2 * 1.6 * 1.4 / 5e7 + 2 * 1.75 * 1.25 / 1e9));
  EXPECT_DOUBLE_EQ(c.friction, 0.4);  // mean of 0.5 and 0.3 by default
  t.set_pair(ia, ib, 0.7, 0.45);
  EXPECT_DOUBLE_EQ(t.pair(ib, ia).friction, 0.45);
  EXPECT_DOUBLE_EQ(t.pair(ia, ib).beta, damping_beta(0.7));
  EXPECT_DOUBLE_EQ(t.pair(ia, ia).friction, 0.5);
  EXPECT_DOUBLE_EQ(t.pair(ib, ib).friction, 0.3);
}

TEST(Material, DefaultsAreThePapersMaterial) {
  // He et al., Methods: E = 5e7 Pa, nu = 0.4, e = 0.8, mu_p = 0.5, rho = 2500 kg/m3.
  const Material m;
  EXPECT_EQ(m.youngs_modulus, 5e7);
  EXPECT_EQ(m.poisson_ratio, 0.4);
  EXPECT_EQ(m.restitution, 0.8);
  EXPECT_EQ(m.friction, 0.5);
  EXPECT_EQ(kDefaultDensity, 2500.0);
}

TEST(Material, RayleighTimeByHand) {
  // t_R = pi r sqrt(rho/G) / (0.1631 nu + 0.8766), G = E / (2 (1 + nu)).
  // The paper's material: G = 5e7 / 2.8 Pa, rho/G = 1.4e-4 s2/m2, and
  // 0.1631 * 0.4 + 0.8766 = 0.94184.
  const double per_radius = std::numbers::pi * std::sqrt(1.4e-4) / 0.94184;  // s/m
  // Mean particle, d = 5 mm: 98.7 us.
  EXPECT_NEAR(rayleigh_time(2.5e-3, 2500, 5e7, 0.4), 98.67e-6, 0.01e-6);
  EXPECT_NEAR(rayleigh_time(2.5e-3, 2500, 5e7, 0.4), 2.5e-3 * per_radius, 1e-18);
  // Smallest of d = 5 mm +- 10 %: r = 2.25 mm, 88.8 us (what `granlift info` prints).
  EXPECT_NEAR(rayleigh_time(2.25e-3, 2500, 5e7, 0.4), 88.80e-6, 0.01e-6);
  // Stiffer: E = 1e9 Pa gives sqrt(20) times less, 19.9 us.
  EXPECT_NEAR(rayleigh_time(2.25e-3, 2500, 1e9, 0.4), 88.80e-6 / std::sqrt(20.0), 0.01e-6);
  // nu enters through G and the wave speed: nu = 0 gives pi r sqrt(rho/(E/2)) / 0.8766.
  EXPECT_NEAR(rayleigh_time(2.25e-3, 2500, 5e7, 0.0),
              std::numbers::pi * 2.25e-3 * std::sqrt(2500 / 2.5e7) / 0.8766, 1e-18);
}

TEST(HertzMindlin, StaticForceFollowsHertzLaw) {
  Material m{5e7, 0.4, 0.8, 0.5};
  const auto c = mix(m, m, 0.8, 0.5);
  for (double delta : {1e-7, 1e-6, 1e-5, 5e-5}) {
    for (double rj : {0.0025, 0.0075}) {
      const double ri = 0.0025;
      double shear[3] = {0, 0, 0};
      PairForce f;
      ASSERT_TRUE(hertz_mindlin(at_rest(delta, ri, rj), c, 1e-5, shear, f));
      const double reff = ri * rj / (ri + rj);
      // The overlap itself carries the round-off of r_i + r_j - |dx|.
      EXPECT_NEAR(f.overlap, delta, 4e-16 * (ri + rj));
      const double expected =
          4.0 / 3.0 * c.youngs_eff * std::sqrt(reff) * std::pow(f.overlap, 1.5);
      EXPECT_NEAR(f.fx, expected, 1e-13 * expected) << delta;
      EXPECT_EQ(f.fy, 0.0);
    }
  }
}

TEST(HertzMindlin, NoContactClearsHistory) {
  Material m{5e7, 0.4, 0.8, 0.5};
  const auto c = mix(m, m, 0.8, 0.5);
  double shear[3] = {1e-6, 2e-6, 3e-6};
  PairForce f;
  EXPECT_FALSE(hertz_mindlin(at_rest(-1e-6, 0.0025, 0.0025), c, 1e-5, shear, f));
  EXPECT_EQ(shear[0], 0.0);
  EXPECT_EQ(shear[2], 0.0);
}

TEST(HertzMindlin, NormalDampingFromRestitution) {
  // F_n = k_n delta - gamma_n v_n, gamma_n = -2 sqrt(5/6) beta sqrt(S_n m*).
  Material m{5e7, 0.4, 0.8, 0.5};
  const auto c = mix(m, m, 0.8, 0.5);
  PairState s = at_rest(1e-5, 0.0025, 0.0025);
  s.vx = -0.1;  // approaching
  s.inv_mass_sum = 2.0 / 1e-4;
  double shear[3] = {0, 0, 0};
  PairForce f;
  hertz_mindlin(s, c, 1e-5, shear, f);
  const double reff = 0.00125, meff = 0.5e-4;
  const double Sn = 2 * c.youngs_eff * std::sqrt(reff * 1e-5);
  const double gamman = -2 * std::sqrt(5.0 / 6.0) * c.beta * std::sqrt(Sn * meff);
  const double kn = 4.0 / 3.0 * c.youngs_eff * std::sqrt(reff * 1e-5);
  EXPECT_NEAR(f.fn, kn * 1e-5 + gamman * 0.1, 1e-12);
}

TEST(HertzMindlin, CoulombLimitAndNoDampingWhenSliding) {
  Material m{5e7, 0.4, 0.8, 0.5};
  const auto c = mix(m, m, 0.8, 0.5);
  PairState s = at_rest(1e-5, 0.0025, 0.0025);
  s.vy = 0.5;  // fast tangential slip
  s.inv_mass_sum = 2.0 / 1e-4;
  double shear[3] = {0, 0, 0};
  PairForce f;
  bool slid = false;
  for (int k = 0; k < 200; ++k) {
    hertz_mindlin(s, c, 1e-5, shear, f);
    const double ft = std::hypot(f.fy, f.fz);
    EXPECT_LE(f.ft_spring, c.friction * std::abs(f.fn) * (1 + 1e-12));
    if (f.sliding) {
      slid = true;
      // No tangential damping while sliding: |F_t| = mu |F_n| exactly.
      EXPECT_NEAR(ft, c.friction * std::abs(f.fn), 1e-12);
      const double kt = 8 * c.shear_eff * std::sqrt(0.00125 * 1e-5);
      EXPECT_NEAR(kt * std::abs(shear[1]), c.friction * std::abs(f.fn), 1e-12);
    }
  }
  EXPECT_TRUE(slid);
}

TEST(HertzMindlin, AntisymmetricUnderExchange) {
  Material m{5e7, 0.4, 0.8, 0.5};
  const auto c = mix(m, m, 0.8, 0.5);
  PairState s{};
  s.dx = 0.0031; s.dy = -0.0017; s.dz = 0.0029;
  s.ri = 0.0026; s.rj = 0.0022;
  s.vx = 0.1; s.vy = -0.3; s.vz = 0.05;
  s.wix = 3; s.wiy = -7; s.wiz = 11; s.wjx = -2; s.wjy = 5; s.wjz = 1;
  s.inv_mass_sum = 1e4;
  PairState t = s;
  t.dx = -s.dx; t.dy = -s.dy; t.dz = -s.dz;
  t.ri = s.rj; t.rj = s.ri;
  t.vx = -s.vx; t.vy = -s.vy; t.vz = -s.vz;
  t.wix = s.wjx; t.wiy = s.wjy; t.wiz = s.wjz; t.wjx = s.wix; t.wjy = s.wiy; t.wjz = s.wiz;
  double h1[3] = {1e-6, -2e-6, 0.5e-6}, h2[3] = {-1e-6, 2e-6, -0.5e-6};
  for (int k = 0; k < 20; ++k) {
    PairForce a, b;
    ASSERT_TRUE(hertz_mindlin(s, c, 1e-5, h1, a));
    ASSERT_TRUE(hertz_mindlin(t, c, 1e-5, h2, b));
    EXPECT_EQ(a.fx, -b.fx);
    EXPECT_EQ(a.fy, -b.fy);
    EXPECT_EQ(a.fz, -b.fz);
    EXPECT_EQ(a.tix, b.tjx);
    EXPECT_EQ(a.tiy, b.tjy);
    EXPECT_EQ(a.tjz, b.tiz);
    EXPECT_EQ(h1[0], -h2[0]);
    EXPECT_EQ(h1[1], -h2[1]);
  }
}

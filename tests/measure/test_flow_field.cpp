// The xz flow field: sphere-bin volume sharing (packing fraction), mass-
// weighted velocity, the contact-virial pressure and stress tensor against
// hand-computed Hertz contacts, pathlines in a known shear field,
// serialisation (with the older state without the tensor).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <numbers>

#include "contact/hertz_mindlin.hpp"
#include "contact/material.hpp"
#include "contact/pair_forces.hpp"
#include "measure/flow_field.hpp"
#include "neighbor/verlet_list.hpp"

namespace gm = granlift::measure;
using granlift::Box;
using granlift::Kind;
using granlift::Particles;

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double d = 0.005;

struct World {
  Particles p;
  Box box;
  granlift::contact::MaterialTable mats;
  granlift::neighbor::VerletList list;
  World(double L, double W) {
    box.lo = {-0.5 * L, -0.5 * W, -0.5};
    box.hi = {0.5 * L, 0.5 * W, 0.5};
    box.periodic = {true, true, false};
    mats.add({5e7, 0.4, 0.8, 0.5});
  }
  std::size_t intruder() const {
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.kind[i] == static_cast<std::uint8_t>(Kind::Intruder)) return i;
    return 0;
  }
};

gm::FlowFieldSettings settings(double L, double H) {
  return {.bin = 0.5 * d, .slab_half_width = 0.5 * d, .length = L, .half_height = H};
}

double total_volume(const gm::FlowField& f) {
  double v = 0;
  for (const auto& b : f.bins()) v += b.packing_fraction;
  return v * f.bin_dx() * f.bin_dz() * d * static_cast<double>(f.samples());
}
}  // namespace

TEST(FlowField, SphereVolumeIsSharedExactlyInsideTheSlab) {
  World w(0.1, 0.1);
  w.p.add(Kind::Intruder, 0, 0.5 * d, 2500, {0, 0, 0});
  // A sphere wholly inside the slab (r = 0.3 d < d/2) straddling bin edges.
  const double r = 0.3 * d;
  w.p.add(Kind::Bed, 0, r, 2500, {0.013, 0.0, 0.0101});
  w.list.build(w.p, w.box, 0);
  gm::FlowField f(settings(0.1, 0.03));
  f.sample(w.p, w.box, w.list, w.mats, w.intruder());
  EXPECT_NEAR(total_volume(f), 4.0 / 3.0 * kPi * r * r * r, 1e-12 * r * r * r);
  // Shared among several bins, centre bin holding the most.
  int nonzero = 0;
  for (const auto& b : f.bins()) nonzero += b.packing_fraction > 0;
  EXPECT_GE(nonzero, 2);
}

TEST(FlowField, SphereCutBySlabEdgeKeepsItsInsidePart) {
  World w(0.1, 0.1);
  w.p.add(Kind::Intruder, 0, 0.5 * d, 2500, {0, 0, 0});
  const double r = 0.5 * d;  // centre on the slab edge y = d/2: half inside
  w.p.add(Kind::Bed, 0, r, 2500, {0.02, 0.5 * d, 0.0});
  w.list.build(w.p, w.box, 0);
  gm::FlowField f(settings(0.1, 0.03));
  f.sample(w.p, w.box, w.list, w.mats, w.intruder());
  EXPECT_NEAR(total_volume(f) / (4.0 / 3.0 * kPi * r * r * r), 0.5, 1e-12);
  // Centre 0.3 r inside the slab: all but a cap of height 0.7 r.
  World v(0.1, 0.1);
  v.p.add(Kind::Intruder, 0, 0.5 * d, 2500, {0, 0, 0});
  v.p.add(Kind::Bed, 0, r, 2500, {0.02, 0.5 * d - 0.3 * r, 0.0});
  v.list.build(v.p, v.box, 0);
  gm::FlowField g(settings(0.1, 0.03));
  g.sample(v.p, v.box, v.list, v.mats, v.intruder());
  const double hc = 0.7 * r, cap = kPi * hc * hc * (3 * r - hc) / 3, V = 4.0 / 3.0 * kPi * r * r * r;
  EXPECT_NEAR(total_volume(g) / V, 1 - cap / V, 0.04);
}

TEST(FlowField, MassWeightedVelocityRelativeToIntruder) {
  World w(0.1, 0.1);
  w.p.add(Kind::Intruder, 0, 0.5 * d, 2500, {0, 0, 0}, {0.0, 0, 0.01});
  w.p.add(Kind::Bed, 0, 0.2 * d, 2500, {0.02, 0, 0.02}, {0.3, 0, 0.05});
  w.p.add(Kind::Bed, 0, 0.2 * d, 5000, {0.02, 0, 0.02}, {0.6, 0, 0.05});  // same place, twice the mass
  w.list.build(w.p, w.box, 0);
  gm::FlowField f(settings(0.1, 0.03));
  f.sample(w.p, w.box, w.list, w.mats, w.intruder());
  for (const auto& b : f.bins())
    if (b.packing_fraction > 0) {
      EXPECT_NEAR(b.u, (0.3 + 2 * 0.6) / 3, 1e-12);
      EXPECT_NEAR(b.w, 0.05 - 0.01, 1e-12);
    }
}

TEST(FlowField, KineticPressureFromFluctuationsAboutTheBinMean) {
  World w(0.1, 0.1);
  w.p.add(Kind::Intruder, 0, 0.5 * d, 2500, {0, 0, 0}, {0.0, 0, 0.01});
  w.p.add(Kind::Bed, 0, 0.2 * d, 2500, {0.02, 0, 0.02}, {0.3, 0, 0.05});
  w.p.add(Kind::Bed, 0, 0.2 * d, 5000, {0.02, 0, 0.02}, {0.6, 0, 0.05});
  w.list.build(w.p, w.box, 0);
  gm::FlowField f(settings(0.1, 0.03));
  f.sample(w.p, w.box, w.list, w.mats, w.intruder());
  // Mean u = 0.5: sum m (u - <u>)^2 = m 0.2^2 + 2m 0.1^2 = 0.06 m; w has no spread.
  const double m = w.p.mass[1];
  const double Vb = f.bin_dx() * f.bin_dz() * d;
  double sum = 0;
  for (const auto& b : f.bins()) sum += 3.0 * b.pressure_kinetic * Vb;
  EXPECT_NEAR(sum, 0.06 * m, 1e-9 * m);
  // One sphere moving steadily has none; its speed changing between samples does.
  World v(0.1, 0.1);
  v.p.add(Kind::Intruder, 0, 0.5 * d, 2500, {0, 0, 0});
  v.p.add(Kind::Bed, 0, 0.2 * d, 2500, {0.02, 0, 0.02}, {0.3, 0.1, 0.05});
  v.list.build(v.p, v.box, 0);
  gm::FlowField g(settings(0.1, 0.03));
  g.sample(v.p, v.box, v.list, v.mats, v.intruder());
  for (const auto& b : g.bins()) EXPECT_NEAR(b.pressure_kinetic, 0.0, 1e-9);
  v.p.vx[1] = 0.5;
  g.sample(v.p, v.box, v.list, v.mats, v.intruder());
  sum = 0;
  for (const auto& b : g.bins()) sum += 3.0 * b.pressure_kinetic * Vb * 2;  // two samples
  EXPECT_NEAR(sum, v.p.mass[1] * (0.1 * 0.1 + 0.1 * 0.1), 1e-9 * v.p.mass[1]);
}

TEST(FlowField, VirialPressureAndStressOfOneHertzContact) {
  World w(0.1, 0.1);
  w.p.add(Kind::Intruder, 0, 0.5 * d, 2500, {0, 0, 0.04});
  const double r = 0.2 * d, delta = 0.01 * r, dist = 2 * r - delta;
  w.p.add(Kind::Bed, 0, r, 2500, {0.01, 0, 0});
  w.p.add(Kind::Bed, 0, r, 2500, {0.01 + dist, 0, 0});
  w.list.build(w.p, w.box, 0);
  gm::FlowField f(settings(0.1, 0.06));
  f.sample(w.p, w.box, w.list, w.mats, w.intruder());
  // At rest: F_n = (4/3) E* sqrt(R* delta) delta; sum_b P_b V_b = F_n dist / 3.
  const auto& c = w.mats.pair(0, 0);
  const double Fn = 4.0 / 3.0 * c.youngs_eff * std::sqrt(0.5 * r * delta) * delta;
  double PV = 0;
  for (const auto& b : f.bins()) PV += b.pressure * f.bin_dx() * f.bin_dz() * d;
  EXPECT_GT(Fn, 0);
  EXPECT_NEAR(PV, Fn * dist / 3.0, 1e-9 * Fn * dist);
  // The stress tensor of the contact along x: only s_xx, with sum_b s_xx V_b
  // = F_n dist (the lever arms c_i + c_j = dist), and in every bin the trace
  // / 3 is the pressure.
  const double Vb = f.bin_dx() * f.bin_dz() * d;
  std::array<double, 6> sV{};
  for (const auto& b : f.bins()) {
    for (int k = 0; k < 6; ++k) sV[k] += b.stress[k] * Vb;
    EXPECT_NEAR((b.stress[0] + b.stress[1] + b.stress[2]) / 3.0, b.pressure,
                1e-12 * std::abs(b.pressure) + 1e-9);
  }
  EXPECT_NEAR(sV[0], Fn * dist, 1e-9 * Fn * dist);
  for (int k = 1; k < 6; ++k) EXPECT_NEAR(sV[k], 0.0, 1e-12 * Fn * dist) << k;
}

// A contact along z carrying a tangential spring force along x: with f the
// force on the upper sphere (lever arm r = -c_i z^, the lower's +c_j z^ with
// -f), sum r (x) f has zx part -dist f_x, so the compressive-positive
// s_xz V = +(dist / 2) f_x, and s_zz V = dist f_z.
TEST(FlowField, ShearStressOfATangentialContact) {
  World w(0.1, 0.1);
  w.p.add(Kind::Intruder, 0, 0.5 * d, 2500, {0.04, 0, 0.04});
  const double r = 0.2 * d, delta = 0.01 * r, dist = 2 * r - delta;
  w.p.add(Kind::Bed, 0, r, 2500, {0.01, 0, 0.0});
  w.p.add(Kind::Bed, 0, r, 2500, {0.01, 0, dist});
  w.list.build(w.p, w.box, 0);
  ASSERT_EQ(w.list.partner.size(), 1u);
  // The stored tangential displacement of the pair: 0.2 % of r along x.
  w.list.history[0] = 0.002 * r;
  std::size_t i = 0;
  while (w.list.first[i + 1] == w.list.first[i]) ++i;
  const std::size_t j = w.list.partner[0];
  const auto st = granlift::contact::pair_state(w.p, w.box, i, j);
  double shear[3] = {w.list.history[0], 0, 0};
  granlift::contact::PairForce pf;
  ASSERT_TRUE(granlift::contact::hertz_mindlin(st, w.mats.pair(0, 0), 0.0, shear, pf));
  // Force on the upper sphere.
  const double sgn = w.p.z[i] > w.p.z[j] ? 1.0 : -1.0;
  const double fx = sgn * pf.fx, fz = sgn * pf.fz;
  ASSERT_GT(std::abs(fx), 1e-3 * std::abs(fz));
  gm::FlowField f(settings(0.1, 0.06));
  f.sample(w.p, w.box, w.list, w.mats, w.intruder());
  const double Vb = f.bin_dx() * f.bin_dz() * d;
  std::array<double, 6> sV{};
  for (const auto& b : f.bins())
    for (int k = 0; k < 6; ++k) sV[k] += b.stress[k] * Vb;
  EXPECT_NEAR(sV[5], 0.5 * dist * fx, 1e-9 * std::abs(dist * fx));
  EXPECT_NEAR(sV[2], dist * fz, 1e-9 * std::abs(dist * fz));
  EXPECT_NEAR(sV[0], 0.0, 1e-12 * std::abs(dist * fz));
}

TEST(FlowField, PathlinesFollowAKnownShearFlow) {
  // A lattice of bed particles moving with u = gamma z: pathlines are
  // straight, x(t) = -L/2 + gamma z t above z = 0 (rightwards), from +L/2
  // below; the line at z = 0 does not move and is skipped.
  const double L = 0.04, gamma = 5.0;
  World w(L, 0.04);
  w.p.add(Kind::Intruder, 0, 0.05 * d, 2500, {0, 0.01, 0});  // out of the way of the slab
  const double a = 0.5 * d;
  for (int i = 0; i < static_cast<int>(L / a); ++i)
    for (int j = -2; j <= 2; ++j)
      for (int k = -12; k < 12; ++k) {
        const double x = -0.5 * L + (i + 0.5) * a, y = 0.01 + j * a, z = (k + 0.5) * a;
        w.p.add(Kind::Bed, 0, 0.45 * a, 2500, {x, y, z}, {gamma * z, 0, 0});
      }
  w.list.build(w.p, w.box, 0);
  gm::FlowField f(settings(L, 0.03));
  f.sample(w.p, w.box, w.list, w.mats, w.intruder());
  const auto lines = f.pathlines(0.5 * d, 2 * d, 10.0, 0.05);
  ASSERT_FALSE(lines.empty());
  int checked = 0;
  double z0 = 0;
  for (const auto& q : lines) {
    if (q.t == 0) z0 = q.z;
    const double x0 = z0 > 0 ? -0.5 * L : 0.5 * L;
    EXPECT_NEAR(q.z, z0, 1e-9);
    EXPECT_NEAR(q.x, x0 + gamma * z0 * q.t, 2e-3 * std::abs(gamma * z0 * q.t) + 1e-9);
    ++checked;
  }
  EXPECT_GT(checked, 20);
  EXPECT_EQ(lines.back().line, 7);  // z = -2d..2d every d/2, z = 0 skipped: 8 lines
}

TEST(FlowField, SerializeRoundTripAndCsv) {
  World w(0.1, 0.1);
  w.p.add(Kind::Intruder, 0, 0.5 * d, 2500, {0, 0, 0});
  w.p.add(Kind::Bed, 0, 0.4 * d, 2500, {0.02, 0.001, 0.01}, {0.1, 0, 0});
  w.list.build(w.p, w.box, 0);
  gm::FlowField a(settings(0.1, 0.03)), b(settings(0.1, 0.03)), other(settings(0.1, 0.05));
  a.sample(w.p, w.box, w.list, w.mats, w.intruder());
  b.deserialize(a.serialize());
  EXPECT_EQ(a.serialize(), b.serialize());
  EXPECT_THROW(other.deserialize(a.serialize()), std::runtime_error);
  // The state written before the stress tensor (FLOWFLD2: no tensor sums at
  // the end) loads; the pressure stays, the stress is NaN for that run.
  std::string old = a.serialize();
  const std::size_t nbins = a.bins().size();
  old.resize(old.size() - sizeof(std::uint64_t) - 6 * nbins * sizeof(double));
  old.replace(0, 8, "FLOWFLD2");
  gm::FlowField c(settings(0.1, 0.03));
  c.deserialize(old);
  c.sample(w.p, w.box, w.list, w.mats, w.intruder());
  a.sample(w.p, w.box, w.list, w.mats, w.intruder());
  for (std::size_t k = 0; k < nbins; ++k) {
    EXPECT_EQ(c.bins()[k].pressure, a.bins()[k].pressure);
    EXPECT_TRUE(std::isnan(c.bins()[k].stress[2]));
    EXPECT_FALSE(std::isnan(a.bins()[k].stress[2]));
  }
  old.replace(0, 8, "FLOWFLD3");
  EXPECT_THROW(c.deserialize(old), std::runtime_error);
  const auto path = std::filesystem::temp_directory_path() / "granlift_field_test.csv";
  a.write_csv(path.string());
  std::ifstream in(path);
  std::string h, row;
  std::getline(in, h);
  std::getline(in, row);
  EXPECT_EQ(h, "x,z,u,w,packing_fraction,pressure,samples,pressure_kinetic,stress_xx,stress_yy,"
               "stress_zz,stress_xy,stress_yz,stress_xz");
  EXPECT_NE(row.rfind("#", 0), 0u) << row;  // no comment rows
  std::ifstream uj(std::filesystem::temp_directory_path() / "granlift_field_test.units.json");
  std::stringstream us;
  us << uj.rdbuf();
  EXPECT_NE(us.str().find("\"pressure_kinetic\": \"Pa\""), std::string::npos) << us.str();
  std::filesystem::remove(path);
}

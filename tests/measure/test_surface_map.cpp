// Intruder surface stress maps: equal-area bins, the fluid solver's angle
// convention, sign conventions, force balance (the area integral of the
// traction maps is the mean contact force), serialisation and the outputs.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

#include "measure/surface_map.hpp"

namespace gm = granlift::measure;
using granlift::contact::IntruderContact;

namespace {
constexpr double kPi = std::numbers::pi;

// A contact at outward direction o on the intruder with force f on it.
IntruderContact contact_at(double ox, double oy, double oz, double fx, double fy, double fz) {
  const double r = std::sqrt(ox * ox + oy * oy + oz * oz);
  IntruderContact c{};
  c.nx = -ox / r; c.ny = -oy / r; c.nz = -oz / r;  // partner -> intruder centre
  c.fx = fx; c.fy = fy; c.fz = fz;
  return c;
}
}  // namespace

TEST(SphereGrid, AboutGivesEvenBandsAndQuarterSectors) {
  for (int n : {8, 100, 400, 1000, 5000}) {
    const auto g = gm::SphereGrid::about(n);
    EXPECT_EQ(g.n_theta % 2, 0) << n;
    EXPECT_EQ(g.n_phi % 4, 0) << n;
    EXPECT_NEAR(g.bins(), n, 0.25 * n + 8) << n;
  }
}

TEST(SphereGrid, BinsReallyAreEqualArea) {
  // Uniform directions on the sphere land in each bin with probability
  // 1/bins if and only if the bins have equal area: counts within 5 sigma.
  const auto g = gm::SphereGrid::about(96);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> N(0, 1);
  const int samples = 960000;
  std::vector<int> count(g.bins(), 0);
  for (int s = 0; s < samples; ++s) ++count[g.bin_of(N(rng), N(rng), N(rng))];
  const double mean = static_cast<double>(samples) / g.bins();
  for (int b = 0; b < g.bins(); ++b) EXPECT_NEAR(count[b], mean, 5 * std::sqrt(mean)) << "bin " << b;
  // And the band areas from the edges: 2 pi (cos t_j - cos t_j+1) / n_phi.
  for (int j = 0; j < g.n_theta; ++j)
    EXPECT_NEAR(2 * kPi * (std::cos(g.theta_edge(j)) - std::cos(g.theta_edge(j + 1))) / g.n_phi,
                4 * kPi / g.bins(), 1e-12);
}

TEST(SphereGrid, FluidSolverAngleConvention) {
  // n = (sin th sin ph, cos th, sin th cos ph): +y is theta = 0, +z phi = 0,
  // +x phi = pi/2 (fluid/fluid.hpp SurfaceCell).
  gm::SurfaceMap m(400, 1.0);
  const auto bins = m.bins();
  for (int b = 0; b < m.grid().bins(); ++b) {
    const auto& s = bins[b];
    EXPECT_EQ(m.grid().bin_of(s.nx, s.ny, s.nz), b);
    EXPECT_NEAR(s.nx, std::sin(s.theta) * std::sin(s.phi), 1e-14);
    EXPECT_NEAR(s.ny, std::cos(s.theta), 1e-14);
    EXPECT_NEAR(s.nz, std::sin(s.theta) * std::cos(s.phi), 1e-14);
  }
  const auto& g = m.grid();
  const int top = g.bin_of(1e-3, 1e-3, 1), lead = g.bin_of(1, 1e-3, 1e-3);
  EXPECT_LT(bins[top].phi, kPi / 4);
  EXPECT_NEAR(bins[lead].phi, kPi / 2, 2 * kPi / g.n_phi);
  EXPECT_NEAR(bins[lead].theta, kPi / 2, kPi / g.n_theta);
}

TEST(SurfaceMap, CompressionIsPositivePressureAndSignsOfPz) {
  const double R = 0.0075;
  gm::SurfaceMap m(400, R);
  // A bed particle pressing on the top of the intruder pushes it down:
  // force -z at outward normal +z.
  m.add_step({contact_at(0.01, 0.02, 1, 0, 0, -2.0)});
  const auto bins = m.bins();
  const int b = m.grid().bin_of(0.01, 0.02, 1);
  EXPECT_GT(bins[b].pressure, 0);
  EXPECT_LT(bins[b].P_z, 0);  // downward normal traction on top
  EXPECT_NEAR(bins[b].sigma_z * bins[b].area, -2.0, 1e-12);
  EXPECT_NEAR(bins[b].pressure * bins[b].area, 2.0 / std::sqrt(1 + 1e-4 + 4e-4), 1e-12);
}

TEST(SurfaceMap, AreaIntegralOfTractionsIsMeanContactForce) {
  const double R = 0.0075;
  gm::SurfaceMap m(400, R);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> N(0, 1);
  std::uniform_int_distribution<int> ncont(0, 40);
  double sum[3] = {0, 0, 0};
  const int steps = 500;
  for (int s = 0; s < steps; ++s) {
    std::vector<IntruderContact> cs;
    for (int k = ncont(rng); k > 0; --k) {
      // Mostly compressive, with friction-like tangential parts.
      const double ox = N(rng), oy = N(rng), oz = N(rng) + 0.3;
      const double r = std::sqrt(ox * ox + oy * oy + oz * oz);
      const double fn = std::abs(N(rng));
      cs.push_back(contact_at(ox, oy, oz, -fn * ox / r + 0.3 * N(rng), -fn * oy / r + 0.3 * N(rng),
                              -fn * oz / r + 0.3 * N(rng)));
      sum[0] += cs.back().fx; sum[1] += cs.back().fy; sum[2] += cs.back().fz;
    }
    m.add_step(cs);
  }
  EXPECT_EQ(m.samples(), static_cast<std::uint64_t>(steps));
  double F[3] = {0, 0, 0}, Fz_parts = 0, tz = 0, pz = 0;
  for (const auto& b : m.bins()) {
    F[0] += (b.normal_x + b.shear_x) * b.area;
    F[1] += (b.normal_y + b.shear_y) * b.area;
    F[2] += b.sigma_z * b.area;
    Fz_parts += (b.P_z + b.tau_z) * b.area;
    tz += b.tau_z * b.area;
    pz += b.P_z * b.area;
  }
  const auto mf = m.mean_force();
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(mf[a], sum[a] / steps, 1e-12 * (1 + std::abs(sum[a])));
    EXPECT_NEAR(F[a], sum[a] / steps, 1e-11 * (1 + std::abs(sum[a] / steps))) << "axis " << a;
  }
  EXPECT_NEAR(Fz_parts, F[2], 1e-12);
  EXPECT_NE(tz, 0.0);  // both parts are really there
  EXPECT_NE(pz, 0.0);
}

TEST(SurfaceMap, SerializeRoundTripIsExact) {
  gm::SurfaceMap a(100, 0.005), b(100, 0.005), wrong(400, 0.005);
  a.add_step({contact_at(1, 2, 3, -0.1, 0.2, -0.3), contact_at(-1, 0, 0.5, 0.4, 0, -0.1)});
  a.add_step({contact_at(0, 0, -1, 0, 0, 1.5)});
  b.deserialize(a.serialize());
  EXPECT_EQ(a.serialize(), b.serialize());
  EXPECT_EQ(b.samples(), 2u);
  EXPECT_THROW(wrong.deserialize(a.serialize()), std::runtime_error);
  EXPECT_THROW(b.deserialize(a.serialize().substr(0, 40)), std::runtime_error);
}

TEST(SurfaceMap, WritesCsvWithFluidColumnsAndVtp) {
  const auto dir = std::filesystem::temp_directory_path() / "granlift_surface_test";
  std::filesystem::create_directories(dir);
  gm::SurfaceMap m(96, 0.005);
  m.add_step({contact_at(0, 0, 1, 0, 0, -1)});
  m.write_csv((dir / "surface.csv").string());
  m.write_vtp((dir / "surface.vtp").string());
  std::ifstream f(dir / "surface.csv");
  std::string header, line;
  std::getline(f, header);
  EXPECT_EQ(header, "theta,phi,nx,ny,nz,area,pressure,shear_x,shear_y,shear_z,P_z,tau_z,sigma_z");
  int rows = 0;
  while (std::getline(f, line)) {
    EXPECT_NE(line.rfind("#", 0), 0u) << line;
    ++rows;
  }
  {
    std::ifstream uj(dir / "surface.units.json");
    std::stringstream us;
    us << uj.rdbuf();
    EXPECT_NE(us.str().find("\"theta\": \"rad\""), std::string::npos) << us.str();
  }
  EXPECT_EQ(rows, m.grid().bins());
  std::ifstream v(dir / "surface.vtp");
  std::stringstream ss;
  ss << v.rdbuf();
  const auto s = ss.str();
  EXPECT_NE(s.find("NumberOfPolys=\"" + std::to_string(m.grid().bins()) + "\""), std::string::npos);
  EXPECT_NE(s.find("Name=\"sigma_z\""), std::string::npos);
  EXPECT_NE(s.find("</VTKFile>"), std::string::npos);
  std::filesystem::remove_all(dir);
}

// The surroundings' scalars (measure/neighbourhood.hpp) on hand-made maps:
// which field bins count as behind the intruder for either slip sign, and
// the leading/trailing split and sums of the surface map.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "measure/neighbourhood.hpp"

namespace gm = granlift::measure;

namespace {
constexpr double a = 0.0075, shell = 0.005;

gm::FieldBin field_bin(double x, double z, double phi) {
  gm::FieldBin b;
  b.x = x;
  b.z = z;
  b.packing_fraction = phi;
  return b;
}

gm::SurfaceBin surface_bin(double nx, double area, double P, double P_z, double tau_z) {
  gm::SurfaceBin b;
  b.nx = nx;
  b.area = area;
  b.pressure = P;
  b.P_z = P_z;
  b.tau_z = tau_z;
  return b;
}
}  // namespace

TEST(Neighbourhood, TrailingRegionIsBehindTheIntruderForEitherSlipSign) {
  const double r = a + 0.5 * shell;
  const std::vector<gm::FieldBin> field = {
      field_bin(-r, 0, 0.1),                                    // behind for u_s > 0
      field_bin(-r * std::cos(0.6), r * std::sin(0.6), 0.3),    // 34 deg off the axis: behind
      field_bin(-r * std::cos(1.0), r * std::sin(1.0), 0.9),    // 57 deg: not
      field_bin(-0.5 * a, 0, 0.9),                               // inside the intruder
      field_bin(-(a + 1.5 * shell), 0, 0.9),                     // beyond the shell
      field_bin(r, 0, 0.6),                                      // in front for u_s > 0
  };
  const auto pos = gm::neighbourhood_scalars({}, field, a, shell, 0.1);
  EXPECT_EQ(pos.trailing_bins, 2);
  EXPECT_DOUBLE_EQ(pos.trailing_packing_fraction, 0.2);
  const auto zero = gm::neighbourhood_scalars({}, field, a, shell, 0.0);
  EXPECT_DOUBLE_EQ(zero.trailing_packing_fraction, 0.2);  // u_s = 0: the -x side trails
  const auto neg = gm::neighbourhood_scalars({}, field, a, shell, -0.1);
  EXPECT_EQ(neg.trailing_bins, 1);
  EXPECT_DOUBLE_EQ(neg.trailing_packing_fraction, 0.6);
  EXPECT_TRUE(std::isnan(pos.abs_P_z));  // no surface map
  EXPECT_TRUE(gm::to_json(pos)["abs_P_z"].is_null());
}

TEST(Neighbourhood, SurfaceSumsAndTheLeadingAndTrailingHemispheres) {
  const std::vector<gm::SurfaceBin> surface = {
      surface_bin(0.7, 1e-5, 900, -300, 20),   // leading
      surface_bin(0.2, 3e-5, 500, 100, -10),   // leading
      surface_bin(-0.5, 2e-5, 40, 50, 5),      // trailing
      surface_bin(-0.9, 2e-5, 0, 0, 0),        // trailing, no contact
  };
  const auto s = gm::neighbourhood_scalars(surface, {}, a, shell, 0.2);
  EXPECT_DOUBLE_EQ(s.abs_P_z, 300 * 1e-5 + 100 * 3e-5 + 50 * 2e-5);
  EXPECT_DOUBLE_EQ(s.abs_tau_z, 20 * 1e-5 + 10 * 3e-5 + 5 * 2e-5);
  EXPECT_DOUBLE_EQ(s.leading_abs_P_z, (300 * 1e-5 + 100 * 3e-5) / 4e-5);
  EXPECT_DOUBLE_EQ(s.trailing_min_pressure, 0.0);
  EXPECT_TRUE(std::isnan(s.trailing_packing_fraction));
  const auto back = gm::neighbourhood_scalars(surface, {}, a, shell, -0.2);
  EXPECT_DOUBLE_EQ(back.leading_abs_P_z, 50.0 / 2);  // the -x bins lead: (50 A + 0 A) / 2A
  EXPECT_DOUBLE_EQ(back.trailing_min_pressure, 500.0);
  EXPECT_NEAR(gm::to_json(s)["abs_tau_z_over_abs_P_z"].get<double>(), 6e-4 / 7e-3, 1e-12);
}

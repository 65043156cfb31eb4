#pragma once
// Contact-stress maps on the intruder surface (He et al. JFM §3.4-3.5,
// figs 10 and 12-14): every bed-intruder contact force of the measure phase
// is accumulated at its contact point in equal-area bins on the sphere, and
// the time average gives the pressure P, the shear-stress vector and the
// vertical tractions P_z, tau_z, sigma_z = P_z + tau_z.
//
// Angles follow the fluid solver's surface output (fluid/fluid.hpp,
// SurfaceCell; fluid_surface_<u>.csv), so granular and fluid maps can be
// compared bin by bin in one plotting code: theta is the polar angle from
// +y (the spanwise axis), phi the azimuth from +z towards +x, and the
// outward normal is n = (sin th sin ph, cos th, sin th cos ph). So phi = 0
// is the top of the intruder, phi = pi/2 the leading (+x) side facing the
// incoming bed for u_s > 0 (the bed far from the intruder moves along -x),
// phi = pi the bottom and 3 pi/2 the trailing side.
//
// Equal-area bins: n_theta bands uniform in cos(theta) times n_phi uniform
// azimuthal sectors; the area of a band is 2 pi R^2 d(cos theta), so every
// bin has area 4 pi R^2 / (n_theta n_phi) exactly (Archimedes' hat-box).
//
// Sign conventions: the traction on the intruder is t = f / A (force per
// area exerted by the bed). P = -(t . n) is positive in compression; the
// normal traction vector is -P n and the shear traction t - (t . n) n. Both
// are accumulated contact by contact with the contact's own normal (not
// the bin centre's), so that the area integral of -P n + shear over the
// sphere equals the mean contact force exactly; P_z is the z-component of
// the accumulated normal traction, i.e. -P n_z averaged inside the bin.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "io/vtk.hpp"

#include "contact/pair_forces.hpp"

namespace granlift::measure {

// The equal-area grid of bins on the unit sphere.
struct SphereGrid {
  int n_theta = 2, n_phi = 4;
  // About `bins` bins with near-square bins at the equator (n_phi ~ pi
  // n_theta): n_theta even (mirror symmetry y -> -y maps bands onto bands)
  // and n_phi a multiple of 4 (top, leading side, bottom and trailing side
  // on bin edges, so fore/aft and up/down halves are sums of whole bins).
  static SphereGrid about(int bins);
  int bins() const { return n_theta * n_phi; }
  // Bin of an outward unit normal (need not be exactly normalised).
  int bin_of(double nx, double ny, double nz) const;
  double theta_edge(int j) const;   // j = 0..n_theta
  double phi_edge(int k) const;     // k = 0..n_phi
  double theta_centre(int j) const; // the band's area median
  double phi_centre(int k) const;
};

// One bin of the time-averaged map (SI: angles rad, area m2, stresses Pa).
struct SurfaceBin {
  double theta = 0, phi = 0;
  double nx = 0, ny = 0, nz = 0;  // outward normal at the bin centre
  double area = 0;
  double pressure = 0;                          // P, compressive positive
  double shear_x = 0, shear_y = 0, shear_z = 0; // tangential traction
  double P_z = 0, tau_z = 0, sigma_z = 0;
  double normal_x = 0, normal_y = 0;            // -P n, x and y (not in the CSV)
  double contacts = 0;                          // mean number of contacts in the bin
};

class SurfaceMap {
 public:
  SurfaceMap() = default;
  // `bins`: about this many bins (SphereGrid::about); `radius`: intruder
  // radius, m (contact points lie on this sphere).
  SurfaceMap(int bins, double radius);

  // Adds the contacts of one time step (one sample of the time average).
  void add_step(const std::vector<contact::IntruderContact>& contacts);

  const SphereGrid& grid() const { return grid_; }
  double radius() const { return radius_; }
  std::uint64_t samples() const { return samples_; }
  double bin_area() const;
  // Time averages per bin (empty bins give zeros).
  std::vector<SurfaceBin> bins() const;
  // Mean contact force on the intruder: sum of all added forces / samples, N.
  std::array<double, 3> mean_force() const;

  // DIR/surface.csv and surface.units.json: the columns of
  // fluid_surface_<u>.csv (measure/surface_columns.hpp).
  void write_csv(const std::string& path) const;
  // DIR/surface.vtp: the bins as polygons on the sphere (intruder frame,
  // m), cell data P, shear vector, P_z, tau_z, sigma_z, area, contacts.
  void write_vtp(const std::string& path, const io::VtkOptions& o = {}) const;

  // Exact binary state for checkpoints (resumed runs stay bitwise equal).
  std::string serialize() const;
  void deserialize(const std::string& bytes);

 private:
  SphereGrid grid_;
  double radius_ = 0;
  std::uint64_t samples_ = 0;
  // Per bin: sum of -(f.n) [N], normal force vector (f.n)n [N, 3], shear
  // force vector [N, 3], contact count.
  std::vector<double> p_, nvec_, tvec_, count_;
  std::array<double, 3> total_{0, 0, 0};
};

}  // namespace granlift::measure

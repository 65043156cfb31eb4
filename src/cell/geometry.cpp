#include "cell/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "theory/fluid_lift.hpp"

namespace granlift::cell {

namespace {

constexpr double kPi = std::numbers::pi;

// A portable uniform deviate in [0, 1): the same numbers on every platform
// (std::uniform_real_distribution is implementation-defined).
struct Rng {
  std::uint64_t s;
  explicit Rng(std::uint64_t seed) : s(seed * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull) {}
  std::uint64_t next() {  // splitmix64
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double symmetric() { return 2.0 * uniform() - 1.0; }
};

struct Site { double x, y, z; };

// The disks of one wall layer, binned in the periodic xy plane by bins at
// least `reach` wide (the largest sum of two radii), so that a new disk is
// tested against the disks of its own and the neighbouring bins only: the
// same answer as a test against every disk, in time independent of the
// layer's size.
class DiskBins {
 public:
  DiskBins(const Box& box, double reach) : box_(box) {
    for (int a = 0; a < 2; ++a) n_[a] = std::max(1, static_cast<int>(std::floor(box.length(a) / reach)));
    bins_.resize(static_cast<std::size_t>(n_[0]) * n_[1]);
  }
  // True if a disk of radius r at (x, y) overlaps none of `placed`.
  bool free(double x, double y, double r, const std::vector<Site>& placed,
            const std::vector<double>& radii) const {
    int cx[3], cy[3], nxs = 0, nys = 0;
    neighbours(bin(x, 0), 0, cx, nxs);
    neighbours(bin(y, 1), 1, cy, nys);
    for (int a = 0; a < nxs; ++a)
      for (int b = 0; b < nys; ++b)
        for (const auto q : bins_[static_cast<std::size_t>(cx[a]) * n_[1] + cy[b]]) {
          const double dx = box_.minimum_image(x - placed[q].x, 0);
          const double dy = box_.minimum_image(y - placed[q].y, 1);
          if (dx * dx + dy * dy < (r + radii[q]) * (r + radii[q])) return false;
        }
    return true;
  }
  void add(double x, double y, std::size_t q) {
    bins_[static_cast<std::size_t>(bin(x, 0)) * n_[1] + bin(y, 1)].push_back(q);
  }

 private:
  int bin(double c, int axis) const {
    const int k = static_cast<int>(std::floor((c - box_.lo[axis]) / box_.length(axis) * n_[axis]));
    return std::clamp(k, 0, n_[axis] - 1);
  }
  // The bins k-1, k, k+1 (periodic), each once.
  void neighbours(int k, int axis, int* out, int& count) const {
    const int n = n_[axis];
    count = 0;
    for (int dk = -1; dk <= 1; ++dk) {
      const int m = ((k + dk) % n + n) % n;
      if (std::find(out, out + count, m) == out + count) out[count++] = m;
    }
  }
  const Box& box_;
  int n_[2] = {1, 1};
  std::vector<std::vector<std::size_t>> bins_;
};

}  // namespace

CellGeometry build_bed_and_walls(const io::CaseSpec& c, const CellScales& scales, const Box& box,
                                 Particles& p) {
  CellGeometry geo;
  const double d = scales.d, poly = c.bed.polydispersity, rho = c.bed.density;
  const double Lx = scales.length, Ly = scales.width, H = scales.height;
  const double Ri = 0.5 * scales.d_i;
  const double rmax = 0.5 * d * (1.0 + poly);
  Rng rng(c.run.seed);

  // The intruder at the origin.
  std::uint8_t dof = kDofNone;
  if (c.intruder.motion != io::IntruderMotion::Fixed) dof |= kDofTz;
  if (c.intruder.rotation == io::IntruderRotation::Free) dof |= kDofRy;
  Vec3 omega{0, 0, 0};
  if (c.intruder.rotation == io::IntruderRotation::Imposed)
    omega.y = c.intruder.angular_velocity_scaled * c.flow.shear_rate;
  geo.intruder = p.add(Kind::Intruder, 0, Ri, rho, {0, 0, 0}, {0, 0, 0}, omega, dof);

  // Bed: as many particles as fill the gap at phi = 0.58 (the sheared
  // packing fraction of the paper), started on an FCC lattice whose nearest
  // neighbours are one largest diameter apart: no overlaps at all.
  const double mean_volume = kPi / 6.0 * d * d * d * (1.0 + poly * poly);
  const double area = Lx * Ly;
  const double v_avail = area * (H - d) - 4.0 / 3.0 * kPi * Ri * Ri * Ri;
  const auto n_bed = static_cast<std::size_t>(std::llround(theory::kDefaultPackingFraction * v_avail / mean_volume));
  const double a = 2.0 * rmax * 1.001;
  const double b = a * std::numbers::sqrt2;
  const int nx = std::max(1, static_cast<int>(std::floor(Lx / b)));
  const int ny = std::max(1, static_cast<int>(std::floor(Ly / b)));
  const double bx = Lx / nx, by = Ly / ny, bz = b;
  const int K = static_cast<int>(std::ceil((n_bed / (4.0 * nx * ny) + 4.0) / 2.0)) + 2;
  std::vector<Site> sites;
  const double off[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  for (int k = -K; k < K; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        for (const auto& o : off) {
          Site s{-0.5 * Lx + (i + o[0] + 0.25) * bx, -0.5 * Ly + (j + o[1] + 0.25) * by,
                 (k + o[2] + 0.25) * bz};
          if (s.x * s.x + s.y * s.y + s.z * s.z < (Ri + rmax + 0.01 * d) * (Ri + rmax + 0.01 * d))
            continue;
          sites.push_back(s);
        }
  std::stable_sort(sites.begin(), sites.end(),
                   [](const Site& l, const Site& r) { return std::abs(l.z) < std::abs(r.z); });
  if (sites.size() < n_bed) throw std::logic_error("shear cell: lattice too small for the bed");
  double zext = Ri;
  const double g0 = c.flow.shear_rate, u0 = c.u0();
  for (std::size_t q = 0; q < n_bed; ++q) {
    const auto& s = sites[q];
    const double r = 0.5 * d * (1.0 + poly * rng.symmetric());
    const double noise = 0.05 * g0 * d;
    p.add(Kind::Bed, 0, r, rho, {s.x, s.y, s.z},
          {g0 * s.z + u0 + noise * rng.symmetric(), noise * rng.symmetric(), noise * rng.symmetric()});
    zext = std::max(zext, std::abs(s.z) + rmax);
  }
  geo.counts.bed = n_bed;

  // Walls: two layers of frozen particles each, placed by random sequential
  // addition in the plane (no overlaps), jittered in z for roughness. The
  // inner layer's centre plane is the wall position z_t = -z_b = h.
  const double h0 = zext + 0.15 * d + rmax + 0.01 * d;
  geo.half_gap = h0;
  geo.area = area;
  double wall_mass = 0;
  for (int side : {+1, -1}) {
    for (int layer = 0; layer < 2; ++layer) {
      const double zc = side * (h0 + layer * 0.9 * d);
      const double jitter = layer == 0 ? 0.15 * d : 0.05 * d;
      std::vector<Site> placed;
      std::vector<double> radii;
      DiskBins bins(box, 2.0 * rmax);
      const auto target = static_cast<std::size_t>(0.5 * area / (kPi * 0.25 * d * d));
      for (std::size_t attempt = 0; attempt < 400 * target && placed.size() < target; ++attempt) {
        const double r = 0.5 * d * (1.0 + poly * rng.symmetric());
        Site s{-0.5 * Lx + Lx * rng.uniform(), -0.5 * Ly + Ly * rng.uniform(),
               zc + jitter * rng.symmetric()};
        if (!bins.free(s.x, s.y, r, placed, radii)) continue;
        bins.add(s.x, s.y, placed.size());
        placed.push_back(s);
        radii.push_back(r);
      }
      const std::size_t n_random = placed.size();  // the fill below adds no wall inertia
      if (layer == 1) {
        // Close the outer layer: wherever a disk a little smaller than the
        // smallest bed particle still fits between its particles (checked on
        // a lattice of spacing 0.05 d), add a wall particle there. Half-covered
        // random layers leave holes a bed particle can pass through (seen
        // once in a 4 s R = 1 run, and in LIGGGHTS from the same state);
        // deterministic, so the random layers are as before.
        const double r_fill = 0.5 * d * (1.0 - poly) - 0.05 * d;
        const double h = 0.05 * d;
        const int nx = static_cast<int>(std::ceil(Lx / h)), ny = static_cast<int>(std::ceil(Ly / h));
        for (int a = 0; a < nx; ++a)
          for (int b = 0; b < ny; ++b) {
            const double x = -0.5 * Lx + (a + 0.5) * Lx / nx, y = -0.5 * Ly + (b + 0.5) * Ly / ny;
            if (!bins.free(x, y, r_fill, placed, radii)) continue;
            bins.add(x, y, placed.size());
            placed.push_back({x, y, zc});
            radii.push_back(r_fill);
          }
      }
      for (std::size_t q = 0; q < placed.size(); ++q) {
        const auto i = p.add(Kind::Wall, 0, radii[q], rho, {placed[q].x, placed[q].y, placed[q].z},
                             {g0 * side * h0 + u0, 0, 0}, {0, 0, 0}, kDofNone);
        // The pressure-controlled wall's inertia is that of its random
        // layers (the closing particles only block leaks).
        if (side > 0 && q < n_random) wall_mass += p.mass[i];
        ++geo.counts.wall;
      }
    }
  }
  geo.wall_mass = wall_mass;
  geo.counts.total = p.size();
  return geo;
}
}  // namespace granlift::cell

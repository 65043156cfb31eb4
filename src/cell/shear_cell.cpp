#include "cell/shear_cell.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "stats/correlated_mean.hpp"
#include "theory/granular_scaling.hpp"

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

constexpr std::uint8_t kBed = static_cast<std::uint8_t>(Kind::Bed);
constexpr std::uint8_t kWall = static_cast<std::uint8_t>(Kind::Wall);
constexpr std::uint8_t kIntruder = static_cast<std::uint8_t>(Kind::Intruder);

}  // namespace

CellScales cell_scales(const io::CaseSpec& c) {
  CellScales s;
  s.d = c.bed.diameter;
  s.d_i = c.intruder_diameter();
  s.inertial_number = theory::inertial_number(c.flow.shear_rate, s.d, c.flow.pressure, c.bed.density);
  s.mu_I = theory::mu_of_I(s.inertial_number);
  s.viscosity = theory::granular_viscosity(s.mu_I, c.flow.pressure, c.flow.shear_rate);
  s.controller_gain = theory::controller_gain(c.controller.gain, c.flow.pressure, s.d,
                                              s.inertial_number, c.flow.shear_rate);
  // Rayleigh time pi r sqrt(rho/G) / (0.1631 nu + 0.8766), smallest particle.
  const double nu = c.material.poisson_ratio;
  const double G = c.material.youngs_modulus / (2.0 * (1.0 + nu));
  const double rmin = 0.5 * s.d * (1.0 - c.bed.polydispersity);
  s.rayleigh_time = kPi * rmin * std::sqrt(c.bed.density / G) / (0.1631 * nu + 0.8766);
  s.lift_scale = theory::lift_force_scale(c.flow.pressure, s.d_i, s.d);
  s.slip_scale = theory::slip_velocity_scale(c.flow.shear_rate, s.d_i, s.d);
  s.length = c.domain.length * s.d_i;
  s.width = c.domain.width * s.d_i;
  s.height = c.domain.height * s.d_i;
  return s;
}

ShearCell::ShearCell(const io::CaseSpec& c) : spec_(c), scales_(cell_scales(c)) {
  if (spec_.run.threads > 0) omp_set_num_threads(spec_.run.threads);
  contact::Material m{c.material.youngs_modulus, c.material.poisson_ratio, c.material.restitution,
                      c.material.friction};
  sim_.materials.add(m);
  sim_.dt = c.run.time_step;
  const double d = scales_.d;
  sim_.box.lo = {-0.5 * scales_.length, -0.5 * scales_.width, -1.0};
  sim_.box.hi = {0.5 * scales_.length, 0.5 * scales_.width, 1.0};
  sim_.box.periodic = {true, true, false};
  // Two-level list: the cells are searched with a skin of 0.1 d (LIGGGHTS'
  // usual one), and the force sweep goes over the pairs within 0.012 d,
  // selected again from those every 13-18 steps; displacements are measured
  // against the imposed streaming flow. In a dense bed 40 % of the pairs
  // within 0.05 d do not touch (R = 1: 11.2k of 18.5k touch), within 0.012
  // d 25 % (14.9k). Against the one-level list of 0.05 d: R = 1 +15 %, R = 3
  // +7 to +10 % on one thread; 0.008, 0.016 and 0.02 d were no better, nor
  // were outer skins of 0.05 to 0.085 d (2026-12-18, docs/performance.md).
  sim_.neighbors = neighbor::VerletList({.skin = kSkinPerDiameter * d,
                                         .affine_shear_rate = c.flow.shear_rate,
                                         .affine_offset_velocity = c.u0(),
                                         .contact_skin = kContactSkinPerDiameter * d});
  build_bed_and_walls();
  controller_ = {scales_.controller_gain, c.flow.shear_rate, c.u0(),
                 c.controller.exclusion_radius * scales_.d_i, {0, 0, 0}};
  sim_.post_force = [this](integrate::Simulation& s) { post_force(s); };
  // The stabilising force acts on bed particles only (fully free): it is
  // applied in the force sweep, range by range, as the contact forces of a
  // range are complete. Its centre is the intruder's, which moves only
  // after post_force.
  sim_.local_force = [this](integrate::Simulation& s, std::uint32_t lo, std::uint32_t hi) {
    auto ctl = controller_;
    const auto& p = s.particles;
    ctl.centre = {p.x[intruder_], p.y[intruder_], p.z[intruder_]};
    ctl.apply_range(s.particles, s.box, lo, hi);
  };
  sim_.on_reorder = [this](integrate::Simulation&) { refresh_indices(); };
  refresh_indices();
}

void ShearCell::build_bed_and_walls() {
  const auto& c = spec_;
  const double d = scales_.d, poly = c.bed.polydispersity, rho = c.bed.density;
  const double Lx = scales_.length, Ly = scales_.width, H = scales_.height;
  const double Ri = 0.5 * scales_.d_i;
  const double rmax = 0.5 * d * (1.0 + poly);
  Rng rng(c.run.seed);
  auto& p = sim_.particles;

  // The intruder at the origin.
  std::uint8_t dof = kDofNone;
  if (c.intruder.motion != io::IntruderMotion::Fixed) dof |= kDofTz;
  if (c.intruder.rotation == io::IntruderRotation::Free) dof |= kDofRy;
  Vec3 omega{0, 0, 0};
  if (c.intruder.rotation == io::IntruderRotation::Imposed)
    omega.y = c.intruder.angular_velocity_scaled * c.flow.shear_rate;
  intruder_ = p.add(Kind::Intruder, 0, Ri, rho, {0, 0, 0}, {0, 0, 0}, omega, dof);
  intruder_tag_ = p.tag[intruder_];

  // Bed: as many particles as fill the gap at phi = 0.58 (the sheared
  // packing fraction of the paper), started on an FCC lattice whose nearest
  // neighbours are one largest diameter apart: no overlaps at all.
  const double mean_volume = kPi / 6.0 * d * d * d * (1.0 + poly * poly);
  const double area = Lx * Ly;
  const double v_avail = area * (H - d) - 4.0 / 3.0 * kPi * Ri * Ri * Ri;
  const auto n_bed = static_cast<std::size_t>(std::llround(0.58 * v_avail / mean_volume));
  const double a = 2.0 * rmax * 1.001;
  const double b = a * std::numbers::sqrt2;
  const int nx = std::max(1, static_cast<int>(std::floor(Lx / b)));
  const int ny = std::max(1, static_cast<int>(std::floor(Ly / b)));
  const double bx = Lx / nx, by = Ly / ny, bz = b;
  const int K = static_cast<int>(std::ceil((n_bed / (4.0 * nx * ny) + 4.0) / 2.0)) + 2;
  struct Site { double x, y, z; };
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
  counts_.bed = n_bed;

  // Walls: two layers of frozen particles each, placed by random sequential
  // addition in the plane (no overlaps), jittered in z for roughness. The
  // inner layer's centre plane is the wall position z_t = -z_b = h.
  const double h0 = zext + 0.15 * d + rmax + 0.01 * d;
  walls_.half_gap = h0;
  walls_.area = area;
  walls_.pressure = c.flow.pressure;
  double wall_mass = 0;
  for (int side : {+1, -1}) {
    for (int layer = 0; layer < 2; ++layer) {
      const double zc = side * (h0 + layer * 0.9 * d);
      const double jitter = layer == 0 ? 0.15 * d : 0.05 * d;
      std::vector<Site> placed;
      std::vector<double> radii;
      const auto target = static_cast<std::size_t>(0.5 * area / (kPi * 0.25 * d * d));
      for (std::size_t attempt = 0; attempt < 400 * target && placed.size() < target; ++attempt) {
        const double r = 0.5 * d * (1.0 + poly * rng.symmetric());
        Site s{-0.5 * Lx + Lx * rng.uniform(), -0.5 * Ly + Ly * rng.uniform(),
               zc + jitter * rng.symmetric()};
        bool ok = true;
        for (std::size_t q = 0; q < placed.size() && ok; ++q) {
          const double dx = sim_.box.minimum_image(s.x - placed[q].x, 0);
          const double dy = sim_.box.minimum_image(s.y - placed[q].y, 1);
          ok = dx * dx + dy * dy >= (r + radii[q]) * (r + radii[q]);
        }
        if (!ok) continue;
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
            bool ok = true;
            for (std::size_t q = 0; q < placed.size() && ok; ++q) {
              const double dx = sim_.box.minimum_image(x - placed[q].x, 0);
              const double dy = sim_.box.minimum_image(y - placed[q].y, 1);
              ok = dx * dx + dy * dy >= (r_fill + radii[q]) * (r_fill + radii[q]);
            }
            if (!ok) continue;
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
        ++counts_.wall;
      }
    }
  }
  walls_.mass = wall_mass;
  counts_.total = p.size();
}

void ShearCell::refresh_indices() {
  const auto& p = sim_.particles;
  top_.clear();
  bottom_.clear();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] == kWall) (p.z[i] > 0 ? top_ : bottom_).push_back(static_cast<std::uint32_t>(i));
    else if (p.kind[i] == kIntruder) intruder_ = i;
  }
}

double ShearCell::total_time() const {
  return spec_.run.pressure_time + spec_.run.settle_time + spec_.run.measure_time;
}

std::uint64_t ShearCell::total_steps() const {
  return static_cast<std::uint64_t>(std::llround(total_time() / sim_.dt));
}

int ShearCell::phase() const {
  // Phases by step count (exact), not by accumulated time.
  const double t = static_cast<double>(sim_.step_count) * sim_.dt;
  if (t < spec_.run.pressure_time - 0.5 * sim_.dt) return 1;
  if (t < spec_.run.pressure_time + spec_.run.settle_time - 0.5 * sim_.dt) return 2;
  return 3;
}

void ShearCell::post_force(integrate::Simulation& s) {
  auto& p = s.particles;
  const std::size_t I = intruder_;
  ifx_ = p.fx[I]; ify_ = p.fy[I]; ifz_ = p.fz[I]; ity_ = p.ty[I];
  double ft = 0, fb = 0, fxt = 0, fxb = 0;
  for (auto i : top_) { ft += p.fz[i]; fxt += p.fx[i]; }
  for (auto i : bottom_) { fb += p.fz[i]; fxb += p.fx[i]; }
  wall_fz_top_ = ft; wall_fz_bottom_ = fb; wall_fx_top_ = fxt; wall_fx_bottom_ = fxb;

  // Walls: pressure control in phase 1, then the time-averaged gap (trap a
  // of issue 3: the fixed-volume pressure is very sensitive to the gap).
  const double dt = s.dt;
  const int ph = phase();
  const double Tp = spec_.run.pressure_time;
  if (ph == 1) {
    walls_.pressure_step(ft, fb, dt);
    const double window = std::min(0.5, 0.25 * Tp);
    if (static_cast<double>(s.step_count) * dt >= Tp - window) {
      gap_sum_ += walls_.half_gap * dt;
      gap_time_ += dt;
    }
  } else {
    if (!gap_frozen_) {
      target_half_gap_ = gap_time_ > 0 ? gap_sum_ / gap_time_ : walls_.half_gap;
      gap_frozen_ = true;
    }
    // Relax to the target gap with time constant tau. Then, during the
    // settle phase up to its last quarter, trim the gap slowly on the
    // running-average wall pressure: the time-averaged gap of phase 1 alone
    // leaves P 10-20 % off P0 (the pressure is a steep, convex function of
    // the gap, and the bed still compacts). The measure phase is then
    // strictly fixed-volume.
    const double tau = std::min(0.02, std::max(spec_.run.settle_time, dt) / 20.0);
    const double since = static_cast<double>(s.step_count) * dt - Tp;
    const double P0 = spec_.flow.pressure;
    const double p_now = 0.5 * (ft - fb) / walls_.area;
    constexpr double kEmaTime = 0.05;  // s
    constexpr double kTrimRate = 0.05; // 1/s: relative gap rate per unit relative pressure error
    if (since < 10.0 * tau) {
      walls_.velocity = (target_half_gap_ - walls_.half_gap) / tau;
      pressure_ema_ = P0;
    } else if (ph == 2 && since < 0.75 * spec_.run.settle_time) {
      pressure_ema_ += (p_now - pressure_ema_) * dt / kEmaTime;
      walls_.velocity = -kTrimRate * walls_.half_gap * (P0 - pressure_ema_) / P0;
    } else {
      walls_.velocity = 0.0;
    }
  }
  const double g0 = spec_.flow.shear_rate, u0 = spec_.u0();
  const double h = walls_.half_gap;
  for (auto i : top_) { p.vz[i] = walls_.velocity; p.vx[i] = g0 * h + u0; }
  for (auto i : bottom_) { p.vz[i] = -walls_.velocity; p.vx[i] = -g0 * h + u0; }

  if (spec_.intruder.motion == io::IntruderMotion::SpringZ)
    p.fz[I] += -spec_.intruder.spring_stiffness * p.z[I];
}

ShearCell::WallLeaks ShearCell::wall_leaks() const {
  require_synchronised("wall_leaks");
  const auto& p = sim_.particles;
  const double h = walls_.half_gap, outer = h + 1.9 * scales_.d;
  WallLeaks w;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != kBed) continue;
    const double a = std::abs(p.z[i]);
    w.in_walls += a > h && a <= outer;
    w.beyond += a > outer;
  }
  return w;
}

void ShearCell::step(bool sync) {
  // The walls' half-gap advances with the drift that is about to happen.
  walls_.half_gap += walls_.velocity * sim_.dt;
  sim_.step(sync);
}

void ShearCell::advance(std::uint64_t steps) {
  for (std::uint64_t s = 0; s < steps; ++s) step(s + 1 == steps);
}

void ShearCell::require_synchronised(const char* what) const {
  if (!sim_.synchronised())
    throw std::logic_error(std::string("ShearCell::") + what +
                           ": the state is between fused steps (step(false)); end with step(true)");
}

measure::Sample ShearCell::sample() const {
  require_synchronised("sample");
  const auto& p = sim_.particles;
  measure::Sample s;
  s.time = static_cast<double>(sim_.step_count) * sim_.dt;
  s.phase = phase();
  s.fx = ifx_; s.fy = ify_; s.fz = ifz_; s.ty = ity_;
  s.intruder_z = p.z[intruder_];
  s.intruder_wy = p.wy[intruder_];
  const double A = walls_.area;
  s.p_top = wall_fz_top_ / A;
  s.p_bottom = -wall_fz_bottom_ / A;
  s.z_top = walls_.half_gap;
  s.z_bottom = -walls_.half_gap;
  s.wall_shear = 0.5 * (wall_fx_bottom_ - wall_fx_top_) / A;
  // Bulk packing fraction: bed particle volume with centres in the slab
  // |z| < h - 4d, outside a sphere of 2 d_i about the intruder.
  const double d = scales_.d, zmax = walls_.half_gap - 4.0 * d, rex = 2.0 * scales_.d_i;
  double vol = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != kBed || std::abs(p.z[i]) >= zmax) continue;
    const double dx = sim_.box.minimum_image(p.x[i] - p.x[intruder_], 0);
    const double dy = sim_.box.minimum_image(p.y[i] - p.y[intruder_], 1);
    const double dz = p.z[i] - p.z[intruder_];
    if (dx * dx + dy * dy + dz * dz < rex * rex) continue;
    vol += 4.0 / 3.0 * kPi * p.radius[i] * p.radius[i] * p.radius[i];
  }
  const double region = A * 2.0 * zmax - 4.0 / 3.0 * kPi * rex * rex * rex;
  s.packing_fraction = region > 0 ? vol / region : 0.0;
  return s;
}

// ---- checkpoints --------------------------------------------------------

namespace {
template <class T>
void put(std::ofstream& f, const std::vector<T>& v) {
  const std::uint64_t n = v.size();
  f.write(reinterpret_cast<const char*>(&n), sizeof n);
  f.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
}
template <class T>
void get(std::ifstream& f, std::vector<T>& v) {
  std::uint64_t n = 0;
  f.read(reinterpret_cast<char*>(&n), sizeof n);
  if (!f || n > (1ull << 34)) throw std::runtime_error("checkpoint: corrupt array header");
  v.resize(n);
  f.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
  if (!f) throw std::runtime_error("checkpoint: truncated file");
}
constexpr char kMagic[16] = "GRANLIFT-CKPT-1";
}  // namespace

void ShearCell::write_checkpoint(const std::string& path,
                                 const std::vector<measure::Sample>& samples,
                                 const std::string& extra) const {
  require_synchronised("write_checkpoint");
  nlohmann::json h;
  h["case"] = io::case_to_json(spec_);
  h["version"] = GRANLIFT_VERSION;
  h["time"] = sim_.time;
  h["step_count"] = sim_.step_count;
  h["threads"] = omp_get_max_threads();
  h["walls"] = {walls_.half_gap, walls_.velocity, walls_.mass};
  h["gap"] = {gap_sum_, gap_time_, target_half_gap_, gap_frozen_ ? 1.0 : 0.0, pressure_ema_};
  h["forces"] = {ifx_, ify_, ifz_, ity_, wall_fz_top_, wall_fz_bottom_, wall_fx_top_, wall_fx_bottom_};
  h["counts"] = {counts_.bed, counts_.wall, counts_.total};
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error("cannot write checkpoint " + tmp);
    f.write(kMagic, sizeof kMagic);
    const std::string hs = h.dump();
    const std::uint64_t n = hs.size();
    f.write(reinterpret_cast<const char*>(&n), sizeof n);
    f.write(hs.data(), static_cast<std::streamsize>(n));
    const auto& p = sim_.particles;
    for (auto* v : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz, &p.fx, &p.fy, &p.fz,
                    &p.tx, &p.ty, &p.tz, &p.radius, &p.mass, &p.inertia, &p.inv_mass_contact})
      put(f, *v);
    for (auto* v : {&p.kind, &p.material, &p.dof}) put(f, *v);
    put(f, p.tag);
    put(f, sim_.neighbors.export_history());
    put(f, samples);
    put(f, std::vector<char>(extra.begin(), extra.end()));
    f.flush();
    if (!f) throw std::runtime_error("checkpoint write failed: " + tmp);
  }
  std::filesystem::rename(tmp, path);  // atomic: a reader sees old or new, never half
}

void ShearCell::read_checkpoint(const std::string& path, std::vector<measure::Sample>& samples,
                                std::string* extra) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot read checkpoint " + path);
  char magic[16] = {};
  f.read(magic, sizeof magic);
  if (std::memcmp(magic, kMagic, sizeof kMagic) != 0)
    throw std::runtime_error(path + " is not a granlift checkpoint");
  std::uint64_t n = 0;
  f.read(reinterpret_cast<char*>(&n), sizeof n);
  if (!f || n > (1u << 26)) throw std::runtime_error("checkpoint: corrupt header");
  std::string hs(n, '\0');
  f.read(hs.data(), static_cast<std::streamsize>(n));
  const auto h = nlohmann::json::parse(hs);
  // The measure phase may be lengthened or shortened on resume (more or
  // fewer samples of the same state); every other key must be the same.
  auto stored = h["case"];
  const auto here = io::case_to_json(spec_);
  const double stored_measure = stored["run"]["measure_time"].get<double>();
  stored["run"]["measure_time"] = here["run"]["measure_time"];
  if (stored != here)
    throw std::runtime_error("checkpoint " + path +
                             " belongs to a different case: run without --resume, or use the "
                             "case it was written with (only run.measure_time may change)");
  auto& p = sim_.particles;
  for (auto* v : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz, &p.fx, &p.fy, &p.fz,
                  &p.tx, &p.ty, &p.tz, &p.radius, &p.mass, &p.inertia, &p.inv_mass_contact})
    get(f, *v);
  for (auto* v : {&p.kind, &p.material, &p.dof}) get(f, *v);
  get(f, p.tag);
  std::vector<neighbor::VerletList::HistoryEntry> hist;
  get(f, hist);
  get(f, samples);
  std::vector<char> extra_bytes;
  get(f, extra_bytes);
  if (extra) extra->assign(extra_bytes.begin(), extra_bytes.end());
  sim_.time = h["time"].get<double>();
  sim_.step_count = h["step_count"].get<std::uint64_t>();
  if (sim_.step_count > total_steps())
    throw std::runtime_error(fmt::format(
        "checkpoint {} is at t = {:.6g} s, past the end of this case (t = {:.6g} s with "
        "run.measure_time = {:.6g} s; it was written with {:.6g} s): give a measure_time that ends "
        "after the checkpoint",
        path, sim_.time, total_time(), spec_.run.measure_time, stored_measure));
  walls_.half_gap = h["walls"][0]; walls_.velocity = h["walls"][1]; walls_.mass = h["walls"][2];
  gap_sum_ = h["gap"][0]; gap_time_ = h["gap"][1]; target_half_gap_ = h["gap"][2];
  gap_frozen_ = h["gap"][3].get<double>() != 0.0;
  pressure_ema_ = h["gap"].size() > 4 ? h["gap"][4].get<double>() : spec_.flow.pressure;
  const auto& fc = h["forces"];
  ifx_ = fc[0]; ify_ = fc[1]; ifz_ = fc[2]; ity_ = fc[3];
  wall_fz_top_ = fc[4]; wall_fz_bottom_ = fc[5]; wall_fx_top_ = fc[6]; wall_fx_bottom_ = fc[7];
  refresh_indices();
  // The checkpoint was written right after a list build from these very
  // positions: rebuilding now reproduces that list, then the history.
  sim_.neighbors = neighbor::VerletList(sim_.neighbors.settings());
  sim_.setup(/*compute_initial_forces=*/false);
  sim_.neighbors.import_history(p, hist);
}

}  // namespace granlift::cell

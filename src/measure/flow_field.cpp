#include "measure/flow_field.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <ostream>
#include <stdexcept>

#include <fmt/printf.h>

#include "contact/hertz_mindlin.hpp"
#include "contact/pair_forces.hpp"
#include "io/csv_table.hpp"
#include "io/atomic_file.hpp"

namespace granlift::measure {

namespace {
constexpr double kPi = std::numbers::pi;
constexpr std::uint8_t kBed = static_cast<std::uint8_t>(Kind::Bed);
// Bins with less material than this packing fraction count as empty for
// pathlines (inside the intruder or a void behind it).
constexpr double kEmpty = 0.02;
}  // namespace

FlowField::FlowField(const FlowFieldSettings& s) : s_(s) {
  if (!(s.bin > 0 && s.length > 0 && s.half_height > 0 && s.slab_half_width > 0))
    throw std::invalid_argument("FlowField: bin, length, half_height and slab width must be > 0");
  // x: whole periodic length, bins of nearly `bin` that tile it exactly.
  nx_ = std::max(1, static_cast<int>(std::lround(s.length / s.bin)));
  dx_ = s.length / nx_;
  // z: an even number of bins of exactly `bin`, symmetric about z_i = 0.
  nz_ = 2 * std::max(1, static_cast<int>(std::ceil(s.half_height / s.bin)));
  dz_ = s.bin;
  const std::size_t n = static_cast<std::size_t>(nx_) * nz_;
  for (auto* v : {&vol_, &mass_, &mu_, &mw_, &virial_, &seen_, &mv_, &mvv_}) v->assign(n, 0.0);
  for (auto& v : virial_tensor_) v.assign(n, 0.0);
  // Unit-sphere lattice: cell centres of an 8^3 grid on [-1, 1]^3 inside
  // the sphere (256 points, each 1/M of the volume; symmetric about the
  // centre, no layer on the centre planes).
  const int m = 8;
  const double h = 2.0 / m;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j)
      for (int k = 0; k < m; ++k) {
        const double a = (i + 0.5) * h - 1, b = (j + 0.5) * h - 1, c = (k + 0.5) * h - 1;
        if (a * a + b * b + c * c <= 1.0) lattice_.push_back({a, b, c});
      }
}

void FlowField::sample(const Particles& p, const Box& box, const neighbor::VerletList& list,
                       const contact::MaterialTable& materials, std::size_t I) {
  const std::size_t n = p.size();
  const double xi = p.x[I], yi = p.y[I], zi = p.z[I], vix = p.vx[I], viz = p.vz[I];
  const double slab = s_.slab_half_width;
  in_slab_.assign(n, 0);
  w_scratch_.assign(n, 0.0);
  w6_scratch_.assign(n, {});
  for (std::size_t q = 0; q < n; ++q)
    if (p.kind[q] == kBed && std::abs(box.minimum_image(p.y[q] - yi, 1)) < slab + p.radius[q])
      in_slab_[q] = 1;

  // Per-particle virial sum_c r_pc (x) f_c with r_pc = -c_p n: its trace
  // -c_p F_n and its symmetric part (see header). f is the force on i; j
  // gets -f at r_jc = +c_j n, so both add -c n (x) f.
  auto add_tensor = [](std::array<double, 6>& w, double c, const double* n, const double* f) {
    w[0] += -c * n[0] * f[0];
    w[1] += -c * n[1] * f[1];
    w[2] += -c * n[2] * f[2];
    w[3] += -c * 0.5 * (n[0] * f[1] + n[1] * f[0]);
    w[4] += -c * 0.5 * (n[1] * f[2] + n[2] * f[1]);
    w[5] += -c * 0.5 * (n[0] * f[2] + n[2] * f[0]);
  };
  auto pair = [&](std::size_t i, std::size_t j, const double* hist, bool add_i) {
    const contact::PairState st = contact::pair_state(p, box, i, j);
    if (!(st.inv_mass_sum > 0)) return;  // two prescribed bodies: no force law
    double shear[3] = {hist[0], hist[1], hist[2]};  // a copy: the run's history is untouched
    contact::PairForce f;
    if (!contact::hertz_mindlin(st, materials.pair(p.material[i], p.material[j]), 0.0, shear, f))
      return;
    const double ci = st.ri - 0.5 * f.overlap, cj = st.rj - 0.5 * f.overlap;
    const double dist = std::sqrt(st.dx * st.dx + st.dy * st.dy + st.dz * st.dz);
    const double nrm[3] = {st.dx / dist, st.dy / dist, st.dz / dist};
    const double force[3] = {f.fx, f.fy, f.fz};
    if (add_i) {
      w_scratch_[i] += -ci * f.fn;
      add_tensor(w6_scratch_[i], ci, nrm, force);
    }
    w_scratch_[j] += -cj * f.fn;
    add_tensor(w6_scratch_[j], cj, nrm, force);
  };
  for (std::size_t i = 0; i + 1 < list.first.size(); ++i)
    for (std::uint32_t k = list.first[i]; k < list.first[i + 1]; ++k) {
      const std::uint32_t j = list.partner[k];
      if (in_slab_[i] || in_slab_[j]) pair(i, j, &list.history[3 * k], true);
    }
  for (std::size_t k = 0; k < list.tracked_i.size(); ++k) {
    const std::uint32_t j = list.tracked_j[k];
    if (in_slab_[j]) pair(list.tracked_i[k], j, &list.tracked_history[3 * k], false);
  }

  // Share each sphere's volume, mass, momentum and virial among the bins.
  const double q = 1.0 / static_cast<double>(lattice_.size());
  const double x0 = -0.5 * s_.length, z0 = -0.5 * nz_ * dz_;
  std::vector<std::uint8_t> touched(vol_.size(), 0);
  for (std::size_t a = 0; a < n; ++a) {
    if (!in_slab_[a]) continue;
    const double r = p.radius[a];
    const double V = 4.0 / 3.0 * kPi * r * r * r;
    const double m = p.mass[a];
    const double u = p.vx[a] - vix, w = p.vz[a] - viz, v = p.vy[a];
    const double vv = u * u + v * v + w * w;
    const double W = w_scratch_[a];
    const auto& W6 = w6_scratch_[a];
    const double rx = box.minimum_image(p.x[a] - xi, 0);
    const double ry = box.minimum_image(p.y[a] - yi, 1);
    const double rz = p.z[a] - zi;
    for (const auto& l : lattice_) {
      if (std::abs(ry + r * l[1]) > slab) continue;
      const double x = box.minimum_image(rx + r * l[0], 0);
      int ix = static_cast<int>(std::floor((x - x0) / dx_));
      ix = ((ix % nx_) + nx_) % nx_;
      const int iz = static_cast<int>(std::floor((rz + r * l[2] - z0) / dz_));
      if (iz < 0 || iz >= nz_) continue;
      const std::size_t b = static_cast<std::size_t>(iz) * nx_ + ix;
      vol_[b] += q * V;
      mass_[b] += q * m;
      mu_[b] += q * m * u;
      mw_[b] += q * m * w;
      mv_[b] += q * m * v;
      mvv_[b] += q * m * vv;
      virial_[b] += q * W;
      for (int k = 0; k < 6; ++k) virial_tensor_[k][b] += q * W6[k];
      touched[b] = 1;
    }
  }
  for (std::size_t b = 0; b < touched.size(); ++b) seen_[b] += touched[b];
  ++samples_;
  ++stress_samples_;
}

std::vector<FieldBin> FlowField::bins() const {
  std::vector<FieldBin> out(vol_.size());
  const double Vb = dx_ * dz_ * 2.0 * s_.slab_half_width;
  const double S = samples_ > 0 ? static_cast<double>(samples_) : 1.0;
  for (int iz = 0; iz < nz_; ++iz)
    for (int ix = 0; ix < nx_; ++ix) {
      const std::size_t b = static_cast<std::size_t>(iz) * nx_ + ix;
      auto& o = out[b];
      o.x = -0.5 * s_.length + (ix + 0.5) * dx_;
      o.z = -0.5 * nz_ * dz_ + (iz + 0.5) * dz_;
      if (mass_[b] > 0) {
        o.u = mu_[b] / mass_[b];
        o.w = mw_[b] / mass_[b];
      }
      o.packing_fraction = vol_[b] / (Vb * S);
      o.pressure = -virial_[b] / (3.0 * Vb * S);
      const bool whole = stress_samples_ == samples_;
      for (int k = 0; k < 6; ++k)
        o.stress[k] = whole ? -virial_tensor_[k][b] / (Vb * S) : NAN;
      if (mass_[b] > 0) {
        // sum m |v - <v>|^2 = sum m |v|^2 - |sum m v|^2 / sum m
        const double mean2 = (mu_[b] * mu_[b] + mv_[b] * mv_[b] + mw_[b] * mw_[b]) / mass_[b];
        o.pressure_kinetic = std::max(0.0, mvv_[b] - mean2) / (3.0 * Vb * S);
      }
      o.samples = static_cast<std::uint64_t>(seen_[b]);
    }
  return out;
}

void FlowField::write_vti(const std::string& path, double time, const io::VtkOptions& o) const {
  const auto b = bins();
  io::CellArray vel{"velocity", 3, {}}, phi{"packing_fraction", 1, {}}, P{"pressure", 1, {}},
      Pk{"pressure_kinetic", 1, {}}, sigma{"stress", 6, {}}, n{"samples", 1, {}};
  for (const auto& c : b) {
    vel.values.insert(vel.values.end(), {c.u, 0.0, c.w});
    phi.values.push_back(c.packing_fraction);
    P.values.push_back(c.pressure);
    Pk.values.push_back(c.pressure_kinetic);
    sigma.values.insert(sigma.values.end(), c.stress.begin(), c.stress.end());
    n.values.push_back(static_cast<double>(c.samples));
  }
  io::ImageGrid g;
  g.cells = {nx_, 1, nz_};
  g.origin = {-0.5 * s_.length, -s_.slab_half_width, -0.5 * nz_ * dz_};
  g.spacing = {dx_, 2.0 * s_.slab_half_width, dz_};
  if (!io::write_image_vti(path, g, {vel, phi, P, Pk, sigma, n}, time, o))
    throw std::runtime_error("cannot write " + path);
}

bool FlowField::velocity_at(double x, double z, double& u, double& w) const {
  // Bilinear between bin centres; periodic in x.
  const double Vb = dx_ * dz_ * 2.0 * s_.slab_half_width;
  const double S = samples_ > 0 ? static_cast<double>(samples_) : 1.0;
  const double fx = (x + 0.5 * s_.length) / dx_ - 0.5;
  const double fz = (z + 0.5 * nz_ * dz_) / dz_ - 0.5;
  const int ix0 = static_cast<int>(std::floor(fx)), iz0 = static_cast<int>(std::floor(fz));
  if (iz0 < 0 || iz0 + 1 >= nz_) return false;
  const double tx = fx - ix0, tz = fz - iz0;
  u = w = 0;
  for (int a = 0; a < 2; ++a)
    for (int c = 0; c < 2; ++c) {
      const int ix = (((ix0 + a) % nx_) + nx_) % nx_;
      const std::size_t b = static_cast<std::size_t>(iz0 + c) * nx_ + ix;
      if (!(mass_[b] > 0) || vol_[b] / (Vb * S) < kEmpty) return false;
      const double wt = (a ? tx : 1 - tx) * (c ? tz : 1 - tz);
      u += wt * mu_[b] / mass_[b];
      w += wt * mw_[b] / mass_[b];
    }
  return true;
}

std::vector<PathPoint> FlowField::pathlines(double spacing, double z_max, double t_max,
                                            double dt) const {
  if (samples_ == 0) return {};
  const PlaneVelocity velocity = [this](double x, double z, double& u, double& w) {
    return velocity_at(x, z, u, w);
  };
  return integrate_pathlines(velocity, {-0.5 * s_.length, 0.5 * s_.length, true},
                             {spacing, z_max, t_max, dt});
}

// The columns of field_xz.csv: x and z relative to the intruder centre; u, w
// mass-weighted relative to the intruder; packing fraction from sphere-bin
// intersection volumes; pressure = -tr(sigma)/3 of the contact virial
// stress; pressure_kinetic = (1/3V) sum m |v - <v>|^2 about the bin's mean
// velocity; stress_ab the contact stress tensor, compressive positive
// (docs/microstructure.md).
constexpr io::CsvColumn kFieldColumns[] = {
    {"x", "m"}, {"z", "m"}, {"u", "m/s"}, {"w", "m/s"}, {"packing_fraction", "1"},
    {"pressure", "Pa"}, {"samples", "1"}, {"pressure_kinetic", "Pa"},
    {"stress_xx", "Pa"}, {"stress_yy", "Pa"}, {"stress_zz", "Pa"},
    {"stress_xy", "Pa"}, {"stress_yz", "Pa"}, {"stress_xz", "Pa"},
};

void FlowField::write_csv(const std::string& path) const {
  io::write_units_sidecar(path, kFieldColumns);
  io::write_file_atomically(path, [&](std::ostream& f) {
    f << io::csv_header(kFieldColumns) << '\n';
    for (const auto& b : bins())
      f << fmt::sprintf("%.9g,%.9g,%.9g,%.9g,%.6g,%.9g,%llu,%.6g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n",
                        b.x, b.z, b.u, b.w, b.packing_fraction, b.pressure,
                        static_cast<unsigned long long>(b.samples), b.pressure_kinetic,
                        b.stress[0], b.stress[1], b.stress[2], b.stress[3], b.stress[4],
                        b.stress[5]);
  });
}

void FlowField::write_pathlines(const std::string& path, const std::vector<PathPoint>& lines) {
  // Pathlines of the mean xz velocity relative to the intruder (RK4,
  // bilinear in the bins); t from the seed.
  measure::write_pathlines(path, lines);
}

// FLOWFLD3: the FLOWFLD2 layout (grid, samples, eight per-bin sums), then
// the stress samples and the six tensor sums. A FLOWFLD2 state (written
// before the tensor was recorded) still loads; its tensor starts empty and
// the stress columns are NaN for that run (FieldBin::stress).
std::string FlowField::serialize() const {
  std::string s("FLOWFLD3");
  s.append(reinterpret_cast<const char*>(&nx_), sizeof nx_);
  s.append(reinterpret_cast<const char*>(&nz_), sizeof nz_);
  s.append(reinterpret_cast<const char*>(&samples_), sizeof samples_);
  for (const auto* v : {&vol_, &mass_, &mu_, &mw_, &virial_, &seen_, &mv_, &mvv_})
    s.append(reinterpret_cast<const char*>(v->data()), v->size() * sizeof(double));
  s.append(reinterpret_cast<const char*>(&stress_samples_), sizeof stress_samples_);
  for (const auto& v : virial_tensor_)
    s.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double));
  return s;
}

void FlowField::deserialize(const std::string& bytes) {
  const std::size_t v2 = 8 + 2 * sizeof(int) + sizeof samples_ + 8 * vol_.size() * sizeof(double);
  const std::size_t v3 = v2 + sizeof stress_samples_ + 6 * vol_.size() * sizeof(double);
  const bool is3 = bytes.size() == v3 && bytes.compare(0, 8, "FLOWFLD3") == 0;
  const bool is2 = bytes.size() == v2 && bytes.compare(0, 8, "FLOWFLD2") == 0;
  if (!is3 && !is2) throw std::runtime_error("flow field state: wrong size or magic");
  std::size_t at = 8;
  int nx = 0, nz = 0;
  std::memcpy(&nx, bytes.data() + at, sizeof nx); at += sizeof nx;
  std::memcpy(&nz, bytes.data() + at, sizeof nz); at += sizeof nz;
  if (nx != nx_ || nz != nz_) throw std::runtime_error("flow field state: different grid");
  std::memcpy(&samples_, bytes.data() + at, sizeof samples_); at += sizeof samples_;
  for (auto* v : {&vol_, &mass_, &mu_, &mw_, &virial_, &seen_, &mv_, &mvv_}) {
    std::memcpy(v->data(), bytes.data() + at, v->size() * sizeof(double));
    at += v->size() * sizeof(double);
  }
  stress_samples_ = 0;
  for (auto& v : virial_tensor_) std::fill(v.begin(), v.end(), 0.0);
  if (!is3) return;
  std::memcpy(&stress_samples_, bytes.data() + at, sizeof stress_samples_);
  at += sizeof stress_samples_;
  for (auto& v : virial_tensor_) {
    std::memcpy(v.data(), bytes.data() + at, v.size() * sizeof(double));
    at += v.size() * sizeof(double);
  }
}

}  // namespace granlift::measure

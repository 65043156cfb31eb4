#include "measure/surface_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <ostream>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/printf.h>

#include "io/atomic_file.hpp"
#include "io/csv_table.hpp"
#include "measure/surface_columns.hpp"
#include "io/vtk.hpp"

namespace granlift::measure {

namespace {
constexpr double kPi = std::numbers::pi;
}

SphereGrid SphereGrid::about(int bins) {
  bins = std::max(bins, 8);
  SphereGrid g;
  // Square bins at the equator: d(theta) = 2/n_theta ~ d(phi) = 2 pi/n_phi.
  const double nt = std::sqrt(static_cast<double>(bins) / kPi);
  g.n_theta = std::max(2, 2 * static_cast<int>(std::lround(0.5 * nt)));
  g.n_phi = std::max(4, 4 * static_cast<int>(std::lround(bins / (4.0 * g.n_theta))));
  return g;
}

int SphereGrid::bin_of(double nx, double ny, double nz) const {
  const double r = std::sqrt(nx * nx + ny * ny + nz * nz);
  const double c = r > 0 ? ny / r : 1.0;  // cos(theta)
  int j = static_cast<int>(std::floor(0.5 * (1.0 - c) * n_theta));
  j = std::clamp(j, 0, n_theta - 1);
  double ph = std::atan2(nx, nz);
  if (ph < 0) ph += 2.0 * kPi;
  int k = static_cast<int>(std::floor(ph / (2.0 * kPi) * n_phi));
  k = std::clamp(k, 0, n_phi - 1);
  return j * n_phi + k;
}

double SphereGrid::theta_edge(int j) const {
  return std::acos(std::clamp(1.0 - 2.0 * j / n_theta, -1.0, 1.0));
}
double SphereGrid::phi_edge(int k) const { return 2.0 * kPi * k / n_phi; }
double SphereGrid::theta_centre(int j) const { return std::acos(1.0 - 2.0 * (j + 0.5) / n_theta); }
double SphereGrid::phi_centre(int k) const { return 2.0 * kPi * (k + 0.5) / n_phi; }

SurfaceMap::SurfaceMap(int bins, double radius) : grid_(SphereGrid::about(bins)), radius_(radius) {
  const auto n = static_cast<std::size_t>(grid_.bins());
  p_.assign(n, 0.0);
  nvec_.assign(3 * n, 0.0);
  tvec_.assign(3 * n, 0.0);
  count_.assign(n, 0.0);
}

double SurfaceMap::bin_area() const { return 4.0 * kPi * radius_ * radius_ / grid_.bins(); }

void SurfaceMap::add_step(const std::vector<contact::IntruderContact>& contacts) {
  for (const auto& c : contacts) {
    // The contact's n points from the partner to the intruder centre: the
    // outward normal of the intruder at the contact point is -n.
    const double ox = -c.nx, oy = -c.ny, oz = -c.nz;
    const auto b = static_cast<std::size_t>(grid_.bin_of(ox, oy, oz));
    const double fn_out = c.fx * ox + c.fy * oy + c.fz * oz;  // f . n_out (< 0 in compression)
    p_[b] += -fn_out;
    const double nfx = fn_out * ox, nfy = fn_out * oy, nfz = fn_out * oz;
    nvec_[3 * b] += nfx;
    nvec_[3 * b + 1] += nfy;
    nvec_[3 * b + 2] += nfz;
    tvec_[3 * b] += c.fx - nfx;
    tvec_[3 * b + 1] += c.fy - nfy;
    tvec_[3 * b + 2] += c.fz - nfz;
    count_[b] += 1.0;
    total_[0] += c.fx;
    total_[1] += c.fy;
    total_[2] += c.fz;
  }
  ++samples_;
}

std::array<double, 3> SurfaceMap::mean_force() const {
  if (samples_ == 0) return {0, 0, 0};
  const double s = static_cast<double>(samples_);
  return {total_[0] / s, total_[1] / s, total_[2] / s};
}

std::vector<SurfaceBin> SurfaceMap::bins() const {
  std::vector<SurfaceBin> out;
  out.reserve(static_cast<std::size_t>(grid_.bins()));
  const double A = bin_area();
  const double inv = samples_ > 0 ? 1.0 / (A * static_cast<double>(samples_)) : 0.0;
  for (int j = 0; j < grid_.n_theta; ++j)
    for (int k = 0; k < grid_.n_phi; ++k) {
      const auto b = static_cast<std::size_t>(j * grid_.n_phi + k);
      SurfaceBin s;
      s.theta = grid_.theta_centre(j);
      s.phi = grid_.phi_centre(k);
      s.nx = std::sin(s.theta) * std::sin(s.phi);
      s.ny = std::cos(s.theta);
      s.nz = std::sin(s.theta) * std::cos(s.phi);
      s.area = A;
      s.pressure = p_[b] * inv;
      s.shear_x = tvec_[3 * b] * inv;
      s.shear_y = tvec_[3 * b + 1] * inv;
      s.shear_z = tvec_[3 * b + 2] * inv;
      s.normal_x = nvec_[3 * b] * inv;
      s.normal_y = nvec_[3 * b + 1] * inv;
      s.P_z = nvec_[3 * b + 2] * inv;
      s.tau_z = s.shear_z;
      s.sigma_z = s.P_z + s.tau_z;
      s.contacts = samples_ > 0 ? count_[b] / static_cast<double>(samples_) : 0.0;
      out.push_back(s);
    }
  return out;
}

void SurfaceMap::write_csv(const std::string& path) const {
  io::write_units_sidecar(path, kSurfaceColumns);
  io::write_file_atomically(path, [&](std::ostream& f) {
    f << io::csv_header(kSurfaceColumns) << '\n';
    for (const auto& s : bins())
      f << fmt::sprintf(
          "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n",
          s.theta, s.phi, s.nx, s.ny, s.nz, s.area, s.pressure, s.shear_x, s.shear_y, s.shear_z,
          s.P_z, s.tau_z, s.sigma_z);
  });
}

void SurfaceMap::write_vtp(const std::string& path, const io::VtkOptions& o) const {
  // Each bin is a polygon through its corners with its edges subdivided so
  // that the sphere looks round in ParaView; a polar edge (theta = 0 or pi)
  // collapses to one vertex.
  const int sub = std::max(1, 48 / grid_.n_phi);
  const int subt = std::max(1, 24 / grid_.n_theta);
  std::vector<double> pts;
  std::vector<long> conn, offs;
  auto vertex = [&](double th, double ph) {
    pts.push_back(radius_ * std::sin(th) * std::sin(ph));
    pts.push_back(radius_ * std::cos(th));
    pts.push_back(radius_ * std::sin(th) * std::cos(ph));
    conn.push_back(static_cast<long>(pts.size() / 3 - 1));
  };
  for (int j = 0; j < grid_.n_theta; ++j)
    for (int k = 0; k < grid_.n_phi; ++k) {
      const double t0 = grid_.theta_edge(j), t1 = grid_.theta_edge(j + 1);
      const double p0 = grid_.phi_edge(k), p1 = grid_.phi_edge(k + 1);
      auto th = [&](int s) { return std::acos(std::cos(t0) + (std::cos(t1) - std::cos(t0)) * s / subt); };
      if (j == 0) vertex(0.0, p0);
      else for (int s = 0; s < sub; ++s) vertex(t0, p0 + (p1 - p0) * s / sub);
      for (int s = (j == 0 ? 1 : 0); s < subt; ++s) vertex(th(s), p1);
      if (j == grid_.n_theta - 1) vertex(kPi, p1);
      else for (int s = 0; s < sub; ++s) vertex(t1, p1 - (p1 - p0) * s / sub);
      for (int s = subt - (j == grid_.n_theta - 1 ? 1 : 0); s >= 1; --s) vertex(th(s), p0);
      offs.push_back(static_cast<long>(conn.size()));
    }
  const auto b = bins();
  io::CellArray P{"pressure", 1, {}}, S{"shear", 3, {}}, Pz{"P_z", 1, {}}, Tz{"tau_z", 1, {}},
      Sz{"sigma_z", 1, {}}, A{"area", 1, {}}, C{"contacts", 1, {}};
  for (const auto& s : b) {
    P.values.push_back(s.pressure);
    S.values.insert(S.values.end(), {s.shear_x, s.shear_y, s.shear_z});
    Pz.values.push_back(s.P_z);
    Tz.values.push_back(s.tau_z);
    Sz.values.push_back(s.sigma_z);
    A.values.push_back(s.area);
    C.values.push_back(s.contacts);
  }
  if (!io::write_polygons_vtp(path, pts, conn, offs, {P, S, Pz, Tz, Sz, A, C}, o))
    throw std::runtime_error("cannot write " + path);
}

namespace {
void put_bytes(std::string& s, const void* p, std::size_t n) {
  s.append(reinterpret_cast<const char*>(p), n);
}
void get_bytes(const std::string& s, std::size_t& at, void* p, std::size_t n) {
  if (at + n > s.size()) throw std::runtime_error("surface map state: truncated");
  std::memcpy(p, s.data() + at, n);
  at += n;
}
}  // namespace

std::string SurfaceMap::serialize() const {
  std::string s("SURFMAP1");
  put_bytes(s, &grid_.n_theta, sizeof(int));
  put_bytes(s, &grid_.n_phi, sizeof(int));
  put_bytes(s, &radius_, sizeof radius_);
  put_bytes(s, &samples_, sizeof samples_);
  put_bytes(s, total_.data(), sizeof total_);
  for (const auto* v : {&p_, &nvec_, &tvec_, &count_}) put_bytes(s, v->data(), v->size() * sizeof(double));
  return s;
}

void SurfaceMap::deserialize(const std::string& bytes) {
  if (bytes.compare(0, 8, "SURFMAP1") != 0) throw std::runtime_error("surface map state: bad magic");
  std::size_t at = 8;
  SphereGrid g;
  get_bytes(bytes, at, &g.n_theta, sizeof(int));
  get_bytes(bytes, at, &g.n_phi, sizeof(int));
  if (g.n_theta != grid_.n_theta || g.n_phi != grid_.n_phi)
    throw std::runtime_error("surface map state: different grid");
  get_bytes(bytes, at, &radius_, sizeof radius_);
  get_bytes(bytes, at, &samples_, sizeof samples_);
  get_bytes(bytes, at, total_.data(), sizeof total_);
  for (auto* v : {&p_, &nvec_, &tvec_, &count_}) get_bytes(bytes, at, v->data(), v->size() * sizeof(double));
  if (at != bytes.size()) throw std::runtime_error("surface map state: trailing bytes");
}

}  // namespace granlift::measure

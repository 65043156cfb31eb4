#include "measure/microstructure.hpp"

#include <cstring>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

#include "io/vtk.hpp"

namespace granlift::measure {

Microstructure::Microstructure(const MicrostructureSettings& s)
    : s_(s), surface_(s.surface_bins, s.intruder_radius), field_(s.field) {}

void Microstructure::after_step(std::uint64_t step, int phase, bool sample_now, const Particles& p,
                                const Box& box, const neighbor::VerletList& list,
                                const contact::MaterialTable& materials, std::size_t intruder,
                                const std::vector<contact::IntruderContact>& contacts) {
  if (phase == 3) {
    surface_.add_step(contacts);
    if (sample_now) field_.sample(p, box, list, materials, intruder);
  }
  maybe_snapshot(step, p);
}

void Microstructure::maybe_snapshot(std::uint64_t step, const Particles& p) {
  if (s_.snapshot_every == 0 || step % s_.snapshot_every != 0) return;
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(s_.out_dir) / "snapshots";
  fs::create_directories(dir);
  const std::uint64_t k = step / s_.snapshot_every;
  const double t = static_cast<double>(step) * s_.dt;
  const auto name = fmt::format("snap_{:06d}.vtp", k);
  if (!io::write_particles_vtp((dir / name).string(), p, t))
    throw std::runtime_error("cannot write snapshot " + (dir / name).string());
  // The collection lists every snapshot up to this one: it depends on the
  // step only, so a resumed run rewrites the same list.
  std::vector<std::pair<double, std::string>> entries;
  for (std::uint64_t q = 0; q <= k; ++q)
    if (fs::exists(dir / fmt::format("snap_{:06d}.vtp", q)))
      entries.emplace_back(static_cast<double>(q * s_.snapshot_every) * s_.dt,
                           fmt::format("snapshots/snap_{:06d}.vtp", q));
  if (!io::write_pvd((fs::path(s_.out_dir) / "snapshots.pvd").string(), entries))
    throw std::runtime_error("cannot write snapshots.pvd");
}

void Microstructure::write_outputs() const {
  namespace fs = std::filesystem;
  const fs::path d(s_.out_dir);
  surface_.write_csv((d / "surface.csv").string());
  surface_.write_vtp((d / "surface.vtp").string());
  field_.write_csv((d / "field_xz.csv").string());
  FlowField::write_pathlines((d / "pathlines.csv").string(),
                             field_.pathlines(s_.path_spacing, s_.path_z_max, s_.path_t_max, s_.path_dt));
}

std::string Microstructure::serialize() const {
  const auto a = surface_.serialize(), b = field_.serialize();
  std::string s("MICRO001");
  const std::uint64_t na = a.size();
  s.append(reinterpret_cast<const char*>(&na), sizeof na);
  s += a;
  s += b;
  return s;
}

void Microstructure::deserialize(const std::string& bytes) {
  if (bytes.size() < 16 || bytes.compare(0, 8, "MICRO001") != 0)
    throw std::runtime_error("checkpoint: no microstructure state");
  std::uint64_t na = 0;
  std::memcpy(&na, bytes.data() + 8, sizeof na);
  if (16 + na > bytes.size()) throw std::runtime_error("checkpoint: microstructure state truncated");
  surface_.deserialize(bytes.substr(16, na));
  field_.deserialize(bytes.substr(16 + na));
}

}  // namespace granlift::measure

#include "measure/microstructure.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

#include "io/lammps_dump.hpp"
#include "io/vtk.hpp"

namespace granlift::measure {

Microstructure::Microstructure(const MicrostructureSettings& s)
    : s_(s), surface_(s.surface_bins, s.intruder_radius), field_(s.field) {}

void Microstructure::after_step(std::uint64_t step, int phase, bool sample_now, const Particles& p,
                                const Box& box, double half_gap, const neighbor::VerletList& list,
                                const contact::MaterialTable& materials, std::size_t intruder,
                                const std::vector<contact::IntruderContact>& contacts) {
  if (phase == 3) {
    surface_.add_step(contacts);
    if (sample_now) field_.sample(p, box, list, materials, intruder);
  }
  maybe_snapshot(step, p, box, half_gap);
}

void Microstructure::maybe_snapshot(std::uint64_t step, const Particles& p, const Box& box,
                                    double half_gap) {
  namespace fs = std::filesystem;
  if (s_.dump_every != 0 && step % s_.dump_every == 0) {
    const fs::path dir = fs::path(s_.out_dir) / "dumps";
    fs::create_directories(dir);
    io::write_lammps_dump((dir / fmt::format("dump.{:010d}.lammpstrj", step)).string(), p, box, step);
  }
  if (s_.snapshot_every == 0 || step % s_.snapshot_every != 0) return;
  const fs::path dir = fs::path(s_.out_dir) / "snapshots";
  fs::create_directories(dir);
  const std::uint64_t k = step / s_.snapshot_every;
  const double t = static_cast<double>(step) * s_.dt;
  const auto name = fmt::format("snap_{:06d}.vtp", k);
  if (!io::write_particles_vtp((dir / name).string(), p, t, s_.vtk))
    throw std::runtime_error("cannot write snapshot " + (dir / name).string());
  const auto walls = fmt::format("walls_{:06d}.vtp", k);
  if (!io::write_cell_frame_vtp((dir / walls).string(), box, half_gap, t, s_.vtk))
    throw std::runtime_error("cannot write " + (dir / walls).string());
  // The collections list every snapshot up to this one: they depend on the
  // step only, so a resumed run rewrites the same lists.
  std::vector<std::pair<double, std::string>> particles;
  for (const auto& e : snapshot_entries(step))
    if (e.part == 0) particles.emplace_back(e.time, e.file);
  if (!io::write_pvd((fs::path(s_.out_dir) / "snapshots.pvd").string(), particles))
    throw std::runtime_error("cannot write snapshots.pvd");
}

std::vector<io::PvdEntry> Microstructure::snapshot_entries(std::uint64_t up_to_step) const {
  namespace fs = std::filesystem;
  std::vector<io::PvdEntry> entries;
  if (s_.snapshot_every == 0) return entries;
  const fs::path dir = fs::path(s_.out_dir) / "snapshots";
  for (std::uint64_t q = 0; q <= up_to_step / s_.snapshot_every; ++q) {
    const double t = static_cast<double>(q * s_.snapshot_every) * s_.dt;
    if (fs::exists(dir / fmt::format("snap_{:06d}.vtp", q)))
      entries.push_back({t, fmt::format("snapshots/snap_{:06d}.vtp", q), 0});
    if (fs::exists(dir / fmt::format("walls_{:06d}.vtp", q)))
      entries.push_back({t, fmt::format("snapshots/walls_{:06d}.vtp", q), 1});
  }
  return entries;
}

void Microstructure::write_outputs(double time, const Box& box, double half_gap,
                                   const std::vector<PathPoint>& lines) const {
  namespace fs = std::filesystem;
  const fs::path d(s_.out_dir);
  surface_.write_csv((d / "surface.csv").string());
  surface_.write_vtp((d / "surface.vtp").string(), s_.vtk);
  field_.write_csv((d / "field_xz.csv").string());
  field_.write_vti((d / "field_xz.vti").string(), time, s_.vtk);
  if (!io::write_cell_frame_vtp((d / "cell.vtp").string(), box, half_gap, time, s_.vtk))
    throw std::runtime_error("cannot write " + (d / "cell.vtp").string());
  auto entries = snapshot_entries(static_cast<std::uint64_t>(std::llround(time / s_.dt)));
  entries.push_back({time, "cell.vtp", 1});
  entries.push_back({time, "field_xz.vti", 2});
  if (!io::write_pvd((d / "run.pvd").string(), entries))
    throw std::runtime_error("cannot write run.pvd");
  FlowField::write_pathlines((d / "pathlines.csv").string(), lines);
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

#pragma once
// ParaView output (VTK XML): particle snapshots as PolyData points with
// point data, a .pvd collection that lists a time series of them, and a
// polygon surface with cell data (the intruder stress maps). Written by
// hand (no VTK dependency); formats per "VTK File Formats" (vtk.org,
// XML PolyData, appended raw binary with UInt64 headers).
#include <string>
#include <utility>
#include <vector>

#include "core/particles.hpp"

namespace granlift::io {

// Particle snapshot: points = centres (m), point data radius (m), velocity
// (m/s), angular_velocity (rad/s), force (N, last step), kind (0 bed,
// 1 wall, 2 intruder), tag. Appended raw binary, little-endian host order
// as declared in the header. Returns false if the file cannot be written.
bool write_particles_vtp(const std::string& path, const Particles& p, double time);

// A .pvd collection: (time s, file name relative to the .pvd) per entry.
bool write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& entries);

// Polygons with cell data, ASCII. `points` holds x,y,z triples; polygon k
// has vertices connectivity[offsets[k-1] .. offsets[k]) (offsets are the
// running ends, as VTK wants them). Each cell array: name, components (1
// or 3), values (components per polygon).
struct CellArray {
  std::string name;
  int components = 1;
  std::vector<double> values;
};
bool write_polygons_vtp(const std::string& path, const std::vector<double>& points,
                        const std::vector<long>& connectivity, const std::vector<long>& offsets,
                        const std::vector<CellArray>& cell_data);

}  // namespace granlift::io

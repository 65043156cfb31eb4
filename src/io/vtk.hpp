#pragma once
// ParaView output (VTK XML): particle snapshots as PolyData points with
// point data, the xz flow field as ImageData with cell data, the cell's box
// and wall planes as a small PolyData, the intruder stress maps as polygons
// with cell data, and .pvd collections that open them with time. Written
// by hand (no VTK dependency); formats per "VTK File Formats" (vtk.org, XML,
// appended binary with UInt64 headers, raw or zlib, io/vtk_appended.hpp).
// Every file carries the provenance of the run in its field data.
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "core/box.hpp"
#include "core/particles.hpp"

namespace granlift::io {

struct VtkOptions {
  bool zlib = true;        // compress the binary arrays (output.vtk_compression)
  std::string provenance;  // JSON text for the field data; "" = none
};

// Particle snapshot: points = centres (m), point data radius (m), velocity
// (m/s), angular_velocity (rad/s), force (N, last step), kind (0 bed,
// 1 wall, 2 intruder), tag. Returns false if the file cannot be written.
bool write_particles_vtp(const std::string& path, const Particles& p, double time,
                         const VtkOptions& o = {});

// One entry of a .pvd collection: time (s), file relative to the .pvd, and
// the part (ParaView shows each part as its own data set).
struct PvdEntry {
  double time = 0;
  std::string file;
  int part = 0;
};
bool write_pvd(const std::string& path, const std::vector<PvdEntry>& entries);
// Part 0 only: (time, file) pairs.
bool write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& entries);

// Cell data of polygons or image cells: name, components (1 or 3), values
// (components per cell, cell after cell).
struct CellArray {
  std::string name;
  int components = 1;
  std::vector<double> values;
};

// Polygons with cell data, ASCII. `points` holds x,y,z triples; polygon k
// has vertices connectivity[offsets[k-1] .. offsets[k]) (offsets are the
// running ends, as VTK wants them).
bool write_polygons_vtp(const std::string& path, const std::vector<double>& points,
                        const std::vector<long>& connectivity, const std::vector<long>& offsets,
                        const std::vector<CellArray>& cell_data, const VtkOptions& o = {});

// A regular grid of cells (ImageData): `cells` per axis (1 for a flat
// axis: its points span one spacing), the corner `origin` and `spacing`
// (m); cell arrays in VTK order (x fastest, then y, then z).
struct ImageGrid {
  std::array<int, 3> cells{1, 1, 1};
  std::array<double, 3> origin{0, 0, 0};
  std::array<double, 3> spacing{1, 1, 1};
};
bool write_image_vti(const std::string& path, const ImageGrid& grid,
                     const std::vector<CellArray>& cell_data, double time, const VtkOptions& o = {});

// The cell at `time`: the box outline (x, y periodic extent, z between the
// walls, as lines) and the two wall planes z = +-half_gap (polygons); cell
// data "part" 0 outline, 1 top wall, 2 bottom wall.
bool write_cell_frame_vtp(const std::string& path, const Box& box, double half_gap, double time,
                          const VtkOptions& o = {});

}  // namespace granlift::io

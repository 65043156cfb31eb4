#include "io/vtk.hpp"

#include <cstdint>
#include <cmath>
#include <ostream>
#include <type_traits>

#include <fmt/format.h>

#include "io/atomic_file.hpp"
#include "io/vtk_appended.hpp"

namespace granlift::io {

namespace {

std::string file_head(const char* type, const AppendedData* a) {
  return fmt::format(
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"{}\" version=\"1.0\" byte_order=\"{}\" "
      "header_type=\"UInt64\"{}>\n",
      type, vtk_byte_order(), a ? a->compressor_attribute() : "");
}

std::vector<double> interleave(const std::vector<double>& a, const std::vector<double>& b,
                               const std::vector<double>& c) {
  std::vector<double> v(3 * a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    v[3 * i] = a[i];
    v[3 * i + 1] = b[i];
    v[3 * i + 2] = c[i];
  }
  return v;
}

void ascii_array(std::ostream& f, const char* type, const std::string& name, int comps,
                 const auto& values) {
  f << "<DataArray type=\"" << type << "\"" << (name.empty() ? "" : " Name=\"" + name + "\"")
    << " NumberOfComponents=\"" << comps << "\" format=\"ascii\">\n";
  for (const auto v : values) {
    if constexpr (std::is_integral_v<std::decay_t<decltype(v)>>) f << v << ' ';
    else f << fmt::format("{:.10g} ", v);
  }
  f << "\n</DataArray>\n";
}

}  // namespace

bool write_particles_vtp(const std::string& path, const Particles& p, double time,
                         const VtkOptions& o) {
  const std::uint64_t n = p.size();
  AppendedData a(o.zlib);
  const auto f64 = [&](const char* name, int comps, const std::vector<double>& v) {
    return a.add(name, "Float64", comps, v.data(), v.size() * sizeof(double));
  };
  // Point data first, then the points, then the vertex cells.
  std::string point_data;
  point_data += f64("radius", 1, p.radius);
  point_data += f64("velocity", 3, interleave(p.vx, p.vy, p.vz));
  point_data += f64("angular_velocity", 3, interleave(p.wx, p.wy, p.wz));
  point_data += f64("force", 3, interleave(p.fx, p.fy, p.fz));
  point_data += a.add("kind", "UInt8", 1, p.kind.data(), n);
  point_data += a.add("tag", "UInt32", 1, p.tag.data(), 4 * n);
  const std::string points = f64("points", 3, interleave(p.x, p.y, p.z));
  std::vector<std::int64_t> conn(n), offs(n);
  for (std::uint64_t i = 0; i < n; ++i) {
    conn[i] = static_cast<std::int64_t>(i);
    offs[i] = static_cast<std::int64_t>(i + 1);
  }
  const std::string verts = a.add("connectivity", "Int64", 1, conn.data(), n * 8) +
                            a.add("offsets", "Int64", 1, offs.data(), n * 8);
  // Atomically, so ParaView never reads half a file of a running simulation.
  return try_write_file_atomically(path, [&](std::ostream& f) {
    f << file_head("PolyData", &a) << "<PolyData>\n" << field_data(time, o.provenance)
      << "<Piece NumberOfPoints=\"" << n << "\" NumberOfVerts=\"" << n
      << "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
      << "<PointData Scalars=\"radius\" Vectors=\"velocity\">\n" << point_data
      << "</PointData>\n<Points>\n" << points << "</Points>\n<Verts>\n" << verts
      << "</Verts>\n</Piece>\n</PolyData>\n";
    a.write(f);
    f << "</VTKFile>\n";
  });
}

bool write_pvd(const std::string& path, const std::vector<PvdEntry>& entries) {
  return try_write_file_atomically(path, [&](std::ostream& f) {
    f << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
    for (const auto& e : entries)
      f << fmt::format("  <DataSet timestep=\"{}\" group=\"\" part=\"{}\" file=\"{}\"/>\n", e.time,
                       e.part, e.file);
    f << "</Collection>\n</VTKFile>\n";
  });
}

bool write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& entries) {
  std::vector<PvdEntry> e;
  for (const auto& [t, file] : entries) e.push_back({t, file, 0});
  return write_pvd(path, e);
}

bool write_polygons_vtp(const std::string& path, const std::vector<double>& points,
                        const std::vector<long>& connectivity, const std::vector<long>& offsets,
                        const std::vector<CellArray>& cell_data, const VtkOptions& o) {
  return try_write_file_atomically(path, [&](std::ostream& f) {
    f << file_head("PolyData", nullptr) << "<PolyData>\n" << field_data(NAN, o.provenance)
      << "<Piece NumberOfPoints=\"" << points.size() / 3
      << "\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\""
      << offsets.size() << "\">\n<CellData>\n";
    for (const auto& a : cell_data) ascii_array(f, "Float64", a.name, a.components, a.values);
    f << "</CellData>\n<Points>\n";
    ascii_array(f, "Float64", "", 3, points);
    f << "</Points>\n<Polys>\n";
    ascii_array(f, "Int64", "connectivity", 1, connectivity);
    ascii_array(f, "Int64", "offsets", 1, offsets);
    f << "</Polys>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  });
}

bool write_image_vti(const std::string& path, const ImageGrid& g,
                     const std::vector<CellArray>& cell_data, double time, const VtkOptions& o) {
  AppendedData a(o.zlib);
  std::string arrays;
  for (const auto& c : cell_data)
    arrays += a.add(c.name, "Float64", c.components, c.values.data(), c.values.size() * sizeof(double));
  const auto extent = fmt::format("0 {} 0 {} 0 {}", g.cells[0], g.cells[1], g.cells[2]);
  return try_write_file_atomically(path, [&](std::ostream& f) {
    f << file_head("ImageData", &a)
      << fmt::format("<ImageData WholeExtent=\"{}\" Origin=\"{:.17g} {:.17g} {:.17g}\" "
                     "Spacing=\"{:.17g} {:.17g} {:.17g}\">\n",
                     extent, g.origin[0], g.origin[1], g.origin[2], g.spacing[0], g.spacing[1],
                     g.spacing[2])
      << field_data(time, o.provenance) << "<Piece Extent=\"" << extent << "\">\n<CellData>\n"
      << arrays << "</CellData>\n</Piece>\n</ImageData>\n";
    a.write(f);
    f << "</VTKFile>\n";
  });
}

bool write_cell_frame_vtp(const std::string& path, const Box& box, double half_gap, double time,
                          const VtkOptions& o) {
  const double x0 = box.lo[0], x1 = box.hi[0], y0 = box.lo[1], y1 = box.hi[1];
  const double h = half_gap;
  // Corners: 0-3 bottom (z = -h), 4-7 top (z = +h), counter-clockwise.
  const std::vector<double> pts = {x0, y0, -h, x1, y0, -h, x1, y1, -h, x0, y1, -h,
                                   x0, y0, h,  x1, y0, h,  x1, y1, h,  x0, y1, h};
  const std::vector<long> line_conn = {0, 1, 1, 2, 2, 3, 3, 0, 4, 5, 5, 6,
                                       6, 7, 7, 4, 0, 4, 1, 5, 2, 6, 3, 7};
  std::vector<long> line_offs;
  for (long k = 1; k <= 12; ++k) line_offs.push_back(2 * k);
  const std::vector<long> poly_conn = {4, 5, 6, 7, 0, 1, 2, 3}, poly_offs = {4, 8};
  // Cells: the 12 lines first, then the 2 polygons (VTK's order for PolyData).
  std::vector<double> part(12, 0.0);
  part.push_back(1.0);
  part.push_back(2.0);
  return try_write_file_atomically(path, [&](std::ostream& f) {
    f << file_head("PolyData", nullptr) << "<PolyData>\n" << field_data(time, o.provenance)
      << "<Piece NumberOfPoints=\"8\" NumberOfVerts=\"0\" NumberOfLines=\"12\" "
         "NumberOfStrips=\"0\" NumberOfPolys=\"2\">\n<CellData Scalars=\"part\">\n";
    ascii_array(f, "Float64", "part", 1, part);
    f << "</CellData>\n<Points>\n";
    ascii_array(f, "Float64", "", 3, pts);
    f << "</Points>\n<Lines>\n";
    ascii_array(f, "Int64", "connectivity", 1, line_conn);
    ascii_array(f, "Int64", "offsets", 1, line_offs);
    f << "</Lines>\n<Polys>\n";
    ascii_array(f, "Int64", "connectivity", 1, poly_conn);
    ascii_array(f, "Int64", "offsets", 1, poly_offs);
    f << "</Polys>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  });
}

}  // namespace granlift::io

#include "io/vtk.hpp"

#include <bit>
#include <cstdint>
#include <ostream>

#include <fmt/format.h>

#include "io/atomic_file.hpp"

namespace granlift::io {

namespace {

const char* byte_order() {
  return std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian";
}

}  // namespace

bool write_particles_vtp(const std::string& path, const Particles& p, double time) {
  const std::uint64_t n = p.size();
  // Arrays in the appended block, in the order declared below.
  struct Arr {
    const char* name;
    const char* type;
    int comps;
    std::uint64_t bytes;
  };
  const std::uint64_t f64 = 8;
  const std::vector<Arr> arrays = {
      {"points", "Float64", 3, 3 * n * f64}, {"radius", "Float64", 1, n * f64},
      {"velocity", "Float64", 3, 3 * n * f64}, {"angular_velocity", "Float64", 3, 3 * n * f64},
      {"force", "Float64", 3, 3 * n * f64},   {"kind", "UInt8", 1, n},
      {"tag", "UInt32", 1, 4 * n},
      {"connectivity", "Int64", 1, n * 8},     {"offsets", "Int64", 1, n * 8}};
  // Atomically, so ParaView never reads half a file of a running simulation.
  return try_write_file_atomically(path, [&](std::ostream& f) {
    std::vector<std::uint64_t> offset(arrays.size());
    std::uint64_t o = 0;
    for (std::size_t a = 0; a < arrays.size(); ++a) {
      offset[a] = o;
      o += 8 + arrays[a].bytes;
    }
    f << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"" << byte_order()
      << "\" header_type=\"UInt64\">\n<PolyData>\n"
      << "<FieldData><DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" "
         "format=\"ascii\">"
      << fmt::format("{:.17g}", time) << "</DataArray></FieldData>\n"
      << "<Piece NumberOfPoints=\"" << n << "\" NumberOfVerts=\"" << n
      << "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
    auto decl = [&](std::size_t a) {
      f << "<DataArray type=\"" << arrays[a].type << "\" Name=\"" << arrays[a].name
        << "\" NumberOfComponents=\"" << arrays[a].comps << "\" format=\"appended\" offset=\""
        << offset[a] << "\"/>\n";
    };
    f << "<PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
    for (std::size_t a = 1; a <= 6; ++a) decl(a);
    f << "</PointData>\n<Points>\n";
    decl(0);
    f << "</Points>\n<Verts>\n";
    decl(7);
    decl(8);
    f << "</Verts>\n</Piece>\n</PolyData>\n<AppendedData encoding=\"raw\">\n_";
    auto raw = [&](const void* data, std::uint64_t bytes) {
      f.write(reinterpret_cast<const char*>(&bytes), sizeof bytes);
      f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(bytes));
    };
    auto triple = [&](const std::vector<double>& a, const std::vector<double>& b,
                      const std::vector<double>& c) {
      std::vector<double> v(3 * n);
      for (std::uint64_t i = 0; i < n; ++i) {
        v[3 * i] = a[i];
        v[3 * i + 1] = b[i];
        v[3 * i + 2] = c[i];
      }
      raw(v.data(), v.size() * f64);
    };
    triple(p.x, p.y, p.z);
    raw(p.radius.data(), n * f64);
    triple(p.vx, p.vy, p.vz);
    triple(p.wx, p.wy, p.wz);
    triple(p.fx, p.fy, p.fz);
    raw(p.kind.data(), n);
    raw(p.tag.data(), 4 * n);
    std::vector<std::int64_t> conn(n), offs(n);
    for (std::uint64_t i = 0; i < n; ++i) {
      conn[i] = static_cast<std::int64_t>(i);
      offs[i] = static_cast<std::int64_t>(i + 1);
    }
    raw(conn.data(), n * 8);
    raw(offs.data(), n * 8);
    f << "\n</AppendedData>\n</VTKFile>\n";
  });
}

bool write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& entries) {
  return try_write_file_atomically(path, [&](std::ostream& f) {
    f << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
    for (const auto& [t, file] : entries)
      f << fmt::format("  <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>\n", t, file);
    f << "</Collection>\n</VTKFile>\n";
  });
}

bool write_polygons_vtp(const std::string& path, const std::vector<double>& points,
                        const std::vector<long>& connectivity, const std::vector<long>& offsets,
                        const std::vector<CellArray>& cell_data) {
  return try_write_file_atomically(path, [&](std::ostream& f) {
    f << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\""
      << byte_order() << "\">\n<PolyData>\n<Piece NumberOfPoints=\"" << points.size() / 3
      << "\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\""
      << offsets.size() << "\">\n<CellData>\n";
    for (const auto& a : cell_data) {
      f << "<DataArray type=\"Float64\" Name=\"" << a.name << "\" NumberOfComponents=\""
        << a.components << "\" format=\"ascii\">\n";
      for (double v : a.values) f << fmt::format("{:.10g} ", v);
      f << "\n</DataArray>\n";
    }
    f << "</CellData>\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" "
         "format=\"ascii\">\n";
    for (double v : points) f << fmt::format("{:.10g} ", v);
    f << "\n</DataArray>\n</Points>\n<Polys>\n<DataArray type=\"Int64\" Name=\"connectivity\" "
         "format=\"ascii\">\n";
    for (long v : connectivity) f << v << ' ';
    f << "\n</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
    for (long v : offsets) f << v << ' ';
    f << "\n</DataArray>\n</Polys>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  });
}

}  // namespace granlift::io

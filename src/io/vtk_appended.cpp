#include "io/vtk_appended.hpp"

#include <zlib.h>

#include <bit>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

namespace granlift::io {

namespace {

void append_u64(std::string& s, std::uint64_t v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof v);
}

}  // namespace

std::string AppendedData::add(std::string_view name, std::string_view type, int components,
                              const void* data, std::uint64_t bytes) {
  const std::uint64_t offset = blob_.size();
  if (!zlib_) {
    append_u64(blob_, bytes);
    blob_.append(static_cast<const char*>(data), bytes);
  } else if (bytes == 0) {
    append_u64(blob_, 0);  // no blocks
    append_u64(blob_, 0);
    append_u64(blob_, 0);
  } else {
    // One block holding the whole array.
    uLongf packed = compressBound(static_cast<uLong>(bytes));
    std::vector<Bytef> out(packed);
    if (compress2(out.data(), &packed, static_cast<const Bytef*>(data), static_cast<uLong>(bytes),
                  Z_DEFAULT_COMPRESSION) != Z_OK)
      throw std::runtime_error(fmt::format("zlib could not compress the VTK array {}", name));
    append_u64(blob_, 1);
    append_u64(blob_, bytes);
    append_u64(blob_, bytes);
    append_u64(blob_, packed);
    blob_.append(reinterpret_cast<const char*>(out.data()), packed);
  }
  return fmt::format("<DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"appended\" "
                     "offset=\"{}\"/>\n",
                     type, name, components, offset);
}

std::string AppendedData::compressor_attribute() const {
  return zlib_ ? " compressor=\"vtkZLibDataCompressor\"" : "";
}

void AppendedData::write(std::ostream& f) const {
  f << "<AppendedData encoding=\"raw\">\n_";
  f.write(blob_.data(), static_cast<std::streamsize>(blob_.size()));
  f << "\n</AppendedData>\n";
}

std::string field_data(double time, const std::string& provenance) {
  std::string s = "<FieldData>\n";
  if (std::isfinite(time))
    s += fmt::format("<DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" "
                     "format=\"ascii\">{:.17g}</DataArray>\n",
                     time);
  if (!provenance.empty()) {
    // A vtkStringArray in ASCII: the bytes as numbers, the string ended by 0.
    s += "<Array type=\"String\" Name=\"provenance\" NumberOfTuples=\"1\" format=\"ascii\">";
    for (unsigned char c : provenance) s += fmt::format("{} ", static_cast<int>(c));
    s += "0</Array>\n";
  }
  return s + "</FieldData>\n";
}

const char* vtk_byte_order() {
  return std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian";
}

}  // namespace granlift::io

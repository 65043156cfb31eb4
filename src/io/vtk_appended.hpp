#pragma once
// The binary parts of a VTK XML file ("VTK File Formats", vtk.org): the
// appended block of arrays, raw or zlib-compressed (vtkZLibDataCompressor:
// a UInt64 header [blocks, block size, last block size, compressed sizes...]
// before the deflated bytes), and the FieldData element that carries the
// time and the provenance (io/provenance.hpp) as a string array.
#include <cstdint>
#include <ostream>
#include <string>
#include <string_view>

namespace granlift::io {

class AppendedData {
 public:
  explicit AppendedData(bool zlib) : zlib_(zlib) {}
  // Appends an array and returns its <DataArray .../> declaration.
  std::string add(std::string_view name, std::string_view type, int components, const void* data,
                  std::uint64_t bytes);
  // The VTKFile attribute naming the compressor ("" when raw).
  std::string compressor_attribute() const;
  // The <AppendedData> element with every array added.
  void write(std::ostream& f) const;

 private:
  bool zlib_;
  std::string blob_;
};

// <FieldData>: TimeValue (when time is finite) and `provenance` (a JSON
// text, when not empty) as a vtkStringArray.
std::string field_data(double time, const std::string& provenance);

// The byte_order attribute of this machine.
const char* vtk_byte_order();

}  // namespace granlift::io

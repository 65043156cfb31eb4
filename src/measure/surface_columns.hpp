#pragma once
// The columns of an intruder surface map with their units, shared by the
// granular map (DIR/surface.csv, measure::SurfaceMap) and the fluid
// analogue's (DIR/fluid_surface_<u>.csv, fluid::write_surface_csv) so that
// both read the same way. theta is the polar angle from +y, phi the azimuth
// from +z towards +x; pressure is compressive > 0.
#include "io/csv_table.hpp"

namespace granlift::measure {

inline constexpr io::CsvColumn kSurfaceColumns[] = {
    {"theta", "rad"},   {"phi", "rad"},     {"nx", "1"},       {"ny", "1"},     {"nz", "1"},
    {"area", "m2"},     {"pressure", "Pa"}, {"shear_x", "Pa"}, {"shear_y", "Pa"},
    {"shear_z", "Pa"},  {"P_z", "Pa"},      {"tau_z", "Pa"},   {"sigma_z", "Pa"},
};

}  // namespace granlift::measure

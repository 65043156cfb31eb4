#pragma once
// The shear cell's current state and model as LAMMPS/LIGGGHTS see them
// (io/lammps_export.hpp): `granlift export` and `granlift bench` write it.
#include "cell/shear_cell.hpp"
#include "io/lammps_export.hpp"

namespace granlift::cell {

// The state of `cell` now (synchronised); `skin` the neighbour skin (m) the
// other code is to use. The cell must stay alive while the state is used.
io::LammpsState lammps_state(const ShearCell& cell, double skin);

}  // namespace granlift::cell

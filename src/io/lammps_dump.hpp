#pragma once
// LAMMPS `dump custom` text files (id type x y z vx vy vz radius fx fy fz),
// one file per frame, which OVITO and the LAMMPS tools (Pizza.py, the
// `read_dump` command) read. Ids and types as in io/lammps_export.hpp.
#include <cstdint>
#include <string>

#include "core/box.hpp"
#include "core/particles.hpp"

namespace granlift::io {

// Writes the frame of step `step` to `path` atomically; x and y periodic
// (box bounds "pp pp ff", z from the particles' extent). Forces are the
// last step's contact forces. Throws std::runtime_error if unwritable.
void write_lammps_dump(const std::string& path, const Particles& p, const Box& box,
                       std::uint64_t step);

}  // namespace granlift::io

#pragma once
// The shear cell's state and model for LAMMPS-family codes: a `read_data`
// file (atom_style sphere / granular: id type diameter density x y z, with
// the Velocities section) and input scripts for LIGGGHTS 3.8 (`pair_style
// gran model hertz tangential history`) and LAMMPS (`pair_style granular`,
// hertz/material + mindlin, Tsuji damping matched to the restitution), with
// the same particles, contact law, material, time step, wall motion,
// streamwise controller and neighbour skin. The walls move at the shear
// velocity with the gap fixed (phases 2-3 of docs/shear-cell.md); walls and
// the fixed intruder are frozen (`fix freeze`: infinitely heavy in the
// effective mass, as in granlift and LIGGGHTS' pair_gran_base.h).
//
// Atom types: 1 bed, 2 top wall, 3 bottom wall, 4 intruder; atom ids are
// the particles' tags + 1, stable across a run.
#include <string>

#include "contact/material.hpp"
#include "core/box.hpp"
#include "core/particles.hpp"

namespace granlift::io {

struct LammpsState {
  const Particles* particles = nullptr;
  Box box;                          // x, y periodic; z from the particles
  double time = 0;                  // s, simulated time of the state
  double time_step = 1e-5;          // s
  double top_wall_velocity = 0;     // m/s along x (gamma0 z_top + u0)
  double bottom_wall_velocity = 0;  // m/s along x (-gamma0 z_top + u0)
  contact::Material material;
  // The controller force K_s (gamma0 z + u0 - u_x) on bed particles beyond
  // exclusion_radius (m) from the intruder at the origin.
  double controller_gain = 0;       // K_s, kg/s
  double shear_rate = 0;            // gamma0, 1/s
  double u0 = 0;                    // m/s
  double exclusion_radius = 0;      // m
  double skin = 0;                  // m, neighbour skin
};

// The restitution e' for LAMMPS' `damping tsuji` that gives the normal
// damping of restitution e in LIGGGHTS' hertz model (lammps_export.cpp).
double tsuji_equivalent_restitution(double e);

// The LAMMPS atom type of particle i (see above).
int lammps_type(const Particles& p, std::size_t i);

// DIR/<name>: the read_data file. Throws std::runtime_error if unwritable.
void write_lammps_data(const std::string& path, const LammpsState& s);

// `run_lines`: the script's closing lines (e.g. "run 1000\n").
void write_liggghts_input(const std::string& path, const LammpsState& s,
                          const std::string& data_file, const std::string& run_lines);
void write_lammps_input(const std::string& path, const LammpsState& s,
                        const std::string& data_file, const std::string& run_lines);

}  // namespace granlift::io

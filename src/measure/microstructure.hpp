#pragma once
// The microstructure outputs of a run (He et al., JFM, §3.4-3.5):
// the intruder surface stress maps (every step of the measure phase), the
// xz flow field (every sample of the measure phase) with its pathlines,
// the ParaView particle snapshots (every output.snapshot_interval, all
// phases) and the LAMMPS dumps (every output.dump_interval, all phases). run_case owns one, feeds it after each step, stores its state
// in the checkpoint and asks it to write its files at the end.
#include <cstdint>
#include <string>
#include <vector>

#include "contact/material.hpp"
#include "contact/pair_forces.hpp"
#include "core/box.hpp"
#include "core/particles.hpp"
#include "io/vtk.hpp"
#include "measure/flow_field.hpp"
#include "measure/neighbourhood.hpp"
#include "measure/surface_map.hpp"
#include "neighbor/verlet_list.hpp"

namespace granlift::measure {

struct MicrostructureSettings {
  std::string out_dir;
  int surface_bins = 400;
  double intruder_radius = 0.0075;  // m
  FlowFieldSettings field;
  std::uint64_t snapshot_every = 0;  // steps; 0 = no snapshots
  std::uint64_t dump_every = 0;      // steps between LAMMPS dumps (dumps/); 0 = none
  io::VtkOptions vtk;                // compression and provenance of the ParaView files
  double dt = 1e-5;                  // s, time step (snapshot times)
  // Pathlines (fig 9): seeds every `path_spacing` in |z| <= path_z_max,
  // points every 0.05 s / 5 (the figure marks every 0.05 s), at most
  // path_t_max seconds per line.
  double path_spacing = 0.0025, path_z_max = 0.03, path_t_max = 20.0, path_dt = 0.01;
};

class Microstructure {
 public:
  explicit Microstructure(const MicrostructureSettings& s);

  // After each step: `step` is the step count now, `phase` the phase now,
  // `sample_now` whether run_case takes a sample at this step, `half_gap`
  // the walls' planes z = +-half_gap.
  void after_step(std::uint64_t step, int phase, bool sample_now, const Particles& p,
                  const Box& box, double half_gap, const neighbor::VerletList& list,
                  const contact::MaterialTable& materials, std::size_t intruder,
                  const std::vector<contact::IntruderContact>& contacts);
  // A snapshot now if `step` is on the snapshot grid, a dump if on the dump
  // grid (also used for step 0).
  void maybe_snapshot(std::uint64_t step, const Particles& p, const Box& box, double half_gap);
  // Whether after_step reads the particles at `step` other than at sample
  // steps (a snapshot): the step must then end synchronised.
  bool observes(std::uint64_t step) const {
    return (s_.snapshot_every != 0 && step % s_.snapshot_every == 0) ||
           (s_.dump_every != 0 && step % s_.dump_every == 0);
  }
  // The pathlines of the mean field so far (pathlines.csv; the blocking
  // indicator reads them too); none before the field has samples.
  std::vector<PathPoint> pathlines() const {
    if (field_.samples() == 0) return {};
    return field_.pathlines(s_.path_spacing, s_.path_z_max, s_.path_t_max, s_.path_dt);
  }
  // DIR/surface.csv, surface.vtp, field_xz.csv, pathlines.csv (`lines`, from
  // pathlines()), and for ParaView field_xz.vti, cell.vtp (box and walls at
  // `time`) and run.pvd (snapshots: particles part 0, walls part 1; at
  // `time` the cell, part 1, and the field, part 2).
  void write_outputs(double time, const Box& box, double half_gap,
                     const std::vector<PathPoint>& lines) const;
  // The surroundings' scalars of the maps so far (measure/neighbourhood.hpp),
  // with the trailing region one bed diameter `d` wide, and the blocking
  // indicator of `lines` (pathlines()).
  NeighbourhoodScalars neighbourhood(double slip_velocity, double d,
                                     const std::vector<PathPoint>& lines) const {
    auto n = neighbourhood_scalars(surface_.bins(), field_.bins(), s_.intruder_radius, d,
                                   slip_velocity);
    n.passes_over_top = passes_over_top(lines, slip_velocity);
    return n;
  }

  const SurfaceMap& surface() const { return surface_; }
  const FlowField& field() const { return field_; }

  std::string serialize() const;
  void deserialize(const std::string& bytes);

 private:
  std::vector<io::PvdEntry> snapshot_entries(std::uint64_t up_to_step) const;
  MicrostructureSettings s_;
  SurfaceMap surface_;
  FlowField field_;
};

}  // namespace granlift::measure

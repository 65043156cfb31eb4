#pragma once
// The xz flow field around the intruder (He et al. JFM §3.4, fig 9):
// time averages over the measure phase in a spanwise slab |y - y_i| <= d/2
// (minimum image) of bins in x and z relative to the intruder centre:
// mass-weighted mean velocity (u, w) relative to the intruder, packing
// fraction, and the contact (virial) pressure. Pathlines are integrated in
// the binned velocity field by the one integrator, measure/pathlines.hpp.
//
// Coarse graining: each bed sphere is represented by a fixed lattice of
// equal-volume points (spacing r/4, 256 points), so the volume, mass,
// momentum and virial of a sphere are shared among the bins in proportion
// to the part of the sphere inside each bin and inside the slab: the
// packing fraction approximates the sphere-bin intersection volume / bin
// volume (for one sphere within a few per cent, unbiased on average over
// positions), rather than "centre in bin" counting, which would leave an
// empty first layer around the intruder and quantise badly at bins of d/2.
//
// Pressure: P = -tr(sigma)/3 with the contact stress sigma = (1/V) sum_p
// sum_c r_pc (x) f_c (r_pc from the centre of particle p to the contact
// point, f_c the contact force on p; Love-Weber / per-particle virial);
// only the trace is needed, and r_pc . f_c = -c_p F_n with c_p = r_p -
// delta/2 and F_n the signed normal force. The kinetic (streaming) part
// P_kin = (1/3V) sum m |v - <v>|^2, with <v> the bin's time-mean velocity,
// is written as its own column: in this dense flow (I ~ 0.04) it is of
// order rho phi (gamma0 d)^2 ~ 1 Pa, a fraction of a per cent of P.
// Stress: the symmetric contact stress itself, compressive positive,
// s_ab = -(1/V) sum_p sum_c (r_pc,a f_c,b + r_pc,b f_c,a) / 2, with
// r_pc = -c_p n (n the unit normal from the partner to p), so that
// P = (s_xx + s_yy + s_zz) / 3; s_xz is the shear stress of the flow (the
// walls move along x and are stacked along z).
// The pair forces are recomputed from the neighbour list with the engine's
// contact law (contact::hertz_mindlin) on a copy of the stored history and
// dt = 0, i.e. the force of the current positions, velocities and
// tangential springs, without touching the simulation's state.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "contact/material.hpp"
#include "core/box.hpp"
#include "core/particles.hpp"
#include "io/vtk.hpp"
#include "measure/pathlines.hpp"
#include "neighbor/verlet_list.hpp"

namespace granlift::measure {

struct FlowFieldSettings {
  double bin = 0.0025;          // m, square xz bins (output.field_bin * d)
  double slab_half_width = 0.0025;  // m, |y - y_i| <= this (d/2)
  double length = 0.1;          // m, periodic streamwise box length l_x
  double half_height = 0.1;     // m, field covers |z - z_i| <= this
};

struct FieldBin {
  double x = 0, z = 0;         // bin centre relative to the intruder, m
  double u = 0, w = 0;         // mass-weighted mean velocity relative to the intruder, m/s
  double packing_fraction = 0;
  double pressure = 0;         // Pa, contact virial, compressive positive
  double pressure_kinetic = 0; // Pa, velocity fluctuations about the bin's mean velocity
  // Pa, contact stress, compressive positive, in ParaView's symmetric-tensor
  // order xx, yy, zz, xy, yz, xz; NaN when the stress was not recorded over
  // every sample (a run resumed from a checkpoint written before it was).
  std::array<double, 6> stress{};
  std::uint64_t samples = 0;   // samples in which the bin held bed material
};

class FlowField {
 public:
  FlowField() = default;
  explicit FlowField(const FlowFieldSettings& s);

  // One sample of the current state. `intruder` is the intruder's index;
  // bed particles (Kind::Bed) carry the field, walls and the intruder do
  // not (their contacts with bed particles do count in the bed particles'
  // virial).
  void sample(const Particles& p, const Box& box, const neighbor::VerletList& list,
              const contact::MaterialTable& materials, std::size_t intruder);

  int nx() const { return nx_; }
  int nz() const { return nz_; }
  double bin_dx() const { return dx_; }
  double bin_dz() const { return dz_; }
  std::uint64_t samples() const { return samples_; }
  std::vector<FieldBin> bins() const;  // row-major, x fastest

  // Pathlines (measure/pathlines.hpp) in the bilinearly interpolated mean
  // velocity, periodic in x with edges x = -+l_x/2; a bin without material
  // (the intruder, a void) has no velocity and ends a line. Seeds every
  // `spacing` in |z| <= z_max, points every `dt`, at most t_max seconds per
  // line (the fields of PathlineSeeding); none before the first sample.
  std::vector<PathPoint> pathlines(double spacing, double z_max, double t_max, double dt) const;

  // DIR/field_xz.csv and DIR/pathlines.csv, each with its units sidecar.
  void write_csv(const std::string& path) const;
  // The same field for ParaView (ImageData, cell data per bin: velocity
  // (u, 0, w) relative to the intruder, packing_fraction, pressure,
  // pressure_kinetic, stress (6 components, symmetric tensor), samples), in
  // coordinates relative to the intruder
  // centre, the slab |y| <= slab_half_width one cell thick.
  void write_vti(const std::string& path, double time, const io::VtkOptions& o) const;
  static void write_pathlines(const std::string& path, const std::vector<PathPoint>& lines);

  std::string serialize() const;
  void deserialize(const std::string& bytes);

 private:
  bool velocity_at(double x, double z, double& u, double& w) const;
  FlowFieldSettings s_;
  int nx_ = 0, nz_ = 0;
  double dx_ = 0, dz_ = 0;
  std::uint64_t samples_ = 0;
  // Samples that recorded the stress tensor (all of them, except in a run
  // resumed from a checkpoint without it).
  std::uint64_t stress_samples_ = 0;
  // Per bin: volume, mass, x/z/y momentum (m^3, kg, kg m/s), trace virial
  // sum r.f (N m), samples with material, sum m |v|^2 (J x 2).
  std::vector<double> vol_, mass_, mu_, mw_, virial_, seen_, mv_, mvv_;
  // Per bin: the symmetric virial sum (r_a f_b + r_b f_a)/2 (N m), in the
  // order of FieldBin::stress.
  std::array<std::vector<double>, 6> virial_tensor_;
  // Scratch, not state: the unit-sphere lattice and per-particle virials.
  std::vector<std::array<double, 3>> lattice_;
  std::vector<double> w_scratch_;
  std::vector<std::array<double, 6>> w6_scratch_;
  std::vector<std::uint8_t> in_slab_;
};

}  // namespace granlift::measure

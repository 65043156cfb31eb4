#pragma once
// The paper's shear cell (He et al., Methods): a gravity-free bed between
// two rough walls of frozen random particles moving at gamma0 z_wall + u0,
// periodic in x and y, with an intruder at the origin. Phase 1 holds the
// walls at pressure P0, phase 2 freezes the gap at its time-averaged value
// (fixed volume) and lets the flow settle, phase 3 measures.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "control/streamwise_controller.hpp"
#include "control/wall_servo.hpp"
#include "integrate/simulation.hpp"
#include "io/case.hpp"
#include "measure/timeseries.hpp"

namespace granlift::cell {

struct CellCounts {
  std::size_t bed = 0, wall = 0, total = 0;
};

// Derived scales of a case (SI): what `granlift info` prints and
// summary.json records.
struct CellScales {
  double d = 0, d_i = 0;
  double inertial_number = 0, mu_I = 0, viscosity = 0;
  double controller_gain = 0;  // K_s, kg/s
  double rayleigh_time = 0;    // of the smallest bed particle, s
  double lift_scale = 0;       // P0 (d_i + d)^2 / 4, N
  double slip_scale = 0;       // gamma0 (d_i + d), m/s
  double length = 0, width = 0, height = 0;  // m
};
CellScales cell_scales(const io::CaseSpec& c);

// Neighbour-list skins of the cell, in mean bed diameters d (shear_cell.cpp):
// the cell search's and the contact list's (two-level list).
inline constexpr double kSkinPerDiameter = 0.1;
inline constexpr double kContactSkinPerDiameter = 0.012;

class ShearCell {
 public:
  explicit ShearCell(const io::CaseSpec& c);

  const io::CaseSpec& spec() const { return spec_; }
  const CellCounts& counts() const { return counts_; }
  const CellScales& scales() const { return scales_; }
  integrate::Simulation& sim() { return sim_; }
  const integrate::Simulation& sim() const { return sim_; }

  double total_time() const;
  int phase() const;  // of the current time
  std::uint64_t total_steps() const;

  // Advances one time step with all boundary conditions and controllers.
  // With sync = false the step is fused with the start of the next one
  // (Simulation::step): faster, but nothing may observe the cell until a
  // step with sync = true; sample() and write_checkpoint() refuse to.
  void step(bool sync = true);
  // `steps` steps, all fused but the last.
  void advance(std::uint64_t steps);

  // Bed particles whose centres are among the wall particles (|z| between
  // the inner layer's plane h and h + 1.9 d) and beyond both layers (leaked
  // through holes of the random walls: they no longer take part). A
  // healthy cell has none beyond; a few in the walls' pockets are normal.
  struct WallLeaks {
    std::size_t in_walls = 0, beyond = 0;
  };
  WallLeaks wall_leaks() const;
  // The observables now.
  measure::Sample sample() const;

  // Checkpoint: the whole state, so that a resumed run continues bitwise.
  // `extra`: opaque bytes stored after the samples (the microstructure
  // accumulators of run_case, issue 6); read back into *extra if given.
  void write_checkpoint(const std::string& path, const std::vector<measure::Sample>& samples,
                        const std::string& extra = {}) const;
  void read_checkpoint(const std::string& path, std::vector<measure::Sample>& samples,
                       std::string* extra = nullptr);

  std::size_t intruder_index() const { return intruder_; }

 private:
  void build_bed_and_walls();
  void refresh_indices();
  void post_force(integrate::Simulation& s);
  void require_synchronised(const char* what) const;

  io::CaseSpec spec_;
  CellScales scales_;
  CellCounts counts_;
  integrate::Simulation sim_;
  control::StreamwiseController controller_;
  control::WallPair walls_;
  std::uint32_t intruder_tag_ = 0;
  std::size_t intruder_ = 0;
  std::vector<std::uint32_t> top_, bottom_;  // wall particle indices
  // State of the phase logic.
  double gap_sum_ = 0;      // time integral of h over the averaging window
  double gap_time_ = 0;
  double target_half_gap_ = 0;
  bool gap_frozen_ = false;
  double pressure_ema_ = 0;  // running-average wall pressure during the gap trim, Pa
  // Contact force and torque on the intruder at the last force evaluation.
  double ifx_ = 0, ify_ = 0, ifz_ = 0, ity_ = 0;
  double wall_fz_top_ = 0, wall_fz_bottom_ = 0, wall_fx_top_ = 0, wall_fx_bottom_ = 0;
};

// Runs a case into `out_dir` (timeseries.csv, summary.json, checkpoint.bin),
// resuming from the checkpoint if asked. Progress goes to `progress` (one
// line, rewritten). Returns the summary JSON.
nlohmann::json run_case(const io::CaseSpec& c, const std::string& out_dir, bool resume,
                        std::function<void(const std::string&)> progress);

}  // namespace granlift::cell

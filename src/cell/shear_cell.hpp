#pragma once
// The paper's shear cell (He et al., Methods): a gravity-free bed between
// two rough walls of frozen random particles moving at gamma0 z_wall + u0,
// periodic in x and y, with an intruder at the origin. The walls follow the
// wall protocol (control/wall_protocol.hpp): pressure P0, then fixed volume.
// This class steps the cell with its boundary conditions and controllers,
// samples it, and checkpoints it (cell/checkpoint.hpp). Under MPI
// (sim().decomposition set) every rank holds one; step, sample, wall_leaks
// and the checkpoint's reading and writing are collective (every rank calls
// them), the sums over particles are reduced across the ranks.
#include <cstdint>
#include <string>
#include <vector>

#include "cell/geometry.hpp"
#include "cell/scales.hpp"
#include "control/streamwise_controller.hpp"
#include "control/wall_protocol.hpp"
#include "integrate/simulation.hpp"
#include "io/case.hpp"
#include "measure/timeseries.hpp"

namespace granlift::cell {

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
  // Lengthens (or shortens) the measure phase (adaptive averaging, resume).
  void set_measure_time(double t);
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
  // `extra`: opaque bytes stored after the samples (run_case's measurement
  // accumulators); read back into *extra if given. Reading refuses a
  // damaged file, or one of another case (only run.measure_time and, see
  // below, run.threads may differ).
  void write_checkpoint(const std::string& path, const std::vector<measure::Sample>& samples,
                        const std::string& extra = {}) const;
  // A checkpoint written with another thread count than this process's
  // (omp_get_max_threads) is refused unless `allow_other_threads`: the sums
  // of the force sweep then go in another order, and the continued run is
  // no longer bitwise the uninterrupted one.
  void read_checkpoint(const std::string& path, std::vector<measure::Sample>& samples,
                       std::string* extra = nullptr, bool allow_other_threads = false);
  // The thread count of the checkpoint read last (0: none read).
  int checkpoint_threads() const { return checkpoint_threads_; }

  std::size_t intruder_index() const { return intruder_; }
  // After read_checkpoint under MPI: whether the checkpoint was written
  // with this rank grid (then the run continues bitwise).
  bool decomposition_matches() const { return decomposition_matches_; }
  const control::WallProtocol& wall_protocol() const { return protocol_; }

 private:
  void refresh_indices();
  void post_force(integrate::Simulation& s);
  void require_synchronised(const char* what) const;

  io::CaseSpec spec_;
  CellScales scales_;
  CellCounts counts_;
  integrate::Simulation sim_;
  control::StreamwiseController controller_;
  control::WallProtocol protocol_;
  std::size_t intruder_ = 0;
  std::vector<std::uint32_t> top_, bottom_;  // wall particle indices
  // Contact force and torque on the intruder at the last force evaluation.
  double ifx_ = 0, ify_ = 0, ifz_ = 0, ity_ = 0;
  double wall_fz_top_ = 0, wall_fz_bottom_ = 0, wall_fx_top_ = 0, wall_fx_bottom_ = 0;
  bool decomposition_matches_ = false;
  int checkpoint_threads_ = 0;
};

}  // namespace granlift::cell

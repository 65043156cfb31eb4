#pragma once
// Health checks of a running shear cell (thresholds: io/case_limits.hpp):
// every particle's position, velocity, spin and force finite, the walls'
// gap and speed finite and the gap open, no particle escaped (far beyond a wall, or far
// outside a periodic side), no contact overlapping by more than a fraction
// of the smaller radius. One pass over the particles and the contact pairs:
// run_case calls it every limits::kHealthCheckSteps steps and before every
// checkpoint, so that a checkpoint on disk is always of a healthy state.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include "cell/shear_cell.hpp"

namespace granlift::cell {

// The first failed check: its name ("non_finite", "walls", "escaped",
// "overlap"),
// the particle (tag; -1 for the walls' state), the step and time, and what
// was seen.
struct HealthFailure {
  std::string check;
  long long tag = -1;
  std::uint64_t step = 0;
  double time = 0;
  std::string detail;
  std::string message() const;  // one line naming all of it
};

// The cell's state must be synchronised (ShearCell::step(true)).
std::optional<HealthFailure> check_health(const ShearCell& cell);

// Thrown by run_case when a check fails.
struct HealthError : std::runtime_error {
  explicit HealthError(HealthFailure f) : std::runtime_error(f.message()), failure(std::move(f)) {}
  HealthFailure failure;
};

}  // namespace granlift::cell

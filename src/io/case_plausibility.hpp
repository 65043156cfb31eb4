#pragma once
// Checks of a resolved case against physics and the machine, before a step
// is taken (thresholds and their reasons: io/case_limits.hpp):
//   - plausibility: the expected Hertz overlap under P0, the inertial number,
//     the slip against the walls' speed, the time step against the collision
//     time at the imposed speeds (the Rayleigh time is a range check of
//     validate_case). `granlift run --allow-implausible` runs such a case
//     anyway and its summary carries the findings as a warning.
//   - size: the particle count and memory, refused always.
#include <string>
#include <vector>

#include "io/case.hpp"

namespace granlift::io {

// One out-of-range number: the key it comes from, the number, the limit and
// why, in one sentence.
struct PlausibilityFinding {
  std::string key;
  std::string message;
};

// Everything implausible about `c` (empty when it is plausible).
std::vector<PlausibilityFinding> plausibility_findings(const CaseSpec& c);
// Throws CaseError with every finding when there is one.
void check_plausibility(const CaseSpec& c);

// The particle counts of a case estimated from its keys alone (the cell
// builds about as many: cell/geometry.cpp): the bed at
// theory::kDefaultPackingFraction, about one wall particle per d^2 of each
// wall's two layers' area.
struct ParticleEstimate {
  double bed = 0, wall = 0, total = 0;
};
ParticleEstimate estimate_particles(const CaseSpec& c);

// Memory of a cell of `particles` with `pairs` contact-list pairs and
// `candidates` candidate pairs on `threads` threads, bytes: the particle
// arrays (19 doubles and 7 bytes each), the contact list (partner, owner,
// candidate index, 24-byte history) and its spare copy, the candidates
// (partner, slot), the reference positions of both list levels, and the
// per-thread force buffers.
double cell_memory_bytes(double particles, double pairs, double candidates, int threads);
// The same from the estimated counts, with the contact and candidate pairs
// per particle of a dense bed (3 and 5, the paper's R = 1 cell).
double estimate_memory_bytes(const CaseSpec& c, int threads);

// Throws CaseError naming the domain keys, the particle and memory estimates
// and the machine's memory when the case cannot fit.
void check_case_size(const CaseSpec& c, int threads);

}  // namespace granlift::io

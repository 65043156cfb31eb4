#pragma once
// What a case costs to run at a nominal speed, for the dry-run table and the
// sweep's ETA (docs/studies.md gives the formulas).
#include <string>

#include "io/case.hpp"

namespace granlift::study {

struct CostEstimate {
  double bed_particles = 0;    // phi (V_box - V_intruder) / (pi <d^3> / 6)
  double wall_particles = 0;   // 2 l_x l_y / d^2
  double particles = 0;        // bed + wall + 1 (the intruder)
  double steps = 0;            // (pressure + settle + measure time) / dt
  double particle_steps = 0;   // particles * steps
  double seconds = 0;          // particle_steps / rate
};
inline constexpr double kDefaultRate = 2e6;  // particle-steps per second
// phi is the bed packing fraction theory::kDefaultPackingFraction (paper Sec. 3.3).
CostEstimate estimate_cost(const io::CaseSpec& c, double rate = kDefaultRate);

// "1h 02m 05s" / "3m 12s" / "45s".
std::string format_duration(double seconds);

}  // namespace granlift::study

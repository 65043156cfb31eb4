#include "io/case_plausibility.hpp"

#include <unistd.h>

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "contact/hertz_mindlin.hpp"
#include "contact/material.hpp"
#include "io/case_limits.hpp"
#include "theory/fluid_lift.hpp"
#include "theory/granular_scaling.hpp"

namespace granlift::io {

namespace {

// The smallest bed particles' pair (the shortest contact): radius, reduced
// radius, reduced mass, effective Young's modulus.
struct SmallestPair {
  double r = 0, reff = 0, meff = 0, youngs_eff = 0;
};
SmallestPair smallest_pair(const CaseSpec& c) {
  SmallestPair s;
  s.r = 0.5 * c.bed.diameter * (1 - c.bed.polydispersity);
  const double m = c.bed.density * 4.0 / 3.0 * std::numbers::pi * s.r * s.r * s.r;
  s.reff = 0.5 * s.r;
  s.meff = 0.5 * m;
  s.youngs_eff = contact::effective_youngs(c.material, c.material);
  return s;
}

std::string g4(double v) { return fmt::format("{:.4g}", v); }

}  // namespace

std::vector<PlausibilityFinding> plausibility_findings(const CaseSpec& c) {
  namespace L = limits;
  std::vector<PlausibilityFinding> out;
  const double d = c.bed.diameter, di = c.intruder_diameter(), P0 = c.flow.pressure;
  const double g0 = c.flow.shear_rate, us = std::abs(c.flow.slip_velocity);

  // Expected overlap: a contact carries F = P0 d^2; Hertz, F = (4/3) Y*
  // sqrt(R*) delta^(3/2) with R* = d/4, gives delta/d = (3 P0 / (2 Y*))^(2/3).
  const double youngs_eff = contact::effective_youngs(c.material, c.material);
  const double overlap = std::pow(1.5 * P0 / youngs_eff, 2.0 / 3.0);
  if (!(overlap <= L::kMaxExpectedOverlap))
    out.push_back({"flow.pressure",
                   fmt::format("flow.pressure = {} Pa with material.youngs_modulus = {} Pa: the "
                               "expected contact overlap (3 P0 / (2 Y*))^(2/3) = {} d is above {} d, "
                               "where the Hertz contact law (a small-strain law) stops describing "
                               "the particles; lower the pressure or stiffen the material",
                               g4(P0), g4(c.material.youngs_modulus), g4(overlap),
                               L::kMaxExpectedOverlap)});

  const double I = theory::inertial_number(g0, d, P0, c.bed.density);
  if (!(I <= L::kMaxInertialNumber))
    out.push_back({"flow.shear_rate",
                   fmt::format("flow.shear_rate = {} 1/s with flow.pressure = {} Pa: the inertial "
                               "number I = gamma0 d / sqrt(P0/rho) = {} is above {}: a granular gas, "
                               "not the dense flow (I < 0.5) of the paper's scalings",
                               g4(g0), g4(P0), g4(I), L::kMaxInertialNumber)});

  const double h = 0.5 * c.domain.height * di;
  const double wall_speed = g0 * h;
  if (!(us <= L::kMaxSlipToWallSpeed * wall_speed))
    out.push_back({"flow.slip_velocity",
                   fmt::format("flow.slip_velocity = {} m/s is {} times the walls' speed gamma0 h = {} "
                               "m/s, more than {}: the bed would pass the intruder as a jet, not as "
                               "a shear flow",
                               g4(c.flow.slip_velocity), g4(us / wall_speed), g4(wall_speed),
                               L::kMaxSlipToWallSpeed)});

  const auto sp = smallest_pair(c);
  const double v_impact = us + 0.5 * g0 * (di + d);
  const double t_c = contact::hertz_contact_time(sp.youngs_eff, sp.reff, sp.meff, v_impact);
  const double steps = t_c / c.run.time_step;
  if (!(steps >= L::kMinStepsPerCollision))
    out.push_back({"run.time_step",
                   fmt::format("run.time_step = {} s: a collision of the smallest bed particles at "
                               "the imposed approach speed |u_s| + gamma0 (d_i + d)/2 = {} m/s lasts "
                               "{} s (elastic Hertz), only {} steps, fewer than {}: lower the time "
                               "step or the speeds",
                               g4(c.run.time_step), g4(v_impact), g4(t_c), g4(steps),
                               L::kMinStepsPerCollision)});
  return out;
}

void check_plausibility(const CaseSpec& c) {
  const auto f = plausibility_findings(c);
  if (f.empty()) return;
  std::string msg = "the case is physically implausible:";
  for (const auto& x : f) msg += "\n  " + x.message;
  msg += "\n(run it anyway with --allow-implausible; its summary then says so)";
  throw CaseError(msg);
}

ParticleEstimate estimate_particles(const CaseSpec& c) {
  ParticleEstimate e;
  const double d = c.bed.diameter, di = c.intruder_diameter(), p = c.bed.polydispersity;
  const double lx = c.domain.length * di, ly = c.domain.width * di, lz = c.domain.height * di;
  // <d^3> of d uniform in d(1 +- p) is d^3 (1 + p^2).
  const double mean_d3 = d * d * d * (1 + p * p);
  const double v_int = std::numbers::pi * di * di * di / 6;
  e.bed = theory::kDefaultPackingFraction * (lx * ly * lz - v_int) / (std::numbers::pi * mean_d3 / 6);
  // Each rough wall: about one particle per d^2 of wall area.
  e.wall = 2 * lx * ly / (d * d);
  e.total = e.bed + e.wall + 1;
  return e;
}

double cell_memory_bytes(double particles, double pairs, double candidates, int threads) {
  return particles * (19 * 8.0 + 7.0) + pairs * 2 * 36.0 + candidates * 8.0 +
         threads * particles * 48.0 + 6 * particles * 8.0;
}

double estimate_memory_bytes(const CaseSpec& c, int threads) {
  const double n = estimate_particles(c).total;
  return cell_memory_bytes(n, 3.0 * n, 5.0 * n, threads);
}

void check_case_size(const CaseSpec& c, int threads) {
  namespace L = limits;
  const double n = estimate_particles(c).total;
  const double mem = estimate_memory_bytes(c, threads);
  const double pages = static_cast<double>(sysconf(_SC_PHYS_PAGES));
  const double page = static_cast<double>(sysconf(_SC_PAGESIZE));
  const double machine = pages > 0 && page > 0 ? pages * page : INFINITY;
  const bool too_many = !(n <= L::kMaxParticles);
  const bool too_big = !(mem <= L::kMaxMemoryFraction * machine);
  if (!too_many && !too_big) return;
  throw CaseError(fmt::format(
      "domain.length = {}, domain.width = {}, domain.height = {} (in d_i = {} m) give about {:.3g} "
      "particles needing about {:.3g} GB of memory; {}: make the domain smaller",
      g4(c.domain.length), g4(c.domain.width), g4(c.domain.height), g4(c.intruder_diameter()), n,
      mem / 1e9,
      too_many ? fmt::format("at most {:.3g} particles can be tagged", L::kMaxParticles)
               : fmt::format("this machine has {:.3g} GB (at most {:.0f} % of it is used)",
                             machine / 1e9, 100 * L::kMaxMemoryFraction)));
}

}  // namespace granlift::io

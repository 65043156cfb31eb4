#pragma once
// The thresholds of granlift's physical checks, in one place, each with why:
// the plausibility and size checks of a case before its first step
// (io/case_plausibility.hpp), the health checks of a running cell
// (cell/health.hpp) and the warnings of its summary (cell/summary.hpp).
// The paper's base case (He et al., Methods: P0 = 1000 Pa, E = 50 MPa,
// gamma0 = 5 1/s, u_s = 0.1 m/s, dt = 10 us) sits well inside every one.
#include <cstddef>
#include <cstdint>

namespace granlift::io::limits {

// ---- before the first step ------------------------------------------------

// Expected Hertz overlap of a bed contact under P0, as a fraction of d. A
// contact in a dense bed carries about F = P0 d^2; Hertz's law is a
// small-strain theory (Johnson, Contact Mechanics, §4.2) and the bed of the
// paper has delta/d = 1.4e-3. At 2 % of d the densest contacts (about ten
// times the mean force) reach the health check's overlap limit below.
inline constexpr double kMaxExpectedOverlap = 0.02;

// Inertial number I = gamma0 d / sqrt(P0/rho). Dense granular flow, and the
// mu(I) rheology the paper's scalings use, holds for I below about 0.5 (GDR
// MiDi 2004); beyond I = 1 the bed is a granular gas. The paper's I = 0.04.
inline constexpr double kMaxInertialNumber = 1.0;

// Slip velocity u_s against the walls' speed gamma0 h in the intruder's
// frame. Beyond ten times it the bed passes the intruder as a jet, not as
// the shear flow the case describes. The paper's largest is about 0.5.
inline constexpr double kMaxSlipToWallSpeed = 10.0;

// Time steps per elastic Hertz collision of the smallest bed particles at
// the imposed approach speed |u_s| + gamma0 (d_i + d)/2 (contact/hertz_mindlin.hpp).
// Velocity Verlet needs of the order of ten steps per contact to resolve it
// (fewer overshoot the overlap and inject energy); the paper has 34.
inline constexpr double kMinStepsPerCollision = 10.0;

// The largest case file read: a fully commented case is about 4 kB.
inline constexpr std::uintmax_t kMaxCaseFileBytes = 1u << 20;

// Particle memory: a case whose estimate exceeds this fraction of the
// machine's physical memory is refused before anything is allocated. The
// rest is for the operating system and the outputs.
inline constexpr double kMaxMemoryFraction = 0.8;
// Particles are tagged with 32-bit integers.
inline constexpr double kMaxParticles = 4.0e9;

// ---- while running (cell/health.hpp) -------------------------------------

// Steps between health checks: a check costs less than a fifth of a step
// (one pass over the particles and the contact pairs), so 1 % of the run.
inline constexpr std::uint64_t kHealthCheckSteps = 20;

// The largest overlap allowed, as a fraction of the smaller radius of the
// pair: ten times the densest contacts of the paper's bed (1.4 % of r);
// beyond it Hertz's small-strain law no longer describes the contact.
inline constexpr double kMaxOverlapOfRadius = 0.2;

// A particle has escaped when it is further than one gap (2h) beyond a
// wall's inner plane (the neighbour grid, which spans every particle in z,
// has then doubled), or more than half a box length outside a periodic
// side (Box::minimum_image holds within 1.5 box lengths).
inline constexpr double kEscapeGaps = 1.0;
inline constexpr double kEscapeBoxLengths = 0.5;

// ---- summary warnings (cell/summary.hpp) -----------------------------------

// Packing fraction of a sheared dense bed of frictional spheres: between
// random loose packing (0.55) and the jammed limit of the paper's
// polydisperse bed (about 0.62).
inline constexpr double kMinPackingFraction = 0.55;
inline constexpr double kMaxPackingFraction = 0.62;
// The measure phase should span a few correlation times of the lift: fewer
// effectively independent samples than this make its standard error
// itself uncertain by more than about 30 % (1/sqrt(2 n_eff)).
inline constexpr double kMinLiftIndependentSamples = 5.0;

}  // namespace granlift::io::limits

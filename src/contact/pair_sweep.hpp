#pragma once
// The bulk pair sweep, the hot loop of a step, and the instruction sets it
// is compiled for. The sweep (contact/kernels/pair_sweep.cpp) is built once
// per instruction set: for the build's baseline ("generic"), and on x86-64
// for x86-64-v3 ("avx2": AVX2, FMA) and x86-64-v4 ("avx512": AVX-512
// F/BW/CD/DQ/VL). Each ContactForces takes the widest one the CPU runs when
// it is made (or the one GRANLIFT_KERNEL names), so one portable binary
// runs the law at the vector width of the machine. Each kernel is held to
// the reference (contact/reference_forces.hpp) to round-off.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "contact/material.hpp"
#include "core/box.hpp"
#include "core/particles.hpp"
#include "neighbor/verlet_list.hpp"

namespace granlift::contact {

// Called with particle ranges [lo, hi) whose contact sums are complete
// (each particle once per compute; ranges of different threads concurrently).
using RangeFn = std::function<void(std::uint32_t lo, std::uint32_t hi)>;

// One block of the sweep: bulk pairs [k0, k1) of `list`, their forces and
// torques added in pair order to `own` (f_x, f_y, f_z, t_x, t_y, t_z, one
// array each), except that partners j >= hi go to `far` (six interleaved
// values per particle, element j - hi) when `far` is not null. Particles
// [from, hi) are handed to `finish` (if set) as soon as their sums are
// complete.
struct BulkSweep {
  const Particles* particles;
  const Box* box;
  neighbor::VerletList* list;
  const MaterialTable* materials;
  double dt;
  std::uint32_t k0, k1;
  double* own[6];
  std::uint32_t hi;
  double* far;
  std::uint32_t from;
  const RangeFn* finish;
};

struct PairKernel {
  const char* name;                     // "generic", "avx2", "avx512"
  const char* instruction_set;          // what it is compiled for, e.g. "x86-64-v3"
  void (*sweep)(const BulkSweep& block);
  // integrate::finish_free (integrate/velocity_verlet.hpp) built for this
  // instruction set: the fused kicks and drift the sweep's `finish` hands
  // each completed range to (the same bits as the baseline build's).
  void (*finish_free)(Particles& p, double dt, std::size_t lo, std::size_t hi);
};

// The kernels this binary holds, narrowest first.
const std::vector<PairKernel>& compiled_kernels();
// Those of them this CPU can run, narrowest first.
std::vector<PairKernel> supported_kernels();
// The kernel a ContactForces takes: the one the environment variable
// GRANLIFT_KERNEL names (it must be compiled in and run on this CPU, else
// std::invalid_argument naming the value and the choices), or the widest
// supported one.
const PairKernel& select_kernel();
// select_kernel().name: the kernel a run on this machine uses (for
// `granlift --version`, summary.json and the bench's JSON).
std::string kernel_name();
// The kernel of that name, if compiled in and supported (else
// std::invalid_argument naming the value and the choices).
const PairKernel& kernel_named(const std::string& name);

}  // namespace granlift::contact

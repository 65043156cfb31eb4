// The table of compiled sweep kernels and the choice among them
// (contact/pair_sweep.hpp). src/CMakeLists.txt defines
// GRANLIFT_KERNEL_AVX2 / GRANLIFT_KERNEL_AVX512 when it builds those.
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "contact/pair_sweep.hpp"

namespace granlift::contact {

namespace generic {
void sweep(const BulkSweep& block);
void finish_free(Particles& p, double dt, std::size_t lo, std::size_t hi);
}  // namespace generic
#ifdef GRANLIFT_KERNEL_AVX2
namespace avx2 {
void sweep(const BulkSweep& block);
void finish_free(Particles& p, double dt, std::size_t lo, std::size_t hi);
}  // namespace avx2
#endif
#ifdef GRANLIFT_KERNEL_AVX512
namespace avx512 {
void sweep(const BulkSweep& block);
void finish_free(Particles& p, double dt, std::size_t lo, std::size_t hi);
}  // namespace avx512
#endif

namespace {

bool cpu_runs(const PairKernel& k) {
#if defined(__x86_64__) && (defined(GRANLIFT_KERNEL_AVX2) || defined(GRANLIFT_KERNEL_AVX512))
  const std::string isa = k.instruction_set;
  __builtin_cpu_init();
  if (isa == "x86-64-v3") return __builtin_cpu_supports("x86-64-v3");
  if (isa == "x86-64-v4") return __builtin_cpu_supports("x86-64-v4");
#else
  (void)k;
#endif
  return true;  // generic: the build's own baseline
}

std::string names(const std::vector<PairKernel>& ks) {
  std::string s;
  for (const auto& k : ks) s += (s.empty() ? "" : ", ") + std::string(k.name);
  return s;
}

}  // namespace

const std::vector<PairKernel>& compiled_kernels() {
  static const std::vector<PairKernel> kernels = {
      {"generic", GRANLIFT_KERNEL_GENERIC_ISA, &generic::sweep, &generic::finish_free},
#ifdef GRANLIFT_KERNEL_AVX2
      {"avx2", "x86-64-v3", &avx2::sweep, &avx2::finish_free},
#endif
#ifdef GRANLIFT_KERNEL_AVX512
      {"avx512", "x86-64-v4", &avx512::sweep, &avx512::finish_free},
#endif
  };
  return kernels;
}

std::vector<PairKernel> supported_kernels() {
  std::vector<PairKernel> out;
  for (const auto& k : compiled_kernels())
    if (cpu_runs(k)) out.push_back(k);
  return out;
}

const PairKernel& kernel_named(const std::string& name) {
  for (const auto& k : compiled_kernels())
    if (name == k.name) {
      if (!cpu_runs(k))
        throw std::invalid_argument("kernel '" + name + "' (" + k.instruction_set +
                                    ") does not run on this CPU; it runs: " +
                                    names(supported_kernels()));
      return k;
    }
  throw std::invalid_argument("kernel '" + name + "' is not one of this build's kernels (" +
                              names(compiled_kernels()) + "; this CPU runs: " +
                              names(supported_kernels()) + ")");
}

const PairKernel& select_kernel() {
  if (const char* env = std::getenv("GRANLIFT_KERNEL"); env && *env) {
    try {
      return kernel_named(env);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("GRANLIFT_KERNEL: ") + e.what());
    }
  }
  const auto& ks = compiled_kernels();
  for (auto it = ks.rbegin(); it != ks.rend(); ++it)
    if (cpu_runs(*it)) return *it;
  return ks.front();
}

std::string kernel_name() { return select_kernel().name; }

}  // namespace granlift::contact

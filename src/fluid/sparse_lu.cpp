#include "fluid/sparse_lu.hpp"

#include <umfpack.h>

#include <string>

#include "fluid/fluid.hpp"

namespace granlift::fluid {

SparseLu::SparseLu(const Triplets& t)
    : n_(t.n), control_(UMFPACK_CONTROL), info_(UMFPACK_INFO) {
  umfpack_dl_defaults(control_.data());
  control_[UMFPACK_ORDERING] = UMFPACK_ORDERING_AMD;
  // The unsymmetric strategy (column ordering of A) needs 2-4x fewer flops
  // than the symmetric one (A + A', diagonal pivots), whose zero pressure
  // diagonal forces delayed pivots (docs/fluid.md, "Method").
  control_[UMFPACK_STRATEGY] = UMFPACK_STRATEGY_UNSYMMETRIC;

  const long nz = static_cast<long>(t.value.size());
  Ap_.assign(static_cast<size_t>(n_ + 1), 0);
  Ai_.resize(static_cast<size_t>(nz));
  Ax_.resize(static_cast<size_t>(nz));
  const long st = umfpack_dl_triplet_to_col(n_, n_, nz, t.row.data(), t.col.data(), t.value.data(), Ap_.data(),
                                            Ai_.data(), Ax_.data(), nullptr);
  if (st != UMFPACK_OK) throw FluidError("fluid: UMFPACK triplet_to_col failed, status " + std::to_string(st));
  Ai_.resize(static_cast<size_t>(Ap_.back()));
  Ax_.resize(static_cast<size_t>(Ap_.back()));

  const long ss = umfpack_dl_symbolic(n_, n_, Ap_.data(), Ai_.data(), Ax_.data(), &symbolic_, control_.data(),
                                      info_.data());
  if (ss != UMFPACK_OK) throw FluidError("fluid: UMFPACK symbolic analysis failed, status " + std::to_string(ss));
  peak_memory_bytes_ = info_[UMFPACK_PEAK_MEMORY_ESTIMATE] * info_[UMFPACK_SIZE_OF_UNIT];
  flops_ = info_[UMFPACK_FLOPS_ESTIMATE];
}

SparseLu::~SparseLu() {
  if (numeric_) umfpack_dl_free_numeric(&numeric_);
  if (symbolic_) umfpack_dl_free_symbolic(&symbolic_);
}

void SparseLu::factorise() {
  const long st = umfpack_dl_numeric(Ap_.data(), Ai_.data(), Ax_.data(), symbolic_, &numeric_, control_.data(),
                                     info_.data());
  if (st != UMFPACK_OK)
    throw FluidError("fluid: UMFPACK factorisation failed (status " + std::to_string(st) +
                     (st == UMFPACK_WARNING_singular_matrix ? ", singular matrix" : "") + ")");
}

void SparseLu::solve(const std::vector<double>& b, std::vector<double>& x) {
  const long st = umfpack_dl_solve(UMFPACK_A, Ap_.data(), Ai_.data(), Ax_.data(), x.data(), b.data(), numeric_,
                                   control_.data(), info_.data());
  if (st != UMFPACK_OK) throw FluidError("fluid: UMFPACK solve failed, status " + std::to_string(st));
}

}  // namespace granlift::fluid

#pragma once
// Sparse LU of the assembled operator: a thin wrapper of UMFPACK
// (umfpack_dl_*), unsymmetric strategy, AMD/COLAMD ordering.
#include <vector>

namespace granlift::fluid {

// Square sparse matrix as (row, column, value) triplets; duplicates add up.
struct Triplets {
  long n = 0;
  std::vector<long> row, col;
  std::vector<double> value;
};

class SparseLu {
 public:
  // Compresses the matrix and runs the symbolic analysis (ordering and the
  // memory and flop estimates); no factorisation yet. Throws FluidError.
  explicit SparseLu(const Triplets& t);
  ~SparseLu();
  SparseLu(const SparseLu&) = delete;
  SparseLu& operator=(const SparseLu&) = delete;

  long size() const { return n_; }
  long nonzeros() const { return Ap_.back(); }
  // From the symbolic analysis: peak memory of the factorisation (bytes) and
  // its flop count.
  double peak_memory_bytes() const { return peak_memory_bytes_; }
  double flops() const { return flops_; }

  // Numeric factorisation. Throws FluidError (singular matrix included).
  void factorise();
  // x = A^-1 b with the factors. Throws FluidError.
  void solve(const std::vector<double>& b, std::vector<double>& x);

 private:
  long n_ = 0;
  std::vector<long> Ap_, Ai_;
  std::vector<double> Ax_;
  void* symbolic_ = nullptr;
  void* numeric_ = nullptr;
  std::vector<double> control_, info_;
  double peak_memory_bytes_ = 0.0, flops_ = 0.0;
};

}  // namespace granlift::fluid

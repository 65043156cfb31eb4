// The solve: assemble the linear Oseen-type operator, factorise it once, and
// iterate the small term rho omega' x u' by defect correction with the
// factors (docs/fluid.md, "Method").
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "fluid/discretisation.hpp"
#include "fluid/fluid.hpp"
#include "fluid/post_processing.hpp"
#include "fluid/sparse_lu.hpp"

namespace granlift::fluid {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Effective rate against UMFPACK's symbolic flop estimate (an upper bound),
// used only for the ETA (docs/fluid.md, "Run time and memory").
constexpr double kFlopRate = 5.0e9;

Estimate symbolic_estimate(const SparseLu& lu, const GridSize& gs) {
  Estimate e;
  e.grid = gs;
  e.unknowns = lu.size();
  e.nonzeros = lu.nonzeros();
  const double matrix = static_cast<double>(e.nonzeros) * (8.0 + 8.0) * 2.5;  // A, triplets
  e.memory_bytes = lu.peak_memory_bytes() + matrix + static_cast<double>(e.unknowns) * 8.0 * 10.0;
  e.flops = lu.flops();
  e.seconds = e.flops / kFlopRate;
  return e;
}

std::string gb(double bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f GB", bytes / 1e9);
  return buf;
}

}  // namespace

Estimate estimate(const Problem& p) {
  const GridSize gs = grid_size(p);
  const Discretisation d(p, gs);
  const SparseLu lu(assemble(d).A);
  return symbolic_estimate(lu, gs);
}

Result solve(const Problem& p, const Progress& progress) {
  const auto t0 = Clock::now();
  auto report = [&](std::string_view stage, double frac, double eta) {
    if (progress) progress(stage, frac, eta);
  };
  const GridSize gs = grid_size(p);
  const Discretisation d(p, gs);
  report("assemble", 0.0, -1.0);
  const LinearSystem sys = assemble(d);
  SparseLu lu(sys.A);
  Result res;
  res.estimate = symbolic_estimate(lu, gs);
  if (res.estimate.memory_bytes > p.memory_limit) {
    throw FluidError("fluid: grid " + std::to_string(gs.n_r) + "x" + std::to_string(gs.n_theta) + "x" +
                     std::to_string(gs.n_phi) + " needs an estimated " + gb(res.estimate.memory_bytes) +
                     ", over the memory limit of " + gb(p.memory_limit) +
                     "; use a coarser grid or a higher limit");
  }
  report("factorise", 0.05, res.estimate.seconds);
  lu.factorise();

  std::vector<double> x(sys.b.size(), 0.0), rhs = sys.b, xn(x.size());
  const auto ts = Clock::now();
  lu.solve(rhs, x);
  const double t_solve = seconds_since(ts);
  res.iterations = 1;
  if (p.nonlinear && p.density > 0.0) {
    // Defect correction: A x_{n+1} = b - N(x_n), N = rho V (omega' x u')_f.
    for (int it = 1; it < p.max_iterations; ++it) {
      rhs = sys.b;
      d.for_each_row([&](const Discretisation::Row& R) {
        const double nl = R.scale * (R.wa.eval(x) * R.ua.eval(x) - R.wb.eval(x) * R.ub.eval(x));
        rhs[static_cast<size_t>(R.row)] -= nl;
      });
      lu.solve(rhs, xn);
      double dmax = 0, xmax = 0;
      for (size_t q = 0; q < x.size(); ++q) {
        dmax = std::max(dmax, std::abs(xn[q] - x[q]));
        xmax = std::max(xmax, std::abs(xn[q]));
      }
      x.swap(xn);
      res.iterations = it + 1;
      res.last_change = xmax > 0 ? dmax / xmax : 0.0;
      report("iterate", 0.9, t_solve * 2.0);
      if (res.last_change < p.tolerance) break;
      if (it + 1 == p.max_iterations)
        throw FluidError("fluid: nonlinear iteration did not converge (relative change " +
                         std::to_string(res.last_change) + ")");
    }
  }

  post_process(d, x, res);
  res.seconds = seconds_since(t0);
  report("done", 1.0, 0.0);
  return res;
}

}  // namespace granlift::fluid

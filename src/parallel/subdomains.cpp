#include "parallel/subdomains.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace granlift::parallel {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

double coordinate(const Particles& p, int axis, std::size_t i) {
  return axis == 0 ? p.x[i] : axis == 1 ? p.y[i] : p.z[i];
}
}  // namespace

int SubdomainGrid::slab(int axis, double c) const {
  const auto& cu = cuts[axis];
  return static_cast<int>(std::upper_bound(cu.begin(), cu.end(), c) - cu.begin());
}

int SubdomainGrid::owner(double x, double y, double z) const {
  return slab(0, x) + n[0] * (slab(1, y) + n[1] * slab(2, z));
}

bool SubdomainGrid::near(int r, double x, double y, double z, double reach) const {
  const int k[3] = {r % n[0], (r / n[0]) % n[1], r / (n[0] * n[1])};
  const double c[3] = {x, y, z};
  for (int a = 0; a < 3; ++a) {
    if (n[a] == 1) continue;
    const bool per = box.periodic[a];
    const double lo = k[a] == 0 ? (per ? box.lo[a] : -kInf) : cuts[a][k[a] - 1];
    const double hi = k[a] == n[a] - 1 ? (per ? box.hi[a] : kInf) : cuts[a][k[a]];
    const auto gap = [&](double v) { return std::max({lo - v, v - hi, 0.0}); };
    double d = gap(c[a]);
    if (per) d = std::min({d, gap(c[a] - box.length(a)), gap(c[a] + box.length(a))});
    if (d > reach) return false;
  }
  return true;
}

SubdomainGrid SubdomainGrid::make(const std::array<int, 3>& n, const Box& box, const Particles& all) {
  SubdomainGrid g;
  g.n = n;
  g.box = box;
  for (int a = 0; a < 3; ++a) {
    auto& cu = g.cuts[a];
    if (box.periodic[a]) {
      for (int k = 1; k < n[a]; ++k) cu.push_back(box.lo[a] + box.length(a) * k / n[a]);
      continue;
    }
    std::vector<double> c(all.size());
    for (std::size_t i = 0; i < all.size(); ++i) c[i] = coordinate(all, a, i);
    std::sort(c.begin(), c.end());
    for (int k = 1; k < n[a]; ++k) cu.push_back(c.empty() ? 0.0 : c[c.size() * k / n[a]]);
  }
  return g;
}

std::array<int, 3> rank_grid(int ranks, const std::array<int, 3>& requested) {
  std::array<int, 3> g = requested;
  int fixed = 1, free_axis = -1;
  for (int a = 0; a < 3; ++a) {
    if (g[a] < 0)
      throw std::invalid_argument("rank grid: counts must be >= 1 (0 = the rest), got " +
                                  std::to_string(g[a]));
    if (g[a] == 0) free_axis = a;
    else fixed *= g[a];
  }
  if (free_axis >= 0) {
    if (fixed <= 0 || ranks % fixed != 0)
      throw std::invalid_argument("rank grid: " + std::to_string(ranks) + " ranks cannot be cut " +
                                  std::to_string(fixed) + " ways across the fixed axes");
    g[free_axis] = ranks / fixed;
    for (int a = 0; a < 3; ++a) if (g[a] == 0) g[a] = 1;
  }
  if (g[0] * g[1] * g[2] != ranks)
    throw std::invalid_argument("rank grid " + std::to_string(g[0]) + "x" + std::to_string(g[1]) +
                                "x" + std::to_string(g[2]) + " has " +
                                std::to_string(g[0] * g[1] * g[2]) + " subdomains for " +
                                std::to_string(ranks) + " ranks: their product must equal the rank count");
  return g;
}

}  // namespace granlift::parallel

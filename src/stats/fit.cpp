#include "stats/fit.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace granlift::stats {
namespace {

void check_inputs(std::span<const double> x, std::span<const double> y,
                  std::span<const double> sigma, std::size_t min_points, const char* who) {
  if (y.size() != x.size() || sigma.size() != x.size()) {
    throw std::invalid_argument(std::string(who) + ": x, y and sigma must have the same length (" +
                                std::to_string(x.size()) + ", " + std::to_string(y.size()) + ", " +
                                std::to_string(sigma.size()) + ")");
  }
  if (x.size() < min_points) {
    throw std::invalid_argument(std::string(who) + ": need at least " +
                                std::to_string(min_points) + " points, got " +
                                std::to_string(x.size()));
  }
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) {
      throw std::invalid_argument(std::string(who) + ": point " + std::to_string(i) +
                                  " is not finite");
    }
    if (!(sigma[i] > 0.0) || !std::isfinite(sigma[i])) {
      throw std::invalid_argument(std::string(who) + ": sigma[" + std::to_string(i) + "] = " +
                                  std::to_string(sigma[i]) + " must be positive and finite");
    }
  }
}

// Inverts a small symmetric positive-definite matrix by Gauss–Jordan with
// partial pivoting; throws if singular.
std::vector<std::vector<double>> invert(std::vector<std::vector<double>> a) {
  const std::size_t n = a.size();
  std::vector<std::vector<double>> inv(n, std::vector<double>(n, 0.0));
  for (std::size_t i = 0; i < n; ++i) inv[i][i] = 1.0;
  double scale = 0.0;
  for (const auto& row : a)
    for (double v : row) scale = std::max(scale, std::abs(v));
  for (std::size_t c = 0; c < n; ++c) {
    std::size_t p = c;
    for (std::size_t r = c + 1; r < n; ++r)
      if (std::abs(a[r][c]) > std::abs(a[p][c])) p = r;
    if (std::abs(a[p][c]) <= 1e-13 * scale) {
      throw std::invalid_argument("weighted_polyfit: singular normal equations (too few distinct x)");
    }
    std::swap(a[p], a[c]);
    std::swap(inv[p], inv[c]);
    const double piv = a[c][c];
    for (std::size_t k = 0; k < n; ++k) {
      a[c][k] /= piv;
      inv[c][k] /= piv;
    }
    for (std::size_t r = 0; r < n; ++r) {
      if (r == c) continue;
      const double f = a[r][c];
      for (std::size_t k = 0; k < n; ++k) {
        a[r][k] -= f * a[c][k];
        inv[r][k] -= f * inv[c][k];
      }
    }
  }
  return inv;
}

// Indices that sort x ascending.
std::vector<std::size_t> order_by_x(std::span<const double> x) {
  std::vector<std::size_t> idx(x.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
  return idx;
}

struct Subset {
  std::vector<double> x, y, s;
};
Subset take(std::span<const double> x, std::span<const double> y, std::span<const double> s,
            const std::vector<std::size_t>& idx, std::size_t first, std::size_t count) {
  Subset out;
  for (std::size_t i = first; i < first + count; ++i) {
    out.x.push_back(x[idx[i]]);
    out.y.push_back(y[idx[i]]);
    out.s.push_back(s[idx[i]]);
  }
  return out;
}

// [first, first+count) of size 2h+1 (or less if too few points) centred on
// `centre`, shifted to stay inside [0, n).
std::pair<std::size_t, std::size_t> window(std::size_t centre, std::size_t lo_width,
                                           std::size_t hi_width, std::size_t n) {
  std::size_t count = std::min(n, lo_width + hi_width + 1);
  std::size_t first = centre >= lo_width ? centre - lo_width : 0;
  if (first + count > n) first = n - count;
  return {first, count};
}

}  // namespace

double PolyFit::eval(double x) const {
  double t = x - x_ref, v = 0.0;
  for (std::size_t p = coef.size(); p-- > 0;) v = v * t + coef[p];
  return v;
}

PolyFit weighted_polyfit(std::span<const double> x, std::span<const double> y,
                         std::span<const double> sigma, int degree, const FitOptions& opt) {
  if (degree < 0 || degree > 6) {
    throw std::invalid_argument("weighted_polyfit: degree " + std::to_string(degree) +
                                " outside 0..6");
  }
  const std::size_t m = static_cast<std::size_t>(degree) + 1;
  check_inputs(x, y, sigma, m, "weighted_polyfit");
  const std::size_t n = x.size();

  PolyFit fit;
  double sw = 0.0, swx = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double w = 1.0 / (sigma[i] * sigma[i]);
    sw += w;
    swx += w * x[i];
  }
  fit.x_ref = swx / sw;
  double h = 0.0;
  for (double v : x) h = std::max(h, std::abs(v - fit.x_ref));
  if (h == 0.0) h = 1.0;

  // Normal equations in u = (x - x_ref)/h, then rescale: c_p = b_p / h^p.
  std::vector<std::vector<double>> ata(m, std::vector<double>(m, 0.0));
  std::vector<double> aty(m, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double w = 1.0 / (sigma[i] * sigma[i]);
    const double u = (x[i] - fit.x_ref) / h;
    std::vector<double> phi(m, 1.0);
    for (std::size_t p = 1; p < m; ++p) phi[p] = phi[p - 1] * u;
    for (std::size_t a = 0; a < m; ++a) {
      aty[a] += w * phi[a] * y[i];
      for (std::size_t b = 0; b < m; ++b) ata[a][b] += w * phi[a] * phi[b];
    }
  }
  const auto cov_u = invert(ata);
  std::vector<double> bu(m, 0.0);
  for (std::size_t a = 0; a < m; ++a)
    for (std::size_t b = 0; b < m; ++b) bu[a] += cov_u[a][b] * aty[b];

  fit.coef.resize(m);
  fit.cov.assign(m, std::vector<double>(m, 0.0));
  for (std::size_t a = 0; a < m; ++a) {
    fit.coef[a] = bu[a] / std::pow(h, static_cast<double>(a));
    for (std::size_t b = 0; b < m; ++b) {
      fit.cov[a][b] = cov_u[a][b] / std::pow(h, static_cast<double>(a + b));
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double r = (y[i] - fit.eval(x[i])) / sigma[i];
    fit.chi2 += r * r;
  }
  fit.dof = static_cast<int>(n) - static_cast<int>(m);
  if (opt.scale_by_chi2 && fit.dof > 0) {
    const double f = fit.chi2 / fit.dof;
    for (auto& row : fit.cov)
      for (double& v : row) v *= f;
  }
  return fit;
}

PeakFit fit_parabola_peak(std::span<const double> x, std::span<const double> y,
                          std::span<const double> sigma, const FitOptions& opt) {
  const PolyFit f = weighted_polyfit(x, y, sigma, 2, opt);
  const double c0 = f.coef[0], c1 = f.coef[1], c2 = f.coef[2];
  if (!(c2 < 0.0)) {
    throw NoMaximum("fit_parabola_peak: fitted curvature " + std::to_string(c2) +
                             " is not negative, the data have no maximum in this window");
  }
  PeakFit pk;
  pk.x_max = f.x_ref - c1 / (2.0 * c2);
  pk.y_max = c0 - c1 * c1 / (4.0 * c2);
  // Gradients of x_max, y_max with respect to (c0, c1, c2).
  const double gx[3] = {0.0, -1.0 / (2.0 * c2), c1 / (2.0 * c2 * c2)};
  const double gy[3] = {1.0, -c1 / (2.0 * c2), c1 * c1 / (4.0 * c2 * c2)};
  double vx = 0.0, vy = 0.0, vxy = 0.0;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      vx += gx[a] * f.cov[a][b] * gx[b];
      vy += gy[a] * f.cov[a][b] * gy[b];
      vxy += gx[a] * f.cov[a][b] * gy[b];
    }
  pk.x_max_err = std::sqrt(vx);
  pk.y_max_err = std::sqrt(vy);
  pk.cov_xy = vxy;
  pk.curvature = c2;
  pk.chi2 = f.chi2;
  pk.dof = f.dof;
  pk.first = 0;
  pk.count = x.size();
  pk.x_first = *std::min_element(x.begin(), x.end());
  pk.x_last = *std::max_element(x.begin(), x.end());
  return pk;
}

PeakFit fit_parabola_peak_around_max(std::span<const double> x, std::span<const double> y,
                                     std::span<const double> sigma, std::size_t half_window,
                                     const FitOptions& opt) {
  check_inputs(x, y, sigma, 3, "fit_parabola_peak_around_max");
  const auto idx = order_by_x(x);
  std::size_t imax = 0;
  for (std::size_t i = 1; i < idx.size(); ++i)
    if (y[idx[i]] > y[idx[imax]]) imax = i;
  const std::size_t h = std::max<std::size_t>(half_window, 1);
  const auto [first, count] = window(imax, h, h, idx.size());
  const Subset s = take(x, y, sigma, idx, first, count);
  PeakFit pk = fit_parabola_peak(s.x, s.y, s.s, opt);
  pk.first = first;
  pk.count = count;
  return pk;
}

ZeroCrossingFit fit_zero_crossing(std::span<const double> x, std::span<const double> y,
                                  std::span<const double> sigma, const FitOptions& opt) {
  const PolyFit f = weighted_polyfit(x, y, sigma, 1, opt);
  const double c0 = f.coef[0], c1 = f.coef[1];
  if (c1 == 0.0) throw std::runtime_error("fit_zero_crossing: fitted slope is zero");
  ZeroCrossingFit z;
  z.x0 = f.x_ref - c0 / c1;
  const double g0 = -1.0 / c1, g1 = c0 / (c1 * c1);
  z.x0_err = std::sqrt(g0 * g0 * f.cov[0][0] + 2.0 * g0 * g1 * f.cov[0][1] + g1 * g1 * f.cov[1][1]);
  z.slope = c1;
  z.slope_err = std::sqrt(f.cov[1][1]);
  z.chi2 = f.chi2;
  z.dof = f.dof;
  z.first = 0;
  z.count = x.size();
  z.x_first = *std::min_element(x.begin(), x.end());
  z.x_last = *std::max_element(x.begin(), x.end());
  return z;
}

ZeroCrossingFit fit_zero_crossing_around_sign_change(std::span<const double> x,
                                                     std::span<const double> y,
                                                     std::span<const double> sigma,
                                                     std::size_t half_window,
                                                     const FitOptions& opt) {
  check_inputs(x, y, sigma, 2, "fit_zero_crossing_around_sign_change");
  const auto idx = order_by_x(x);
  std::size_t k = idx.size();  // first i with sign(y[i]) != sign(y[i-1])
  for (std::size_t i = 1; i < idx.size(); ++i) {
    if ((y[idx[i - 1]] > 0.0) != (y[idx[i]] > 0.0)) {
      k = i;
      break;
    }
  }
  if (k == idx.size()) {
    throw NoSignChange("fit_zero_crossing_around_sign_change: y never changes sign");
  }
  const std::size_t h = std::max<std::size_t>(half_window, 1);
  // h points below the crossing (ending at k-1) and h above (from k).
  const auto [first, count] = window(k - 1, h - 1, h, idx.size());
  const Subset s = take(x, y, sigma, idx, first, count);
  ZeroCrossingFit z = fit_zero_crossing(s.x, s.y, s.s, opt);
  z.first = first;
  z.count = count;
  return z;
}

ZeroCrossingFit fit_zero_crossing_after_max(std::span<const double> x, std::span<const double> y,
                                            std::span<const double> sigma,
                                            std::size_t half_window, const FitOptions& opt) {
  check_inputs(x, y, sigma, 2, "fit_zero_crossing_after_max");
  const auto idx = order_by_x(x);
  std::size_t imax = 0;
  for (std::size_t i = 1; i < idx.size(); ++i)
    if (y[idx[i]] > y[idx[imax]]) imax = i;
  std::size_t k = idx.size();  // first i > imax with y[i-1] > 0 >= y[i]
  for (std::size_t i = imax + 1; i < idx.size(); ++i) {
    if (y[idx[i - 1]] > 0.0 && y[idx[i]] <= 0.0) {
      k = i;
      break;
    }
  }
  if (k == idx.size()) {
    throw NoSignChange(
        "fit_zero_crossing_after_max: y does not fall through zero after its maximum");
  }
  const std::size_t h = std::max<std::size_t>(half_window, 1);
  // Up to h points from k-1 down (not before the maximum), h from k up.
  const std::size_t first = std::max(imax, k >= h ? k - h : 0);
  const std::size_t last = std::min(idx.size(), k + h);  // one past
  const Subset s = take(x, y, sigma, idx, first, last - first);
  ZeroCrossingFit z = fit_zero_crossing(s.x, s.y, s.s, opt);
  z.first = first;
  z.count = last - first;
  return z;
}

}  // namespace granlift::stats

#pragma once
// Weighted least-squares fits used by the analysis to locate the lift
// maximum (F*_L,max ~ 1 at u*_s ~ 1, from a parabola about the maximum) and
// the lift reversal (F_L = 0 at u*_s ~ 3, from a line about the zero
// crossing; paper Sec. 3.1.2), with uncertainties propagated from the
// per-point standard errors.
#include <cstddef>
#include <span>
#include <stdexcept>
#include <vector>

namespace granlift::stats {

// The data have no maximum in the window: the fitted parabola opens upwards.
struct NoMaximum : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// The data do not change sign where a zero crossing is looked for.
struct NoSignChange : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct FitOptions {
  // Multiply the covariance by chi2/dof (when dof > 0). Use when the sigmas
  // are known only up to a common factor; by default the sigmas are taken
  // as absolute standard errors.
  bool scale_by_chi2 = false;
};

// y = sum_p coef[p] (x - x_ref)^p, fitted with weights 1/sigma^2.
struct PolyFit {
  std::vector<double> coef;              // in powers of (x - x_ref)
  std::vector<std::vector<double>> cov;  // covariance of coef
  double x_ref = 0.0;
  double chi2 = 0.0;
  int dof = 0;
  double eval(double x) const;
};

// Throws std::invalid_argument (naming the argument) on size mismatch,
// fewer than degree+1 points, non-finite values, sigma <= 0, or a singular
// system (e.g. repeated x). x_ref = weighted mean of x; internally x is
// also scaled so the normal equations stay well conditioned.
PolyFit weighted_polyfit(std::span<const double> x, std::span<const double> y,
                         std::span<const double> sigma, int degree,
                         const FitOptions& opt = {});

struct PeakFit {
  double x_max = 0.0, x_max_err = 0.0;
  double y_max = 0.0, y_max_err = 0.0;
  double cov_xy = 0.0;    // covariance of (x_max, y_max)
  double curvature = 0.0; // 2nd-order coefficient (< 0 for a maximum)
  double chi2 = 0.0;
  int dof = 0;
  std::size_t first = 0, count = 0;  // points used (indices into x-sorted data)
  double x_first = 0.0, x_last = 0.0;  // smallest and largest x of the points used
};

// Parabola through all points; x_max = -c1/(2c2), y_max = c0 - c1^2/(4c2),
// errors by first-order propagation of the full coefficient covariance.
// Throws NoMaximum if the fitted parabola opens upwards.
PeakFit fit_parabola_peak(std::span<const double> x, std::span<const double> y,
                          std::span<const double> sigma, const FitOptions& opt = {});
// The same using the point of largest y and `half_window` neighbours on each
// side in x order (the window is shifted, not shrunk, at the ends).
PeakFit fit_parabola_peak_around_max(std::span<const double> x, std::span<const double> y,
                                     std::span<const double> sigma, std::size_t half_window,
                                     const FitOptions& opt = {});

struct ZeroCrossingFit {
  double x0 = 0.0, x0_err = 0.0;
  double slope = 0.0, slope_err = 0.0;
  double chi2 = 0.0;
  int dof = 0;
  std::size_t first = 0, count = 0;  // points used (indices into x-sorted data)
  double x_first = 0.0, x_last = 0.0;  // smallest and largest x of the points used
};

// Straight line through all points; x0 = x_ref - c0/c1 with first-order
// propagated error. Throws std::runtime_error if the slope is zero.
ZeroCrossingFit fit_zero_crossing(std::span<const double> x, std::span<const double> y,
                                  std::span<const double> sigma, const FitOptions& opt = {});
// The same using the first sign change of y in x order: the `half_window`
// points on each side of it. Throws NoSignChange if y never changes sign.
ZeroCrossingFit fit_zero_crossing_around_sign_change(std::span<const double> x,
                                                     std::span<const double> y,
                                                     std::span<const double> sigma,
                                                     std::size_t half_window,
                                                     const FitOptions& opt = {});
// The fall of y through zero after its maximum: the first sign change from
// y > 0 to y <= 0 in x order at or after the point of largest y, fitted by a
// line through up to `half_window` points on each side of it, all on the
// falling side (the window is cut, not shifted, at the maximum and the
// ends). This is the lift reversal at finite slip, u_s,F_L=0; noise about
// F_L = 0 near u_s = 0 is before the maximum and stays out. Throws
// NoSignChange if y does not fall through zero after its maximum.
ZeroCrossingFit fit_zero_crossing_after_max(std::span<const double> x, std::span<const double> y,
                                            std::span<const double> sigma,
                                            std::size_t half_window, const FitOptions& opt = {});

}  // namespace granlift::stats

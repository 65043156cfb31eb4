"""Derived quantities and the two small least-squares fits of figure 5b.

These exist only to place points on plots. The reference implementation of
the fits is the C++ stats module; when the study directory has a
``fits.csv`` the figures use those numbers instead (see docs/figures.md).
"""
import math

import numpy as np


# mu(I) rheology, simple shear (paper Sec. 3.2; Jing et al. 2022). Used only
# to place C_D-Re_i points; the C++ theory module holds the same constants.
MU_S, MU_2, I_C = 0.36, 0.91, 0.73


def mu_of_I(I):
    return MU_S + (MU_2 - MU_S) / (I_C / I + 1.0)


def viscosity(row):
    """Granular viscosity eta = mu(I) P0 / gamma0 (Pa s)."""
    return mu_of_I(row.inertial_number) * row.pressure / row.shear_rate


def drag_coefficient(drag, rho, d_i, slip):
    """C_D = 8|F_D| / (rho pi d_i^2 u_s^2)."""
    return 8.0 * np.abs(drag) / (rho * math.pi * d_i ** 2 * np.asarray(slip) ** 2)


def reynolds(rho, d_i, slip, eta):
    """Re_i = rho d_i u_s / eta."""
    return rho * d_i * np.abs(slip) / eta


def ratio_with_error(a, sa, b, sb):
    """r = -a/b and its standard error by first-order propagation
    (independent errors); well defined when a ~ 0."""
    a, sa, b, sb = (np.asarray(x, dtype=float) for x in (a, sa, b, sb))
    r = -a / b
    err = np.sqrt((sa / b) ** 2 + (a * sb / b ** 2) ** 2)
    return r, err


def _weights(sigma, n):
    """np.polyfit weights 1/sigma (i.e. 1/sigma^2 in chi^2), or None when
    the standard errors are missing or not all positive."""
    if sigma is None:
        return None
    s = np.asarray(sigma, float)
    if len(s) != n or not np.all(np.isfinite(s)) or not np.all(s > 0):
        return None
    return 1.0 / s


def parabolic_peak(x, y, sigma=None, half_width=2):
    """(x_max, y_max) of the parabola least-squares fitted (weights 1/sigma^2)
    to the point of largest y and ``half_width`` neighbours on each side in x
    order, the window shifted (not shrunk) at the ends, as in the C++
    stats::fit_parabola_peak_around_max. Falls back to the largest sample
    when the fit is not concave or its vertex lies outside the window."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    if len(x) == 0:
        return math.nan, math.nan
    order = np.argsort(x)
    x, y = x[order], y[order]
    sig = None if sigma is None else np.asarray(sigma, float)[order]
    i = int(np.argmax(y))
    n = min(len(x), 2 * half_width + 1)
    lo = min(max(0, i - half_width), len(x) - n)
    hi = lo + n
    xs, ys = x[lo:hi], y[lo:hi]
    if len(xs) >= 3 and np.ptp(xs) > 0:
        w = _weights(None if sig is None else sig[lo:hi], len(xs))
        a, b, c = np.polyfit(xs, ys, 2, w=w)
        if a < 0:
            xv = -b / (2 * a)
            if xs.min() <= xv <= xs.max():
                return float(xv), float(c - b * b / (4 * a))
    return float(x[i]), float(y[i])


def zero_crossing(x, y, sigma=None, half_width=2):
    """Slip velocity where y changes sign from + to - beyond its maximum,
    from a straight line least-squares fitted (weights 1/sigma^2) to
    ``half_width`` points on each side of the sign change; nan when y never
    turns negative there. (The C++ stats::fit_zero_crossing_around_sign_change
    takes the first sign change overall; starting at the maximum keeps
    noise about F_L = 0 at u_s = 0 out.)"""
    x, y = np.asarray(x, float), np.asarray(y, float)
    if len(x) < 2:
        return math.nan
    order = np.argsort(x)
    x, y = x[order], y[order]
    sig = None if sigma is None else np.asarray(sigma, float)[order]
    start = int(np.argmax(y))
    for j in range(start, len(x) - 1):
        if y[j] > 0 and y[j + 1] <= 0:
            lo, hi = max(0, j - half_width + 1), min(len(x), j + half_width + 1)
            xs, ys = x[lo:hi], y[lo:hi]
            if len(xs) >= 2 and np.ptp(xs) > 0:
                w = _weights(None if sig is None else sig[lo:hi], len(xs))
                m, q = np.polyfit(xs, ys, 1, w=w)
                if m < 0:
                    root = -q / m
                    if xs.min() <= root <= xs.max():
                        return float(root)
            # Linear interpolation between the bracketing points.
            return float(x[j] - y[j] * (x[j + 1] - x[j]) / (y[j + 1] - y[j]))
    return math.nan

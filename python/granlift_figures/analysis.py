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


def parabolic_peak(x, y, half_width=2):
    """(x_max, y_max) of the parabola least-squares fitted to the points
    around the largest y (up to ``half_width`` on each side, at least 3
    points). Falls back to the largest sample when the fit is not concave or
    its vertex lies outside the fitted points."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    if len(x) == 0:
        return math.nan, math.nan
    i = int(np.argmax(y))
    lo, hi = max(0, i - half_width), min(len(x), i + half_width + 1)
    if hi - lo < 3:
        lo, hi = max(0, min(lo, len(x) - 3)), min(len(x), max(hi, 3))
    xs, ys = x[lo:hi], y[lo:hi]
    if len(xs) >= 3 and np.ptp(xs) > 0:
        a, b, c = np.polyfit(xs, ys, 2)
        if a < 0:
            xv = -b / (2 * a)
            if xs.min() <= xv <= xs.max():
                return float(xv), float(c - b * b / (4 * a))
    return float(x[i]), float(y[i])


def zero_crossing(x, y, half_width=2):
    """Slip velocity where y changes sign from + to - beyond the maximum,
    from a straight line least-squares fitted to up to ``half_width`` points
    on each side of the crossing; nan when y never turns negative."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    if len(x) < 2:
        return math.nan
    start = int(np.argmax(y))
    for j in range(start, len(x) - 1):
        if y[j] > 0 and y[j + 1] <= 0:
            lo, hi = max(0, j - half_width + 1), min(len(x), j + half_width + 1)
            xs, ys = x[lo:hi], y[lo:hi]
            if len(xs) >= 2 and np.ptp(xs) > 0:
                m, q = np.polyfit(xs, ys, 1)
                if m < 0:
                    root = -q / m
                    if xs.min() <= root <= xs.max():
                        return float(root)
            # Linear interpolation between the bracketing points.
            return float(x[j] - y[j] * (x[j + 1] - x[j]) / (y[j + 1] - y[j]))
    return math.nan

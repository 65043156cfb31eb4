"""Synthetic granlift study directories for the figure tests.

It stands in for the C++: results.csv carries every column the summary of
``granlift run`` writes (derived.*, scaled.*, drag_law.*), fits.csv the
per-set fits of the gather, with the definitions of the paper (Sec. 3.1-3.2)
written out here as test data. The numbers follow the paper's shapes (not
its data):
F*_L(u*) = C u*(1 - u*/u0*) e^{-u*/2}, maximum 1 at u* = 1 for u0* = 3;
drag between the 8/Re and 24/Re bounds; a freely rotating intruder with
omega* = 0.5 at u* = 0 changing sign at u* = 1; free_z trajectories rising to
z_i/(d_i+d) = u*_s,0 for u*_s,0 <= 3 and sinking beyond.

Usage: python3 synth.py OUTDIR [--minimal]
"""
import csv
import math
import os
import random
import sys
import textwrap

D = 0.005
RHO = 2500.0


def mu_of_I(I):
    return 0.36 + 0.55 / (0.73 / I + 1.0)


def lift_scaled(us, u0=3.0):
    # Maximum of u(1-u/u0)e^{-u/2}: solve numerically on a grid for C.
    f = lambda u: u * (1 - u / u0) * math.exp(-u / 2)
    peak = max(f(i / 1000.0) for i in range(1, 3000))
    return f(us) / peak


CASE_DEFAULTS = {
    "bed": {"diameter": D, "polydispersity": 0.1, "density": RHO},
    "material": {"youngs_modulus": 5e7, "poisson_ratio": 0.4, "friction": 0.5,
                 "restitution": 0.8},
    "intruder": {"size_ratio": 3.0, "motion": "fixed", "spring_stiffness": 200.0,
                 "rotation": "none", "angular_velocity_scaled": 0.0},
    "flow": {"pressure": 1000.0, "shear_rate": 5.0, "slip_velocity": 0.1,
             "slip_velocity_scaled": ""},
    "domain": {"length": 10.0, "width": 10.0, "height": 54.0},
    "controller": {"gain": 0.1, "exclusion_radius": 3.0},
    "run": {"time_step": 1e-5, "pressure_time": 2.0, "settle_time": 2.0,
            "measure_time": 4.0, "sample_interval": 1e-3, "seed": 1, "threads": 0},
    "output": {"checkpoint_interval": 0.5, "snapshot_interval": 0.0},
}

MEASURES = ["lift", "drag", "wall_pressure", "packing_fraction", "friction_coefficient",
            "angular_velocity", "intruder_z"]


def _fmt(v):
    if isinstance(v, str):
        return v
    if isinstance(v, int):
        return str(v)
    return "%.10g" % v


class Builder:
    def __init__(self, seed=7):
        self.rng = random.Random(seed)
        self.rows = []
        self.series = {}
        self.fit_sets = {}  # set key -> what its fits.csv row needs

    def add(self, name, status="ok", **case):
        c = {s: dict(v) for s, v in CASE_DEFAULTS.items()}
        for k, v in case.items():
            sec, key = k.split("__")
            c[sec][key] = v
        R, P0, g = c["intruder"]["size_ratio"], c["flow"]["pressure"], c["flow"]["shear_rate"]
        us = c["flow"]["slip_velocity"]
        di = R * D
        I = g * D / math.sqrt(P0 / RHO)
        vs, fs = g * (di + D), P0 * (di + D) ** 2 / 4
        uss = us / vs
        u0 = 3.0 * (1 + max(0.0, 0.03 - I) * 15)  # later zero crossing at low I
        rot, w0 = c["intruder"]["rotation"], c["intruder"]["angular_velocity_scaled"]
        fstar = (1.0 if uss >= 0 else -1.0) * lift_scaled(abs(uss), u0)
        if rot == "imposed":
            fstar += 0.35 * w0 * (1 + (0.8 if w0 > 0 else 0.2) * max(0, abs(uss) - 1))
        elif rot == "free":
            fstar -= 0.05 * max(0.0, uss - 3)
        noise = 0.03
        F = (fstar + self.rng.gauss(0, noise)) * fs
        eta = mu_of_I(I) * P0 / g
        re = RHO * di * abs(us) / eta
        cfac = 1 + 2 / (1 + (re / 0.05) ** 0.7)
        Fd = -cfac * math.pi * eta * di * us * (1 + self.rng.gauss(0, 0.02))
        omega = 0.5 * g * (1 - uss) / (1 + 0.3 * abs(uss)) if rot == "free" else (
            w0 * g if rot == "imposed" else 0.0)
        k = c["intruder"]["spring_stiffness"]
        z = F / k if c["intruder"]["motion"] == "spring_z" else 0.0
        m = {"lift": (F, noise * fs), "drag": (Fd, 0.02 * abs(Fd) + 1e-4),
             "wall_pressure": (P0 * 1.002, 2.0), "packing_fraction": (0.58, 0.001),
             "friction_coefficient": (mu_of_I(I), 0.005),
             "angular_velocity": (omega, 0.02 * g), "intruder_z": (z, noise * fs / k)}
        row = {"name": name, "status": status}
        for sec, kv in c.items():
            for key, v in kv.items():
                row["case.%s.%s" % (sec, key)] = _fmt(v)
        for q in MEASURES:
            row["measure.%s.mean" % q] = _fmt(m[q][0])
            row["measure.%s.sem" % q] = _fmt(m[q][1])
        if c["intruder"]["motion"] == "spring_z":
            row["measure.spring_lift.mean"] = _fmt(k * z)
            row["measure.spring_lift.sem"] = _fmt(k * m["intruder_z"][1])
        Fe, Fde = m["lift"][1], m["drag"][1]
        Pw = m["wall_pressure"][0]
        drag_law = {"drag_law.reynolds": "", "drag_law.drag_coefficient": "",
                    "drag_law.drag_coefficient_sem": ""}
        if us != 0:
            cd = 8.0 / (RHO * math.pi * di ** 2 * us ** 2)
            drag_law = {"drag_law.reynolds": _fmt(re),
                        "drag_law.drag_coefficient": _fmt(cd * abs(Fd)),
                        "drag_law.drag_coefficient_sem": _fmt(cd * Fde)}
        row.update({"derived.inertial_number": _fmt(I), "derived.mu_I": _fmt(mu_of_I(I)),
                    "derived.viscosity": _fmt(eta), "derived.intruder_diameter": _fmt(di),
                    "derived.lift_scale": _fmt(fs), "derived.slip_scale": _fmt(vs),
                    "scaled.lift": _fmt(F / fs), "scaled.lift_sem": _fmt(Fe / fs),
                    "scaled.slip": _fmt(uss), "scaled.angular_velocity": _fmt(omega / g),
                    "scaled.drag": _fmt(Fd / fs), "scaled.drag_sem": _fmt(Fde / fs),
                    "scaled.lift_to_drag": _fmt(-F / Fd) if Fd else "",
                    "scaled.lift_to_drag_sem":
                        _fmt(math.hypot(Fe / Fd, F * Fde / Fd ** 2)) if Fd else "",
                    "scaled.lift_by_wall_pressure": _fmt(F / (Pw * (di + D) ** 2 / 4)),
                    "scaled.lift_by_wall_pressure_sem": _fmt(Fe / (Pw * (di + D) ** 2 / 4)),
                    "particles.total": "25000", "performance.wall_seconds": "12.5",
                    "performance.steps_per_second": "8000"})
        row.update(drag_law)
        self.rows.append(row)
        key = (g, P0, R, c["intruder"]["motion"], rot, w0 if rot == "imposed" else 0.0)
        self.fit_sets.setdefault(key, {"I": I, "u0": u0, "fs": fs, "vs": vs, "n": 0})
        self.fit_sets[key]["n"] += 1
        if c["intruder"]["motion"] == "free_z":
            self.series[name] = self._trajectory(uss, di)
        return row

    def _trajectory(self, uss, di):
        out = []
        dt = 0.01
        for i in range(801):
            t = i * dt
            phase = "pressure" if t < 2 else ("settle" if t < 4 else "measure")
            s = max(0.0, t - 4.0)
            if uss <= 3.0 + 1e-9:
                lag = 0.5 if uss >= 2.99 else 0.0
                s2 = max(0.0, s - lag)
                zs = uss * (1 - math.exp(-s2 / 0.8))
            else:
                zs = -1.5 * (uss - 2.5) * s ** 2
            zs += self.rng.gauss(0, 0.03) if s > 0 else 0.0
            z = zs * (di + D)
            out.append({"time": "%.4f" % t, "phase": phase, "intruder_fx": "-0.5",
                        "intruder_fy": "0.0", "intruder_fz": "0.01", "intruder_ty": "0",
                        "intruder_z": "%.6g" % z, "intruder_wy": "0"})
        return out

    def write(self, outdir, fits=True):
        os.makedirs(outdir, exist_ok=True)
        cols = list(dict.fromkeys(k for r in self.rows for k in r)) or ["name", "status"]
        with open(os.path.join(outdir, "results.csv"), "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=cols, restval="")
            w.writeheader()
            w.writerows(self.rows)
        if fits:
            self.write_fits(os.path.join(outdir, "fits.csv"))
        for name, rows in self.series.items():
            d = os.path.join(outdir, "cases", name)
            os.makedirs(d, exist_ok=True)
            with open(os.path.join(d, "timeseries.csv"), "w", newline="") as f:
                w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
                w.writeheader()
                w.writerows(rows)


    def write_fits(self, path):
        """fits.csv as the C++ gather writes it: the exact maximum and zero
        of the synthetic F*_L for each fixed non-rotating set; the other sets
        get no numbers and a fit_note."""
        with open(path, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(FITS_COLUMNS)
            for i, (key, v) in enumerate(self.fit_sets.items()):
                g, P0, R, motion, rot, w0 = key
                row = {"set": "set%d" % i, "shear_rate": g, "pressure": P0, "size_ratio": R,
                       "motion": motion, "rotation": rot, "angular_velocity_scaled": w0,
                       "inertial_number": v["I"], "points": v["n"]}
                if motion == "fixed" and rot == "none":
                    u0, um = v["u0"], peak_slip(v["u0"])
                    row.update({"lift_max_scaled": 1.0, "lift_max_scaled_sem": 0.02,
                                "slip_at_lift_max_scaled": um,
                                "slip_at_lift_max_scaled_sem": 0.05,
                                "zero_crossing_slip_scaled": u0,
                                "zero_crossing_slip_scaled_sem": 0.04,
                                "lift_max": v["fs"], "lift_max_sem": 0.02 * v["fs"],
                                "zero_crossing_slip": u0 * v["vs"],
                                "zero_crossing_slip_sem": 0.04 * v["vs"], "fit_note": ""})
                else:
                    row["fit_note"] = "synthetic: not fitted"
                w.writerow([_fmt(row[c]) if c in row else "" for c in FITS_COLUMNS])


FITS_COLUMNS = ["set", "shear_rate", "pressure", "size_ratio", "motion", "rotation",
                "angular_velocity_scaled", "inertial_number", "points", "lift_max_scaled",
                "lift_max_scaled_sem", "slip_at_lift_max_scaled", "slip_at_lift_max_scaled_sem",
                "zero_crossing_slip_scaled", "zero_crossing_slip_scaled_sem", "lift_max",
                "lift_max_sem", "zero_crossing_slip", "zero_crossing_slip_sem", "fit_note"]


def peak_slip(u0):
    """u* of the maximum of u(1 - u/u0)e^{-u/2}."""
    # d/du = 0: u^2/u0 - u(1 + 4/u0) + 2 = 0, smaller root.
    b = 1 + 4 / u0
    return (b - math.sqrt(b * b - 8 / u0)) * u0 / 2


def full_study(outdir, fluid=True):
    b = Builder()
    uss_list = [0.0, 0.1, 0.2, 0.3, 0.5, 0.75, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 5.0]
    sets = [dict()]
    sets += [dict(flow__shear_rate=g) for g in (2.5, 10.0)]
    sets += [dict(flow__pressure=p) for p in (250.0, 500.0, 2000.0)]
    sets += [dict(intruder__size_ratio=r) for r in (1.0, 2.0, 4.0)]
    for i, s in enumerate(sets):
        R = s.get("intruder__size_ratio", 3.0)
        g = s.get("flow__shear_rate", 5.0)
        vs = g * (R * D + D)
        lst = uss_list + ([6.5, 8.0] if g == 10.0 else [])
        for u in lst:
            b.add("s%d_u%g" % (i, u), flow__slip_velocity=u * vs, **s)
    vs = 5.0 * 0.02
    for u in (-1.0, -0.5):  # antisymmetry check points for fig 2
        b.add("neg_u%g" % u, flow__slip_velocity=u * vs)
    for w in (1.0, -1.0):
        for u in uss_list[::2] + [5.0]:
            b.add("rot%g_u%g" % (w, u), flow__slip_velocity=u * vs,
                  intruder__rotation="imposed", intruder__angular_velocity_scaled=w)
    for u in uss_list[::2] + [5.0]:
        b.add("free_u%g" % u, flow__slip_velocity=u * vs, intruder__rotation="free")
    for u in uss_list[::2]:
        b.add("spring_u%g" % u, flow__slip_velocity=u * vs, intruder__motion="spring_z")
    for u in (0, 1, 2, 3, 4, 5):
        b.add("freez_u%g" % u, flow__slip_velocity=u * vs, intruder__motion="free_z")
    b.add("broken", status="failed", flow__slip_velocity=0.1)
    b.write(outdir)
    if fluid:
        write_fluid(outdir)
    return b


FLUID_DRAG_LAW = ("reynolds", "drag_coefficient")
FLUID_COLUMNS = ("slip_velocity,slip_scaled,lift,drag,torque_y,lift_leading_hemisphere,"
                 "lift_positive_pressure")


FLUID_PARAMETERS = ("d,rho,rho_f,eta,a,gamma0,P0,wall,grid,grid_size,far_field,outer_radius,"
                    "outer_condition")


def fluid_parameter_cells(d=D, a=0.0075, g=5.0, P0=1000.0, eta=77.72):
    """fluid.csv's parameter cells as granlift fluid writes them on every row
    (d, rho, rho_f, eta, a, gamma0, P0, wall, grid, ...)."""
    return ("%g,%g,%g,%g,%g,%g,%g,no-slip,coarse,54x8x32,limited,200,zero"
            % (d, RHO, 0.58 * RHO, eta, a, g, P0))


def write_fluid(outdir, drag_law=True):
    """fluid/fluid.csv as granlift fluid writes it, with the reynolds and
    drag_coefficient columns figure 6 draws its CFD points from (the C_D-Re_i
    definitions of the DEM rows, base-case rho and eta); ``drag_law=False``
    leaves them out, as an older fluid.csv."""
    d = os.path.join(outdir, "fluid")
    os.makedirs(d, exist_ok=True)
    eta, a, g = 77.72, 0.0075, 5.0
    with open(os.path.join(d, "fluid.csv"), "w") as f:
        f.write(FLUID_COLUMNS + ("," + ",".join(FLUID_DRAG_LAW) if drag_law else "")
                + "," + FLUID_PARAMETERS + "\n")
        for u in (0.0, 0.05, 0.1, 0.2, 0.3, 0.5):
            lift = -0.26 * u / (1 + 1.3 * u)
            lh = math.pi * eta * g * a * a
            pp = 1.25 * lh * (1 - math.exp(-(u / 0.1) ** 1.5 / 1.2))
            drag = -6 * math.pi * eta * a * u
            f.write("%g,%g,%g,%g,%g,%g,%g" % (u, u / 0.1, lift, drag,
                                              4 * math.pi * eta * a ** 3 * g, lh, pp))
            if drag_law:
                re = RHO * 2 * a * u / eta
                cd = 8 * abs(drag) / (RHO * math.pi * (2 * a * u) ** 2) if u else float("nan")
                f.write(",%g,%g" % (re, cd))
            f.write("," + fluid_parameter_cells(a=a, g=g, eta=eta) + "\n")


def write_fluid_pathlines(fluid_dir, u, lines):
    """fluid/fluid_pathlines_<u>.csv as granlift fluid writes it (header,
    then line,t,x,z rows): ``lines`` is a list of (t, x, z) point lists."""
    with open(os.path.join(fluid_dir, "fluid_pathlines_%g.csv" % u), "w") as f:
        f.write("line,t,x,z\n")
        for k, pts in enumerate(lines):
            for t, x, z in pts:
                f.write("%d,%.6g,%.9g,%.9g\n" % (k, t, x, z))


FAKE_GRANLIFT = textwrap.dedent('''\
    #!/usr/bin/python3
    """Stand-in for 'granlift theory CASE --slip LIST' (synthetic curves)."""
    import math, sys, tomllib
    args = sys.argv[1:]
    if len(args) != 3 or args[0] != "theory" or not args[2].startswith("--slip="):
        sys.stderr.write("fake granlift: usage: theory CASE --slip=LIST\\n"); sys.exit(2)
    with open(args[1], "rb") as f:
        c = tomllib.load(f)
    d = c["bed"]["diameter"]; rho = c["bed"]["density"]
    R = c["intruder"]["size_ratio"]; P0 = c["flow"]["pressure"]; g = c["flow"]["shear_rate"]
    assert all(isinstance(v, float) for sec in c.values() for v in sec.values())
    di = R * d; a = di / 2
    I = g * d / math.sqrt(P0 / rho); mu = 0.36 + 0.55 / (0.73 / I + 1)
    eta = mu * P0 / g; nu = eta / (0.58 * rho)
    print("# fake theory")
    print("slip_velocity,slip_scaled,lift_saffman,lift_shi_rzehak,"
          "lift_leading_hemisphere,lift_positive_pressure,drag_stokes")
    for s in args[2][len("--slip="):].split(","):
        u = float(s)
        saff = -6.46 * eta * a * a * u * math.sqrt(g / nu)
        eps = math.sqrt(g * nu) / abs(u) if u else 1e9
        J = 2.255 * (1 + 0.02304 / eps ** 2) ** -12.77
        shi = saff * J / 2.255
        lh = math.pi * eta * g * a * a
        pp = 1.25 * lh * (1 - math.exp(-(abs(u) / (g * (di + d))) / 1.5))
        print("%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g" % (
            u, u / (g * (di + d)), saff, shi, lh, pp, -6 * math.pi * eta * a * u))
''')


def write_fake_granlift(path):
    with open(path, "w") as f:
        f.write(FAKE_GRANLIFT)
    os.chmod(path, 0o755)
    return path


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    full_study(sys.argv[1])

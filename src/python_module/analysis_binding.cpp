// granlift.stats, granlift.theory and granlift.fluid: the C++ statistics
// (src/stats, the lift fits of src/study), theory (src/theory) and fluid
// solver (src/fluid) called from python; nothing is recomputed here.
#include <cmath>
#include <iterator>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "python_module/bindings.hpp"
#include "stats/correlated_mean.hpp"
#include "stats/fit.hpp"
#include "study/lift_fits.hpp"
#include "theory/fluid_lift.hpp"
#include "theory/granular_scaling.hpp"
#include "theory/stokes_sphere.hpp"
#ifdef GRANLIFT_HAVE_FLUID
#include "fluid/fluid.hpp"
#include "measure/surface_columns.hpp"
#endif

namespace granlift::python {
namespace {

using Series = py::array_t<double, py::array::c_style | py::array::forcecast>;

std::span<const double> span_of(const Series& a, const char* name) {
  if (a.ndim() != 1) throw std::invalid_argument(std::string(name) + " must be one-dimensional");
  return {a.data(), static_cast<std::size_t>(a.shape(0))};
}

py::dict peak_dict(const stats::PeakFit& p) {
  py::dict d;
  d["x_max"] = p.x_max;
  d["x_max_err"] = p.x_max_err;
  d["y_max"] = p.y_max;
  d["y_max_err"] = p.y_max_err;
  d["cov_xy"] = p.cov_xy;
  d["curvature"] = p.curvature;
  d["chi2"] = p.chi2;
  d["dof"] = p.dof;
  d["first"] = p.first;
  d["count"] = p.count;
  return d;
}

py::dict zero_dict(const stats::ZeroCrossingFit& z) {
  py::dict d;
  d["x0"] = z.x0;
  d["x0_err"] = z.x0_err;
  d["slope"] = z.slope;
  d["slope_err"] = z.slope_err;
  d["chi2"] = z.chi2;
  d["dof"] = z.dof;
  d["first"] = z.first;
  d["count"] = z.count;
  return d;
}

void bind_stats(py::module_& s) {
  s.def("correlated_mean", [](const Series& x) {
    const auto e = stats::mean_with_error(span_of(x, "x"));
    py::dict d;
    d["mean"] = e.mean;
    d["sem"] = e.sem;
    d["sem_naive"] = e.sem_naive;
    d["sem_blocking"] = e.sem_blocking;
    d["blocking_converged"] = e.blocking_converged;
    d["n"] = e.n;
    d["n_eff"] = e.n_eff;
    d["cutoff_lag"] = e.cutoff_lag;
    d["g"] = e.g;
    d["g_fallback"] = e.g_fallback;
    return d;
  }, py::arg("x"), R"(Mean of a time-correlated series and its standard error (Zhang 2006,
with Flyvbjerg-Petersen blocking as cross-check; docs/statistics.md), as
`granlift stats` and summary.json give them: dict with mean, sem, sem_naive,
sem_blocking, blocking_converged, n, n_eff, cutoff_lag, g, g_fallback.)");
  s.def("blocking", [](const Series& x) {
    const auto b = stats::blocking_sem(span_of(x, "x"));
    py::list levels;
    for (const auto& l : b.levels) {
      py::dict d;
      d["block_size"] = l.block_size;
      d["blocks"] = l.blocks;
      d["sem"] = l.sem;
      d["sem_error"] = l.sem_error;
      levels.append(d);
    }
    py::dict d;
    d["sem"] = b.sem;
    d["level"] = b.level;
    d["converged"] = b.converged;
    d["levels"] = levels;
    return d;
  }, py::arg("x"), "Flyvbjerg-Petersen blocking: the plateau SEM and every level.");
  s.def("autocorrelation", [](const Series& x, std::size_t max_lag) {
    const auto r = stats::autocorrelation(span_of(x, "x"), max_lag);
    return py::array_t<double>(r.size(), r.data());
  }, py::arg("x"), py::arg("max_lag"), "Sample autocorrelation r_1..r_max_lag.");
  s.def("fit_parabola_peak", [](const Series& x, const Series& y, const Series& sigma) {
    return peak_dict(stats::fit_parabola_peak(span_of(x, "x"), span_of(y, "y"), span_of(sigma, "sigma")));
  }, py::arg("x"), py::arg("y"), py::arg("sigma"), "Weighted parabola and its maximum with errors.");
  s.def("fit_zero_crossing", [](const Series& x, const Series& y, const Series& sigma) {
    return zero_dict(stats::fit_zero_crossing(span_of(x, "x"), span_of(y, "y"), span_of(sigma, "sigma")));
  }, py::arg("x"), py::arg("y"), py::arg("sigma"), "Weighted line and its zero with errors.");
  s.def("fit_lift_curve", [](const Series& x, const Series& y, const Series& sigma) {
    const auto f = study::fit_lift_curve(
        std::vector<double>(x.data(), x.data() + span_of(x, "x").size()),
        std::vector<double>(y.data(), y.data() + span_of(y, "y").size()),
        std::vector<double>(sigma.data(), sigma.data() + span_of(sigma, "sigma").size()));
    py::dict d;
    d["peak"] = f.peak ? py::object(peak_dict(*f.peak)) : py::none();
    d["zero"] = f.zero ? py::object(zero_dict(*f.zero)) : py::none();
    d["notes"] = f.notes;
    return d;
  }, py::arg("x"), py::arg("y"), py::arg("sigma"),
     R"(The fits of fits.csv for one curve F_L(u_s): the parabola about the
maximum and the line about the zero crossing after it (peak, zero: dicts or
None; notes: why a fit is missing).)");
}

void bind_theory(py::module_& t) {
  t.def("inertial_number", &theory::inertial_number, py::arg("shear_rate"), py::arg("d"),
        py::arg("pressure"), py::arg("rho"), "I = gamma0 d / sqrt(P0/rho)");
  t.def("mu_of_I", [](double I) { return theory::mu_of_I(I); }, py::arg("I"),
        "mu(I) of Jop, Forterre & Pouliquen (2006) with the paper's parameters");
  t.def("granular_viscosity", &theory::granular_viscosity, py::arg("mu"), py::arg("pressure"),
        py::arg("shear_rate"), "eta = mu P0 / gamma0");
  t.def("lift_force_scale", &theory::lift_force_scale, py::arg("pressure"), py::arg("d_i"),
        py::arg("d"), "P0 (d_i + d)^2 / 4 (paper Sec. 3.1.2)");
  t.def("slip_velocity_scale", &theory::slip_velocity_scale, py::arg("shear_rate"), py::arg("d_i"),
        py::arg("d"), "gamma0 (d_i + d)");

  py::class_<theory::FluidAnalogue>(t, "FluidAnalogue",
                                    "A Newtonian fluid standing in for the bed (Sec. 3.3): SI fields")
      .def(py::init<>())
      .def_readwrite("density", &theory::FluidAnalogue::density)
      .def_readwrite("viscosity", &theory::FluidAnalogue::viscosity)
      .def_readwrite("radius", &theory::FluidAnalogue::radius)
      .def_readwrite("shear_rate", &theory::FluidAnalogue::shear_rate)
      .def_readwrite("pressure", &theory::FluidAnalogue::pressure)
      .def("__repr__", [](const theory::FluidAnalogue& f) {
        return "FluidAnalogue(density=" + std::to_string(f.density) + ", viscosity=" +
               std::to_string(f.viscosity) + ", radius=" + std::to_string(f.radius) + ")";
      });
  t.def("fluid_analogue",
        [](const Case& c, double phi) {
          return theory::granular_fluid_analogue(c.spec.bed.diameter, c.spec.intruder_diameter(),
                                                 c.spec.bed.density, c.spec.flow.pressure,
                                                 c.spec.flow.shear_rate, phi);
        },
        py::arg("case"), py::arg("packing_fraction") = theory::kDefaultPackingFraction,
        "The analogue of a case: rho_f = rho phi, eta = mu(I) P0/gamma0, a = d_i/2");
  t.def("granular_fluid_analogue",
        [](double d, double di, double rho, double P0, double g, double phi) {
          return theory::granular_fluid_analogue(d, di, rho, P0, g, phi);
        },
        py::arg("bed_diameter"), py::arg("intruder_diameter"), py::arg("particle_density"),
        py::arg("pressure"), py::arg("shear_rate"),
        py::arg("packing_fraction") = theory::kDefaultPackingFraction);
  t.def("saffman_lift", py::vectorize([](theory::FluidAnalogue f, double u) { return theory::saffman_lift(f, u); }), py::arg("fluid"), py::arg("slip"),
        "Saffman (1965) lift, paper eq. C.1 (N); slip may be an array");
  t.def("shi_rzehak_lift", py::vectorize([](theory::FluidAnalogue f, double u) { return theory::shi_rzehak_lift(f, u); }), py::arg("fluid"), py::arg("slip"),
        "Shi & Rzehak (2019) lift, eqs. C.2-C.3 (N)");
  // The analogue is taken by value: pybind11's vectorize passes a
  // non-vectorized argument through a non-const pointer.
  auto stokes = [](const theory::FluidAnalogue& f, double u) {
    theory::StokesShearFlow s;
    s.viscosity = f.viscosity;
    s.radius = f.radius;
    s.shear_rate = f.shear_rate;
    s.slip_velocity = u;
    s.pressure = f.pressure;
    return s;
  };
  t.def("stokes_drag", py::vectorize([stokes](theory::FluidAnalogue f, double u) {
          return theory::stokes_drag(stokes(f, u));
        }), py::arg("fluid"), py::arg("slip"), "-6 pi eta a u_s (N)");
  t.def("leading_hemisphere_lift", py::vectorize([stokes](theory::FluidAnalogue f, double u) {
          return theory::leading_hemisphere_lift(stokes(f, u));
        }), py::arg("fluid"), py::arg("slip"), "Stokes traction on the leading half only (N)");
  t.def("positive_pressure_lift", py::vectorize([stokes](theory::FluidAnalogue f, double u) {
          return theory::positive_pressure_lift(stokes(f, u));
        }), py::arg("fluid"), py::arg("slip"), "Stokes (P>0, tau=0) modification (N)");
}

#ifdef GRANLIFT_HAVE_FLUID
py::dict columns(const std::vector<fluid::SurfaceCell>& s) {
  std::vector<double> c[13];
  for (const auto& q : s) {
    const double v[13] = {q.theta, q.phi, q.nx, q.ny, q.nz, q.area, q.pressure,
                          q.shear_x, q.shear_y, q.shear_z, q.P_z, q.tau_z, q.sigma_z};
    for (int k = 0; k < 13; ++k) c[k].push_back(v[k]);
  }
  // Keyed as fluid_surface_<u>.csv's columns, in their order.
  static_assert(std::size(measure::kSurfaceColumns) == 13);
  py::dict d;
  for (int k = 0; k < 13; ++k)
    d[measure::kSurfaceColumns[k].name] = py::array_t<double>(c[k].size(), c[k].data());
  return d;
}

void bind_fluid(py::module_& f) {
  py::register_exception<fluid::FluidError>(f, "FluidError", PyExc_RuntimeError);
  py::class_<fluid::Problem>(f, "Problem", R"(Steady Navier-Stokes flow past the fixed sphere
in linear shear (docs/fluid.md): Problem(analogue, slip_velocity); grid
'coarse'|'medium'|'fine', outer_radius (in a), free_slip.)")
      .def(py::init<const theory::FluidAnalogue&, double>(), py::arg("fluid"), py::arg("slip_velocity"))
      .def_readwrite("slip_velocity", &fluid::Problem::slip_velocity)
      .def_readwrite("outer_radius", &fluid::Problem::outer_radius)
      .def_readwrite("max_iterations", &fluid::Problem::max_iterations)
      .def_readwrite("memory_limit", &fluid::Problem::memory_limit)
      .def_property("grid",
          [](const fluid::Problem& p) {
            return std::string(p.grid == fluid::GridLevel::Fine     ? "fine"
                               : p.grid == fluid::GridLevel::Medium ? "medium"
                                                                    : "coarse");
          },
          [](fluid::Problem& p, const std::string& g) {
            if (g == "coarse") p.grid = fluid::GridLevel::Coarse;
            else if (g == "medium") p.grid = fluid::GridLevel::Medium;
            else if (g == "fine") p.grid = fluid::GridLevel::Fine;
            else throw std::invalid_argument("grid '" + g + "': use coarse, medium or fine");
          })
      .def_property("free_slip", [](const fluid::Problem& p) { return p.wall == fluid::Wall::FreeSlip; },
                    [](fluid::Problem& p, bool v) { p.wall = v ? fluid::Wall::FreeSlip : fluid::Wall::NoSlip; });
  f.def("solve", [](const fluid::Problem& p) {
    fluid::Result r;
    {
      py::gil_scoped_release nogil;
      r = fluid::solve(p);
    }
    py::dict d;
    d["lift"] = r.lift;
    d["drag"] = r.drag;
    d["torque_y"] = r.torque_y;
    d["lift_leading_hemisphere"] = r.lift_leading_hemisphere;
    d["lift_positive_pressure"] = r.lift_positive_pressure;
    d["iterations"] = r.iterations;
    d["seconds"] = r.seconds;
    d["surface"] = columns(r.surface);
    return d;
  }, py::arg("problem"), "Solves (GIL released): forces in N, the surface map as arrays.");
}
#endif

}  // namespace

void bind_analysis(py::module_& m) {
  auto s = m.def_submodule("stats", "Correlated standard errors, blocking and fits (src/stats)");
  bind_stats(s);
  auto t = m.def_submodule("theory", "Granular scales, mu(I), fluid-analogue lift theories (src/theory)");
  bind_theory(t);
#ifdef GRANLIFT_HAVE_FLUID
  auto f = m.def_submodule("fluid", "The Navier-Stokes solver of the fluid analogue (src/fluid)");
  bind_fluid(f);
#endif
}

}  // namespace granlift::python

// granlift.Simulation: a shear cell (cell/shear_cell.hpp) stepped from
// python, its particle state read as NumPy arrays.
//
// The state is structure-of-arrays (core/particles.hpp): one contiguous
// array per component. positions() etc. are (N, 3) copies, since the
// components are separate arrays; view("x") is a read-only view of one
// component without a copy. A neighbour-list rebuild reorders the particles
// into new arrays (Particles::permute), so a view is only valid until the
// next step: step() refuses to run while a view is alive (del it, or keep
// a .copy()).
#include <array>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "cell/shear_cell.hpp"
#include "measure/timeseries.hpp"
#include "python_module/bindings.hpp"

namespace granlift::python {
namespace {

class PySimulation {
 public:
  // The intruder's contacts are recorded every step, so that sample() has
  // the lift's normal part whatever the step (a run records them only where
  // it samples or maps them).
  explicit PySimulation(const Case& c) : cell_(std::make_unique<cell::ShearCell>(c.spec)) {
    cell_->sim().record_intruder_contacts = true;
  }

  cell::ShearCell& cell() { return *cell_; }

  void step(std::uint64_t n) {
    refuse_if_viewed("step");
    if (n == 0) return;
    py::gil_scoped_release nogil;
    if (n == 1) cell_->step(true);
    else cell_->advance(n);
  }

  // One component as an (N,) read-only view, its base this object.
  py::array view(const std::string& name, const py::object& self) {
    const auto* v = component(name);
    const std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(v->size())};
    const std::vector<py::ssize_t> strides{static_cast<py::ssize_t>(sizeof(double))};
    py::array a(py::dtype::of<double>(), shape, strides, v->data(), self);
    a.attr("setflags")(py::arg("write") = false);
    views_.push_back(py::weakref(a));
    return a;
  }

  // Three components as an (N, 3) copy.
  py::array_t<double> stacked(const char* a, const char* b, const char* c) const {
    const auto *x = component(a), *y = component(b), *z = component(c);
    py::array_t<double> out(std::vector<py::ssize_t>{static_cast<py::ssize_t>(x->size()), 3});
    auto o = out.mutable_unchecked<2>();
    for (std::size_t i = 0; i < x->size(); ++i) {
      o(i, 0) = (*x)[i];
      o(i, 1) = (*y)[i];
      o(i, 2) = (*z)[i];
    }
    return out;
  }

  py::array_t<double> copy_of(const char* name) const {
    const auto* v = component(name);
    return py::array_t<double>(v->size(), v->data());
  }

  const std::vector<double>* component(const std::string& name) const {
    const auto& p = cell_->sim().particles;
    const std::vector<std::pair<const char*, const std::vector<double>*>> all = {
        {"x", &p.x},   {"y", &p.y},   {"z", &p.z},   {"vx", &p.vx}, {"vy", &p.vy},
        {"vz", &p.vz}, {"wx", &p.wx}, {"wy", &p.wy}, {"wz", &p.wz}, {"fx", &p.fx},
        {"fy", &p.fy}, {"fz", &p.fz}, {"tx", &p.tx}, {"ty", &p.ty}, {"tz", &p.tz},
        {"radius", &p.radius}, {"mass", &p.mass}};
    std::string names;
    for (const auto& [n, v] : all) {
      if (name == n) return v;
      names += names.empty() ? n : std::string(", ") + n;
    }
    throw py::key_error(fmt::format("no particle component '{}': one of {}", name, names));
  }

 private:
  void refuse_if_viewed(const char* what) {
    std::vector<py::weakref> alive;
    for (auto& w : views_)
      if (!w().is_none()) alive.push_back(w);
    views_ = alive;
    if (!views_.empty())
      throw std::runtime_error(fmt::format(
          "Simulation.{}: {} view(s) of the particle arrays are alive; a step may reorder the "
          "particles into new arrays: del the views (or keep view(...).copy()) first",
          what, views_.size()));
  }

  std::unique_ptr<cell::ShearCell> cell_;
  std::vector<py::weakref> views_;
};

}  // namespace

void bind_simulation(py::module_& m) {
  py::class_<PySimulation>(m, "Simulation", R"(A shear cell built from a case (the paper's
cell, cell/shear_cell.hpp): step it and read its particles. positions(),
velocities(), angular_velocities(), forces(), torques() are (N, 3) copies and
radii() an (N,) copy; view(name) is a read-only view of one component (x,
y, z, vx, ..., fx, fy, fz, radius, mass) valid until the next step.)")
      .def(py::init([](const Case& c) {
             py::gil_scoped_release nogil;
             return new PySimulation(c);
           }),
           py::arg("case"))
      .def("step", &PySimulation::step, py::arg("n") = 1,
           "Advances n time steps with the cell's walls, controllers and phases (GIL released).")
      .def("view",
           [](py::object self, const std::string& name) {
             return self.cast<PySimulation&>().view(name, self);
           },
           py::arg("name"), "One particle component as a read-only view (no copy), valid until the next step.")
      .def("positions", [](const PySimulation& s) { return s.stacked("x", "y", "z"); })
      .def("velocities", [](const PySimulation& s) { return s.stacked("vx", "vy", "vz"); })
      .def("angular_velocities", [](const PySimulation& s) { return s.stacked("wx", "wy", "wz"); })
      .def("forces", [](const PySimulation& s) { return s.stacked("fx", "fy", "fz"); })
      .def("torques", [](const PySimulation& s) { return s.stacked("tx", "ty", "tz"); })
      .def("radii", [](const PySimulation& s) { return s.copy_of("radius"); })
      .def("kinds", [](PySimulation& s) {
        const auto& k = s.cell().sim().particles.kind;
        return py::array_t<std::uint8_t>(k.size(), k.data());
      }, "0 bed, 1 wall, 2 intruder (copy)")
      .def_property_readonly("intruder_index", [](PySimulation& s) { return s.cell().intruder_index(); })
      .def_property_readonly("size", [](PySimulation& s) { return s.cell().sim().particles.size(); })
      .def_property_readonly("time", [](PySimulation& s) { return s.cell().sim().time; })
      .def_property_readonly("step_count", [](PySimulation& s) { return s.cell().sim().step_count; })
      .def_property_readonly("time_step", [](PySimulation& s) { return s.cell().sim().dt; })
      .def_property_readonly("total_steps", [](PySimulation& s) { return s.cell().total_steps(); })
      .def_property_readonly("phase", [](PySimulation& s) { return s.cell().phase(); },
                             "1 pressure-controlled, 2 fixed-volume settling, 3 measuring")
      .def("sample", [](PySimulation& s) {
        const auto r = s.cell().sample();
        const auto v = measure::timeseries_row(r);
        py::dict d;
        for (std::size_t k = 0; k < v.size(); ++k) d[measure::kTimeseriesColumns[k].name] = v[k];
        d["phase"] = r.phase;
        return d;
      }, "The observables now, named as timeseries.csv's columns (SI).");
}

}  // namespace granlift::python

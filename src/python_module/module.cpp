// granlift._granlift: the C++ half of the python package granlift
// (python/granlift/__init__.py re-exports it).
#include "python_module/bindings.hpp"

#include "io/provenance.hpp"

namespace granlift::python {

py::object to_python(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (auto it = j.begin(); it != j.end(); ++it) d[py::str(it.key())] = to_python(it.value());
      return d;
    }
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const auto& v : j) l.append(to_python(v));
      return l;
    }
    case nlohmann::json::value_t::string: return py::str(j.get<std::string>());
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: return py::float_(j.get<double>());
    default: return py::none();
  }
}

}  // namespace granlift::python

PYBIND11_MODULE(_granlift, m) {
  m.doc() = "granlift: the shear-cell DEM engine, its statistics, theory and fluid solver";
#ifdef GRANLIFT_VERSION
  m.attr("__version__") = GRANLIFT_VERSION;
#endif
  m.def(
      "provenance",
      []() {
        return granlift::python::to_python(
            granlift::io::provenance_json(granlift::io::collect_provenance()));
      },
      R"(The provenance of this process now, as summary.json["provenance"] records it
(io/provenance.hpp, docs/provenance.md): version, git_commit, git_dirty,
compiler, flags, build_type, openmp_threads, host, date, command_line.)");
  granlift::python::bind_case(m);
  granlift::python::bind_simulation(m);
  granlift::python::bind_analysis(m);
}

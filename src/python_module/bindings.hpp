#pragma once
// The parts of the python module granlift._granlift (docs/python.md): cases
// and runs, the Simulation object, and the analysis (stats, fits, theory,
// fluid solver). Each binds C++ functions of src/; nothing is recomputed here.
#include <string>

#include <nlohmann/json.hpp>
#include <pybind11/pybind11.h>

#include "io/case.hpp"

namespace granlift::python {

namespace py = pybind11;

// A case as python holds it: the TOML text it came from, the overrides set
// on it in order, and the resolved spec they give (io::parse_case).
struct Case {
  std::string text;
  std::string source;
  std::vector<std::string> overrides;
  io::CaseSpec spec;
};

// A JSON document as python objects (dict, list, float, int, str, bool, None).
py::object to_python(const nlohmann::json& j);

void bind_case(py::module_& m);
void bind_simulation(py::module_& m);
void bind_analysis(py::module_& m);

}  // namespace granlift::python

// granlift.Case and granlift.run: a case file with --set overrides, checked
// by the same C++ (io/case) as the command line, and its run (cell/run_case).
#include <Python.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include <fmt/format.h>

#include <pybind11/stl.h>

#include "cell/run_case.hpp"
#include "study/gather.hpp"
#include "python_module/bindings.hpp"

namespace granlift::python {
namespace {

// A python value as the text of `--set key=value`: bool -> true/false,
// numbers as python writes them (round-trip), strings as they are.
std::string override_text(const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(v) || py::isinstance<py::float_>(v)) return py::repr(v).cast<std::string>();
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  throw py::type_error(fmt::format("case value {} is not a number, bool or str",
                                   py::repr(v).cast<std::string>()));
}

Case load(const std::string& path, const std::vector<std::string>& overrides) {
  Case c;
  c.spec = io::load_case(path, overrides);  // the file's messages, as the CLI gives them
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  c.text = ss.str();
  c.source = path;
  c.overrides = overrides;
  return c;
}

// The case with one more override; the case itself is unchanged if it is bad.
Case with_value(const Case& c, const std::string& key, const py::handle& value) {
  Case n = c;
  n.overrides.push_back(key + "=" + override_text(value));
  n.spec = io::parse_case(n.text, n.source, n.overrides);
  return n;
}

}  // namespace

void bind_case(py::module_& m) {
  // io::CaseError -> granlift.CaseError (a ValueError) with the CLI's message.
  py::register_exception<io::CaseError>(m, "CaseError", PyExc_ValueError);

  py::class_<Case>(m, "Case", R"(A granlift case: a TOML case file (docs/case-files.md) and the
overrides set on it, resolved and checked by the same C++ as `granlift run
CASE --set key=value`. Case() is the paper's defaults.)")
      .def(py::init([]() {
             Case c;
             c.source = "(paper defaults)";
             c.spec = io::parse_case("", c.source);
             return c;
           }))
      .def_static("load", &load, py::arg("path"), py::arg("overrides") = std::vector<std::string>{},
                  "Reads a case file; `overrides` are 'section.key=value' strings as --set takes. "
                  "Raises CaseError naming the key, the value and what is allowed.")
      .def_static("from_toml",
                  [](const std::string& text, const std::string& source) {
                    Case c;
                    c.text = text;
                    c.source = source;
                    c.spec = io::parse_case(text, source);
                    return c;
                  },
                  py::arg("text"), py::arg("source") = "(text)")
      .def(
          "set",
          [](Case& c, const std::string& key, const py::object& value) -> Case& {
            c = with_value(c, key, value);
            return c;
          },
          py::arg("key"), py::arg("value"), py::return_value_policy::reference_internal,
          "Sets 'section.key' to value, checked as `--set section.key=value` is; raises "
          "CaseError (and leaves the case unchanged) if it is not allowed. Returns the case.")
      .def("resolved", [](const Case& c) { return to_python(io::case_to_json(c.spec)); },
           "Every key of the resolved case as a dict {section: {key: value}} (SI units).")
      .def("to_toml", [](const Case& c) { return io::case_to_toml(c.spec); },
           "The resolved case as a commented case file (round-trips through Case.from_toml).")
      .def_property_readonly("source", [](const Case& c) { return c.source; })
      .def_property_readonly("overrides", [](const Case& c) { return c.overrides; })
      .def("copy", [](const Case& c) { return c; })
      .def("__repr__", [](const Case& c) {
        return fmt::format("granlift.Case('{}' with {} override(s))", c.source, c.overrides.size());
      });

  m.def(
      "run",
      [](const Case& case_in, const std::string& out, std::optional<int> threads, bool resume,
         const py::object& progress) {
        Case c = case_in;
        if (threads) c = with_value(c, "run.threads", py::int_(*threads));
        // The run releases the GIL; every progress line (about every 2 s of
        // wall time, cell/run_case.cpp) takes it back to check for Ctrl-C:
        // KeyboardInterrupt leaves the last checkpoint (output.
        // checkpoint_interval) for run(..., resume=True).
        auto hook = [&progress](const std::string& line) {
          py::gil_scoped_acquire gil;
          if (PyErr_CheckSignals() != 0) throw py::error_already_set();
          if (!progress.is_none()) progress(line);
        };
        nlohmann::json summary;
        {
          py::gil_scoped_release nogil;
          summary = cell::run_case(c.spec, out, resume, hook);
        }
        return to_python(summary);
      },
      py::arg("case"), py::arg("out"), py::arg("threads") = py::none(), py::arg("resume") = false,
      py::arg("progress") = py::none(),
      R"(Runs a case into the folder `out` as `granlift run CASE --out OUT` does
(timeseries.csv, summary.json, checkpoint.bin, ...; docs/shear-cell.md) and
returns the summary as a dict. threads: OpenMP threads (run.threads).
progress(line) is called with the progress line about every 2 s. Ctrl-C
(KeyboardInterrupt) stops the run within about 2 s, leaving the last
checkpoint; run(case, out, resume=True) continues from it bitwise.)");

  m.def(
      "gather",
      [](const std::string& dir) {
        study::GatherReport g;
        {
          py::gil_scoped_release nogil;
          g = study::gather(std::filesystem::path(dir), nullptr);
        }
        py::dict d;
        d["rows"] = g.rows;
        d["done"] = g.done;
        d["fit_sets"] = g.fit_sets;
        d["problems"] = py::cast(g.problems);
        return d;
      },
      py::arg("dir"),
      R"(Gathers DIR/cases/*/summary.json into DIR/results.csv and DIR/fits.csv (with
their units sidecars) as `granlift sweep --gather-only` does: runs made with
run(case, out=DIR/cases/NAME) become a study that load_study and `granlift
figures DIR` read.)");
}

}  // namespace granlift::python

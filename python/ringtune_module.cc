// ringtune._ringtune: the Python binding of the C++ API (pybind11). The package's
// ringtune/__init__.py re-exports it and adds read_report(). This file defines the module: the
// exception types, the Config class (py_config.h) and the module's functions and constants.
//
// Only the files of python/ see Python. They convert Python values to the library's types at the
// boundary (convert.h: TypeError naming the argument for a wrong type, ValueError for a value
// outside an argument's range, ringtune.ConfigError for a config or gains rule, with the
// library's message), release the GIL around every simulation, and convert the library's
// results back: NumPy arrays for series and metrics, and the report module's JSON as dicts.
// Nothing here computes a number: every value comes from the same library call as the CLI's.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <exception>
#include <string>

#include "python/convert.h"
#include "python/py_config.h"
#include "ringtune/ringtune.h"

PYBIND11_MODULE(_ringtune, m) {
  using ringtune::python::PyConfig;
  m.doc() = "ringtune's C++ library in Python (see the ringtune package)";
  ringtune::QuietCeresLogging();
  ringtune::python::InstallForkHandler();  // the module is glog's host in Python: no log lines

  // ringtune.Error and its subclasses, each also a standard exception of its kind.
  static py::exception<ringtune::Error> error(m, "Error", PyExc_Exception);
  static py::exception<ringtune::ConfigError> config_error(
      m, "ConfigError", py::make_tuple(error, py::handle(PyExc_ValueError)));
  static py::exception<ringtune::IoError> io_error(
      m, "IoError", py::make_tuple(error, py::handle(PyExc_OSError)));
  static py::exception<ringtune::OutputError> output_error(
      m, "OutputError", py::make_tuple(error, py::handle(PyExc_OSError)));
  static py::exception<ringtune::ResumeError> resume_error(m, "ResumeError", error);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ringtune::ConfigError& e) {
      config_error(e.what());
    } catch (const ringtune::IoError& e) {
      io_error(e.what());
    } catch (const ringtune::OutputError& e) {
      output_error(e.what());
    } catch (const ringtune::ResumeError& e) {
      resume_error(e.what());
    } catch (const ringtune::Error& e) {
      error(e.what());
    }
  });

  py::class_<PyConfig>(m, "Config", R"doc(
A loaded, validated ringtune config and its resolved scenario batch. Make one with
ringtune.load_config(); it is immutable (load again with overrides to change it).)doc")
      .def_property_readonly("name", [](const PyConfig& c) { return c.config().name; })
      .def_property_readonly(
          "resolved", [](const PyConfig& c) { return ringtune::python::ToPython(c.config().resolved); },
          "The fully resolved config (every field, defaults included), as a dict.")
      .def_property_readonly(
          "gains", [](const PyConfig& c) { return ringtune::python::ToPython(ringtune::GainsJson(c.config().gains)); },
          "The config's gains (vref_max None when there is no cap).")
      .def_property_readonly("scenarios",
                             [](const PyConfig& c) {
                               py::list names;
                               for (const auto& s : c.batch().scenarios()) names.append(s.name);
                               return names;
                             },
                             "The names of the batch's scenarios, in batch order.")
      .def_property_readonly("objectives",
                             [](const PyConfig& c) { return c.config().tuner.objectives; })
      .def("simulate", &PyConfig::Simulate, py::arg("gains") = py::none(),
           py::arg("scenario") = 0, py::arg("every") = 1, R"doc(
Simulates one scenario of the batch (an index or a name; 0 is the base scenario) with `gains`
(None: the config's; a dict of any of mu1, mu2, k, k2, k3, vref_max, the rest the config's; or
5 or 6 numbers). Returns a dict of NumPy arrays named as the CSV's columns, one row every
`every` steps and the last step: t, pl, pf, vf, q (N x 3), f1, f2, ring_error, vref, s, xi,
ud, u (N x 3); plus metrics and extremes (as in simulate --json), settled, diverged,
termination, scenario and gains.)doc")
      .def("evaluate", &PyConfig::Evaluate, py::arg("gains"), py::arg("threads") = py::none(),
           R"doc(
Scores gains over the batch: one gains dict (or 5 or 6 numbers), or many (a list of dicts, an
(n, 5) or (n, 6) array, columns mu1, mu2, k, k2, k3[, vref_max]). Many vectors run in
parallel on `threads` threads (default: the number of cores), without the GIL. Returns
gains, aggregate (metric -> value, or -> (n,) array), settled and diverged (counts),
per_scenario (metric -> (S,) or (n, S) array, with settled, diverged and t_end), scenarios
(names) and threads.)doc")
      .def("tune", &PyConfig::Tune, py::arg("budget") = py::none(), py::arg("seed") = py::none(),
           py::arg("threads") = py::none(), py::arg("progress") = py::none(), R"doc(
Runs the tuning search (as `ringtune tune`, without a journal) and returns the report as a dict,
the content of the JSON file. `progress(info)` is called after every evaluation with a dict
(evaluations, budget, replayed, front, id, gains, objectives, feasible). A KeyboardInterrupt
(Ctrl-C, or raised by `progress`) stops the search cleanly and returns the partial report
("partial": True); any other exception from `progress` stops it and is re-raised.)doc")
      .def("__repr__", [](const PyConfig& c) {
        return "<ringtune.Config '" + c.config().name + "': " +
               std::to_string(c.batch().size()) +
               (c.batch().size() == 1 ? " scenario>" : " scenarios>");
      });

  m.def("load_config", &ringtune::python::LoadConfigArgument, py::arg("source"),
        py::arg("overrides") = py::none(), R"doc(
Loads and validates a config: a path, 'builtin:NAME', JSON text (a str starting with '{') or a
dict, then `overrides` with the --set semantics ({"gains.mu1": 1.0, "leader.kind": "sturn"} or
["gains.mu1=1"]). Raises ringtune.ConfigError with the CLI's message.)doc");
  m.def("builtin_configs", &ringtune::BuiltinConfigNames,
        "The names of the embedded configs (builtin:NAME).");
  m.def("default_threads", &ringtune::DefaultThreads, "The number of cores (threads=None).");
  m.attr("GAIN_NAMES") = [] {
    py::list names;
    for (int i = 0; i < ringtune::kNumGains; ++i) names.append(ringtune::GainName(i));
    return py::tuple(names);
  }();
  m.attr("METRIC_NAMES") = py::tuple(py::cast(ringtune::MetricNames()));
  m.attr("__version__") = ringtune::Version();
  m.attr("git_hash") = ringtune::GitHash();
}

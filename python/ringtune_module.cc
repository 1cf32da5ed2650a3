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
  ringtune::QuietCeresLogging();  // the module is glog's host in Python: no log lines
  ringtune::python::InstallForkHandler();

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

  error.attr("__doc__") =
      "The base class of every error ringtune raises itself (ConfigError, IoError, OutputError,\n"
      "ResumeError). Its message is the CLI's message without the 'ringtune: ' prefix.";
  config_error.attr("__doc__") =
      "A config, override, gains or report rule is broken (also a ValueError). The message\n"
      "names the field (its JSON path), the value and the rule, as the CLI's does.";
  io_error.attr("__doc__") = "A file cannot be read or written (also an OSError).";
  output_error.attr("__doc__") =
      "An output path is refused: not a regular file, an input, or not writable (also an\n"
      "OSError).";
  resume_error.attr("__doc__") = "A journal cannot be resumed (it belongs to another run).";

  py::class_<PyConfig>(m, "Config", R"doc(
A loaded, validated ringtune config and its resolved scenario batch.

Make one with ringtune.load_config(); a Config cannot be constructed directly. It is
immutable: load again with overrides to change it.

Attributes
----------
name : str
    The config's name ("<dict>" or "<json text>" for a config given inline).
resolved : dict
    The fully resolved config, every field with its default.
gains : dict
    The config's gains (vref_max None when there is no cap).
scenarios : list of str
    The names of the batch's scenarios, in batch order.
objectives : list of str
    tuner.objectives.
)doc")
      .def_property_readonly("name", [](const PyConfig& c) { return c.config().name; },
                             "The config's name (str): its \"name\" field, or \"<dict>\" / "
                             "\"<json text>\" for a config given inline.")
      .def_property_readonly(
          "resolved", [](const PyConfig& c) { return ringtune::python::ToPython(c.config().resolved); },
          "The fully resolved config (every field, defaults included), as a dict: what "
          "`ringtune config show --resolved` prints.")
      .def_property_readonly(
          "gains", [](const PyConfig& c) { return ringtune::python::ToPython(ringtune::GainsJson(c.config().gains)); },
          "The config's gains as a dict of mu1, mu2, k, k2, k3 and vref_max (None when there "
          "is no cap).")
      .def_property_readonly("scenarios",
                             [](const PyConfig& c) {
                               py::list names;
                               for (const auto& s : c.batch().scenarios()) names.append(s.name);
                               return names;
                             },
                             "The names of the batch's scenarios (list of str), in batch order; "
                             "index 0 is the base scenario.")
      .def_property_readonly("objectives",
                             [](const PyConfig& c) { return c.config().tuner.objectives; },
                             "The tuning objectives, tuner.objectives (list of str).")
      .def("simulate", &PyConfig::Simulate, py::arg("gains") = py::none(),
           py::arg("scenario") = 0, py::arg("every") = 1, R"doc(
Simulates one scenario of the batch and returns its time series as NumPy arrays.

Parameters
----------
gains : None, dict or sequence of 5 or 6 numbers, optional
    None: the config's gains. A dict of any of mu1, mu2, k, k2, k3, vref_max (the rest are
    the config's; vref_max None or inf for no cap), or the numbers in that order.
scenario : int or str, optional
    The scenario's index in the batch or its name (0, the default, is the base scenario).
every : int, optional
    Keep one row every `every` steps, plus the last step (1 to 1000000000).

Returns
-------
dict
    t, f1, f2, ring_error of shape (N,) and pl, pf, vf, q, vref, s, xi, ud, u of shape
    (N, 3), named as the CSV's columns; metrics and extremes (the objects of
    `simulate --json`), settled, diverged, termination, scenario and gains.

Raises
------
ringtune.ConfigError
    if a gain breaks its rule (named with its value and the rule).
ValueError
    if `scenario` or `every` is out of range, or if the series would hold more than
    1,082,401 rows (256 MiB of arrays; sim.T / sim.dt / every + 1 rows): the message
    names sim.T, sim.dt, the limit and the smallest `every` that fits.
TypeError
    if an argument has the wrong type (the message names it).
KeyboardInterrupt
    on Ctrl-C (checked every 8192 steps). Its attribute `partial` holds the rows
    simulated so far (the series arrays, scenario and gains; no metrics).
)doc")
      .def("evaluate", &PyConfig::Evaluate, py::arg("gains"), py::arg("threads") = py::none(),
           R"doc(
Scores gains over the config's scenario batch, as `ringtune evaluate` does.

Parameters
----------
gains : dict, sequence, list of dicts or array
    One gains vector (a dict, or 5 or 6 numbers) or many (a list of dicts, an (n, 5) or
    (n, 6) array, columns mu1, mu2, k, k2, k3[, vref_max]; inf for no cap).
threads : int or None, optional
    Threads to use (default: the number of cores). Many vectors run in parallel, one per
    thread, without the GIL; one vector runs its scenarios in parallel. The results are the
    same bits at every thread count.

Returns
-------
dict
    gains, aggregate (metric -> value, or -> (n,) array), settled and diverged (counts),
    per_scenario (metric -> (S,) or (n, S) array, plus settled, diverged and t_end),
    scenarios (names) and threads (the thread count used).

Raises
------
ringtune.ConfigError
    if a gain breaks its rule.
ValueError, TypeError
    for a wrong shape, range or type of an argument (the message names it).
KeyboardInterrupt
    on Ctrl-C, checked between chunks of 4 vectors per thread. Its attribute `partial` is
    the dict this call returns, for the vectors evaluated before the stop (the first rows
    of `gains`).
RuntimeWarning
    (a warning, not raised unless warnings are errors) in a process forked after its parent
    ran ringtune on several threads: the call then runs on one thread.
)doc")
      .def("tune", &PyConfig::Tune, py::arg("budget") = py::none(), py::arg("seed") = py::none(),
           py::arg("threads") = py::none(), py::arg("progress") = py::none(), R"doc(
Runs the tuning search (as `ringtune tune`, without a journal) and returns its report.

Parameters
----------
budget : int or None, optional
    Evaluations to spend (1 to 1000000000; default: tuner.budget).
seed : int or None, optional
    The search's seed (0 to 2^53; default: tuner.seed).
threads : int or None, optional
    Threads to use (default: the number of cores); the report is the same at every count.
progress : callable or None, optional
    Called after every evaluation with a dict: evaluations, budget, replayed, front (its
    size), id, gains, objectives, feasible, and as the CLI's progress line has them:
    hypervolume (of the front in the normalised space, recomputed at most every 0.25 s and
    at the last evaluation), dominate_baseline (front points that dominate the baseline),
    elapsed_s, evals_per_s (fresh evaluations per second) and eta_s (the remaining budget at
    that rate; None before a fresh evaluation).

Returns
-------
dict
    The report, the content of the JSON file `ringtune tune --out` writes (schema
    "ringtune.pareto/1"). After a stop it is the partial report ("partial": True, "stop":
    "interrupted").

Raises
------
ringtune.ConfigError
    if `budget` or `seed` makes the config invalid.
ValueError, TypeError
    for an argument out of range or of the wrong type.
Exception
    any exception other than KeyboardInterrupt raised by `progress` stops the search and is
    re-raised. A KeyboardInterrupt (Ctrl-C, or raised by `progress`) is not raised: the
    search stops and the partial report is returned.
)doc")
      .def("sensitivity", &PyConfig::Sensitivity, py::arg("gains"), py::arg("steps") = py::none(),
           py::arg("threads") = py::none(), R"doc(
The local sensitivity of gains to each searched gain, as `ringtune sensitivity` computes it.

Each searched gain (tuner.bounds, not fixed) is multiplied by (1 - step) and (1 + step), and
the objectives and the settled count are evaluated there; each gain's margins down and up are
the smallest relative changes found (by a scan up to the bounds, then a bisection to 1 %)
that make a scenario stop settling or cross a tuner constraint. The evaluations run in
parallel batches; the result is the same at every thread count.

Parameters
----------
gains : dict or sequence
    One gains vector (a dict, or 5 or 6 numbers); the rest from the config's gains.
steps : float, sequence of float or None, optional
    The relative steps of the elasticities, each in (0, 1) (default: 0.1).
threads : int or None, optional
    Threads to use (default: the number of cores).

Returns
-------
dict
    The report `ringtune sensitivity --json` writes (schema "ringtune.sensitivity/1"), with
    report "" and point label "the given gains": per gain its samples (down, up: the
    objectives, elasticity per objective, settled), sharpness and margins (down, up).

Raises
------
ringtune.ConfigError
    if a gain breaks its rule or a step is not in (0, 1).
ValueError, TypeError
    for an argument of the wrong shape, range or type (the message names it).
)doc")
      .def("verify", &PyConfig::Verify, py::arg("gains"), py::arg("scenarios"), py::arg("seed"),
           py::arg("reported_settled") = py::none(), py::arg("reported_scenarios") = py::none(),
           py::arg("threads") = py::none(), R"doc(
Checks gains on a fresh batch drawn from the config's generators, as `ringtune verify` does.

The fresh batch holds `scenarios` scenarios shared among scenarios.generators in proportion
to their counts, generator g drawing with seed `seed` + g (the base and explicit scenarios
are left out). The gains and tuner.baseline are evaluated there; they hold when the gains
settle at least the share reported_settled / reported_scenarios of the scenarios, dominate
the baseline on the tuner objectives and meet every tuner constraint.

Parameters
----------
gains : dict or sequence
    One gains vector (a dict, or 5 or 6 numbers); the rest from the config's gains.
scenarios : int
    Scenarios of the fresh batch, 1 to 100000.
seed : int
    Seed of the fresh batch, 0 to 2^53 (less the number of generators).
reported_settled : int or None, optional
    Scenarios the gains settled in their report (with reported_scenarios); default: the
    gains must settle every fresh scenario.
reported_scenarios : int or None, optional
    Scenarios of that report's batch (with reported_settled).
threads : int or None, optional
    Threads to use (default: the number of cores).

Returns
-------
dict
    The report `ringtune verify --json` writes (schema "ringtune.verify/1"), with report ""
    and point label "the given gains": comparison (objective -> point, baseline, better,
    worse), settled, constraints, worst (objective -> the worst scenario), checks and holds.

Raises
------
ringtune.ConfigError
    if the config has no scenario generator, or a gain breaks its rule.
ValueError, TypeError
    for an argument of the wrong range or type (the message names it).
)doc")
      .def("compare", &PyConfig::Compare, py::arg("budget") = py::none(),
           py::arg("seed") = py::none(), py::arg("threads") = py::none(),
           py::arg("progress") = py::none(), R"doc(
Compares the families of compare.families (as `ringtune compare`, without journals) and
returns its report.

Each family is evaluated at its configured gains, then tuned with the same budget and seed;
every front is normalised by the same scales, so the hypervolumes compare.

Parameters
----------
budget : int or None, optional
    Evaluations per family (1 to 1000000000; default: tuner.budget).
seed : int or None, optional
    The searches' seed (0 to 2^53; default: tuner.seed).
threads : int or None, optional
    Threads to use (default: the number of cores); the report is the same at every count.
progress : callable or None, optional
    Called after every evaluation with the dict tune() gives, plus family (the name of the
    family being tuned).

Returns
-------
dict
    The report, the content of the JSON file `ringtune compare --out` writes (schema
    "ringtune.compare/1"): configured, families, knee_comparison,
    hypervolume_comparison, warnings, ...

Raises
------
ringtune.ConfigError
    if `budget` or `seed` makes the config invalid.
ValueError, TypeError
    for an argument out of range or of the wrong type.
KeyboardInterrupt
    on Ctrl-C (or raised by `progress`): the comparison stops and no report is returned.
Exception
    any other exception raised by `progress` stops the comparison and is re-raised.
)doc")
      .def("sanity", &PyConfig::Sanity, py::arg("budget") = py::none(),
           py::arg("seed") = py::none(), py::arg("threads") = py::none(),
           py::arg("progress") = py::none(), R"doc(
Runs the sanity gate (as `ringtune sanity`): a tuning run, then the checks of the config's
sanity section, and returns its report.

Parameters
----------
budget : int or None, optional
    Evaluations to spend (1 to 1000000000; default: tuner.budget).
seed : int or None, optional
    The search's seed (0 to 2^53; default: tuner.seed).
threads : int or None, optional
    Threads to use (default: the number of cores).
progress : callable or None, optional
    Called after every evaluation with the dict tune() gives.

Returns
-------
dict
    The report `ringtune sanity --out` writes (schema "ringtune.pareto/1") with its
    "sanity" block: passed, failures, checks, point. A failed check is not an exception:
    report["sanity"]["passed"] is False.

Raises
------
ringtune.ConfigError
    if `budget` or `seed` makes the config invalid.
ValueError, TypeError
    for an argument out of range or of the wrong type.
KeyboardInterrupt
    on Ctrl-C (or raised by `progress`): the run stops and no report is returned.
Exception
    any other exception raised by `progress` stops the run and is re-raised.
)doc")
      .def("__repr__", [](const PyConfig& c) {
        return "<ringtune.Config '" + c.config().name + "': " +
               std::to_string(c.batch().size()) +
               (c.batch().size() == 1 ? " scenario>" : " scenarios>");
      });

  m.def("load_config", &ringtune::python::LoadConfigArgument, py::arg("source"),
        py::arg("overrides") = py::none(), R"doc(
Loads and validates a config, as the CLI's config argument and --set options do.

Parameters
----------
source : str, os.PathLike or dict
    A path to a config file, "builtin:NAME", JSON text (a str whose first non-blank
    character is '{') or a dict (converted under the JSON reader's rules: at most 64 levels
    of nesting, no dict or list holding itself, str keys, valid Unicode, numbers within a
    double, at most 64 MiB as JSON text).
overrides : dict, list of str or None, optional
    --set overrides: {"gains.mu1": 1.0, "leader.kind": "sturn"} (a str value is the text
    after --set's '=', any other value is written as JSON) or ["gains.mu1=1", ...].

Returns
-------
ringtune.Config
    The loaded config and its resolved scenario batch.

Raises
------
ringtune.ConfigError
    if the config or an override breaks a rule, with the CLI's message (the field's JSON
    path, the value and the rule), e.g. "sim.dt: -0.01 must be > 0" or
    "<dict>: description[0]...: nested deeper than 64 levels".
TypeError
    if `source` or `overrides` (or a value inside a dict) has a type JSON cannot hold; the
    message names it ("source['sim']['T'] must be ...").
)doc");
  m.def("builtin_configs", &ringtune::BuiltinConfigNames, R"doc(
The names of the configs embedded in ringtune.

Returns
-------
list of str
    Each name NAME loads as load_config("builtin:NAME").

Raises
------
Nothing.
)doc");
  m.def("default_threads", &ringtune::DefaultThreads, R"doc(
The thread count used when threads=None: the number of cores (not OMP_NUM_THREADS).

Returns
-------
int
    At least 1.

Raises
------
Nothing.
)doc");
  m.attr("GAIN_NAMES") = [] {
    py::list names;
    for (int i = 0; i < ringtune::kNumGains; ++i) names.append(ringtune::GainName(i));
    return py::tuple(names);
  }();
  m.attr("METRIC_NAMES") = py::tuple(py::cast(ringtune::MetricNames()));
  m.attr("__version__") = ringtune::Version();
  m.attr("git_hash") = ringtune::GitHash();
}

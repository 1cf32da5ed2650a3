// Conversion between Python values and the library's types at the binding's boundary: JSON to
// and from Python (configs given as dicts, reports as dicts), int and threads arguments, gains in
// every form the methods accept, and load_config's overrides. A wrong type is a TypeError naming
// the argument, a value outside an argument's range a ValueError.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "ringtune/ringtune.h"

namespace py = pybind11;

namespace ringtune {
namespace python {

std::string TypeName(py::handle h);

[[noreturn]] void ThrowType(const std::string& message);
[[noreturn]] void ThrowValue(const std::string& message);

/// A JSON value as Python, the way the JSON file reads back: a non-finite number (which
/// nlohmann::json writes as null) becomes None.
py::object ToPython(const nlohmann::json& j);

/// A Python value as JSON under the JSON reader's rules (ringtune/config/json.h): nesting of at
/// most 64 levels, no dict or list that contains itself, at most 64 MiB as JSON text, str valid
/// Unicode, ints within a double. A broken rule is a ConfigError in the JSON reader's words:
/// `origin` starts a message about the structure ("<dict>: description[0]...: nested deeper
/// than 64 levels"), `base` is the JSON path of the value's root ("" for a whole config, the
/// path for an override). A wrong type is a TypeError naming `argument` ("source['sim']['T']").
/// `finite`: NaN and infinities are refused too (an override's value, JSON text on the CLI).
nlohmann::json FromPython(py::handle h, const std::string& origin, const std::string& argument,
                          const std::string& base = "", bool finite = false);

/// A str as UTF-8; a lone surrogate is a ConfigError naming `path` (or `origin` if the path is
/// empty), the value and the rule.
std::string Utf8Of(py::handle h, const std::string& path, const std::string& origin);

/// An int argument (not a bool, not a float) in [lo, hi].
long IntArgument(py::handle h, const char* name, long lo, long hi);

/// threads=None: the number of cores (DefaultThreads), as the CLI's default.
int ThreadsArgument(py::handle h);

struct GainsList {
  std::vector<Gains> list;
  bool single = true;  ///< one dict or one vector (results without the leading n axis)
};

/// `gains` as the library's Gains: None (the config's), a dict, a list of dicts, or an
/// array-like of numbers of shape (5,), (6,), (n, 5) or (n, 6).
GainsList GainsArgument(py::handle h, const Gains& base, bool allow_none);

py::array_t<double> GainsArray(const std::vector<Gains>& list);

std::vector<std::string> OverridesArgument(py::handle h);

}  // namespace python
}  // namespace ringtune

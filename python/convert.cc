// Conversion between Python values and the library's types (convert.h): JSON, int and threads
// arguments, gains, overrides.
#include "python/convert.h"

#include <cmath>
#include <string>
#include <vector>

#include "ringtune/config/json.h"
#include "tuner/config/config_io.h"

namespace ringtune {
namespace python {

// --- Python <-> JSON ------------------------------------------------------------------------

std::string TypeName(py::handle h) { return py::str(py::type::handle_of(h).attr("__name__")); }

[[noreturn]] void ThrowType(const std::string& message) { throw py::type_error(message); }
[[noreturn]] void ThrowValue(const std::string& message) { throw py::value_error(message); }

py::object ToPython(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.get<long long>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<unsigned long long>());
    case nlohmann::json::value_t::number_float: {
      const double x = j.get<double>();
      if (!std::isfinite(x)) return py::none();
      return py::float_(x);
    }
    case nlohmann::json::value_t::string: return py::str(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      py::list out;
      for (const nlohmann::json& v : j) out.append(ToPython(v));
      return std::move(out);
    }
    case nlohmann::json::value_t::object: {
      py::dict out;
      for (auto it = j.begin(); it != j.end(); ++it) out[py::str(it.key())] = ToPython(it.value());
      return std::move(out);
    }
    default: break;
  }
  return py::none();
}

namespace {

bool IsNumber(py::handle h) {
  if (py::isinstance<py::bool_>(h)) return false;
  if (py::isinstance<py::float_>(h) || py::isinstance<py::int_>(h)) return true;
  // NumPy scalars (np.float32, np.int64, ...), but not np.bool_.
  py::module_ np = py::module_::import("numpy");
  return py::isinstance(h, np.attr("number")) && !py::isinstance(h, np.attr("bool_"));
}

/// An int as a message quotes it: its digits (clipped), or its size when it has more digits
/// than Python converts to text.
std::string ShowInt(py::handle h) {
  try {
    return Clip(py::str(h).cast<std::string>(), 40);
  } catch (const py::error_already_set&) {
    const long long bits = py::int_(h.attr("bit_length")()).cast<long long>();
    return "an int of " + std::to_string(static_cast<long long>(bits * 0.30103) + 1) + " digits";
  }
}

/// A number as a message quotes it (repr, clipped).
std::string ShowValue(py::handle h) {
  if (py::isinstance<py::int_>(h)) return ShowInt(h);
  return Clip(py::repr(h).cast<std::string>(), 40);
}

}  // namespace

namespace {

/// The rules of the JSON reader every CLI input goes through (ringtune/config/json.h), applied
/// while a Python value is converted, so that Python refuses what the CLI refuses, with the
/// same messages: at most kMaxDepth levels of nesting (a value that contains itself is caught
/// first, as such), at most kMaxJsonInputBytes of JSON text, every str valid Unicode (no lone
/// surrogate) and every number within a double. The recursion is bounded by kMaxDepth, so no
/// input can exhaust the C stack.
class PythonToJson {
 public:
  /// The deepest nesting a JSON input may use (the JSON reader's rule).
  static constexpr size_t kMaxDepth = 64;

  /// `finite`: a NaN or an infinity is refused here (an override's value is JSON text on the
  /// CLI, which has neither); a config's own values are left to the config's rules, which
  /// refuse them naming the field.
  PythonToJson(std::string origin, std::string argument, std::string base, bool finite)
      : origin_(std::move(origin)), argument_(std::move(argument)), base_(std::move(base)),
        finite_(finite) {}

  nlohmann::json Convert(py::handle h) {
    if (h.is_none()) return Count(2), nullptr;
    if (py::isinstance<py::bool_>(h)) return Count(5), h.cast<bool>();
    if (py::isinstance<py::int_>(h)) return Count(2), IntOf(h);
    if (IsNumber(h)) return Count(2), FloatOf(h);
    if (py::isinstance<py::str>(h)) {
      std::string s = Utf8Of(h, JsonPath(), origin_);
      Count(s.size() + 3);
      return s;
    }
    const bool dict = py::isinstance<py::dict>(h);
    const bool seq = py::isinstance<py::list>(h) || py::isinstance<py::tuple>(h);
    if (!dict && !seq) {
      ThrowType(PyPath() + " must be a dict, list, str, number, bool or None, not " +
                TypeName(h));
    }
    Enter(h);
    nlohmann::json out = dict ? nlohmann::json::object() : nlohmann::json::array();
    Count(2);
    if (dict) {
      for (auto item : py::reinterpret_borrow<py::dict>(h)) {
        if (!py::isinstance<py::str>(item.first)) {
          ThrowType(PyPath() + ": keys must be str, not " + TypeName(item.first));
        }
        std::string key = Utf8Of(item.first, JsonPath(), origin_);
        Count(key.size() + 4);
        segments_.push_back({false, 0, key});
        nlohmann::json v = Convert(item.second);
        segments_.pop_back();
        out[key] = std::move(v);
      }
    } else {
      size_t i = 0;
      for (py::handle v : h) {
        segments_.push_back({true, i++, {}});
        out.push_back(Convert(v));
        segments_.pop_back();
      }
    }
    open_.pop_back();
    return out;
  }

 private:
  struct Segment {
    bool index;
    size_t i;
    std::string key;
  };

  /// The JSON path of the value being converted, as the CLI's messages write it
  /// ("scenarios.explicit[2].wind").
  std::string JsonPath() const {
    std::string p = base_;
    for (const Segment& s : segments_) {
      p += s.index ? "[" + std::to_string(s.i) + "]" : (p.empty() ? "" : ".") + s.key;
    }
    return p;
  }

  /// The Python expression of the value being converted ("source['sim']['dt']"), for a
  /// TypeError naming the argument.
  std::string PyPath() const {
    std::string p = argument_;
    for (const Segment& s : segments_) {
      p += s.index ? "[" + std::to_string(s.i) + "]" : "['" + s.key + "']";
    }
    return p;
  }

  /// "origin: path: " for a message about the structure, as the JSON reader writes it.
  std::string Where() const {
    const std::string path = Clip(JsonPath(), 60);
    return origin_ + ": " + (path.empty() ? "" : path + ": ");
  }

  /// "path" (or the origin at the root) for a message about one value.
  std::string ValuePath() const {
    const std::string path = JsonPath();
    return path.empty() ? origin_ : Clip(path, 60);
  }

  void Enter(py::handle h) {
    for (PyObject* p : open_) {
      if (p == h.ptr()) {
        throw ConfigError(Where() + "contains itself (a JSON value is a tree: a dict or list "
                                    "may not hold a reference to one that encloses it)");
      }
    }
    if (open_.size() >= kMaxDepth) {
      throw ConfigError(Where() + "nested deeper than " + std::to_string(kMaxDepth) +
                        " levels");
    }
    open_.push_back(h.ptr());
  }

  /// At least `bytes` more of JSON text: a value that cannot be written in kMaxJsonInputBytes
  /// is refused as the CLI refuses the text (a list holding one object a million times is
  /// small in Python and huge as JSON).
  void Count(size_t bytes) {
    bytes_ += bytes;
    if (bytes_ > kMaxJsonInputBytes) {
      throw ConfigError(origin_ + ": more than the limit of 64 MiB as JSON text (at " +
                        Clip(JsonPath(), 60) + ")");
    }
  }

  nlohmann::json IntOf(py::handle h) {
    int overflow = 0;
    const long long v = PyLong_AsLongLongAndOverflow(h.ptr(), &overflow);
    if (overflow == 0) {
      if (v == -1 && PyErr_Occurred()) throw py::error_already_set();
      return v;
    }
    if (overflow > 0) {
      const unsigned long long u = PyLong_AsUnsignedLongLong(h.ptr());
      if (!PyErr_Occurred()) return u;
      PyErr_Clear();
    }
    // As the JSON reader does: an integer beyond 64 bits is a double if it fits in one.
    const double x = PyLong_AsDouble(h.ptr());
    if (x == -1.0 && PyErr_Occurred()) {
      PyErr_Clear();
      throw ConfigError(ValuePath() + ": " + ShowInt(h) +
                        " must be a finite number (too large for a double)");
    }
    return x;
  }

  double FloatOf(py::handle h) {
    PyObject* f = PyNumber_Float(h.ptr());
    if (f == nullptr) {
      if (!PyErr_ExceptionMatches(PyExc_OverflowError)) throw py::error_already_set();
      PyErr_Clear();
      throw ConfigError(ValuePath() + ": " + ShowValue(h) +
                        " must be a finite number (too large for a double)");
    }
    const double x = PyFloat_AsDouble(f);
    Py_DECREF(f);
    if (finite_ && !std::isfinite(x)) {
      throw ConfigError(ValuePath() + ": " + ShowNumber(x) + " must be a finite number");
    }
    return x;
  }

  std::string origin_, argument_, base_;
  bool finite_;
  std::vector<Segment> segments_;
  std::vector<PyObject*> open_;  ///< the dicts and lists enclosing the value, outermost first
  size_t bytes_ = 0;
};

}  // namespace

std::string Utf8Of(py::handle h, const std::string& path, const std::string& origin) {
  Py_ssize_t size = 0;
  const char* data = PyUnicode_AsUTF8AndSize(h.ptr(), &size);
  if (data != nullptr) return std::string(data, static_cast<size_t>(size));
  if (!PyErr_ExceptionMatches(PyExc_UnicodeError)) throw py::error_already_set();
  PyErr_Clear();
  // ascii(): the surrogate shown as \udXXX, so the message itself is valid UTF-8.
  const std::string shown = py::module_::import("builtins").attr("ascii")(h).cast<std::string>();
  throw ConfigError((path.empty() ? origin : Clip(path, 60)) + ": " + Clip(shown, 40) +
                    " is not valid UTF-8 (a str with a lone surrogate cannot be JSON text)");
}

nlohmann::json FromPython(py::handle h, const std::string& origin, const std::string& argument,
                          const std::string& base, bool finite) {
  return PythonToJson(origin, argument, base, finite).Convert(h);
}

long IntArgument(py::handle h, const char* name, long lo, long hi) {
  py::module_ np = py::module_::import("numpy");
  const bool integral = !py::isinstance<py::bool_>(h) && !py::isinstance(h, np.attr("bool_")) &&
                        (py::isinstance<py::int_>(h) || py::isinstance(h, np.attr("integer")));
  if (!integral) ThrowType(std::string(name) + " must be an int, not " + TypeName(h));
  long long v = 0;
  try {
    v = py::int_(py::reinterpret_borrow<py::object>(h)).cast<long long>();
  } catch (const py::cast_error&) {
    ThrowValue(std::string(name) + ": " + py::str(h).cast<std::string>() + " must be in [" +
               std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  if (v < lo || v > hi) {
    ThrowValue(std::string(name) + ": " + std::to_string(v) + " must be in [" +
               std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return static_cast<long>(v);
}

int ThreadsArgument(py::handle h) {
  if (h.is_none()) return DefaultThreads();
  return static_cast<int>(IntArgument(h, "threads", 1, kMaxThreads));
}

// --- gains ----------------------------------------------------------------------------------

namespace {

/// One gains dict: each key one of the six names (an unknown key is the library's ConfigError),
/// each value a number (vref_max also None: no cap). Validated as the config's gains section.
Gains GainsOfDict(py::handle h, const Gains& base, const std::string& where) {
  nlohmann::json obj = nlohmann::json::object();
  for (auto item : py::reinterpret_borrow<py::dict>(h)) {
    if (!py::isinstance<py::str>(item.first)) {
      ThrowType(where + ": keys must be gain names (str), not " + TypeName(item.first));
    }
    const std::string key = Utf8Of(item.first, where, where);
    if (item.second.is_none()) {
      obj[key] = nullptr;
    } else if (IsNumber(item.second)) {
      obj[key] = FromPython(item.second, where, where + "['" + key + "']", where + "." + key);
    } else {
      ThrowType(where + "['" + key + "'] must be a number, not " + TypeName(item.second));
    }
  }
  return GainsFromJson(obj, base, where);
}

/// A row of an array of gains: columns mu1, mu2, k, k2, k3[, vref_max]; vref_max inf is no cap.
Gains GainsOfRow(const double* row, long columns, const Gains& base, const std::string& where) {
  nlohmann::json obj = nlohmann::json::object();
  for (long c = 0; c < columns; ++c) {
    const double x = row[c];
    if (c == 5 && std::isinf(x) && x > 0) {
      obj[GainName(5)] = nullptr;
    } else {
      obj[GainName(static_cast<int>(c))] = x;
    }
  }
  return GainsFromJson(obj, base, where);
}

}  // namespace

GainsList GainsArgument(py::handle h, const Gains& base, bool allow_none) {
  GainsList out;
  if (h.is_none()) {
    if (!allow_none) ThrowType("gains must be a dict or an array of numbers, not None");
    out.list.push_back(base);
    return out;
  }
  if (py::isinstance<py::dict>(h)) {
    out.list.push_back(GainsOfDict(h, base, "gains"));
    return out;
  }
  if ((py::isinstance<py::list>(h) || py::isinstance<py::tuple>(h)) && py::len(h) > 0 &&
      py::isinstance<py::dict>(py::reinterpret_borrow<py::sequence>(h)[0])) {
    out.single = false;
    size_t i = 0;
    for (py::handle item : h) {
      const std::string where = "gains[" + std::to_string(i++) + "]";
      if (!py::isinstance<py::dict>(item)) {
        ThrowType(where + " must be a dict (as gains[0] is), not " + TypeName(item));
      }
      out.list.push_back(GainsOfDict(item, base, where));
    }
    return out;
  }
  const bool array_like = py::isinstance<py::array>(h) || py::isinstance<py::list>(h) ||
                          py::isinstance<py::tuple>(h);
  if (!array_like) {
    ThrowType("gains must be a dict, a list of dicts or an array of numbers, not " + TypeName(h));
  }
  py::module_ np = py::module_::import("numpy");
  py::array raw;
  try {
    raw = np.attr("asarray")(h);
  } catch (const py::error_already_set&) {
    ThrowType("gains must be a dict, a list of dicts or an array of numbers (a ragged "
              "sequence is none of these)");
  }
  const std::string kind = py::str(raw.dtype().attr("kind"));
  if (kind != "f" && kind != "i" && kind != "u") {
    ThrowType("gains must be an array of numbers, not an array of dtype " +
              py::str(raw.dtype()).cast<std::string>());
  }
  const auto arr = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(raw);
  const std::string shape_rule =
      " must be (5,), (6,), (n, 5) or (n, 6): columns mu1, mu2, k, k2, k3[, vref_max]";
  std::string shape = "(";
  for (py::ssize_t d = 0; d < arr.ndim(); ++d) {
    shape += (d ? ", " : "") + std::to_string(arr.shape(d));
  }
  shape += arr.ndim() == 1 ? ",)" : ")";
  if (arr.ndim() == 1 && (arr.shape(0) == 5 || arr.shape(0) == 6)) {
    out.list.push_back(GainsOfRow(arr.data(), arr.shape(0), base, "gains"));
    return out;
  }
  if (arr.ndim() != 2 || (arr.shape(1) != 5 && arr.shape(1) != 6)) {
    ThrowValue("gains: shape " + shape + shape_rule);
  }
  if (arr.shape(0) == 0) ThrowValue("gains: shape " + shape + " holds no gain vector");
  out.single = false;
  const long columns = static_cast<long>(arr.shape(1));
  for (py::ssize_t i = 0; i < arr.shape(0); ++i) {
    out.list.push_back(
        GainsOfRow(arr.data() + i * columns, columns, base, "gains[" + std::to_string(i) + "]"));
  }
  return out;
}

py::array_t<double> GainsArray(const std::vector<Gains>& list) {
  py::array_t<double> out({static_cast<py::ssize_t>(list.size()), py::ssize_t{kNumGains}});
  auto w = out.mutable_unchecked<2>();
  for (size_t i = 0; i < list.size(); ++i) {
    for (int g = 0; g < kNumGains; ++g) w(i, g) = GainAt(list[i], g);
  }
  return out;
}

// --- load_config ----------------------------------------------------------------------------

std::vector<std::string> OverridesArgument(py::handle h) {
  std::vector<std::string> out;
  if (h.is_none()) return out;
  if (py::isinstance<py::dict>(h)) {
    py::module_ json = py::module_::import("json");
    for (auto item : py::reinterpret_borrow<py::dict>(h)) {
      if (!py::isinstance<py::str>(item.first)) {
        ThrowType("overrides: keys must be config paths (str), not " + TypeName(item.first));
      }
      const std::string path = Utf8Of(item.first, "overrides", "overrides");
      const py::handle v = item.second;
      std::string text;
      // A str is the text after --set's '=', as on the command line (sturn, 1e-3, [1,2,3]);
      // any other value is written as JSON (floats shortest round-trip, so bit-exact), under
      // the rules --set's JSON text is read with, and named as --set names it.
      if (py::isinstance<py::str>(v)) {
        text = Utf8Of(v, path, "--set " + Clip(path));
      } else {
        text = FromPython(v, "--set " + Clip(path), "overrides['" + path + "']", path, true)
                   .dump();
      }
      out.push_back(path + "=" + text);
    }
    return out;
  }
  if (py::isinstance<py::list>(h) || py::isinstance<py::tuple>(h)) {
    size_t i = 0;
    for (py::handle item : h) {
      if (!py::isinstance<py::str>(item)) {
        ThrowType("overrides[" + std::to_string(i) + "] must be a str 'path=value', not " +
                  TypeName(item));
      }
      out.push_back(Utf8Of(item, "overrides[" + std::to_string(i) + "]", "overrides"));
      ++i;
    }
    return out;
  }
  ThrowType("overrides must be a dict {path: value}, a list of 'path=value' strings or None, "
            "not " + TypeName(h));
}

}  // namespace python
}  // namespace ringtune

// Conversion between Python values and the library's types (convert.h): JSON, int and threads
// arguments, gains, overrides.
#include "python/convert.h"

#include <cmath>
#include <string>
#include <vector>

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

/// A Python number as a double (int, float or NumPy scalar; not bool).
double NumberOf(py::handle h) { return py::cast<double>(py::float_(py::reinterpret_borrow<py::object>(h))); }

}  // namespace

nlohmann::json FromPython(py::handle h, const std::string& where) {
  if (h.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(h)) return h.cast<bool>();
  if (py::isinstance<py::int_>(h)) {
    // An integer too large for 64 bits becomes a double, and its rule names it.
    try {
      return h.cast<long long>();
    } catch (const py::cast_error&) {
      return NumberOf(h);
    }
  }
  if (IsNumber(h)) return NumberOf(h);
  if (py::isinstance<py::str>(h)) return h.cast<std::string>();
  if (py::isinstance<py::dict>(h)) {
    nlohmann::json out = nlohmann::json::object();
    for (auto item : py::reinterpret_borrow<py::dict>(h)) {
      if (!py::isinstance<py::str>(item.first)) {
        ThrowType(where + ": keys must be str, not " + TypeName(item.first));
      }
      const std::string key = item.first.cast<std::string>();
      out[key] = FromPython(item.second, where + "['" + key + "']");
    }
    return out;
  }
  if (py::isinstance<py::list>(h) || py::isinstance<py::tuple>(h)) {
    nlohmann::json out = nlohmann::json::array();
    size_t i = 0;
    for (py::handle v : h) out.push_back(FromPython(v, where + "[" + std::to_string(i++) + "]"));
    return out;
  }
  ThrowType(where + " must be a dict, list, str, number, bool or None, not " + TypeName(h));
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
    const std::string key = item.first.cast<std::string>();
    if (item.second.is_none()) {
      obj[key] = nullptr;
    } else if (IsNumber(item.second)) {
      obj[key] = NumberOf(item.second);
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
      const std::string path = item.first.cast<std::string>();
      const py::handle v = item.second;
      std::string text;
      // A str is the text after --set's '=', as on the command line (sturn, 1e-3, [1,2,3]);
      // any other value is written as JSON (floats shortest round-trip, so bit-exact).
      if (py::isinstance<py::str>(v)) {
        text = v.cast<std::string>();
      } else {
        text = FromPython(v, "overrides['" + path + "']").dump();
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
      out.push_back(item.cast<std::string>());
      ++i;
    }
    return out;
  }
  ThrowType("overrides must be a dict {path: value}, a list of 'path=value' strings or None, "
            "not " + TypeName(h));
}

}  // namespace python
}  // namespace ringtune

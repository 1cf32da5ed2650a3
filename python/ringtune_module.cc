// ringtune._ringtune: the Python binding of the C++ API (pybind11). The package's
// ringtune/__init__.py re-exports it and adds read_report().
//
// Only this file sees Python. It converts Python values to the library's types at the
// boundary (TypeError naming the argument for a wrong type, ValueError for a value outside an
// argument's range, ringtune.ConfigError for a config or gains rule, with the library's
// message), releases the GIL around every simulation, and converts the library's results back:
// NumPy arrays for series and metrics, and the report module's JSON as dicts. Nothing here
// computes a number: every value comes from the same library call as the CLI's.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ringtune/ringtune.h"

namespace py = pybind11;

namespace ringtune {
namespace python {
namespace {

// --- Python <-> JSON ------------------------------------------------------------------------

std::string TypeName(py::handle h) { return py::str(py::type::handle_of(h).attr("__name__")); }

[[noreturn]] void ThrowType(const std::string& message) { throw py::type_error(message); }
[[noreturn]] void ThrowValue(const std::string& message) { throw py::value_error(message); }

/// A JSON value as Python, the way the JSON file reads back: a non-finite number (which
/// nlohmann::json writes as null) becomes None.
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

bool IsNumber(py::handle h) {
  if (py::isinstance<py::bool_>(h)) return false;
  if (py::isinstance<py::float_>(h) || py::isinstance<py::int_>(h)) return true;
  // NumPy scalars (np.float32, np.int64, ...), but not np.bool_.
  py::module_ np = py::module_::import("numpy");
  return py::isinstance(h, np.attr("number")) && !py::isinstance(h, np.attr("bool_"));
}

/// A Python number as a double (int, float or NumPy scalar; not bool).
double NumberOf(py::handle h) { return py::cast<double>(py::float_(py::reinterpret_borrow<py::object>(h))); }

/// A Python value as JSON, for a config given as a dict. `where` names it in a TypeError
/// ("source['sim']['dt']").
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

/// An int argument (not a bool, not a float) in [lo, hi].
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

/// threads=None: the number of cores (DefaultThreads), as the CLI's default.
int ThreadsArgument(py::handle h) {
  if (h.is_none()) return DefaultThreads();
  return static_cast<int>(IntArgument(h, "threads", 1, kMaxThreads));
}

// --- gains ----------------------------------------------------------------------------------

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

struct GainsList {
  std::vector<Gains> list;
  bool single = true;  ///< one dict or one vector (results without the leading n axis)
};

/// `gains` as the library's Gains: None (the config's), a dict, a list of dicts, or an
/// array-like of numbers of shape (5,), (6,), (n, 5) or (n, 6).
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

// --- the Config object ----------------------------------------------------------------------

/// A loaded, validated config and its resolved scenario batch (immutable).
class PyConfig {
 public:
  explicit PyConfig(Config config)
      : config_(std::move(config)), batch_(std::make_shared<const Batch>(config_)) {}

  const Config& config() const { return config_; }
  const Batch& batch() const { return *batch_; }

  py::dict Simulate(py::handle gains, py::handle scenario, py::handle every) const;
  py::dict Evaluate(py::handle gains, py::handle threads) const;
  py::object Tune(py::handle budget, py::handle seed, py::handle threads,
                  py::handle progress) const;

 private:
  size_t ScenarioIndex(py::handle scenario) const;

  Config config_;
  std::shared_ptr<const Batch> batch_;
};

size_t PyConfig::ScenarioIndex(py::handle h) const {
  const size_t n = batch_->size();
  if (py::isinstance<py::str>(h)) {
    const std::string name = h.cast<std::string>();
    for (size_t i = 0; i < n; ++i) {
      if (batch_->scenarios()[i].name == name) return i;
    }
    ThrowValue("scenario: no scenario named '" + name + "' in " + config_.name + "'s batch");
  }
  return static_cast<size_t>(IntArgument(h, "scenario", 0, static_cast<long>(n) - 1));
}

/// The simulate command's series, one row every `every` steps and the last step (the CSV's
/// rule), written into arrays allocated before the run.
struct Series {
  static constexpr int kVectors = 9;  // pl pf vf q vref s xi ud u
  long rows = 0;
  long written = 0;
  py::array_t<double> t, f1, f2, ring_error;
  py::array_t<double> vec[kVectors];
  double* t_data = nullptr;
  double* f1_data = nullptr;
  double* f2_data = nullptr;
  double* ring_error_data = nullptr;
  double* vec_data[kVectors] = {};

  explicit Series(long n) : rows(n), t(n), f1(n), f2(n), ring_error(n) {
    t_data = t.mutable_data();
    f1_data = f1.mutable_data();
    f2_data = f2.mutable_data();
    ring_error_data = ring_error.mutable_data();
    for (int i = 0; i < kVectors; ++i) {
      vec[i] = py::array_t<double>({static_cast<py::ssize_t>(n), py::ssize_t{3}});
      vec_data[i] = vec[i].mutable_data();
    }
  }

  /// Called without the GIL: raw pointers only.
  void Record(const Sample& s) {
    if (written >= rows) return;
    const long r = written++;
    t_data[r] = s.t;
    f1_data[r] = s.out.ring.f1;
    f2_data[r] = s.out.ring.f2;
    ring_error_data[r] = s.ring_error;
    const Vec3* v[kVectors] = {&s.leader.p, &s.x.p,  &s.x.v,  &s.out.ring.q, &s.out.vref,
                               &s.out.s,    &s.x.xi, &s.out.ud, &s.out.u};
    for (int i = 0; i < kVectors; ++i) {
      for (int a = 0; a < 3; ++a) vec_data[i][r * 3 + a] = (*v[i])[a];
    }
  }
};

py::object Head(const py::array& a, long n) {
  return a[py::slice(0, static_cast<py::ssize_t>(n), 1)];
}

py::dict PyConfig::Simulate(py::handle gains_arg, py::handle scenario, py::handle every_arg) const {
  const GainsList gl = GainsArgument(gains_arg, config_.gains, true);
  if (!gl.single) ThrowValue("gains: simulate takes one gains vector, not " +
                             std::to_string(gl.list.size()));
  const Gains gains = gl.list[0];
  const size_t index = ScenarioIndex(scenario);
  const long every = IntArgument(every_arg, "every", 1, 1000000000L);

  const Plant& plant = batch_->plant(index);
  const long steps = plant.sim.Steps();
  Series series(steps / every + 1 + (steps % every != 0 ? 1 : 0));
  MetricsAccumulator metrics(
      MakeMetricSettings(plant, SettleTolerance(config_, plant.ring.radius)), plant.ring);
  SeriesExtremes extremes;
  SimStatus status;
  {
    py::gil_scoped_release release;
    status = ringtune::Simulate(plant, gains, [&](const Sample& s) {
      metrics(s);
      extremes(s);
      if (s.k % every == 0 || s.k == steps) series.Record(s);
    });
  }
  const Metrics m = metrics.Finish(status);
  const nlohmann::json report = SimulateReportJson(config_, status, m, extremes);

  static const char* kVectorNames[Series::kVectors] = {"pl",   "pf", "vf", "q", "vref",
                                                       "s",    "xi", "ud", "u"};
  const long n = series.written;
  py::dict out;
  out["t"] = Head(series.t, n);
  for (int i = 0; i < 4; ++i) out[kVectorNames[i]] = Head(series.vec[i], n);
  out["f1"] = Head(series.f1, n);
  out["f2"] = Head(series.f2, n);
  out["ring_error"] = Head(series.ring_error, n);
  for (int i = 4; i < Series::kVectors; ++i) out[kVectorNames[i]] = Head(series.vec[i], n);
  out["metrics"] = ToPython(report["metrics"]);
  out["extremes"] = ToPython(report["extremes"]);
  out["settled"] = py::bool_(m.settled);
  out["diverged"] = py::bool_(m.diverged);
  out["termination"] = py::str(TerminationName(status.termination));
  out["scenario"] = py::str(batch_->scenarios()[index].name);
  out["gains"] = ToPython(GainsJson(gains));
  return out;
}

py::dict PyConfig::Evaluate(py::handle gains_arg, py::handle threads_arg) const {
  const GainsList gl = GainsArgument(gains_arg, config_.gains, false);
  const int threads = ThreadsArgument(threads_arg);
  std::vector<Evaluation> results;
  {
    py::gil_scoped_release release;
    results = EvaluateEach(*batch_, config_.aggregation, gl.list, threads);
  }
  const py::ssize_t n = static_cast<py::ssize_t>(results.size());
  const py::ssize_t s = static_cast<py::ssize_t>(batch_->size());
  // Arrays of shape (n,) and (n, S); a single gains vector drops the leading axis.
  auto shaped = [&](std::vector<py::ssize_t> tail) {
    std::vector<py::ssize_t> shape;
    if (!gl.single) shape.push_back(n);
    shape.insert(shape.end(), tail.begin(), tail.end());
    return shape;
  };
  py::dict aggregate, per_scenario;
  for (int m = 0; m < kNumMetrics; ++m) {
    py::array_t<double> a(shaped({}));
    py::array_t<double> p(shaped({s}));
    double* ad = a.mutable_data();
    double* pd = p.mutable_data();
    for (py::ssize_t i = 0; i < n; ++i) {
      ad[i] = results[i].aggregate[m];
      for (py::ssize_t j = 0; j < s; ++j) pd[i * s + j] = MetricAt(results[i].per_scenario[j], m);
    }
    aggregate[py::str(MetricNames()[m])] = gl.single ? py::object(py::float_(ad[0])) : a;
    per_scenario[py::str(MetricNames()[m])] = p;
  }
  py::array_t<bool> settled_s(shaped({s})), diverged_s(shaped({s}));
  py::array_t<double> t_end(shaped({s}));
  py::array_t<long long> settled(shaped({})), diverged(shaped({}));
  for (py::ssize_t i = 0; i < n; ++i) {
    settled.mutable_data()[i] = results[i].settled;
    diverged.mutable_data()[i] = results[i].diverged;
    for (py::ssize_t j = 0; j < s; ++j) {
      const Metrics& m = results[i].per_scenario[j];
      settled_s.mutable_data()[i * s + j] = m.settled;
      diverged_s.mutable_data()[i * s + j] = m.diverged;
      t_end.mutable_data()[i * s + j] = m.t_end;
    }
  }
  per_scenario["settled"] = settled_s;
  per_scenario["diverged"] = diverged_s;
  per_scenario["t_end"] = t_end;
  py::list names;
  for (const ScenarioSpec& spec : batch_->scenarios()) names.append(py::str(spec.name));

  py::dict out;
  if (gl.single) {
    out["gains"] = ToPython(GainsJson(gl.list[0]));
    out["aggregate"] = aggregate;
    out["settled"] = py::int_(results[0].settled);
    out["diverged"] = py::int_(results[0].diverged);
  } else {
    out["gains"] = GainsArray(gl.list);
    out["aggregate"] = aggregate;
    out["settled"] = settled;
    out["diverged"] = diverged;
  }
  out["per_scenario"] = per_scenario;
  out["scenarios"] = names;
  out["threads"] = py::int_(threads);
  return out;
}

/// What the progress callable receives after every evaluation.
py::dict ProgressInfo(const TuningProblem& p, const Evaluation& r) {
  py::dict info;
  info["evaluations"] = py::int_(p.evaluations());
  info["budget"] = py::int_(p.budget());
  info["replayed"] = py::int_(p.replayed());
  info["front"] = py::int_(p.archive().size());
  info["id"] = py::int_(r.id);
  info["gains"] = ToPython(GainsJson(r.gains));
  py::dict objectives;
  const std::vector<std::string>& names = p.config().tuner.objectives;
  for (size_t i = 0; i < names.size() && i < r.objectives.size(); ++i) {
    objectives[py::str(names[i])] = py::float_(ReportedObjective(names[i], r.objectives[i]));
  }
  info["objectives"] = objectives;
  info["feasible"] = py::bool_(r.feasible);
  return info;
}

py::object PyConfig::Tune(py::handle budget, py::handle seed, py::handle threads_arg,
                          py::handle progress) const {
  Config config = config_;
  if (!budget.is_none()) config.tuner.budget = IntArgument(budget, "budget", 1, 1000000000L);
  if (!seed.is_none()) config.tuner.seed = IntArgument(seed, "seed", 0, 9007199254740992L);
  if (!budget.is_none() || !seed.is_none()) Resolve(&config);
  const int threads = ThreadsArgument(threads_arg);
  if (!progress.is_none() && !PyCallable_Check(progress.ptr())) {
    ThrowType("progress must be callable or None, not " + TypeName(progress));
  }

  // Python runs only in the callbacks, on the thread that called tune(), with the GIL
  // re-acquired: a pending signal (KeyboardInterrupt) or an exception from `progress` sets the
  // stop flag, and the search ends with a partial summary at its next evaluation.
  std::atomic<bool> stop{false};
  std::optional<py::error_already_set> error;
  const py::object callback = py::reinterpret_borrow<py::object>(progress);
  auto poll = [&](const TuningProblem* p, const Evaluation* r) {
    py::gil_scoped_acquire gil;
    if (error) return;
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (p != nullptr && !callback.is_none()) callback(ProgressInfo(*p, *r));
    } catch (py::error_already_set& e) {
      error.emplace(std::move(e));
      stop.store(true);
    }
  };
  TuneOptions options;
  options.threads = threads;
  options.stop = StopToken(&stop);
  options.on_start = [&](const TuningProblem&, size_t) { poll(nullptr, nullptr); };
  options.on_evaluation = [&](const TuningProblem& p, const Evaluation& r) { poll(&p, &r); };
  TuneSummary summary;
  {
    py::gil_scoped_release release;
    summary = ringtune::Tune(config, options);
  }
  if (error && !error->matches(PyExc_KeyboardInterrupt)) throw std::move(*error);
  // A KeyboardInterrupt ends the search cleanly: the partial report ("partial": true).
  return ToPython(TuneReportJson(summary));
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

PyConfig LoadConfigArgument(py::handle source, py::handle overrides_arg) {
  const std::vector<std::string> overrides = OverridesArgument(overrides_arg);
  py::module_ os = py::module_::import("os");
  if (py::isinstance<py::dict>(source)) {
    nlohmann::json doc = FromPython(source, "source");
    for (const std::string& o : overrides) ApplyOverride(o, &doc);
    return PyConfig(ConfigFromJson(doc, "<dict>"));
  }
  if (py::isinstance<py::str>(source) || py::isinstance(source, os.attr("PathLike"))) {
    const bool is_str = py::isinstance<py::str>(source);
    const std::string text = is_str ? source.cast<std::string>()
                                    : py::str(os.attr("fspath")(source)).cast<std::string>();
    const size_t first = text.find_first_not_of(" \t\r\n");
    if (is_str && first != std::string::npos && text[first] == '{') {
      return PyConfig(ParseConfig(text, "<json text>", overrides));
    }
    return PyConfig(LoadConfig(text, overrides));
  }
  ThrowType("source must be a path, 'builtin:NAME', JSON text or a dict, not " +
            TypeName(source));
}

}  // namespace
}  // namespace python
}  // namespace ringtune

PYBIND11_MODULE(_ringtune, m) {
  using ringtune::python::PyConfig;
  m.doc() = "ringtune's C++ library in Python (see the ringtune package)";
  ringtune::QuietCeresLogging();  // the module is glog's host in Python: no log lines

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

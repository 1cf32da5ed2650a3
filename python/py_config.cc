// The Config class's methods (simulate, evaluate, tune, compare, sanity; py_config.h), each releasing the GIL
// around its simulations, and load_config()'s Config from a path, JSON text or a dict.
#include "python/py_config.h"

#include <pthread.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "python/convert.h"
#include "ringtune/tune/compare.h"
#include "ringtune/tune/sanity.h"
#include "tuner/config/config_io.h"
#include "ringtune/tune/pareto.h"

namespace ringtune {
namespace python {

size_t PyConfig::ScenarioIndex(py::handle h) const {
  const size_t n = batch_->size();
  if (py::isinstance<py::str>(h)) {
    const std::string name = Utf8Of(h, "scenario", "scenario");
    for (size_t i = 0; i < n; ++i) {
      if (batch_->scenarios()[i].name == name) return i;
    }
    ThrowValue("scenario: no scenario named '" + name + "' in " + config_.name + "'s batch");
  }
  return static_cast<size_t>(IntArgument(h, "scenario", 0, static_cast<long>(n) - 1));
}

// --- stops and forks -------------------------------------------------------------------------

namespace {

/// Set when this process ran a parallel region on more than one OpenMP thread; its forked
/// children inherit it. GNU OpenMP's thread pool does not survive fork(): a child whose parent
/// used it hangs in its first parallel region of more than one thread.
std::atomic<bool> g_used_threads{false};
/// Set in a child forked after g_used_threads was set.
std::atomic<bool> g_forked_after_threads{false};

void RecordFork() {
  if (g_used_threads.load()) g_forked_after_threads.store(true);
}

/// Thrown from a simulation's observer (on the calling thread, not through Python) when a
/// signal handler raised an exception: the GIL-holding caller re-raises it.
struct Interrupted {};

/// PyErr_CheckSignals() from the thread that called in, with the GIL: true if a signal handler
/// raised (the exception is then set, to be raised with py::error_already_set).
bool SignalRaised() {
  py::gil_scoped_acquire gil;
  return PyErr_CheckSignals() != 0;
}

}  // namespace

void InstallForkHandler() { pthread_atfork(nullptr, nullptr, &RecordFork); }

int UsableThreads(int threads) {
  if (threads <= 1) return threads;
  if (g_forked_after_threads.load()) {
    if (PyErr_WarnEx(PyExc_RuntimeWarning,
                     "ringtune: this process was forked after its parent ran ringtune on "
                     "several threads; GNU OpenMP cannot start threads in such a child, so this "
                     "call runs on 1 thread (use the 'spawn' or 'forkserver' start method of "
                     "multiprocessing for parallel children)",
                     1) != 0) {
      throw py::error_already_set();
    }
    return 1;
  }
  g_used_threads.store(true);
  return threads;
}

namespace {

/// The columns of a simulate() series (t, f1, f2, ring_error and 9 vectors of 3).
constexpr long kSeriesColumns = 4 + 9 * 3;
/// simulate() refuses a series larger than 256 MiB of arrays before it allocates them
/// (every= thins it): about 1.08 million rows.
constexpr long kMaxSeriesBytes = 256L << 20;
constexpr long kMaxSeriesRows = kMaxSeriesBytes / (kSeriesColumns * 8);
/// simulate() checks for a signal (Ctrl-C) every this many steps.
constexpr long kStepsBetweenChecks = 8192;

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

/// Raises the pending Python exception (set by PyErr_CheckSignals), with `partial` as its
/// attribute "partial" when it is a KeyboardInterrupt: the results computed before the stop.
[[noreturn]] void RaiseWithPartial(const std::function<py::object()>& partial) {
  py::error_already_set e;
  if (e.matches(PyExc_KeyboardInterrupt)) {
    py::object value = e.value();
    if (value && !value.is_none()) py::setattr(value, "partial", partial());
  }
  throw e;
}

py::object Head(const py::array& a, long n) {
  return a[py::slice(0, static_cast<py::ssize_t>(n), 1)];
}

}  // namespace

py::dict PyConfig::Simulate(py::handle gains_arg, py::handle scenario, py::handle every_arg) const {
  const GainsList gl = GainsArgument(gains_arg, config_.gains, true);
  if (!gl.single) ThrowValue("gains: simulate takes one gains vector, not " +
                             std::to_string(gl.list.size()));
  const Gains gains = gl.list[0];
  const size_t index = ScenarioIndex(scenario);
  const long every = IntArgument(every_arg, "every", 1, 1000000000L);

  const Plant& plant = batch_->plant(index);
  const long steps = plant.sim.Steps();
  const long rows = steps / every + 1 + (steps % every != 0 ? 1 : 0);
  if (rows > kMaxSeriesRows) {
    const long need = (steps + kMaxSeriesRows - 2) / (kMaxSeriesRows - 1);
    ThrowValue("simulate: sim.T = " + ShowNumber(plant.sim.T) + " s at sim.dt = " +
               ShowNumber(plant.sim.dt) + " s is " + std::to_string(steps) + " steps: " +
               std::to_string(rows) + " rows of " + std::to_string(kSeriesColumns) +
               " numbers (" + std::to_string((rows * kSeriesColumns * 8) >> 20) +
               " MiB), more than the limit of " + std::to_string(kMaxSeriesRows) + " rows (" +
               std::to_string(kMaxSeriesBytes >> 20) + " MiB); pass every=" +
               std::to_string(std::max(need, every + 1)) +
               " or more to keep one row every that many steps");
  }
  Series series(rows);
  MetricsAccumulator metrics(
      MakeMetricSettings(plant, SettleTolerance(config_, plant.ring.radius)), plant.ring);
  SeriesExtremes extremes;
  SimStatus status;
  static const char* kVectorNames[Series::kVectors] = {"pl",   "pf", "vf", "q", "vref",
                                                       "s",    "xi", "ud", "u"};
  // The rows written so far, named as the CSV's columns.
  auto series_dict = [&]() {
    const long n = series.written;
    py::dict out;
    out["t"] = Head(series.t, n);
    for (int i = 0; i < 4; ++i) out[kVectorNames[i]] = Head(series.vec[i], n);
    out["f1"] = Head(series.f1, n);
    out["f2"] = Head(series.f2, n);
    out["ring_error"] = Head(series.ring_error, n);
    for (int i = 4; i < Series::kVectors; ++i) out[kVectorNames[i]] = Head(series.vec[i], n);
    return out;
  };
  try {
    py::gil_scoped_release release;
    status = ringtune::Simulate(plant, gains, [&](const Sample& s) {
      metrics(s);
      extremes(s);
      if (s.k % every == 0 || s.k == steps) series.Record(s);
      if (s.k % kStepsBetweenChecks == kStepsBetweenChecks - 1 && SignalRaised()) {
        throw Interrupted();
      }
    });
  } catch (const Interrupted&) {
    // A KeyboardInterrupt carries the rows simulated before it as .partial (no metrics: the
    // run did not end).
    RaiseWithPartial([&]() -> py::object {
      py::dict partial = series_dict();
      partial["scenario"] = py::str(batch_->scenarios()[index].name);
      partial["gains"] = ToPython(GainsJson(gains));
      return partial;
    });
  }
  const Metrics m = metrics.Finish(status);
  const nlohmann::json report = SimulateReportJson(config_, status, m, extremes);

  py::dict out = series_dict();
  out["metrics"] = ToPython(report["metrics"]);
  out["extremes"] = ToPython(report["extremes"]);
  out["settled"] = py::bool_(m.settled);
  out["diverged"] = py::bool_(m.diverged);
  out["termination"] = py::str(TerminationName(status.termination));
  out["scenario"] = py::str(batch_->scenarios()[index].name);
  out["gains"] = ToPython(GainsJson(gains));
  return out;
}

namespace {

/// evaluate()'s dict for `results` (of gains `list`, in order); `single`: one gains vector,
/// whose arrays drop the leading axis.
py::dict EvaluateDict(const Batch& batch, bool single, const std::vector<Gains>& list,
                      const std::vector<Evaluation>& results, int threads) {
  const py::ssize_t n = static_cast<py::ssize_t>(results.size());
  const py::ssize_t s = static_cast<py::ssize_t>(batch.size());
  // Arrays of shape (n,) and (n, S); a single gains vector drops the leading axis.
  auto shaped = [&](std::vector<py::ssize_t> tail) {
    std::vector<py::ssize_t> shape;
    if (!single) shape.push_back(n);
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
    aggregate[py::str(MetricNames()[m])] = single ? py::object(py::float_(ad[0])) : a;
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
  for (const ScenarioSpec& spec : batch.scenarios()) names.append(py::str(spec.name));

  py::dict out;
  if (single) {
    out["gains"] = ToPython(GainsJson(list[0]));
    out["aggregate"] = aggregate;
    out["settled"] = py::int_(results[0].settled);
    out["diverged"] = py::int_(results[0].diverged);
  } else {
    out["gains"] = GainsArray(list);
    out["aggregate"] = aggregate;
    out["settled"] = settled;
    out["diverged"] = diverged;
  }
  out["per_scenario"] = per_scenario;
  out["scenarios"] = names;
  out["threads"] = py::int_(threads);
  return out;
}

}  // namespace

py::dict PyConfig::Evaluate(py::handle gains_arg, py::handle threads_arg) const {
  const GainsList gl = GainsArgument(gains_arg, config_.gains, false);
  const int threads = UsableThreads(ThreadsArgument(threads_arg));
  // In chunks of a few vectors per thread, with a check for a signal (Ctrl-C) between them,
  // made with the GIL: each vector's result does not depend on the chunking. A
  // KeyboardInterrupt carries the results of the vectors done before it as .partial.
  std::vector<Evaluation> results;
  results.reserve(gl.list.size());
  const size_t chunk = static_cast<size_t>(threads) * 4;
  for (size_t first = 0; first < gl.list.size(); first += chunk) {
    const size_t last = std::min(gl.list.size(), first + chunk);
    const std::vector<Gains> part(gl.list.begin() + static_cast<long>(first),
                                  gl.list.begin() + static_cast<long>(last));
    std::vector<Evaluation> done;
    {
      py::gil_scoped_release release;
      done = EvaluateEach(*batch_, config_.aggregation, part, threads);
    }
    for (Evaluation& e : done) results.push_back(std::move(e));
    if (last < gl.list.size() && PyErr_CheckSignals() != 0) {
      RaiseWithPartial([&]() -> py::object {
        const std::vector<Gains> evaluated(gl.list.begin(),
                                           gl.list.begin() + static_cast<long>(last));
        return EvaluateDict(*batch_, false, evaluated, results, threads);
      });
    }
  }
  return EvaluateDict(*batch_, gl.single, gl.list, results, threads);
}

namespace {

/// The timing and hypervolume part of the progress dict, as the CLI's progress line has them:
/// the rate of fresh (not replayed) evaluations since the start, the ETA at that rate, and
/// the front's hypervolume, recomputed at most every 0.25 s and at the last evaluation (it
/// costs more than an evaluation on a large front).
class ProgressClock {
 public:
  ProgressClock() : start_(std::chrono::steady_clock::now()), last_hv_(start_) {}
  void Fill(const TuningProblem& p, py::dict* info) {
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const long fresh = p.evaluations() - p.replayed();
    const double rate = fresh > 0 && elapsed > 0 ? static_cast<double>(fresh) / elapsed : 0.0;
    if (!have_hv_ || p.evaluations() >= p.budget() ||
        std::chrono::duration<double>(now - last_hv_).count() >= 0.25) {
      hv_ = p.Hypervolume();
      have_hv_ = true;
      last_hv_ = now;
    }
    long dominating = 0;
    for (const ArchiveEntry& e : p.archive().entries()) {
      if (e.feasible && Dominates(e.f, p.baseline().objectives)) ++dominating;
    }
    (*info)["hypervolume"] = py::float_(hv_);
    (*info)["dominate_baseline"] = py::int_(dominating);
    (*info)["elapsed_s"] = py::float_(elapsed);
    (*info)["evals_per_s"] = py::float_(rate);
    (*info)["eta_s"] = rate > 0 ? py::object(py::float_(static_cast<double>(p.remaining()) / rate))
                                : py::object(py::none());
  }

 private:
  std::chrono::steady_clock::time_point start_, last_hv_;
  double hv_ = 0.0;
  bool have_hv_ = false;
};

/// What the progress callable receives after every evaluation.
py::dict ProgressInfo(const TuningProblem& p, const ScoredEvaluation& r, ProgressClock* clock) {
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
  clock->Fill(p, &info);
  return info;
}

}  // namespace

namespace {

/// `config` with the budget and seed arguments applied (None: the config's).
Config WithBudgetAndSeed(Config config, py::handle budget, py::handle seed) {
  if (!budget.is_none()) config.tuner.budget = IntArgument(budget, "budget", 1, 1000000000L);
  if (!seed.is_none()) config.tuner.seed = IntArgument(seed, "seed", 0, 9007199254740992L);
  if (!budget.is_none() || !seed.is_none()) Resolve(&config);
  return config;
}

/// Runs `run(options)` (a search) without the GIL. Python runs only in the callbacks, on the
/// thread that called, with the GIL re-acquired: a pending signal (KeyboardInterrupt) or an
/// exception from `progress` sets the stop flag, and the search ends with a partial summary
/// at its next evaluation. An exception other than KeyboardInterrupt is re-raised; a
/// KeyboardInterrupt is re-raised only if `raise_interrupt`. `family`, when not null, names
/// the running compare family in the progress dict.
template <typename Run>
auto PolledSearch(py::handle progress, int threads, const std::string* family,
                  bool raise_interrupt, Run run) -> decltype(run(std::declval<TuneOptions&>())) {
  if (!progress.is_none() && !PyCallable_Check(progress.ptr())) {
    ThrowType("progress must be callable or None, not " + TypeName(progress));
  }
  std::atomic<bool> stop{false};
  std::optional<py::error_already_set> error;
  const py::object callback = py::reinterpret_borrow<py::object>(progress);
  ProgressClock clock;
  auto poll = [&](const TuningProblem* p, const ScoredEvaluation* r) {
    py::gil_scoped_acquire gil;
    if (error) return;
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (p != nullptr && !callback.is_none()) {
        py::dict info = ProgressInfo(*p, *r, &clock);
        if (family != nullptr) info["family"] = py::str(*family);
        callback(info);
      }
    } catch (py::error_already_set& e) {
      error.emplace(std::move(e));
      stop.store(true);
    }
  };
  TuneOptions options;
  options.threads = threads;
  options.stop = StopToken(&stop);
  options.on_start = [&](const TuningProblem&, size_t) { poll(nullptr, nullptr); };
  options.on_evaluation = [&](const TuningProblem& p, const ScoredEvaluation& r) { poll(&p, &r); };
  decltype(run(options)) result;
  {
    py::gil_scoped_release release;
    result = run(options);
  }
  if (error && (raise_interrupt || !error->matches(PyExc_KeyboardInterrupt))) {
    throw std::move(*error);
  }
  return result;
}

}  // namespace

py::object PyConfig::Tune(py::handle budget, py::handle seed, py::handle threads_arg,
                          py::handle progress) const {
  const Config config = WithBudgetAndSeed(config_, budget, seed);
  const int threads = UsableThreads(ThreadsArgument(threads_arg));
  const TuneSummary summary = PolledSearch(
      progress, threads, nullptr, false,
      [&](const TuneOptions& options) { return ringtune::Tune(config, options); });
  // A KeyboardInterrupt ends the search cleanly: the partial report ("partial": true).
  return ToPython(TuneReportJson(summary));
}

py::object PyConfig::Compare(py::handle budget, py::handle seed, py::handle threads_arg,
                             py::handle progress) const {
  const Config config = WithBudgetAndSeed(config_, budget, seed);
  const int threads = UsableThreads(ThreadsArgument(threads_arg));
  std::string family;
  const CompareSummary summary = PolledSearch(
      progress, threads, &family, true, [&](const TuneOptions& options) {
        return ringtune::Compare(config, options,
                                 [&](const Config&, const char* name) { family = name; });
      });
  return ToPython(CompareReportJson(summary));
}

py::object PyConfig::Sanity(py::handle budget, py::handle seed, py::handle threads_arg,
                            py::handle progress) const {
  const Config config = WithBudgetAndSeed(config_, budget, seed);
  const int threads = UsableThreads(ThreadsArgument(threads_arg));
  const SanitySummary summary = PolledSearch(
      progress, threads, nullptr, true,
      [&](const TuneOptions& options) { return ringtune::Sanity(config, options); });
  return ToPython(SanityReportJson(summary));
}

// --- sensitivity and verify ---------------------------------------------------------------

py::dict PyConfig::Sensitivity(py::handle gains_arg, py::handle steps_arg,
                               py::handle threads_arg) const {
  const GainsList gl = GainsArgument(gains_arg, config_.gains, true);
  if (!gl.single) ThrowValue("gains: sensitivity takes one gains vector, not " +
                             std::to_string(gl.list.size()));
  SensitivityOptions options;
  if (!steps_arg.is_none()) {
    options.steps.clear();
    if (py::isinstance<py::float_>(steps_arg) || py::isinstance<py::int_>(steps_arg)) {
      options.steps.push_back(py::cast<double>(steps_arg));
    } else if (py::isinstance<py::sequence>(steps_arg) && !py::isinstance<py::str>(steps_arg)) {
      for (py::handle s : steps_arg) {
        if (!(py::isinstance<py::float_>(s) || py::isinstance<py::int_>(s))) {
          ThrowType("steps must hold numbers, not " + TypeName(s));
        }
        options.steps.push_back(py::cast<double>(s));
      }
    } else {
      ThrowType("steps must be a number, a sequence of numbers or None, not " +
                TypeName(steps_arg));
    }
  }
  options.threads = UsableThreads(ThreadsArgument(threads_arg));
  SensitivityResult result;
  {
    py::gil_scoped_release release;
    result = ringtune::Sensitivity(config_, *batch_, gl.list[0], options);
  }
  return ToPython(SensitivityReportJson(result, CheckedPoint{"", "the given gains", -1}));
}

py::dict PyConfig::Verify(py::handle gains_arg, py::handle scenarios_arg, py::handle seed_arg,
                          py::handle settled_arg, py::handle of_arg,
                          py::handle threads_arg) const {
  const GainsList gl = GainsArgument(gains_arg, config_.gains, true);
  if (!gl.single) ThrowValue("gains: verify takes one gains vector, not " +
                             std::to_string(gl.list.size()));
  const long scenarios = IntArgument(scenarios_arg, "scenarios", 1, kMaxScenarios);
  const long seed = IntArgument(seed_arg, "seed", 0, 9007199254740992L);
  long of = 1, settled = 1;  // default: every fresh scenario must settle
  if (!of_arg.is_none()) of = IntArgument(of_arg, "reported_scenarios", 1, kMaxScenarios);
  if (!settled_arg.is_none()) settled = IntArgument(settled_arg, "reported_settled", 0, of);
  if (settled_arg.is_none() != of_arg.is_none()) {
    ThrowValue("reported_settled and reported_scenarios are given together or not at all");
  }
  const int threads = UsableThreads(ThreadsArgument(threads_arg));
  const Config fresh_config = FreshBatchConfig(config_, scenarios, seed);
  VerifyResult result;
  {
    py::gil_scoped_release release;
    const Batch fresh(fresh_config);
    result = ringtune::Verify(config_, fresh, seed, gl.list[0], settled, of, threads);
  }
  return ToPython(VerifyReportJson(result, CheckedPoint{"", "the given gains", -1}));
}

// --- load_config ----------------------------------------------------------------------------

PyConfig LoadConfigArgument(py::handle source, py::handle overrides_arg) {
  const std::vector<std::string> overrides = OverridesArgument(overrides_arg);
  py::module_ os = py::module_::import("os");
  if (py::isinstance<py::dict>(source)) {
    nlohmann::json doc = FromPython(source, "<dict>", "source");
    for (const std::string& o : overrides) ApplyOverride(o, &doc);
    return PyConfig(ConfigFromJson(doc, "<dict>"));
  }
  if (py::isinstance<py::str>(source) || py::isinstance(source, os.attr("PathLike"))) {
    const bool is_str = py::isinstance<py::str>(source);
    const py::object name = is_str ? py::reinterpret_borrow<py::object>(source)
                                   : py::object(py::str(os.attr("fspath")(source)));
    const std::string text = Utf8Of(name, "source", "source");
    const size_t first = text.find_first_not_of(" \t\r\n");
    if (is_str && first != std::string::npos && text[first] == '{') {
      return PyConfig(ParseConfig(text, "<json text>", overrides));
    }
    return PyConfig(LoadConfig(text, overrides));
  }
  ThrowType("source must be a path, 'builtin:NAME', JSON text or a dict, not " +
            TypeName(source));
}

}  // namespace python
}  // namespace ringtune

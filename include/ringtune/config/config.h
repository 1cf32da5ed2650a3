/// \file
/// The ringtune config: plain structs with the paper's defaults, loaded from JSON with
/// validation at the boundary, overridable with `--set path=value`.
///
/// This is ringtune::config: the schema (these structs), its visitors and validation, loading,
/// --set overrides and the embedded configs. Plants are assembled from it in ringtune::eval.
///
/// Loading order: read the file (or an embedded config, "builtin:NAME"), parse the JSON, apply
/// every --set override to the JSON document, then map it to the structs through the section
/// visitors (tuner/config/config_io.h), which check types and ranges and reject unknown keys, and finally
/// check the rules that span several fields. Every failure is a ConfigError whose text names
/// the JSON path, the value and the rule.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ringtune/config/errors.h"
#include "ringtune/core/model.h"
#include "ringtune/objectives/aggregate.h"
#include "ringtune/objectives/metrics.h"

namespace ringtune {

/// A closed interval [lo, hi] that a GeneratorSpec draws a field from; a fixed value has
/// lo == hi (written as a plain number in the config, an interval as [lo, hi]). Units are the
/// field's.
struct Range {
  double lo = 0.0;  ///< lower end, <= hi
  double hi = 0.0;  ///< upper end
  /// The point at fraction `u` of the interval, lo + (hi - lo) u (exactly lo when lo == hi);
  /// `u` is a draw in [0, 1) (UniformDraw()).
  double Lerp(double u) const { return lo == hi ? lo : lo + (hi - lo) * u; }
};
/// A per-axis interval: axis i is drawn from [lo[i], hi[i]], independently of the others.
struct Range3 {
  Vec3 lo = Vec3::Zero();  ///< lower ends, per axis
  Vec3 hi = Vec3::Zero();  ///< upper ends, per axis
};

/// The follower's initial condition as the user writes it: an inertial position or an offset
/// in the leader frame (exactly one), a speed and a heading error relative to the leader.
/// The config's `follower` section; ResolveFollower() turns it into a FollowerInit.
struct FollowerSpec {
  bool has_position = true;     ///< `position` is given (the default); false when `offset` is
  Vec3 position{-350.0, -520.0, 1010.0};  ///< p_f(0), inertial, m
  bool has_offset = false;      ///< `offset` is given instead of `position`
  Vec3 offset = Vec3::Zero();   ///< p_f(0) - p_l(0) in the leader frame at t = 0, m
  double speed = 25.0;          ///< |v_f(0)|, m/s, >= 0
  double heading_error = 0.0;   ///< course of v_f(0) minus the leader's chi(0), rad, in [-pi, pi]
  /// Flight-path angle of v_f(0) minus the leader's gamma(0), rad, in [-1.5, 1.5].
  double climb_error = 0.0;
};

/// The config's `metrics` section.
struct MetricsSpec {
  double settle_tol = kInf;  ///< settling band on the ring error, m (+inf/null = 0.05 Rr)
};

/// One closed-loop scenario as configured (before MakePlant() makes it a Plant): what varies
/// from scenario to scenario of a batch. The rest of the Plant is the config's. The base
/// scenario is BaseScenario(); an entry of `scenarios.explicit` starts from it.
struct ScenarioSpec {
  std::string name = "base";   ///< names the scenario in tables and reports
  LeaderParams leader;         ///< the leader (as the config's `leader` section)
  FollowerSpec follower;       ///< the follower's initial condition
  Disturbance disturbance;     ///< w(t) acting on the follower
  double ring_radius = 10.0;   ///< Rr, m, > 0
  Vec3 ubar{10.0, 5.0, 5.0};   ///< per-axis acceleration limits, m/s^2, > 0
};

/// A Monte Carlo scenario generator: `count` scenarios with fields drawn uniformly from
/// intervals (a fixed value is the interval [x, x]). The defaults below are the paper's
/// constants (not the config's base scenario), except ring_radius and ubar, which keep the
/// base values unless given. Units as in ScenarioSpec.
/// Scenario i of a generator is GenerateScenario(config, gen, i): the base scenario with these
/// fields drawn by UniformDraw(seed, i, j), each field with its own fixed j, so scenario i does
/// not depend on `count`. Every generated follower is given by its offset; every gust phase is
/// drawn in [0, 2 pi).
struct GeneratorSpec {
  std::string name = "mc";   ///< scenario i is named "NAME-i"
  long count = 16;           ///< scenarios generated, in [1, 100000]
  long seed = 1;             ///< seed of the draws, in [0, 2^53]
  // follower
  Range3 offset{Vec3(-60.0, -30.0, -20.0), Vec3(-20.0, 30.0, 20.0)};  ///< leader frame, m
  Range speed{25.0, 25.0};                   ///< follower speed, m/s, >= 0
  Range heading_error{0.0, 0.0};             ///< rad, in [-pi, pi]
  // leader
  std::vector<LeaderKind> kinds{LeaderKind::kStraight};  ///< drawn uniformly
  Range leader_speed{30.0, 30.0};            ///< m/s, >= 0
  Range chi0{0.0, 0.0};                      ///< rad, in [-2 pi, 2 pi]
  Range amplitude{0.6, 0.6};                 ///< sturn, rad, in [-pi, pi]
  Range period{40.0, 40.0};                  ///< sturn, s, > 0
  Range turn_rate{0.05, 0.05};               ///< turn, rad/s, in [-10, 10]
  // disturbance
  Range3 wind;                               ///< constant disturbance acceleration, m/s^2
  Range3 gust_amplitude;                     ///< m/s^2, >= 0
  Range gust_frequency{0.1, 0.1};            ///< Hz, >= 0, drawn per axis
  // optional vehicle and ring variation
  Range ring_radius{-1.0, -1.0};             ///< m; [-1, -1] (absent) keeps the base radius
  Range3 ubar{Vec3::Constant(-1.0), Vec3::Constant(-1.0)};  ///< m/s^2; absent keeps the base
};

/// The most scenarios a batch may hold (base, explicit and generated together).
constexpr long kMaxScenarios = 100000;

/// scenarios section: the batch every evaluation runs.
/// The batch holds 1 to kMaxScenarios scenarios (ResolveScenarios() lists them).
struct ScenariosSpec {
  bool include_base = true;                  ///< the top-level scenario is scenario 0
  std::vector<ScenarioSpec> explicit_list;   ///< "explicit": each defaults to the base values
  std::vector<GeneratorSpec> generators;     ///< "generators", expanded in order after those
};

/// aggregation section: how each metric is reduced over the batch (each key a metric name or
/// "default", each value an aggregation as ParseAggregation() reads it: "mean", "max" or "cvar:ALPHA").
struct AggregationSpec {
  Aggregation fallback{AggregationKind::kMean, 1.0};  ///< "default": for the metrics not named
  /// kNumMetrics entries, in registry order.
  std::vector<Aggregation> per_metric =
      std::vector<Aggregation>(kNumMetrics, Aggregation{AggregationKind::kMean, 1.0});

  /// The aggregation of registry metric `metric`, in [0, kNumMetrics) (unchecked).
  const Aggregation& For(int metric) const { return per_metric[metric]; }
};

/// The six tunable gains, in this order everywhere (search vectors, reports).
constexpr int kNumGains = 6;
/// The name of gain `i`, in [0, kNumGains): "mu1", "mu2", "k", "k2", "k3", "vref_max"
/// (a static string; `i` is not checked).
const char* GainName(int i);
/// Gain `i` of `g` in the order of GainName() (any `i` outside [0, 5) reads vref_max).
double GainAt(const Gains& g, int i);
/// Sets gain `i` of `*g` to `value`, in the order of GainName() (any `i` outside [0, 5) sets
/// vref_max). Does not validate `value`.
void SetGain(Gains* g, int i, double value);

/// Search bounds of one gain (`tuner.bounds.NAME`), in the gain's unit.
struct GainBounds {
  double min = 0.0;  ///< lower bound, >= 0 (> 0 for a searched mu1, k, k2 or vref_max)
  double max = 0.0;  ///< upper bound, >= min (min == max leaves the gain at that value)
  bool log = false;  ///< search in log(gain) (requires min > 0)
};

/// The optimiser drivers a tuning run can use (tuner.drivers), run in the order listed, and
/// the two stages of every run that are not listed: the seeded Latin-hypercube design that
/// starts it (kDesign) and the front refinement before its end (kRefine).
enum class DriverKind {
  kNlopt,   ///< "nlopt": an NLopt algorithm on the scalarised objectives (tuner.nlopt)
  kCeres,   ///< "ceres": Ceres least squares on the simulated series (tuner.ceres)
  kDesign,  ///< "design": the seeded Latin-hypercube design (tuner.initial_design)
  kRefine   ///< "refine": the front refinement (tuner.refine)
};
/// The report name of a driver: "nlopt", "ceres", "design" or "refine" (a static string).
const char* DriverName(DriverKind d);
/// Sets *kind to the driver `tuner.drivers` names "nlopt" or "ceres" and returns true;
/// false (and *kind unchanged) for any other name, "design" and "refine" included.
bool ParseDriverKind(const std::string& name, DriverKind* kind);

/// Bounds on an aggregated metric: min <= metric <= max, either side optional (a tuner
/// constraint has at least one; a sanity threshold is an upper bound only).
struct ConstraintSpec {
  std::string metric;    ///< a metric name (a tuner constraint may also name settled_fraction)
  double max = 0.0;      ///< upper bound, in the metric's unit, >= 0
  bool has_max = true;   ///< `max` is given
  double min = 0.0;      ///< lower bound, in the metric's unit, >= 0, <= max
  bool has_min = false;  ///< `min` is given
};

/// tuner.nlopt: one NLopt algorithm, run once per weight vector and start.
struct NloptSpec {
  /// Any derivative-free NLopt name (LN_ or GN_, of NloptAlgorithmNames()), e.g. GN_DIRECT_L,
  /// LN_COBYLA.
  std::string algorithm = "LN_BOBYQA";
  std::string local_algorithm = "LN_NELDERMEAD";  ///< for MLSL and AUGLAG; an LN_ algorithm
  long maxeval = 0;        ///< evaluations per run, in [0, 1e9]; 0 = the budget's share
  double maxtime = 0.0;    ///< per run, s, >= 0; 0 = none
  double ftol_rel = 1e-6;  ///< NLopt's relative tolerance on the objective, >= 0; 0 = off
  double xtol_rel = 1e-5;  ///< NLopt's relative tolerance on the gains, >= 0; 0 = off
  /// Runs per weight vector, in [1, 1000]: the baseline, then seeded random points.
  long starts = 1;
  long population = 0;     ///< for CRS2, ISRES, ESCH, MLSL, in [0, 1e5]; 0 = NLopt's default
};

/// The NLopt algorithm names tuner.nlopt accepts, in NLopt's enum order (NLopt 2.7).
const std::vector<std::string>& NloptAlgorithmNames();

/// tuner.scalarization: augmented weighted Chebyshev over a simplex lattice.
struct ScalarizationSpec {
  long divisions = 2;   ///< h, in [1, 50]: weights are multiples of 1/h
  double rho = 1e-3;    ///< augmentation weight, in [0, 1]
  /// Each lattice weight w is pulled this far towards the centroid (1/m, ..., 1/m):
  /// w' = (1 - c) w + c / m. With c > 0 no weight leaves an objective out, so no run optimises
  /// a subset of the objectives into a point outside the hypervolume's reference box. In [0, 1].
  double centroid_pull = 0.5;
};

/// tuner.ceres: nonlinear least squares on the simulated series.
struct CeresSpec {
  bool enabled = true;            ///< false skips the ceres driver even when it is listed
  long max_iterations = 15;       ///< Ceres iterations per run, in [1, 10000]
  double decay_time = 10.0;       ///< tau of the desired ring-error decay e0 exp(-t/tau), s, > 0
  double sample_every = 0.5;      ///< tracking residual spacing, s, > 0
  double weight_tracking = 1.0;   ///< weight of the tracking residuals, >= 0
  double weight_saturation = 1.0; ///< weight of the saturation residuals, >= 0
  double weight_f2 = 1.0;         ///< weight of the f2 residuals, >= 0
  /// Central-difference step, relative to each parameter, in (0, 0.5].
  double relative_step = 1e-3;
};

/// tuner section: what is searched, for which objectives, by which drivers, with what budget.
struct TunerSpec {
  /// Bounds per gain (registry order). vref_max is only searched if bounded here.
  GainBounds bounds[kNumGains] = {{0.5, 100.0, true}, {0.0, 20.0, false}, {0.05, 5.0, true},
                                  {0.2, 20.0, true},  {0.0, 5.0, false},  {0.0, 0.0, false}};
  /// Whether bounds[i] applies: gain i is searched only if it has bounds and is not fixed.
  bool has_bounds[kNumGains] = {true, true, true, true, true, false};
  /// Fixed gains: not searched. A fixed value must lie within that gain's bounds.
  bool is_fixed[kNumGains] = {false, false, false, false, false, false};
  /// The values of the fixed gains (where is_fixed[i]), each obeying its gain's rule.
  double fixed[kNumGains] = {0, 0, 0, 0, 0, 0};
  Gains baseline;  ///< the paper's gains by default
  /// The objectives to minimise: 1 to 4 distinct tuner metrics (a registry metric or
  /// settled_fraction).
  std::vector<std::string> objectives{"settling_time", "overshoot", "saturation_duration",
                                      "f2_oscillation_energy"};
  /// Bounds on aggregated metrics that a feasible point meets (one per metric).
  std::vector<ConstraintSpec> constraints;
  /// The drivers to run, non-empty ("nlopt", "ceres"), in this order.
  std::vector<DriverKind> drivers{DriverKind::kNlopt, DriverKind::kCeres};
  NloptSpec nlopt;                  ///< tuner.nlopt
  ScalarizationSpec scalarization;  ///< tuner.scalarization
  CeresSpec ceres;                  ///< tuner.ceres
  /// Share of the budget spent first on a seeded Latin-hypercube design (0 = none), in
  /// [0, 0.9]; initial_design + refine <= 0.9.
  double initial_design = 0.1;
  /// The design's floor: at least this many points per searched gain, up to a quarter of the
  /// budget (when initial_design > 0; 0 = no floor). In [0, 1000].
  long initial_design_per_gain = 10;
  /// Share of the budget for the front refinement (bred from the front, parallel batches), in
  /// [0, 0.9].
  double refine = 0.8;
  /// Total evaluations over all runs (exactly this many, distinct), in [1, 1e9].
  long budget = 600;
  long seed = 1;       ///< seed of every random choice of the search, in [0, 2^53]
  double progress_every = 5.0;  ///< s between progress lines when stderr is not a TTY, > 0
};

/// The reference families `ringtune compare` can put side by side (compare.families).
enum class CompareFamily {
  kGradient,    ///< "gradient": mu2 = 0, the v_ref cap searched, the paper's reference (11)
  kDamped,      ///< "damped": mu2 searched, no cap, the paper's reference (11)
  kDampedFf,    ///< "damped_ff": as damped, with reference.feedforward = true
  kGradientFf,  ///< "gradient_ff": as gradient, with reference.feedforward = true
};
/// The config name of a family: "gradient", "damped", "damped_ff" or "gradient_ff" ("?" for a
/// value outside the enum). Returns a static string.
const char* CompareFamilyName(CompareFamily f);
/// Whether the family searches with mu2 = 0 and the cap (gradient, gradient_ff).
bool IsGradientFamily(CompareFamily f);
/// Whether the family's reference has the feed-forward (damped_ff, gradient_ff).
bool IsFeedForwardFamily(CompareFamily f);
/// The fewest families one comparison takes (compare.families).
constexpr size_t kMinCompareFamilies = 2, kMaxCompareFamilies = 4;
/// \var kMaxCompareFamilies
/// The most families one comparison takes (compare.families).

/// compare section: the families `ringtune compare` puts side by side.
struct CompareSpec {
  /// The families, in the order of the tables and the report (2 to 4, no duplicates).
  std::vector<CompareFamily> families{CompareFamily::kGradient, CompareFamily::kDamped};
  /// The gradient family's configured gains (the paper's case 1: mu2 = 0, |v_ref| <= 20).
  Gains gradient{10.0, 0.0, 0.5, 2.0, 1.0, 20.0};
  /// The damped family's configured gains (the paper's case 2).
  Gains damped{10.0, 2.0, 0.5, 2.0, 1.0, kInf};
  /// Search bounds of the gradient family's v_ref cap, m/s, 0 < min <= max (its mu2 is fixed
  /// at 0).
  GainBounds gradient_vref_max{5.0, 40.0, false};
};

/// sanity section: what `ringtune sanity` requires of the tuned front.
struct SanitySpec {
  /// Upper bounds that one feasible front point must meet together (aggregated metrics).
  std::vector<ConstraintSpec> thresholds;
  /// That point must also be no worse than the baseline on every objective.
  bool no_worse_than_baseline = true;
  /// The run's wall time limit, s, > 0.
  double max_wall_time_s = 60.0;
  /// What exceeding max_wall_time_s does: fail the run (the default) or only warn
  /// ("on_max_wall_time": "fail" | "warn"), for shared CI runners whose speed varies.
  enum class OnWallTime {
    kFail,  ///< "fail": the time check fails the sanity run
    kWarn   ///< "warn": the time check only warns
  };
  OnWallTime on_max_wall_time = OnWallTime::kFail;  ///< see OnWallTime
  /// The search must improve on the baseline: the passing point must also beat the baseline
  /// by at least this much on one objective, in normalised units (the objective over the
  /// baseline's value on the batch, so 0.05 is 5 % of the baseline). 0 turns the check off.
  /// >= 0.
  double min_improvement = 0.0;
};

/// The whole config: one member per section, with the paper's defaults (`{}` is a valid
/// config). Obtain one from LoadConfig(), ParseConfig() or ConfigFromJson(), which validate
/// it; after editing fields, call Resolve(). Plain data: a const Config may be shared between
/// threads.
///
/// \code
/// ringtune::Config config = ringtune::LoadConfig("builtin:paper_case2_damped",
///                                                {"tuner.budget=60", "leader.kind=sturn"});
/// config.tuner.seed = 7;
/// ringtune::Resolve(&config);  // throws ringtune::ConfigError naming the field if invalid
/// \endcode
struct Config {
  std::string name;         ///< used to name results; defaults to the file's stem
  std::string description;  ///< free text, carried into the resolved config
  LeaderParams leader;      ///< the base scenario's leader
  FollowerSpec follower;    ///< the base scenario's follower
  RingParams ring;          ///< the ring (its radius is the base scenario's)
  ReferenceParams reference;  ///< the `reference` section (feed-forward on or off)
  ControllerParams controller;  ///< the controller (its ubar is the base scenario's)
  FilterParams filter;      ///< the command filter
  Disturbance disturbance;  ///< the base scenario's disturbance
  SimSettings sim;          ///< step, horizon and divergence bounds
  Gains gains;              ///< the gains `simulate` and `evaluate` run
  MetricsSpec metrics;      ///< the settling band
  ScenariosSpec scenarios;  ///< the batch every evaluation runs
  AggregationSpec aggregation;  ///< how metrics are reduced over the batch
  TunerSpec tuner;          ///< the search
  CompareSpec compare;      ///< the families of `ringtune compare`
  SanitySpec sanity;        ///< the checks of `ringtune sanity`

  /// The fully resolved config (every field, defaults included), as JSON.
  nlohmann::json resolved;
};

/// The validation boundaries: the rules that span several fields of one spec struct (the
/// rules of single fields are checked as they are read). Each returns false and sets *error
/// to a message naming the JSON path, the value and the rule, e.g.
/// "tuner.bounds.mu1: min 5 > max 1". `error` may be null; it is left unchanged on success.
///
/// Of SimSettings: dt <= T, T a whole multiple of dt, at most 1e8 steps.
bool IsValid(const SimSettings& sim, std::string* error);
/// Of ScenariosSpec: 1 to kMaxScenarios scenarios in total.
bool IsValid(const ScenariosSpec& scenarios, std::string* error);
/// Of TunerSpec: bounds (min <= max, >= 0, log needs min > 0, searched mu1, k, k2, vref_max
/// need min > 0), fixed values within their bounds, at least one free gain, 1 to 4 distinct
/// objectives and one constraint per metric naming tuner metrics, budget >= 1, seed >= 0,
/// initial_design + refine <= 0.9, a non-empty driver list, derivative-free NLopt algorithms.
bool IsValid(const TunerSpec& tuner, std::string* error);
/// Of CompareSpec: 2 to 4 distinct families, gradient_vref_max min <= max.
bool IsValid(const CompareSpec& compare, std::string* error);
/// Of SanitySpec: every threshold's metric is one of tuner.objectives.
bool IsValid(const SanitySpec& sanity, const TunerSpec& tuner, std::string* error);
/// All of the above, in that order.
bool IsValid(const Config& config, std::string* error);
/// Throws ConfigError unless IsValid(config).
void Validate(const Config& config);
/// After a typed edit of a loaded config (e.g. config.tuner.budget = 200): validates it and
/// rewrites config->resolved. Throws ConfigError.
void Resolve(Config* config);

/// Loads, overrides and validates a config. `source` is a path, or "builtin:NAME" for a config
/// embedded in the library (BuiltinConfigNames()). Each of `overrides` is a "path=value" as for
/// ApplyOverride(), applied in order to the JSON document before it is read.
/// Throws ConfigError for a missing/unreadable file, an unknown builtin, invalid JSON, a bad
/// override, an unknown key or a failed validation; the message names the JSON path, the
/// value and the rule, and is valid UTF-8. Thread-safe (no shared state).
///
/// \code
/// const ringtune::Config config = ringtune::LoadConfig("builtin:paper_case2_damped");
/// const ringtune::Config mine = ringtune::LoadConfig("my.json", {"sim.T=30"});
/// \endcode
Config LoadConfig(const std::string& source, const std::vector<std::string>& overrides = {});

/// Parses and validates a config from JSON text, as LoadConfig() does a file's. `origin` names
/// it in messages and its stem is the default Config::name. Throws ConfigError (an empty text
/// included).
Config ParseConfig(const std::string& text, const std::string& origin,
                   const std::vector<std::string>& overrides = {});

/// Maps an already parsed JSON document (an object) to a validated Config; `default_name` is
/// the Config::name when the document has none. Throws ConfigError.
Config ConfigFromJson(const nlohmann::json& doc, const std::string& default_name);

/// Applies one "path=value" override to a JSON document. The value is parsed as JSON when it
/// can be (numbers, true/false, null, arrays, quoted strings), else taken as a plain string.
/// Path segments are separated by '.', and an integer segment indexes an existing element of an
/// array (an array the document leaves at its default starts from the default). Missing
/// objects on the path are created; the key is not checked here (reading the config rejects
/// an unknown one). Throws ConfigError for a malformed assignment or a path through a
/// non-object.
void ApplyOverride(const std::string& assignment, nlohmann::json* doc);

/// Gains from a JSON object with any of mu1, mu2, k, k2, k3, vref_max (the rest from `base`),
/// validated exactly as the config's gains section; `path` prefixes messages. Throws
/// ConfigError for a non-object, an unknown key or a value out of its range.
Gains GainsFromJson(const nlohmann::json& object, const Gains& base, const std::string& path);
/// Gains from one line of JSON text (an object as for GainsFromJson), read by ParseJsonText's
/// rules. `where` starts every message ("stdin line 3"); a syntax error reads exactly
/// "WHERE: not valid JSON" (JsonSyntaxError). The rest come from `base`.
Gains GainsFromJsonText(const std::string& text, const Gains& base, const std::string& where);
/// The gains as a JSON object with the six names (vref_max null when there is no cap).
nlohmann::json GainsJson(const Gains& gains);

/// The names of the configs embedded in the library (the files of configs/), for
/// LoadConfig("builtin:NAME").
std::vector<std::string> BuiltinConfigNames();
/// The text of an embedded config, or "" if there is none of that name.
std::string BuiltinConfigText(const std::string& name);

}  // namespace ringtune

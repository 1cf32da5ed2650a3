// The ringtune config: plain structs with the paper's defaults, loaded from JSON with
// validation at the boundary, overridable with `--set path=value`.
//
// This is ringtune::config: the schema (these structs), its visitors and validation, loading,
// --set overrides and the embedded configs. Plants are assembled from it in ringtune::eval.
//
// Loading order: read the file (or an embedded config, "builtin:NAME"), parse the JSON, apply
// every --set override to the JSON document, then map it to the structs through the section
// visitors (tuner/config/config_io.h), which check types and ranges and reject unknown keys, and finally
// check the rules that span several fields. Every failure is a ConfigError whose text names
// the JSON path, the value and the rule.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ringtune/config/errors.h"
#include "ringtune/core/model.h"
#include "ringtune/objectives/aggregate.h"
#include "ringtune/objectives/metrics.h"

namespace ringtune {

/// A closed interval [lo, hi] to draw from; a fixed value has lo == hi.
struct Range {
  double lo = 0.0;
  double hi = 0.0;
  double Lerp(double u) const { return lo == hi ? lo : lo + (hi - lo) * u; }
};
/// A per-axis interval.
struct Range3 {
  Vec3 lo = Vec3::Zero();
  Vec3 hi = Vec3::Zero();
};

/// The follower's initial condition as the user writes it: an inertial position or an offset
/// in the leader frame (exactly one), a speed and a heading error relative to the leader.
struct FollowerSpec {
  bool has_position = true;
  Vec3 position{-350.0, -520.0, 1010.0};  ///< p_f(0), inertial, m
  bool has_offset = false;
  Vec3 offset = Vec3::Zero();   ///< p_f(0) - p_l(0) in the leader frame at t = 0, m
  double speed = 25.0;          ///< |v_f(0)|, m/s
  double heading_error = 0.0;   ///< course of v_f(0) minus the leader's chi(0), rad
  double climb_error = 0.0;     ///< flight-path angle of v_f(0) minus the leader's gamma(0), rad
};

/// metrics section.
struct MetricsSpec {
  double settle_tol = kInf;  ///< settling band on the ring error, m (+inf/null = 0.05 Rr)
};

/// One closed-loop scenario as configured (before it becomes a Plant).
struct ScenarioSpec {
  std::string name = "base";
  LeaderParams leader;
  FollowerSpec follower;
  Disturbance disturbance;
  double ring_radius = 10.0;   ///< Rr, m
  Vec3 ubar{10.0, 5.0, 5.0};   ///< m/s^2
};

/// A Monte Carlo scenario generator: `count` scenarios with fields drawn uniformly from
/// intervals (a fixed value is the interval [x, x]). The defaults below are the paper's
/// constants (not the config's base scenario), except ring_radius and ubar, which keep the
/// base values unless given. Units as in ScenarioSpec.
struct GeneratorSpec {
  std::string name = "mc";
  long count = 16;
  long seed = 1;
  // follower
  Range3 offset{Vec3(-60.0, -30.0, -20.0), Vec3(-20.0, 30.0, 20.0)};  ///< leader frame, m
  Range speed{25.0, 25.0};                   ///< m/s
  Range heading_error{0.0, 0.0};             ///< rad
  // leader
  std::vector<LeaderKind> kinds{LeaderKind::kStraight};  ///< drawn uniformly
  Range leader_speed{30.0, 30.0};            ///< m/s
  Range chi0{0.0, 0.0};                      ///< rad
  Range amplitude{0.6, 0.6};                 ///< sturn, rad
  Range period{40.0, 40.0};                  ///< sturn, s
  Range turn_rate{0.05, 0.05};               ///< turn, rad/s
  // disturbance
  Range3 wind;                               ///< constant disturbance acceleration, m/s^2
  Range3 gust_amplitude;                     ///< m/s^2
  Range gust_frequency{0.1, 0.1};            ///< Hz, drawn per axis
  // optional vehicle and ring variation
  Range ring_radius{-1.0, -1.0};             ///< m; [-1, -1] (absent) keeps the base radius
  Range3 ubar{Vec3::Constant(-1.0), Vec3::Constant(-1.0)};  ///< m/s^2; absent keeps the base
};

/// The most scenarios a batch may hold (base, explicit and generated together).
constexpr long kMaxScenarios = 100000;

/// scenarios section: the batch every evaluation runs.
struct ScenariosSpec {
  bool include_base = true;                  ///< the top-level scenario is scenario 0
  std::vector<ScenarioSpec> explicit_list;   ///< "explicit": each defaults to the base values
  std::vector<GeneratorSpec> generators;
};

/// aggregation section: how each metric is reduced over the batch.
struct AggregationSpec {
  Aggregation fallback{AggregationKind::kMean, 1.0};  ///< "default"
  /// kNumMetrics entries, in registry order.
  std::vector<Aggregation> per_metric =
      std::vector<Aggregation>(kNumMetrics, Aggregation{AggregationKind::kMean, 1.0});

  const Aggregation& For(int metric) const { return per_metric[metric]; }
};

/// The six tunable gains, in this order everywhere (search vectors, reports).
constexpr int kNumGains = 6;
/// "mu1", "mu2", "k", "k2", "k3", "vref_max".
const char* GainName(int i);
double GainAt(const Gains& g, int i);
void SetGain(Gains* g, int i, double value);

/// Search bounds of one gain.
struct GainBounds {
  double min = 0.0;
  double max = 0.0;
  bool log = false;  ///< search in log(gain) (requires min > 0)
};

/// The optimiser drivers a tuning run can use (tuner.drivers), run in the order listed, and
/// the two stages of every run that are not listed: the seeded Latin-hypercube design that
/// starts it (kDesign) and the front refinement before its end (kRefine).
enum class DriverKind { kNlopt, kCeres, kDesign, kRefine };
/// "nlopt", "ceres", "design" or "refine".
const char* DriverName(DriverKind d);
/// False if `name` is not a driver's name.
bool ParseDriverKind(const std::string& name, DriverKind* kind);

/// Bounds on an aggregated metric: min <= metric <= max, either side optional (a tuner
/// constraint has at least one; a sanity threshold is an upper bound only).
struct ConstraintSpec {
  std::string metric;
  double max = 0.0;
  bool has_max = true;
  double min = 0.0;
  bool has_min = false;
};

/// tuner.nlopt: one NLopt algorithm, run once per weight vector and start.
struct NloptSpec {
  std::string algorithm = "LN_BOBYQA";   ///< any NLopt name, e.g. GN_DIRECT_L, LN_COBYLA
  std::string local_algorithm = "LN_NELDERMEAD";  ///< for MLSL and AUGLAG
  long maxeval = 0;        ///< per run; 0 = the budget's share
  double maxtime = 0.0;    ///< per run, s; 0 = none
  double ftol_rel = 1e-6;  ///< 0 = off
  double xtol_rel = 1e-5;  ///< 0 = off
  long starts = 1;         ///< runs per weight vector: the baseline, then seeded random points
  long population = 0;     ///< for CRS2, ISRES, ESCH, MLSL; 0 = NLopt's default
};

/// The NLopt algorithm names tuner.nlopt accepts, in NLopt's enum order (NLopt 2.7).
const std::vector<std::string>& NloptAlgorithmNames();

/// tuner.scalarization: augmented weighted Chebyshev over a simplex lattice.
struct ScalarizationSpec {
  long divisions = 2;   ///< h: weights are multiples of 1/h
  double rho = 1e-3;    ///< augmentation weight
  /// Each lattice weight w is pulled this far towards the centroid (1/m, ..., 1/m):
  /// w' = (1 - c) w + c / m. With c > 0 no weight leaves an objective out, so no run optimises
  /// a subset of the objectives into a point outside the hypervolume's reference box.
  double centroid_pull = 0.5;
};

/// tuner.ceres: nonlinear least squares on the simulated series.
struct CeresSpec {
  bool enabled = true;
  long max_iterations = 15;
  double decay_time = 10.0;       ///< tau of the desired ring-error decay e0 exp(-t/tau), s
  double sample_every = 0.5;      ///< tracking residual spacing, s
  double weight_tracking = 1.0;
  double weight_saturation = 1.0;
  double weight_f2 = 1.0;
  double relative_step = 1e-3;    ///< central-difference step, relative to each parameter
};

/// tuner section.
struct TunerSpec {
  /// Bounds per gain (registry order). vref_max is only searched if bounded here.
  GainBounds bounds[kNumGains] = {{0.5, 100.0, true}, {0.0, 20.0, false}, {0.05, 5.0, true},
                                  {0.2, 20.0, true},  {0.0, 5.0, false},  {0.0, 0.0, false}};
  bool has_bounds[kNumGains] = {true, true, true, true, true, false};
  /// Fixed gains: not searched. A fixed value must lie within that gain's bounds.
  bool is_fixed[kNumGains] = {false, false, false, false, false, false};
  double fixed[kNumGains] = {0, 0, 0, 0, 0, 0};
  Gains baseline;  ///< the paper's gains by default
  std::vector<std::string> objectives{"settling_time", "overshoot", "saturation_duration",
                                      "f2_oscillation_energy"};
  std::vector<ConstraintSpec> constraints;
  std::vector<DriverKind> drivers{DriverKind::kNlopt, DriverKind::kCeres};  ///< in this order
  NloptSpec nlopt;
  ScalarizationSpec scalarization;
  CeresSpec ceres;
  /// Share of the budget spent first on a seeded Latin-hypercube design (0 = none).
  double initial_design = 0.1;
  /// The design's floor: at least this many points per searched gain, up to a quarter of the
  /// budget (when initial_design > 0; 0 = no floor).
  long initial_design_per_gain = 10;
  /// Share of the budget for the front refinement (bred from the front, parallel batches).
  double refine = 0.8;
  long budget = 600;   ///< total evaluations over all runs (exactly this many, distinct)
  long seed = 1;
  double progress_every = 5.0;  ///< s between progress lines when stderr is not a TTY
};

/// The reference families `ringtune compare` can put side by side (compare.families).
enum class CompareFamily {
  kGradient,    ///< "gradient": mu2 = 0, the v_ref cap searched, the paper's reference (11)
  kDamped,      ///< "damped": mu2 searched, no cap, the paper's reference (11)
  kDampedFf,    ///< "damped_ff": as damped, with reference.feedforward = true
  kGradientFf,  ///< "gradient_ff": as gradient, with reference.feedforward = true
};
/// "gradient", "damped", "damped_ff" or "gradient_ff".
const char* CompareFamilyName(CompareFamily f);
/// Whether the family searches with mu2 = 0 and the cap (gradient, gradient_ff).
bool IsGradientFamily(CompareFamily f);
/// Whether the family's reference has the feed-forward (damped_ff, gradient_ff).
bool IsFeedForwardFamily(CompareFamily f);
/// The fewest and the most families one comparison takes.
constexpr size_t kMinCompareFamilies = 2, kMaxCompareFamilies = 4;

/// compare section: the families `ringtune compare` puts side by side.
struct CompareSpec {
  /// The families, in the order of the tables and the report (2 to 4, no duplicates).
  std::vector<CompareFamily> families{CompareFamily::kGradient, CompareFamily::kDamped};
  /// The gradient family's configured gains (the paper's case 1: mu2 = 0, |v_ref| <= 20).
  Gains gradient{10.0, 0.0, 0.5, 2.0, 1.0, 20.0};
  /// The damped family's configured gains (the paper's case 2).
  Gains damped{10.0, 2.0, 0.5, 2.0, 1.0, kInf};
  /// Search bounds of the gradient family's v_ref cap (its mu2 is fixed at 0).
  GainBounds gradient_vref_max{5.0, 40.0, false};
};

/// sanity section: what `ringtune sanity` requires of the tuned front.
struct SanitySpec {
  /// Upper bounds that one feasible front point must meet together (aggregated metrics).
  std::vector<ConstraintSpec> thresholds;
  /// That point must also be no worse than the baseline on every objective.
  bool no_worse_than_baseline = true;
  /// The run's wall time limit, s.
  double max_wall_time_s = 60.0;
  /// What exceeding max_wall_time_s does: fail the run (the default) or only warn
  /// ("on_max_wall_time": "fail" | "warn"), for shared CI runners whose speed varies.
  enum class OnWallTime { kFail, kWarn };
  OnWallTime on_max_wall_time = OnWallTime::kFail;
  /// The search must improve on the baseline: the passing point must also beat the baseline
  /// by at least this much on one objective, in normalised units (the objective over the
  /// baseline's value on the batch, so 0.05 is 5 % of the baseline). 0 turns the check off.
  double min_improvement = 0.0;
};

/// The whole config.
struct Config {
  std::string name;         ///< used to name results; defaults to the file's stem
  std::string description;
  LeaderParams leader;
  FollowerSpec follower;
  RingParams ring;
  ReferenceParams reference;  ///< the `reference` section (feed-forward on or off)
  ControllerParams controller;
  FilterParams filter;
  Disturbance disturbance;
  SimSettings sim;
  Gains gains;
  MetricsSpec metrics;
  ScenariosSpec scenarios;
  AggregationSpec aggregation;
  TunerSpec tuner;
  CompareSpec compare;
  SanitySpec sanity;

  /// The fully resolved config (every field, defaults included), as JSON.
  nlohmann::json resolved;
};

/// The validation boundaries: the rules that span several fields of one spec struct (the
/// rules of single fields are checked as they are read). Each returns false and sets *error
/// to a message naming the JSON path, the value and the rule, e.g.
/// "tuner.bounds.mu1: min 5 > max 1".
bool IsValid(const SimSettings& sim, std::string* error);
bool IsValid(const ScenariosSpec& scenarios, std::string* error);
bool IsValid(const TunerSpec& tuner, std::string* error);
bool IsValid(const CompareSpec& compare, std::string* error);
bool IsValid(const SanitySpec& sanity, const TunerSpec& tuner, std::string* error);
/// All of the above, in that order.
bool IsValid(const Config& config, std::string* error);
/// Throws ConfigError unless IsValid(config).
void Validate(const Config& config);
/// After a typed edit of a loaded config (e.g. config.tuner.budget = 200): validates it and
/// rewrites config->resolved. Throws ConfigError.
void Resolve(Config* config);

/// Where a config comes from: a path, or "builtin:NAME" for a config embedded in the binary.
/// Throws ConfigError for a missing/unreadable file, invalid JSON, or a failed validation.
Config LoadConfig(const std::string& source, const std::vector<std::string>& overrides = {});

/// Parses and validates a config from JSON text. `origin` names it in messages.
Config ParseConfig(const std::string& text, const std::string& origin,
                   const std::vector<std::string>& overrides = {});

/// Maps an already parsed JSON document to a validated Config.
Config ConfigFromJson(const nlohmann::json& doc, const std::string& default_name);

/// Applies one "path=value" override to a JSON document. The value is parsed as JSON when it
/// can be (numbers, true/false, null, arrays, quoted strings), else taken as a plain string.
/// Path segments are separated by '.', and an integer segment indexes an array.
void ApplyOverride(const std::string& assignment, nlohmann::json* doc);

/// Gains from a JSON object with any of mu1, mu2, k, k2, k3, vref_max (the rest from `base`),
/// validated exactly as the config's gains section; `path` prefixes messages.
Gains GainsFromJson(const nlohmann::json& object, const Gains& base, const std::string& path);
/// Gains from one line of JSON text (an object as for GainsFromJson), read by ParseJsonText's
/// rules. `where` starts every message ("stdin line 3"); a syntax error reads exactly
/// "WHERE: not valid JSON" (JsonSyntaxError). The rest come from `base`.
Gains GainsFromJsonText(const std::string& text, const Gains& base, const std::string& where);
/// The gains as a JSON object with the six names (vref_max null when there is no cap).
nlohmann::json GainsJson(const Gains& gains);

/// The names of the configs embedded in the binary (the files of configs/).
std::vector<std::string> BuiltinConfigNames();
/// The text of an embedded config, or "" if there is none of that name.
std::string BuiltinConfigText(const std::string& name);

}  // namespace ringtune

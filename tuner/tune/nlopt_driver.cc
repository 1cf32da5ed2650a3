#include <nlopt.hpp>

#include <cmath>
#include <exception>
#include <cstring>
#include <limits>

#include "ringtune/eval/scenarios.h"
#include "ringtune/tune/drivers.h"

namespace ringtune {

bool NloptHasNativeConstraints(const std::string& a) {
  return a == "GN_ISRES" || a == "LN_COBYLA" || a == "AUGLAG" || a == "AUGLAG_EQ" ||
         a == "LN_AUGLAG" || a == "LN_AUGLAG_EQ" || a == "GN_ORIG_DIRECT" ||
         a == "GN_ORIG_DIRECT_L";
}

namespace {

bool NeedsLocalOptimizer(const std::string& a) {
  return a.find("MLSL") != std::string::npos || a.find("AUGLAG") != std::string::npos;
}

/// One run's state, shared by its objective and constraint callbacks.
struct RunContext {
  TuningProblem* problem;
  std::vector<double> weights;
  double rho;
  bool penalize;
  std::vector<double> last_y;  // the cache: the last evaluated point and its record
  ScoredEvaluation last;
  bool have_last = false;
  StopReason stop = StopReason::kNone;  // set once a StopRequest (or an error) was seen
  std::exception_ptr error;    // any other exception out of Evaluate (I/O, journal mismatch)
  RunSummary* summary;
  long share = 0;              // new evaluations this run may make
  bool share_spent = false;    // the run ended because its share was spent (not the search)

  const ScoredEvaluation& At(const std::vector<double>& y) {
    if (have_last && y.size() == last_y.size() &&
        std::memcmp(y.data(), last_y.data(), y.size() * sizeof(double)) == 0) {
      return last;
    }
    if (summary->evaluations >= share) {
      share_spent = true;
      throw nlopt::forced_stop();
    }
    const long before = problem->evaluations();
    try {
      last = problem->Evaluate(problem->Decode(y.data()));
    } catch (const StopRequest& s) {
      stop = s.reason;
      throw nlopt::forced_stop();
    } catch (...) {
      // NLopt would turn this into a generic failure and go on; carry it out instead.
      error = std::current_exception();
      stop = StopReason::kError;
      throw nlopt::forced_stop();
    }
    last_y = y;
    have_last = true;
    summary->evaluations += problem->evaluations() - before;  // 0 for a cached point
    const double g = problem->Scalarize(last, weights, rho, penalize);
    if (summary->best_id < 0 || g < summary->best_value) {
      summary->best_value = g;
      summary->best_id = last.id;
      summary->best_gains = last.gains;
    }
    return last;
  }
};

double Objective(const std::vector<double>& y, std::vector<double>& /*grad*/, void* data) {
  auto* ctx = static_cast<RunContext*>(data);
  const ScoredEvaluation& r = ctx->At(y);
  return ctx->problem->Scalarize(r, ctx->weights, ctx->rho, ctx->penalize);
}

struct ConstraintData {
  RunContext* ctx;
  size_t index;
};

double Constraint(const std::vector<double>& y, std::vector<double>& /*grad*/, void* data) {
  auto* cd = static_cast<ConstraintData*>(data);
  const ScoredEvaluation& r = cd->ctx->At(y);
  return cd->ctx->problem->ConstraintExcess(cd->index, r.constraints[cd->index]);
}

/// The evaluated gains with the lowest scalarised value for weights w (ties: the lowest id),
/// or `fallback` before any evaluation.
Gains BestFor(const TuningProblem& p, const std::vector<double>& w, double rho, bool penalize,
              const Gains& fallback) {
  // Points inside the hypervolume's reference box first: a start outside it grows nothing.
  const ScoredEvaluation* best = nullptr;
  double best_value = 0.0;
  bool best_inside = false;
  for (const ScoredEvaluation& e : p.history()) {
    const double g = p.Scalarize(e, w, rho, penalize);
    const bool inside = InReferenceBox(p.Normalized(e.objectives));
    if (best == nullptr || (inside && !best_inside) ||
        (inside == best_inside && g < best_value)) {
      best = &e;
      best_value = g;
      best_inside = inside;
    }
  }
  return best != nullptr ? best->gains : fallback;
}

std::string ResultName(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "stopval_reached";
    case nlopt::FTOL_REACHED: return "ftol_reached";
    case nlopt::XTOL_REACHED: return "xtol_reached";
    case nlopt::MAXEVAL_REACHED: return "maxeval_reached";
    case nlopt::MAXTIME_REACHED: return "maxtime_reached";
    default: return "nlopt_result_" + std::to_string(static_cast<int>(r));
  }
}

}  // namespace

std::vector<std::vector<double>> SearchWeights(const TunerSpec& t) {
  const int m = static_cast<int>(t.objectives.size());
  std::vector<std::vector<double>> lattice =
      m == 1 ? std::vector<std::vector<double>>{{1.0}}
             : SimplexLatticeWeights(m, static_cast<int>(t.scalarization.divisions));
  const double pull = t.scalarization.centroid_pull;
  if (pull > 0.0) {
    for (std::vector<double>& w : lattice) {
      for (double& wi : w) wi = (1.0 - pull) * wi + pull / static_cast<double>(m);
    }
  }
  return lattice;
}

NloptRun RunNloptOnce(TuningProblem* problem, const std::vector<double>& w, long start,
                      long run_index, long share, const SearchOptions& options) {
  const TunerSpec& t = problem->config().tuner;
  const SearchSpace& space = problem->space();
  const int n = space.dim();
  const bool native = NloptHasNativeConstraints(t.nlopt.algorithm);
  const bool penalize = !t.constraints.empty() && !native;
  NloptRun out;
  RunSummary& summary = out.summary;
  summary.driver = DriverKind::kNlopt;
  summary.algorithm = t.nlopt.algorithm;
  summary.weights = w;
  summary.start = start;
  if (t.nlopt.maxeval > 0) share = std::min(share, t.nlopt.maxeval);
  share = std::max(1L, share);
  RunContext ctx{problem, w, t.scalarization.rho, penalize, {}, {}, false,
                 StopReason::kNone, nullptr, &summary, share, false};

  // Start 0: the evaluated point best for this weight vector (the baseline if there is
  // none yet), so that the run learns from what the search has seen. Start s > 0: a seeded
  // uniform point in the bounds.
  std::vector<double> y = space.Encode(BestFor(*problem, w, t.scalarization.rho, penalize,
                                               t.baseline));
  if (start > 0) {
    for (int j = 0; j < n; ++j) {
      const double u = UniformDraw(static_cast<std::uint64_t>(t.seed) ^ 0x6e6c6f7074ULL,
                                   static_cast<std::uint64_t>(run_index),
                                   static_cast<std::uint64_t>(j));
      y[j] = space.lower()[j] + (space.upper()[j] - space.lower()[j]) * u;
    }
  }
  nlopt::srand(static_cast<unsigned long>(t.seed) + static_cast<unsigned long>(run_index));
  // A run whose optimiser converges with share left restarts from its best point (a fresh
  // local model), while the restarts improve it: the share is the run's to spend.
  for (int attempt = 0;; ++attempt) {
  const double best_before = summary.best_value;
  const long evaluations_before = summary.evaluations;
  try {
    nlopt::opt opt(t.nlopt.algorithm.c_str(), static_cast<unsigned>(n));
    opt.set_lower_bounds(space.lower());
    opt.set_upper_bounds(space.upper());
    opt.set_min_objective(Objective, &ctx);
    // Calls, cached ones included; the share of new evaluations is enforced in At().
    opt.set_maxeval(static_cast<int>(std::min<long>(2 * share + 2 * n + 2, 1L << 30)));
    if (t.nlopt.maxtime > 0) opt.set_maxtime(t.nlopt.maxtime);
    if (t.nlopt.ftol_rel > 0) opt.set_ftol_rel(t.nlopt.ftol_rel);
    if (t.nlopt.xtol_rel > 0) opt.set_xtol_rel(t.nlopt.xtol_rel);
    if (t.nlopt.population > 0) opt.set_population(static_cast<unsigned>(t.nlopt.population));
    if (NeedsLocalOptimizer(t.nlopt.algorithm)) {
      nlopt::opt local(t.nlopt.local_algorithm.c_str(), static_cast<unsigned>(n));
      local.set_lower_bounds(space.lower());
      local.set_upper_bounds(space.upper());
      local.set_ftol_rel(t.nlopt.ftol_rel > 0 ? t.nlopt.ftol_rel : 1e-4);
      local.set_xtol_rel(t.nlopt.xtol_rel > 0 ? t.nlopt.xtol_rel : 1e-4);
      local.set_maxeval(static_cast<int>(std::max(10L, share / 5)));
      opt.set_local_optimizer(local);
    }
    std::vector<ConstraintData> cdata;
    cdata.reserve(t.constraints.size());
    if (native) {
      for (size_t j = 0; j < t.constraints.size(); ++j) cdata.push_back({&ctx, j});
      for (ConstraintData& cd : cdata) opt.add_inequality_constraint(Constraint, &cd, 0.0);
    }
    double f = 0.0;
    const nlopt::result r = opt.optimize(y, f);
    summary.termination = ResultName(r);
  } catch (const nlopt::forced_stop&) {
    summary.termination = ctx.stop == StopReason::kNone
                              ? (ctx.share_spent ? "maxeval_reached" : "forced_stop")
                              : StopReasonName(ctx.stop);
  } catch (const nlopt::roundoff_limited&) {
    summary.termination = "roundoff_limited";
  } catch (const std::invalid_argument& e) {
    summary.termination = std::string("invalid_argument: ") + e.what();
  } catch (const std::runtime_error& e) {
    summary.termination = ctx.stop == StopReason::kNone ? std::string("failure: ") + e.what()
                                                        : StopReasonName(ctx.stop);
  }
  if (ctx.error) break;
  const bool converged = summary.termination == "success" ||
                         summary.termination == "ftol_reached" ||
                         summary.termination == "xtol_reached";
  if (!converged || ctx.stop != StopReason::kNone || summary.evaluations >= share ||
      attempt >= options.nlopt_max_restarts || summary.evaluations == evaluations_before ||
      (attempt > 0 && !(summary.best_value < best_before)) || summary.best_id < 0) {
    break;
  }
  y = space.Encode(summary.best_gains);
  ctx.have_last = false;
  }
  if (ctx.error) std::rethrow_exception(ctx.error);
  summary.stop = ctx.stop;
  out.stop = ctx.stop;
  return out;
}

DriverResult RunNlopt(TuningProblem* problem, long budget, const SearchOptions& options) {
  const TunerSpec& t = problem->config().tuner;
  const std::vector<std::vector<double>> lattice = SearchWeights(t);
  const long runs = static_cast<long>(lattice.size()) * t.nlopt.starts;
  long spent = 0;  // new evaluations of this call so far
  DriverResult out;
  long run_index = 0;
  for (const std::vector<double>& w : lattice) {
    for (long s = 0; s < t.nlopt.starts; ++s, ++run_index) {
      // The budget left is shared by the runs left, so that what a run does not spend (its
      // optimiser converged, or asked for cached points) goes to the next ones.
      const long share = std::max(1L, (budget - spent) / (runs - run_index));
      const NloptRun r = RunNloptOnce(problem, w, s, run_index, share, options);
      spent += r.summary.evaluations;
      out.runs.push_back(r.summary);
      if (r.stop != StopReason::kNone) {
        out.stop = r.stop;
        return out;
      }
    }
  }
  return out;
}

}  // namespace ringtune

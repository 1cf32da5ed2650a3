// Tuning as nonlinear least squares: Ceres' Levenberg-Marquardt trust region over the search
// coordinates y, with numeric central differences and the search bounds as parameter bounds.
// The residuals are objectives/residuals.h's, for every scenario of the batch, stacked in
// scenario order. Every residual evaluation (incl. the difference quotients) is one problem
// evaluation and enters the archive.
#include <ceres/ceres.h>
#include <glog/logging.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <exception>
#include <mutex>

#include "ringtune/tune/drivers.h"

namespace ringtune {

namespace {

struct CeresContext {
  TuningProblem* problem;
  RunSummary* summary;
  StopReason stop;
  int dim;
  long budget;               // this run's share of the problem's evaluations
  std::exception_ptr error;  // an exception out of Evaluate, rethrown after the solve

  /// Evaluations this run may still spend.
  long Remaining() const { return std::min(problem->remaining(), budget - summary->evaluations); }
};

/// The residual functor: y -> stacked residuals of the batch.
class BatchResiduals {
 public:
  explicit BatchResiduals(CeresContext* ctx) : ctx_(ctx) {}

  bool operator()(double const* const* parameters, double* residuals) const {
    if (ctx_->stop != StopReason::kNone) return false;
    if (ctx_->summary->evaluations >= ctx_->budget) {
      ctx_->stop = StopReason::kBudget;
      return false;
    }
    ScoredEvaluation r;
    const long before = ctx_->problem->evaluations();
    try {
      r = ctx_->problem->Evaluate(ctx_->problem->Decode(parameters[0]), true);
    } catch (const StopRequest& s) {
      ctx_->stop = s.reason;
      return false;
    } catch (...) {
      // Ceres must not see exceptions: stop the solve, rethrow afterwards.
      ctx_->error = std::current_exception();
      ctx_->stop = StopReason::kError;
      return false;
    }
    ctx_->summary->evaluations += ctx_->problem->evaluations() - before;  // 0 when cached
    double cost = 0.0;
    for (size_t i = 0; i < r.residuals.size(); ++i) {
      residuals[i] = r.residuals[i];
      cost += r.residuals[i] * r.residuals[i];
    }
    cost *= 0.5;
    if (ctx_->summary->best_id < 0 || cost < ctx_->summary->best_value) {
      ctx_->summary->best_value = cost;
      ctx_->summary->best_id = r.id;
      ctx_->summary->best_gains = r.gains;
    }
    return true;
  }

 private:
  CeresContext* ctx_;
};

/// Stops the solve once the budget cannot pay for another Jacobian, or on a stop request.
class BudgetCallback : public ceres::IterationCallback {
 public:
  explicit BudgetCallback(CeresContext* ctx) : ctx_(ctx) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    if (ctx_->stop != StopReason::kNone) return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    if (ctx_->Remaining() < 2 * ctx_->dim + 1) {
      ctx_->stop = StopReason::kBudget;
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    }
    return ceres::SOLVER_CONTINUE;
  }

 private:
  CeresContext* ctx_;
};

}  // namespace

void QuietCeresLogging() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (google::IsGoogleLoggingInitialized()) return;
    FLAGS_minloglevel = google::GLOG_FATAL;
    FLAGS_logtostderr = false;
    FLAGS_alsologtostderr = false;
    FLAGS_stderrthreshold = google::GLOG_FATAL;
    google::InitGoogleLogging("ringtune");
  });
}

DriverResult RunCeres(TuningProblem* problem, const Gains& start, long budget) {
  const TunerSpec& t = problem->config().tuner;
  const SearchSpace& space = problem->space();
  const int n = space.dim();
  RunSummary summary;
  summary.driver = DriverKind::kCeres;
  summary.algorithm = "LEVENBERG_MARQUARDT";

  // This run may spend at most `budget` of the problem's remaining evaluations.
  CeresContext ctx{problem, &summary, StopReason::kNone, n, budget, nullptr};
  std::vector<double> y = space.Encode(start);

  ceres::NumericDiffOptions diff;
  diff.relative_step_size = t.ceres.relative_step;
  auto* cost = new ceres::DynamicNumericDiffCostFunction<BatchResiduals, ceres::CENTRAL>(
      new BatchResiduals(&ctx), ceres::TAKE_OWNERSHIP, diff);
  cost->AddParameterBlock(n);
  cost->SetNumResiduals(static_cast<int>(problem->residual_count()));

  ceres::Problem lsq;
  lsq.AddResidualBlock(cost, nullptr, y.data());
  for (int j = 0; j < n; ++j) {
    lsq.SetParameterLowerBound(y.data(), j, space.lower()[j]);
    lsq.SetParameterUpperBound(y.data(), j, space.upper()[j]);
  }

  BudgetCallback callback(&ctx);
  ceres::Solver::Options options;
  options.minimizer_type = ceres::TRUST_REGION;
  options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = static_cast<int>(t.ceres.max_iterations);
  options.num_threads = 1;  // parallelism is in the batch
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  options.callbacks.push_back(&callback);
  options.max_num_consecutive_invalid_steps = 2;

  ceres::Solver::Summary result;
  ceres::Solve(options, &lsq, &result);
  if (ctx.error) std::rethrow_exception(ctx.error);
  summary.termination = ctx.stop == StopReason::kNone
                            ? ceres::TerminationTypeToString(result.termination_type)
                            : StopReasonName(ctx.stop);
  if (summary.termination == std::string("CONVERGENCE") ||
      summary.termination == std::string("NO_CONVERGENCE") ||
      summary.termination == std::string("USER_SUCCESS") ||
      summary.termination == std::string("FAILURE")) {
    std::string lower = summary.termination;
    for (char& c : lower) c = static_cast<char>(std::tolower(c));
    summary.termination = lower + ": " + result.message;
  }
  summary.stop = ctx.stop;
  DriverResult out;
  out.runs.push_back(summary);
  // A spent share ends this run, not the search: only the problem's own budget does.
  out.stop = ctx.stop == StopReason::kBudget && problem->remaining() > 0 ? StopReason::kNone
                                                                        : ctx.stop;
  return out;
}

}  // namespace ringtune

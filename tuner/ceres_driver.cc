// Tuning as nonlinear least squares: Ceres' Levenberg-Marquardt trust region over the search
// coordinates y, with numeric central differences and the search bounds as parameter bounds.
// The residuals are objectives/residuals.h's, for every scenario of the batch, stacked in
// scenario order. Every residual evaluation (incl. the difference quotients) is one problem
// evaluation and enters the archive.
#include <ceres/ceres.h>

#include <cmath>
#include <exception>

#include "tuner/drivers.h"

namespace ringtune {

namespace {

struct CeresContext {
  TuningProblem* problem;
  RunSummary* summary;
  std::string stop;
  int dim;
  std::exception_ptr error;  // an exception out of Evaluate, rethrown after the solve
};

/// The residual functor: y -> stacked residuals of the batch.
class BatchResiduals {
 public:
  explicit BatchResiduals(CeresContext* ctx) : ctx_(ctx) {}

  bool operator()(double const* const* parameters, double* residuals) const {
    if (!ctx_->stop.empty()) return false;
    EvalRecord r;
    try {
      r = ctx_->problem->Evaluate(ctx_->problem->space().Decode(parameters[0]), true);
    } catch (const StopRequest& s) {
      ctx_->stop = s.kind == StopRequest::kBudget ? "budget" : "interrupted";
      return false;
    } catch (...) {
      // Ceres must not see exceptions: stop the solve, rethrow afterwards.
      ctx_->error = std::current_exception();
      ctx_->stop = "error";
      return false;
    }
    ++ctx_->summary->evaluations;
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
    if (!ctx_->stop.empty()) return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    if (ctx_->problem->remaining() < 2 * ctx_->dim + 1) {
      ctx_->stop = "budget";
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    }
    return ceres::SOLVER_CONTINUE;
  }

 private:
  CeresContext* ctx_;
};

}  // namespace

RunSummary RunCeres(TuningProblem* problem, const Gains& start, long budget,
                    std::string* stopped) {
  const TunerSpec& t = problem->config().tuner;
  const SearchSpace& space = problem->space();
  const int n = space.dim();
  RunSummary summary;
  summary.driver = "ceres";
  summary.algorithm = "LEVENBERG_MARQUARDT";
  stopped->clear();

  // This run may spend at most `budget` of the problem's remaining evaluations.
  CeresContext ctx{problem, &summary, "", n, nullptr};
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

  problem->LimitRemaining(budget);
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
  problem->RestoreBudget();
  if (ctx.error) std::rethrow_exception(ctx.error);
  summary.termination = ctx.stop.empty() ? ceres::TerminationTypeToString(result.termination_type)
                                         : ctx.stop;
  if (summary.termination == std::string("CONVERGENCE") ||
      summary.termination == std::string("NO_CONVERGENCE") ||
      summary.termination == std::string("USER_SUCCESS") ||
      summary.termination == std::string("FAILURE")) {
    std::string lower = summary.termination;
    for (char& c : lower) c = static_cast<char>(std::tolower(c));
    summary.termination = lower + ": " + result.message;
  }
  *stopped = ctx.stop;
  return summary;
}

}  // namespace ringtune

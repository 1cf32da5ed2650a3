#include "ringtune/tune/problem.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <iterator>
#include <limits>
#include <set>
#include <utility>

#include "ringtune/config/errors.h"

namespace ringtune {

// ---------------------------------------------------------------------------------------------
// Scoring

bool IsMaximized(const std::string& objective) { return objective == kSettledFractionName; }

double ReportedObjective(const std::string& name, double f) {
  return IsMaximized(name) ? 1.0 - f : f;
}

double ReportedObjectiveOf(const Evaluation& e, const std::string& name) {
  const int m = TunerMetricIndex(name);
  const double v = TunerMetricValue(e, m);
  return ReportedObjective(name, m == kSettledFraction ? 1.0 - v : v);
}

Scoring::Scoring(const TunerSpec& tuner) : constraints_(tuner.constraints) {
  for (const std::string& name : tuner.objectives) {
    objective_index_.push_back(TunerMetricIndex(name));
  }
  for (const ConstraintSpec& c : tuner.constraints) {
    constraint_index_.push_back(TunerMetricIndex(c.metric));
  }
  scales_.assign(objective_index_.size(), 1.0);
}

double Scoring::Excess(size_t j, double v) const {
  const ConstraintSpec& c = constraints_[j];
  double excess = -std::numeric_limits<double>::infinity();
  if (c.has_max) excess = std::max(excess, (v - c.max) / std::max(c.max, 1e-9));
  if (c.has_min) excess = std::max(excess, (c.min - v) / std::max(c.min, 1e-9));
  return excess;
}

void Scoring::Score(ScoredEvaluation* e) const {
  e->objectives.clear();
  e->constraints.clear();
  e->violation = 0.0;
  for (int m : objective_index_) {
    const double v = TunerMetricValue(*e, m);
    e->objectives.push_back(m == kSettledFraction ? 1.0 - v : v);
  }
  for (size_t j = 0; j < constraint_index_.size(); ++j) {
    const double v = TunerMetricValue(*e, constraint_index_[j]);
    e->constraints.push_back(v);
    const double excess = Excess(j, v);
    if (excess > 0.0) e->violation += excess;
  }
  e->feasible = e->violation == 0.0;
}

void Scoring::SetScales(const ScoredEvaluation& baseline) {
  for (size_t i = 0; i < scales_.size(); ++i) {
    scales_[i] = baseline.objectives[i] > 0.0 ? baseline.objectives[i] : 1.0;
  }
}

std::vector<double> Scoring::Normalized(const std::vector<double>& objectives) const {
  std::vector<double> n(objectives.size());
  for (size_t i = 0; i < n.size(); ++i) n[i] = objectives[i] / scales_[i];
  return n;
}

// ---------------------------------------------------------------------------------------------
// TuningProblem

namespace {

bool SameBits(const Gains& a, const Gains& b) {
  for (int i = 0; i < kNumGains; ++i) {
    const double x = GainAt(a, i), y = GainAt(b, i);
    if (std::memcmp(&x, &y, sizeof x) != 0) return false;
  }
  return true;
}

ResidualSettings ResidualSettingsOf(const CeresSpec& cs) {
  return ResidualSettings{cs.decay_time, cs.sample_every, cs.weight_tracking,
                          cs.weight_saturation, cs.weight_f2};
}

/// The archive's decision vector: the six gains in registry order ("no cap" is +inf).
std::vector<double> DecisionVector(const Gains& g) {
  std::vector<double> x(kNumGains);
  for (int i = 0; i < kNumGains; ++i) x[i] = GainAt(g, i);
  return x;
}

}  // namespace

TuningProblem::TuningProblem(const Config& config, const Batch& batch, int threads,
                             Journal* journal, Distributor* distributor)
    : TuningProblem(
          config,
          [&batch, aggregation = config.aggregation,
           rs = ResidualSettingsOf(config.tuner.ceres), threads,
           distributor](const Gains& g, bool want_residuals) {
            return EvaluateOn(distributor, batch, aggregation, g, threads,
                              want_residuals ? &rs : nullptr);
          },
          static_cast<long>(batch.size()) *
              batch.ResidualsPerScenario(ResidualSettingsOf(config.tuner.ceres)),
          threads, journal) {
  batch_ = &batch;
  distributor_ = distributor;
}

TuningProblem::TuningProblem(const Config& config, Evaluator evaluator, long residual_count,
                             int threads, Journal* journal)
    : config_(config),
      evaluator_(std::move(evaluator)),
      residual_count_(residual_count),
      threads_(threads),
      journal_(journal),
      space_(config.tuner, config.gains),
      scoring_(config.tuner),
      residual_settings_(ResidualSettingsOf(config.tuner.ceres)) {
  // The baseline: scored once, not counted, not archived; its objectives set the scales.
  baseline_ = ScoredEvaluation(evaluator_(config.tuner.baseline, false));
  baseline_.gains = config.tuner.baseline;
  scoring_.Score(&baseline_);
  scoring_.SetScales(baseline_);
  baseline_in_space_ = space_.Contains(baseline_.gains);
  if (baseline_in_space_) baseline_encoded_ = EncodedKey(space_.Encode(baseline_.gains).data());
}

std::vector<std::uint64_t> TuningProblem::EncodedKey(const double* y) const {
  std::vector<std::uint64_t> key(static_cast<size_t>(space_.dim()));
  for (int j = 0; j < space_.dim(); ++j) std::memcpy(&key[j], &y[j], sizeof(double));
  return key;
}

Gains TuningProblem::Decode(const double* y) const {
  const auto hit = encoded_.find(EncodedKey(y));
  if (hit != encoded_.end()) return history_[hit->second].gains;
  if (baseline_in_space_ && EncodedKey(y) == baseline_encoded_) return baseline_.gains;
  return space_.Decode(y);
}

TuningProblem::GainsKey TuningProblem::KeyOf(const Gains& gains) {
  GainsKey key;
  for (int i = 0; i < kNumGains; ++i) {
    const double x = GainAt(gains, i);
    std::memcpy(&key[i], &x, sizeof x);
  }
  return key;
}

ScoredEvaluation TuningProblem::Evaluate(const Gains& gains, bool want_residuals) {
  ScoredEvaluation r = EvaluateWith(gains, want_residuals, nullptr);
  SyncJournal();
  return r;
}

void TuningProblem::SyncJournal() {
  if (journal_ != nullptr) journal_->Sync();
}

std::vector<ScoredEvaluation> TuningProblem::EvaluateMany(const std::vector<Gains>& list) {
  // The candidates that need a simulation: new bits, within the budget, not in the journal.
  std::vector<size_t> todo;
  std::set<GainsKey> seen;
  long id = next_id_;
  const size_t journaled = journal_ != nullptr ? journal_->replay().size() : 0;
  for (size_t i = 0; i < list.size() && id < budget(); ++i) {
    const GainsKey key = KeyOf(list[i]);
    if (index_.count(key) != 0 || !seen.insert(key).second) continue;
    if (static_cast<size_t>(id) >= journaled) todo.push_back(i);
    ++id;
  }
  std::vector<Evaluation> computed;
  const long n = static_cast<long>(todo.size());
  const bool parallel = threads_ > 1 || (distributor_ != nullptr && distributor_->size() > 1);
  if (batch_ != nullptr && n > 1 && parallel && !StopRequested()) {
    std::vector<Gains> fresh;
    fresh.reserve(todo.size());
    for (size_t i : todo) fresh.push_back(list[i]);
    computed = distributor_ != nullptr
                   ? distributor_->EvaluateEach(*batch_, config_.aggregation, fresh, threads_)
                   : EvaluateEach(*batch_, config_.aggregation, fresh, threads_);
  } else {
    todo.clear();  // one at a time, through Evaluate()
  }
  std::vector<ScoredEvaluation> out;
  out.reserve(list.size());
  size_t next = 0;
  try {
    for (size_t i = 0; i < list.size(); ++i) {
      Evaluation* pre = next < todo.size() && todo[next] == i ? &computed[next++] : nullptr;
      out.push_back(EvaluateWith(list[i], false, pre));
    }
  } catch (const StopRequest&) {
    SyncJournal();  // the lines of the batch so far reach the disk before the run ends
    throw;
  }
  SyncJournal();  // one fsync for the batch's lines
  return out;
}

bool TuningProblem::StopRequested() {
  const bool local = stop_.requested();
  return distributor_ != nullptr ? distributor_->Any(local) : local;
}

ScoredEvaluation TuningProblem::EvaluateWith(const Gains& gains, bool want_residuals,
                                       Evaluation* computed) {
  if (StopRequested()) throw StopRequest{StopReason::kInterrupted};
  if (next_id_ >= budget()) throw StopRequest{StopReason::kBudget};

  // The exact cache: the same bits give the same evaluation.
  const GainsKey key = KeyOf(gains);
  const auto hit = index_.find(key);
  if (hit != index_.end()) {
    ++cache_hits_;
    ScoredEvaluation cached = history_[hit->second];
    if (want_residuals) {
      // Residuals of gains first evaluated without them: simulated again (the same bits, so
      // the evaluation is unchanged), but neither counted nor journaled: budget N stays N
      // distinct gain vectors. A resume simulates them again in the same way.
      auto res = residuals_.find(hit->second);
      if (res == residuals_.end()) {
        Evaluation again = evaluator_(gains, true);
        res = residuals_.emplace(hit->second, std::move(again.residuals)).first;
      }
      cached.residuals = res->second;
    }
    return cached;
  }
  const long id = next_id_;

  ScoredEvaluation r;
  bool replayed = false;
  if (journal_ != nullptr && static_cast<size_t>(id) < journal_->replay().size()) {
    const Evaluation& rec = journal_->replay()[id];
    const bool residuals_ok = !want_residuals || static_cast<long>(rec.residuals.size()) ==
                                                     residual_count_;
    if (!SameBits(rec.gains, gains) || !residuals_ok) {
      throw ResumeError("cannot resume: journal '" + journal_->path() +
                        "' does not match this run at evaluation " + std::to_string(id) +
                        "; rerun without --resume");
    }
    const std::string where = "journal '" + journal_->path() + "' line " + std::to_string(id + 2);
    if (rec.settled > baseline_.scenarios || rec.diverged > baseline_.scenarios ||
        rec.settled + rec.diverged > baseline_.scenarios) {
      throw DamagedJournalError(
          "cannot resume: " + where + ": settled " + std::to_string(rec.settled) +
          " and diverged " + std::to_string(rec.diverged) + " must be counts of the batch's " +
          std::to_string(baseline_.scenarios) + " scenarios (not a record ringtune writes); " +
          "the journal is left as it is: repair it, or rerun without --resume");
    }
    // The bounds an evaluation obeys whatever the gains: no run saturates longer than the
    // horizon, and |xi| beyond sim.max_internal is a divergence, penalised with that value.
    const struct {
      const char* metric;
      double bound;
      const char* rule;
    } bounds[] = {{"saturation_duration", config_.sim.T, "sim.T, the horizon"},
                  {"peak_xi", config_.sim.max_internal, "sim.max_internal, the divergence bound"}};
    for (const auto& b : bounds) {
      const double x = rec.aggregate[static_cast<size_t>(MetricIndex(b.metric))];
      if (x > b.bound * (1.0 + 1e-9)) {
        throw DamagedJournalError(
            "cannot resume: " + where + ": aggregate." + b.metric + ": " +
            nlohmann::json(x).dump() + " must be <= " + nlohmann::json(b.bound).dump() + " (" +
            b.rule + "; not a record ringtune writes); the journal is left as it is: repair "
            "it, or rerun without --resume");
      }
    }
    r.aggregate = rec.aggregate;
    r.scenarios = baseline_.scenarios;
    r.settled = rec.settled;
    r.diverged = rec.diverged;
    r.residuals = rec.residuals;
    replayed = true;
    ++replayed_;
  } else if (computed != nullptr) {
    r = ScoredEvaluation(std::move(*computed));
  } else if (!want_residuals && SameBits(gains, baseline_.gains)) {
    r = baseline_;  // simulated once, when the problem was built
  } else {
    r = ScoredEvaluation(evaluator_(gains, want_residuals));
  }
  r.id = id;
  r.gains = gains;
  scoring_.Score(&r);
  if (replayed) {
    // The objectives of a record must be usable as the run's own: finite once normalised by
    // the baseline's (an absurd journaled value would overflow the hypervolume).
    const std::vector<double> n = scoring_.Normalized(r.objectives);
    for (size_t i = 0; i < n.size(); ++i) {
      if (!std::isfinite(r.objectives[i]) || !std::isfinite(n[i])) {
        throw DamagedJournalError(
            "cannot resume: journal '" + journal_->path() + "' line " + std::to_string(id + 2) +
            ": aggregate." + config_.tuner.objectives[i] + ": " +
            nlohmann::json(r.objectives[i]).dump() + " must be finite once divided by the "
            "baseline's (it overflows: not a record ringtune writes); the journal is left as it "
            "is: repair it, or rerun without --resume");
      }
    }
  }
  if (!want_residuals) r.residuals.clear();
  if (journal_ != nullptr && !replayed) journal_->Append(JournalRecordJson(r));
  ++next_id_;
  {
    ScoredEvaluation compact = r;
    compact.per_scenario.clear();
    compact.residuals.clear();
    history_.push_back(std::move(compact));
    index_[key] = id;
    encoded_.emplace(EncodedKey(space_.Encode(gains).data()), id);
    if (want_residuals) residuals_[id] = r.residuals;
  }

  ArchiveEntry entry;
  entry.x = DecisionVector(gains);
  entry.f = r.objectives;
  entry.id = id;
  entry.feasible = r.feasible;
  entry.violation = r.violation;
  if (r.diverged > 0) entry.flags.push_back("diverged:" + std::to_string(r.diverged));
  if (!r.feasible) entry.flags.push_back("infeasible");
  if (archive_.Insert(entry)) {
    // Keep the full evaluation of every archived entry (without its residuals), and only
    // those: the entries the insertion displaced leave, the new one joins.
    std::vector<long> ids;
    ids.reserve(archive_.entries().size());
    for (const ArchiveEntry& e : archive_.entries()) ids.push_back(e.id);
    std::sort(ids.begin(), ids.end());
    for (auto it = front_.begin(); it != front_.end();) {
      it = std::binary_search(ids.begin(), ids.end(), it->first) ? std::next(it) : front_.erase(it);
    }
    if (std::binary_search(ids.begin(), ids.end(), id)) {
      ScoredEvaluation stored = r;
      stored.residuals.clear();
      front_.emplace(id, std::move(stored));
    }
  }
  if (on_evaluation) on_evaluation(*this, r);
  return r;
}

double TuningProblem::Scalarize(const ScoredEvaluation& r, const std::vector<double>& w, double rho,
                                bool penalize) const {
  double g = AugmentedChebyshev(Normalized(r.objectives), w, rho);
  if (penalize) g += 100.0 * r.violation;
  // Objectives are finite by construction (penalties); keep the optimiser's input finite.
  return std::isfinite(g) ? g : std::numeric_limits<double>::max();
}

double TuningProblem::Hypervolume() const {
  std::vector<std::vector<double>> pts;
  for (const ArchiveEntry& e : archive_.entries()) {
    if (e.feasible) pts.push_back(Normalized(e.f));
  }
  if (pts.empty()) return 0.0;
  return ringtune::Hypervolume(
      pts, std::vector<double>(config_.tuner.objectives.size(), kHypervolumeReference));
}

}  // namespace ringtune

#include "tuner/problem.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "tuner/commands.h"
#include "tuner/io.h"

namespace ringtune {

std::atomic<bool> g_interrupted{false};

// ---------------------------------------------------------------------------------------------
// SearchSpace

SearchSpace::SearchSpace(const TunerSpec& t, const Gains& config_gains) : base_(config_gains) {
  for (int i = 0; i < kNumGains; ++i) {
    if (t.is_fixed[i]) {
      SetGain(&base_, i, t.fixed[i]);
      continue;
    }
    if (!t.has_bounds[i]) continue;
    const GainBounds& b = t.bounds[i];
    if (b.min == b.max) {
      SetGain(&base_, i, b.min);
      continue;
    }
    free_.push_back(i);
    log_.push_back(b.log);
    lower_.push_back(b.log ? std::log(b.min) : b.min);
    upper_.push_back(b.log ? std::log(b.max) : b.max);
  }
}

Gains SearchSpace::Decode(const double* y) const {
  Gains g = base_;
  for (int j = 0; j < dim(); ++j) {
    const double v = std::min(std::max(y[j], lower_[j]), upper_[j]);
    SetGain(&g, free_[j], log_[j] ? std::exp(v) : v);
  }
  return g;
}

std::vector<double> SearchSpace::Encode(const Gains& g) const {
  std::vector<double> y(dim());
  for (int j = 0; j < dim(); ++j) {
    const double x = GainAt(g, free_[j]);
    double v = log_[j] ? std::log(std::max(x, 1e-300)) : x;
    if (!std::isfinite(v)) v = upper_[j];
    y[j] = std::min(std::max(v, lower_[j]), upper_[j]);
  }
  return y;
}

// ---------------------------------------------------------------------------------------------
// Journal

Journal::Journal(const std::string& path, const nlohmann::json& header, bool resume)
    : path_(path) {
  if (resume) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      throw IoError("cannot resume: cannot read journal '" + path + "': " + std::strerror(errno));
    }
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    size_t good = 0;  // bytes of complete, valid lines
    size_t start = 0;
    bool first = true;
    while (start < text.size()) {
      const size_t nl = text.find('\n', start);
      if (nl == std::string::npos) break;  // a torn last line: dropped
      nlohmann::json rec;
      try {
        rec = nlohmann::json::parse(text.substr(start, nl - start));
      } catch (const nlohmann::json::exception&) {
        break;  // a torn line: drop it and everything after
      }
      if (first) {
        if (rec != header) {
          throw UsageError("cannot resume: journal '" + path +
                           "' was written by a different config, seed, budget or ringtune build; rerun "
                           "without --resume");
        }
        first = false;
      } else {
        replay_.push_back(rec);
      }
      start = nl + 1;
      good = start;
    }
    if (first) {
      throw UsageError("cannot resume: journal '" + path + "' has no header line");
    }
    if (::truncate(path.c_str(), static_cast<off_t>(good)) != 0) {
      throw IoError("cannot resume: cannot truncate journal '" + path + "': " +
                    std::strerror(errno));
    }
    file_ = std::fopen(path.c_str(), "ab");
  } else {
    file_ = std::fopen(path.c_str(), "wb");
  }
  if (file_ == nullptr) {
    throw IoError("cannot write journal '" + path + "': " + std::strerror(errno));
  }
  if (!resume) Append(header);
}

Journal::~Journal() {
  if (file_ != nullptr) std::fclose(file_);
}

void Journal::Append(const nlohmann::json& record) {
  const std::string line = record.dump() + "\n";
  if (std::fwrite(line.data(), 1, line.size(), file_) != line.size() || std::fflush(file_) != 0 ||
      ::fsync(fileno(file_)) != 0) {
    throw IoError("cannot append to journal '" + path_ + "': " + std::strerror(errno));
  }
}

// ---------------------------------------------------------------------------------------------
// TuningProblem

namespace {

nlohmann::json RecordJson(const EvalRecord& r) {
  nlohmann::json j = {{"id", r.id},
                      {"gains", GainsJson(r.gains)},
                      {"aggregate", r.aggregate},
                      {"settled", r.settled},
                      {"diverged", r.diverged}};
  if (!r.residuals.empty()) j["residuals"] = r.residuals;
  return j;
}

bool SameBits(const Gains& a, const Gains& b) {
  for (int i = 0; i < kNumGains; ++i) {
    const double x = GainAt(a, i), y = GainAt(b, i);
    if (std::memcmp(&x, &y, sizeof x) != 0) return false;
  }
  return true;
}

}  // namespace

namespace {
ResidualSettings ResidualSettingsOf(const CeresSpec& cs) {
  return ResidualSettings{cs.decay_time, cs.sample_every, cs.weight_tracking,
                          cs.weight_saturation, cs.weight_f2};
}
}  // namespace

TuningProblem::TuningProblem(const Config& config, const Batch& batch, int threads,
                             Journal* journal)
    : TuningProblem(
          config,
          [&batch, &config, threads](const Gains& g, bool want_residuals) {
            const ResidualSettings rs = ResidualSettingsOf(config.tuner.ceres);
            return ringtune::Evaluate(batch, config.aggregation, g, threads,
                                      want_residuals ? &rs : nullptr);
          },
          static_cast<long>(batch.size()) *
              batch.ResidualsPerScenario(ResidualSettingsOf(config.tuner.ceres)),
          threads, journal) {}

TuningProblem::TuningProblem(const Config& config, Evaluator evaluator, long residual_count,
                             int threads, Journal* journal)
    : config_(config),
      evaluator_(std::move(evaluator)),
      residual_count_(residual_count),
      threads_(threads),
      journal_(journal),
      space_(config.tuner, config.gains),
      budget_(config.tuner.budget) {
  for (const std::string& name : config.tuner.objectives) {
    objective_index_.push_back(MetricIndex(name));
  }
  for (const ConstraintSpec& c : config.tuner.constraints) {
    constraint_index_.push_back(MetricIndex(c.metric));
  }
  residual_settings_ = ResidualSettingsOf(config.tuner.ceres);
  // The baseline: scored once, not counted, not archived; its objectives set the scales.
  scales_.assign(objective_index_.size(), 1.0);
  baseline_ = Score(config.tuner.baseline, -1, evaluator_(config.tuner.baseline, false));
  for (size_t i = 0; i < scales_.size(); ++i) {
    scales_[i] = baseline_.objectives[i] > 0.0 ? baseline_.objectives[i] : 1.0;
  }
}

EvalRecord TuningProblem::Score(const Gains& gains, long id, const Evaluation& e) const {
  EvalRecord r;
  r.id = id;
  r.gains = gains;
  r.aggregate = e.aggregate;
  r.settled = e.settled;
  r.diverged = e.diverged;
  r.residuals = e.residuals;
  for (int m : objective_index_) r.objectives.push_back(e.aggregate[m]);
  const auto& cons = config_.tuner.constraints;
  for (size_t j = 0; j < cons.size(); ++j) {
    const double v = e.aggregate[constraint_index_[j]];
    r.constraints.push_back(v);
    if (v > cons[j].max) r.violation += (v - cons[j].max) / std::max(cons[j].max, 1e-9);
  }
  r.feasible = r.violation == 0.0;
  return r;
}

EvalRecord TuningProblem::Evaluate(const Gains& gains, bool want_residuals) {
  if (g_interrupted.load()) throw StopRequest{StopRequest::kInterrupted};
  if (next_id_ >= budget_) throw StopRequest{StopRequest::kBudget};
  const long id = next_id_;

  Evaluation e;
  bool replayed = false;
  if (journal_ != nullptr && static_cast<size_t>(id) < journal_->replay().size()) {
    const nlohmann::json& rec = journal_->replay()[id];
    const Gains jg = GainsFromJson(rec.at("gains"), Gains{}, "journal");
    if (!SameBits(jg, gains) || (want_residuals && !rec.contains("residuals"))) {
      throw UsageError("cannot resume: journal '" + journal_->path() +
                       "' does not match this run at evaluation " + std::to_string(id) +
                       "; rerun without --resume");
    }
    e.aggregate = rec.at("aggregate").get<std::vector<double>>();
    e.settled = rec.at("settled").get<long>();
    e.diverged = rec.at("diverged").get<long>();
    if (rec.contains("residuals")) e.residuals = rec.at("residuals").get<std::vector<double>>();
    replayed = true;
    ++replayed_;
  } else {
    e = evaluator_(gains, want_residuals);
  }
  EvalRecord r = Score(gains, id, e);
  if (!want_residuals) r.residuals.clear();
  if (journal_ != nullptr && !replayed) journal_->Append(RecordJson(r));
  ++next_id_;

  ArchiveEntry entry;
  entry.x = ArchiveVector(gains);
  entry.f = r.objectives;
  entry.id = id;
  entry.feasible = r.feasible;
  entry.violation = r.violation;
  if (r.diverged > 0) entry.flags.push_back("diverged:" + std::to_string(r.diverged));
  if (!r.feasible) entry.flags.push_back("infeasible");
  archive_.Insert(entry);
  if (on_evaluation) on_evaluation(*this, r);
  return r;
}

std::vector<double> ArchiveVector(const Gains& g) {
  std::vector<double> x(kNumGains);
  for (int i = 0; i < kNumGains; ++i) {
    const double v = GainAt(g, i);
    x[i] = std::isfinite(v) ? v : -1.0;  // no cap: a distinct finite marker
  }
  return x;
}

Gains GainsOfEntry(const ArchiveEntry& e) {
  Gains g;
  for (int i = 0; i < kNumGains; ++i) SetGain(&g, i, e.x[i] < 0 ? kInf : e.x[i]);
  return g;
}

std::vector<double> TuningProblem::Normalized(const std::vector<double>& objectives) const {
  std::vector<double> n(objectives.size());
  for (size_t i = 0; i < n.size(); ++i) n[i] = objectives[i] / scales_[i];
  return n;
}

double TuningProblem::Scalarize(const EvalRecord& r, const std::vector<double>& w, double rho,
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
      pts, std::vector<double>(objective_index_.size(), kHypervolumeReference));
}

}  // namespace ringtune

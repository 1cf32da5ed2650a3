#include "ringtune/tune/compare.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "ringtune/config/errors.h"

namespace ringtune {

const char* VerdictName(Verdict v) {
  switch (v) {
    case Verdict::kGradient: return "gradient";
    case Verdict::kDamped: return "damped";
    case Verdict::kNoneFeasible: return "none feasible";
    case Verdict::kTie: break;
  }
  return "tie";
}

Verdict Winner(double gradient, double damped) {
  const double scale = std::max({std::fabs(gradient), std::fabs(damped), 1e-300});
  if (std::fabs(gradient - damped) <= 1e-9 * scale) return Verdict::kTie;
  return damped < gradient ? Verdict::kDamped : Verdict::kGradient;
}

int WinnerOf(const std::vector<double>& values) {
  int best = kVerdictNoneFeasible;
  for (size_t i = 0; i < values.size(); ++i) {
    if (std::isnan(values[i])) continue;
    if (best < 0 || values[i] < values[best]) best = static_cast<int>(i);
  }
  if (best < 0) return kVerdictNoneFeasible;
  for (size_t i = 0; i < values.size(); ++i) {
    if (static_cast<int>(i) == best || std::isnan(values[i])) continue;
    const double a = values[best], b = values[i];
    const double scale = std::max({std::fabs(a), std::fabs(b), 1e-300});
    if (std::fabs(a - b) <= 1e-9 * scale) return kVerdictTie;
  }
  return best;
}

std::string CompareSummary::VerdictText(int verdict) const {
  if (verdict == kVerdictNoneFeasible) return VerdictName(Verdict::kNoneFeasible);
  if (verdict < 0 || verdict >= static_cast<int>(families.size()))
    return VerdictName(Verdict::kTie);
  return families[verdict].name;
}

Config FamilyConfig(const Config& base, CompareFamily family) {
  Config c = base;
  TunerSpec& t = c.tuner;
  const TunerSpec defaults;
  constexpr int kMu2 = 1, kVrefMax = 5;
  if (IsGradientFamily(family)) {
    // mu2 fixed at 0 (its bounds back to the default), the cap searched.
    t.has_bounds[kMu2] = defaults.has_bounds[kMu2];
    t.bounds[kMu2] = defaults.bounds[kMu2];
    t.is_fixed[kMu2] = true;
    t.fixed[kMu2] = 0.0;
    t.is_fixed[kVrefMax] = false;
    t.fixed[kVrefMax] = defaults.fixed[kVrefMax];
    t.has_bounds[kVrefMax] = true;
    t.bounds[kVrefMax] = base.compare.gradient_vref_max;
  } else {
    // No cap: vref_max fixed at +inf.
    t.has_bounds[kVrefMax] = defaults.has_bounds[kVrefMax];
    t.bounds[kVrefMax] = defaults.bounds[kVrefMax];
    t.is_fixed[kVrefMax] = true;
    t.fixed[kVrefMax] = kInf;
  }
  c.reference.feedforward = IsFeedForwardFamily(family);
  Resolve(&c);
  return c;
}

Config FamilyConfig(const Config& base, bool gradient) {
  return FamilyConfig(base, gradient ? CompareFamily::kGradient : CompareFamily::kDamped);
}

namespace {

ConfiguredPoint Configured(const Config& config, const Batch& batch, const Gains& g, int threads,
                           Distributor* d) {
  ScoredEvaluation scored(EvaluateOn(d, batch, config.aggregation, g, threads));
  ConfiguredPoint p;
  p.gains = g;
  Scoring(config.tuner).Score(&scored);
  p.objectives = scored.objectives;
  p.settled = scored.settled;
  p.diverged = scored.diverged;
  return p;
}

void BestOfFront(FamilySummary* f, size_t objectives) {
  f->best.assign(objectives, std::numeric_limits<double>::quiet_NaN());
  f->best_index.assign(objectives, -1);
  for (size_t i = 0; i < objectives; ++i) {
    double b = kInf;
    for (size_t k = 0; k < f->tuned.front.size(); ++k) {
      const FrontPoint& p = f->tuned.front[k];
      if (p.record.feasible && p.record.objectives[i] < b) {
        b = p.record.objectives[i];
        f->best_index[i] = static_cast<int>(k);
      }
    }
    if (std::isfinite(b)) f->best[i] = b;
  }
}

/// The family's warnings: its tuned warnings, with the gradient families' vref_max bounds
/// named as compare.gradient_vref_max (FamilyConfig sets them from there).
void FamilyWarnings(FamilySummary* f) {
  f->warnings = f->tuned.warnings;
  if (!IsGradientFamily(f->family)) return;
  const std::string from = "tuner.bounds.vref_max.", to = "compare.gradient_vref_max.";
  for (std::string& w : f->warnings) {
    for (size_t at = w.find(from); at != std::string::npos; at = w.find(from, at + to.size())) {
      w.replace(at, from.size(), to);
    }
  }
}

/// What the family's tuned run ends with: its best values and its warnings.
void Finish(FamilySummary* f, size_t objectives) {
  BestOfFront(f, objectives);
  FamilyWarnings(f);
}

}  // namespace

nlohmann::json FamilyJournalHeader(const Config& config, CompareFamily family) {
  return JournalHeader(FamilyConfig(config, family));
}

CompareSummary Compare(
    const Config& config, const TuneOptions& options,
    const std::function<void(const Config& family_config, const char* name)>& on_family,
    const std::vector<Journal*>& journals) {
  CompareSummary s;
  s.config = config;
  s.threads = options.threads > 0 ? options.threads : DefaultThreads();
  const size_t m = config.tuner.objectives.size();
  const size_t n = config.compare.families.size();
  if (!journals.empty() && journals.size() != n) {
    throw InvalidArgument("compare: " + std::to_string(journals.size()) + " journals for " +
                          std::to_string(n) + " families (give none or one per family)");
  }
  if (options.journal != nullptr) {
    throw InvalidArgument("compare: options.journal must be null (give one journal per family)");
  }
  auto journal_of = [&](size_t k) { return journals.empty() ? nullptr : journals[k]; };

  // 1. At the configured gains, each family on its own batch (the same scenarios; the
  // feed-forward families' plants carry the feed-forward).
  std::vector<Config> family_configs;
  bool any_feedforward = false;
  for (CompareFamily f : config.compare.families) {
    FamilySummary fs;
    fs.family = f;
    fs.name = CompareFamilyName(f);
    s.families.push_back(fs);
    family_configs.push_back(FamilyConfig(config, f));
    any_feedforward = any_feedforward || IsFeedForwardFamily(f);
  }
  for (size_t k = 0; k < n; ++k) {
    const Batch batch(family_configs[k], options.simd);
    s.scenarios = static_cast<long>(batch.size());
    const Gains& g = IsGradientFamily(s.families[k].family) ? config.compare.gradient
                                                             : config.compare.damped;
    s.families[k].configured = Configured(config, batch, g, s.threads, options.distributor);
  }
  for (size_t i = 0; i < m; ++i) {
    std::vector<double> v;
    for (const FamilySummary& f : s.families) v.push_back(f.configured.objectives[i]);
    s.configured_verdict.push_back(WinnerOf(v));
  }

  // 2. Each family tuned with the same budget and seed. The feed-forward families are
  // normalised by the scales the others get (the baseline on the paper's reference), so that
  // every hypervolume is measured in the same units.
  TuneOptions family_options = options;
  family_options.threads = s.threads;
  family_options.journal = nullptr;
  std::vector<double> paper_scales;
  if (any_feedforward) {
    const Config paper = FamilyConfig(config, CompareFamily::kDamped);
    const Batch batch(paper, options.simd);
    ScoredEvaluation b(EvaluateOn(options.distributor, batch, paper.aggregation,
                                  paper.tuner.baseline, s.threads));
    Scoring scoring(paper.tuner);
    scoring.Score(&b);
    scoring.SetScales(b);
    paper_scales = scoring.scales();
  }
  auto options_of = [&](size_t k) {
    TuneOptions o = family_options;
    if (IsFeedForwardFamily(s.families[k].family)) o.scales = paper_scales;
    return o;
  };
  if (options.distributor == nullptr) {
    for (size_t k = 0; k < n; ++k) {
      FamilySummary* f = &s.families[k];
      if (on_family) on_family(family_configs[k], f->name.c_str());
      TuneOptions o = options_of(k);
      o.journal = journal_of(k);
      f->tuned = Tune(family_configs[k], o);
      Finish(f, m);
      if (f->tuned.partial) {
        s.partial = true;
        break;
      }
    }
  } else {
    // Independent runs: family k on rank group k mod G, its evaluations journaled in memory.
    // A rank that did not run family k replays them: the same search with every evaluation
    // answered from the journal, so the same summary, at the cost of the search alone.
    s.ranks = options.distributor->size();
    // The writer's journals' records, on every rank: each family's run replays them.
    std::vector<std::vector<Evaluation>> replays(n);
    std::vector<std::string> replay_texts(n);
    for (size_t k = 0; k < n; ++k) {
      std::string records;
      if (journal_of(k) != nullptr) {
        for (const Evaluation& e : journal_of(k)->replay()) records += JournalRecordJson(e).dump() + "\n";
      }
      replay_texts[k] = options.distributor->Broadcast(records);
      replays[k] = ParseJournalRecords(replay_texts[k], JournalHeader(family_configs[k]),
                                       s.families[k].name);
    }
    // Family k's records: the replayed ones, then those its run added (texts[k] after its
    // first line).
    auto all_records = [&](size_t k, const std::string& text) {
      return ParseJournalRecords(replay_texts[k] + text.substr(text.find('\n') + 1),
                                 JournalHeader(family_configs[k]), s.families[k].name);
    };
    std::vector<char> ran;
    const std::vector<std::string> texts = options.distributor->RunIndependent(
        n,
        [&](size_t k, Distributor* group) {
          FamilySummary* f = &s.families[k];
          if (on_family) on_family(family_configs[k], f->name.c_str());
          Journal memory(f->name, replays[k]);
          TuneOptions o = options_of(k);
          o.distributor = group;
          o.journal = &memory;
          f->tuned = Tune(family_configs[k], o);
          const nlohmann::json meta = {{"wall_time_s", f->tuned.wall_time_s},
                                       {"partial", f->tuned.partial}};
          return meta.dump() + "\n" + memory.text();
        },
        &ran);
    for (size_t k = 0; k < n; ++k) {
      FamilySummary* f = &s.families[k];
      if (!ran[k]) {
        const Config& fc = family_configs[k];
        const size_t eol = texts[k].find('\n');
        const nlohmann::json meta = nlohmann::json::parse(texts[k].substr(0, eol));
        Journal replay(f->name, all_records(k, texts[k]));
        TuneOptions o = options_of(k);
        o.journal = &replay;
        o.distributor = nullptr;
        o.on_evaluation = nullptr;
        o.on_start = nullptr;
        f->tuned = Tune(fc, o);
        f->tuned.wall_time_s = meta.at("wall_time_s").get<double>();
        f->tuned.replayed = 0;
        if (meta.at("partial").get<bool>() != f->tuned.partial) {
          throw InternalError("compare: the replay of family " + f->name +
                                 " did not end as its run did");
        }
      }
      f->tuned.ranks = 0;
      Finish(f, m);
      s.partial = s.partial || f->tuned.partial;
      // The family's new records join the writer's journal.
      if (journal_of(k) != nullptr) {
        const std::vector<Evaluation> records = all_records(k, texts[k]);
        for (size_t i = replays[k].size(); i < records.size(); ++i)
          journal_of(k)->Append(JournalRecordJson(records[i]));
        journal_of(k)->Sync();
      }
    }
  }
  for (size_t i = 0; i < m; ++i) {
    std::vector<double> v;
    for (const FamilySummary& f : s.families) v.push_back(f.best.empty() ? std::nan("") : f.best[i]);
    s.tuned_verdict.push_back(WinnerOf(v));
  }
  std::vector<double> hv;
  for (const FamilySummary& f : s.families) hv.push_back(-f.tuned.hypervolume);
  s.hypervolume_verdict = WinnerOf(hv);
  for (size_t i = 0; i < m; ++i) {
    std::vector<double> v;
    for (const FamilySummary& f : s.families) {
      v.push_back(f.tuned.has_knee() ? f.tuned.front[f.tuned.knee].record.objectives[i]
                                     : std::nan(""));
    }
    s.knee_verdict.push_back(WinnerOf(v));
  }
  return s;
}

}  // namespace ringtune

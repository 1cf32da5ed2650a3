#include "ringtune/tune/verify.h"

#include <fmt/format.h>

#include <algorithm>

#include "ringtune/config/errors.h"
#include "ringtune/eval/scenarios.h"
#include "ringtune/objectives/metrics.h"
#include "ringtune/tune/pareto.h"
#include "ringtune/tune/problem.h"

namespace ringtune {

Config FreshBatchConfig(const Config& config, long count, long seed) {
  const std::vector<GeneratorSpec>& gens = config.scenarios.generators;
  if (gens.empty()) {
    throw ConfigError(
        "scenarios.generators: the config has no scenario generator, so no fresh batch can be "
        "drawn (verify draws only from generators; the base and explicit scenarios are the "
        "ones the point was tuned on)");
  }
  if (count < 1 || count > kMaxScenarios) {
    throw ConfigError(fmt::format("--scenarios: {} is not in [1, {}]", count, kMaxScenarios));
  }
  const long max_seed = (1L << 53) - static_cast<long>(gens.size()) + 1;
  if (seed < 0 || seed > max_seed) {
    throw ConfigError(fmt::format(
        "--seed: {} is not in [0, {}] (generator g draws with seed + g, at most 2^53)", seed,
        max_seed));
  }
  // Shares in proportion to the counts, by largest remainders (ties to the earlier one).
  long total = 0;
  for (const GeneratorSpec& g : gens) total += g.count;
  std::vector<long> share(gens.size());
  std::vector<long> remainder(gens.size());
  long given = 0;
  for (size_t g = 0; g < gens.size(); ++g) {
    // count * gens[g].count <= 1e5 * 1e5: exact in a long.
    share[g] = count * gens[g].count / total;
    remainder[g] = count * gens[g].count % total;
    given += share[g];
  }
  std::vector<size_t> order(gens.size());
  for (size_t g = 0; g < gens.size(); ++g) order[g] = g;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return remainder[a] > remainder[b]; });
  for (size_t k = 0; given < count; ++k, ++given) ++share[order[k % order.size()]];

  Config fresh = config;
  fresh.scenarios.include_base = false;
  fresh.scenarios.explicit_list.clear();
  fresh.scenarios.generators.clear();
  for (size_t g = 0; g < gens.size(); ++g) {
    if (share[g] == 0) continue;
    GeneratorSpec spec = gens[g];
    spec.count = share[g];
    spec.seed = seed + static_cast<long>(g);
    spec.name = fmt::format("{}-s{}", gens[g].name, spec.seed);
    fresh.scenarios.generators.push_back(spec);
  }
  return fresh;
}

namespace {

std::string RuleOf(const ConstraintSpec& c) {
  std::string rule;
  if (c.has_min) rule = fmt::format("{} <= ", c.min);
  rule += c.metric;
  if (c.has_max) rule += fmt::format(" <= {}", c.max);
  return rule;
}

}  // namespace

VerifyResult Verify(const Config& config, const Batch& fresh, long seed, const Gains& point,
                    long reported_settled, long reported_scenarios, int threads) {
  const TunerSpec& tuner = config.tuner;
  VerifyResult r;
  r.scenarios = static_cast<long>(fresh.size());
  r.seed = seed;
  for (const ScenarioSpec& s : fresh.scenarios()) r.scenario_names.push_back(s.name);
  r.objectives = tuner.objectives;
  r.point = point;
  r.baseline = tuner.baseline;
  const std::vector<Evaluation> out =
      EvaluateEach(fresh, config.aggregation, {point, tuner.baseline}, std::max(1, threads));
  const Evaluation& p = out[0];
  const Evaluation& b = out[1];

  Scoring scoring(tuner);
  ScoredEvaluation sp(p), sb(b);
  scoring.Score(&sp);
  scoring.Score(&sb);
  for (size_t i = 0; i < r.objectives.size(); ++i) {
    const int idx = TunerMetricIndex(r.objectives[i]);
    r.point_values.push_back(TunerMetricValue(p, idx));
    r.baseline_values.push_back(TunerMetricValue(b, idx));
    // sp.objectives are the minimised forms: lower is better for every objective.
    const double a = sp.objectives[i], c = sb.objectives[i];
    r.comparison.push_back(a < c ? -1 : (a > c ? 1 : 0));
  }
  r.dominates = Dominates(sp.objectives, sb.objectives);

  r.point_settled = p.settled;
  r.baseline_settled = b.settled;
  // The fewest k with k / scenarios >= reported_settled / reported_scenarios.
  const long n = r.scenarios;
  r.required_settled = (reported_settled * n + reported_scenarios - 1) / reported_scenarios;
  r.settles = r.point_settled >= r.required_settled;

  for (size_t j = 0; j < tuner.constraints.size(); ++j) {
    VerifyConstraint c;
    c.rule = RuleOf(tuner.constraints[j]);
    c.value = sp.constraints[j];
    c.holds = !(scoring.Excess(j, c.value) > 0.0);
    r.constraints_hold = r.constraints_hold && c.holds;
    r.constraints.push_back(c);
  }

  for (const std::string& name : r.objectives) {
    WorstScenario w;
    w.objective = name;
    const int idx = TunerMetricIndex(name);
    for (size_t s = 0; s < p.per_scenario.size(); ++s) {
      const Metrics& m = p.per_scenario[s];
      if (idx == kSettledFraction) {
        if (!m.settled) {
          w.scenario = static_cast<long>(s);
          w.value = 0.0;
          break;
        }
        continue;
      }
      const double v = MetricAt(m, idx);
      if (w.scenario < 0 || v > w.value) {
        w.scenario = static_cast<long>(s);
        w.value = v;
      }
    }
    if (w.scenario >= 0) w.name = r.scenario_names[static_cast<size_t>(w.scenario)];
    r.worst.push_back(w);
  }
  r.holds = r.settles && r.dominates && r.constraints_hold;
  return r;
}

}  // namespace ringtune

// Recomputes, in a program built with its builder's own compiler flags, what `ringtune simulate`
// and `ringtune evaluate` wrote, and compares every metric bit for bit:
//   ringtune_bits CONFIG SIMULATE_JSON EVALUATE_JSON MU1 MU2 K K2 K3
// where SIMULATE_JSON is `ringtune simulate CONFIG --json` and EVALUATE_JSON is
// `ringtune evaluate CONFIG --gains mu1=MU1,mu2=MU2,k=K,k2=K2,k3=K3 --json`. Exit 0 and
// "bits: N values identical" when every value has the CLI's bits, else 1 with the first
// difference.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>
#include <ringtune/ringtune.h>

namespace {

int compared = 0;

bool Same(const char* what, double mine, const nlohmann::json& theirs) {
  const double cli = theirs.get<double>();
  ++compared;
  if (std::memcmp(&mine, &cli, sizeof mine) == 0) return true;
  std::printf("bits: %s differs: %.17g here, %.17g from the CLI\n", what, mine, cli);
  return false;
}

nlohmann::json Read(const char* path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 9) {
    std::fprintf(stderr, "usage: %s CONFIG SIMULATE_JSON EVALUATE_JSON MU1 MU2 K K2 K3\n", argv[0]);
    return 2;
  }
  try {
    const ringtune::Config config = ringtune::LoadConfig(argv[1]);
    const nlohmann::json sim = Read(argv[2]);
    const nlohmann::json eval = Read(argv[3]);
    bool ok = true;

    // Simulate() with a MetricsAccumulator, as `ringtune simulate` does.
    const ringtune::Plant plant = ringtune::MakePlant(config, ringtune::BaseScenario(config));
    ringtune::MetricsAccumulator acc(
        ringtune::MakeMetricSettings(plant, ringtune::SettleTolerance(config, plant.ring.radius)),
        plant.ring);
    const ringtune::Metrics m = acc.Finish(ringtune::Simulate(plant, config.gains, acc));
    for (const std::string& name : ringtune::MetricNames()) {
      double v = 0.0;
      ringtune::MetricValue(m, name, &v);
      ok = Same(("simulate " + name).c_str(), v, sim.at("metrics").at(name)) && ok;
    }

    // Evaluate() over the batch, as `ringtune evaluate --gains` does.
    ringtune::Gains g = config.gains;
    g.mu1 = std::strtod(argv[4], nullptr);
    g.mu2 = std::strtod(argv[5], nullptr);
    g.k = std::strtod(argv[6], nullptr);
    g.k2 = std::strtod(argv[7], nullptr);
    g.k3 = std::strtod(argv[8], nullptr);
    const ringtune::Batch batch(config);
    const ringtune::Evaluation e = ringtune::Evaluate(batch, config.aggregation, g, 1);
    const std::vector<std::string>& names = ringtune::MetricNames();
    for (size_t i = 0; i < names.size(); ++i) {
      ok = Same(("evaluate " + names[i]).c_str(), e.aggregate[i], eval.at("aggregate").at(names[i])) &&
           ok;
    }
    if (!ok) return 1;
    std::printf("bits: %d values identical\n", compared);
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "bits: %s\n", ex.what());
    return 1;
  }
  return 0;
}

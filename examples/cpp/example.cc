// Loads the paper's damped case, simulates it while watching the ring error, and evaluates two
// gain vectors over the config's scenario batch.
#include <cstdio>
#include <exception>

#include <ringtune/ringtune.h>

int main() {
  try {
    const ringtune::Config config = ringtune::LoadConfig("builtin:paper_case2_damped");

    // 1. One simulation, with an observer that sees every RK4 sample.
    const ringtune::Plant plant = ringtune::MakePlant(config, ringtune::BaseScenario(config));
    double f2_peak = 0.0;
    const ringtune::SimStatus status =
        ringtune::Simulate(plant, config.gains, [&](const ringtune::Sample& s) {
          if (s.out.ring.f2 > f2_peak) f2_peak = s.out.ring.f2;
        });
    std::printf("simulate: %ld steps, %s, peak f2 %.6g m^2\n", status.steps,
                ringtune::TerminationName(status.termination), f2_peak);

    // 2. Two gain vectors over the batch.
    const ringtune::Batch batch(config);
    ringtune::Gains faster = config.gains;
    faster.k = 1.0;
    for (const ringtune::Gains& g : {config.gains, faster}) {
      const ringtune::Evaluation e = ringtune::Evaluate(batch, config.aggregation, g, 1);
      std::printf("evaluate k=%g: settling_time %.6g s, overshoot %.6g m, settled %ld/%zu\n", g.k,
                  e.aggregate[ringtune::MetricIndex("settling_time")],
                  e.aggregate[ringtune::MetricIndex("overshoot")], e.settled, batch.size());
    }
  } catch (const ringtune::Error& e) {
    std::fprintf(stderr, "example: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "example: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}

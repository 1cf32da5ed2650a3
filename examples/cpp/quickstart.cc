// The C++ API in one program: load a builtin config, evaluate its gains over the scenario
// batch, then tune the gains with a small budget and print the knee of the front. The API
// reference's main page (docs/api-mainpage.md) shows this file; the test suite builds and runs
// it in the build tree (Example.QuickstartRuns) and against the installed package
// (Install.ExampleBuildsAgainstTheInstalledPackage).
#include <cstdio>
#include <exception>
#include <string>

#include <ringtune/ringtune.h>

int main() {
  try {
    ringtune::QuietCeresLogging();  // this program does not set glog up itself

    // 1. A config: a path or "builtin:NAME", plus "path=value" overrides, validated on load.
    const ringtune::Config config = ringtune::LoadConfig("builtin:ci_sanity", {"tuner.budget=40"});

    // 2. Its scenario batch, and the config's gains evaluated over every scenario of it.
    const ringtune::Batch batch(config);
    const ringtune::Evaluation e =
        ringtune::Evaluate(batch, config.aggregation, config.gains, /*threads=*/2);
    std::printf("evaluate: %zu scenarios, %ld settled, settling_time %.6g s, overshoot %.6g m\n",
                batch.size(), e.settled, e.aggregate[ringtune::MetricIndex("settling_time")],
                e.aggregate[ringtune::MetricIndex("overshoot")]);

    // 3. A tuning run: tuner.budget evaluations, the same result at every thread count.
    ringtune::TuneOptions options;
    options.threads = 2;
    const ringtune::TuneSummary summary = ringtune::Tune(config, options);
    std::printf("tune: %ld evaluations, stopped on %s, %zu front points\n", summary.evaluations,
                ringtune::StopReasonName(summary.stop), summary.front.size());
    if (summary.has_knee()) {
      const ringtune::FrontPoint& knee = summary.front[summary.knee];
      const ringtune::Gains& g = knee.record.gains;
      std::printf("knee: mu1 %.6g, mu2 %.6g, k %.6g, k2 %.6g, k3 %.6g; settled %ld/%ld\n", g.mu1,
                  g.mu2, g.k, g.k2, g.k3, knee.record.settled, knee.record.scenarios);
    } else {
      std::printf("knee: none (no feasible point)\n");
    }
    for (const std::string& w : summary.warnings) std::printf("warning: %s\n", w.c_str());
  } catch (const ringtune::Error& e) {
    std::fprintf(stderr, "quickstart: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quickstart: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}

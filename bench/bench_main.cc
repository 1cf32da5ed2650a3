// ringtune_bench: the Google Benchmark harness.
//
//   cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release
//   cmake --build build-bench --target ringtune_bench -j2
//   build-bench/bin/ringtune_bench            # ends with the summary block
//
// What it measures, all in one run:
//   BM_Floor          a minimal hand-written scalar RK4 of the paper's case 2 (bench/floor.cc:
//                     plain doubles, one function, no metrics): ns per RK4 step, the floor.
//   BM_FloorMixed     a minimal hand-written scalar RK4 of paper_tune's mixed batch (bench/floor.cc:
//                     the 256 scenarios of BM_Lanes, every leader kind, wind and gusts, no
//                     metrics): ns per scenario-step, the floor of the lanes' work.
//   BM_RingtuneStep   Simulate(plant, gains, MetricsAccumulator) on paper_case2_damped, single
//                     thread: ns per RK4 step, metrics included.
//   BM_RingtuneMixed  Simulate(plant, gains, MetricsAccumulator), one scenario at a time, over the
//                     256 of BM_FloorMixed: ns per scenario-step, metrics included.
//   BM_ScenarioEval   SimulateMetrics() of the same scenario (6000 steps + metrics + Finish) per
//                     iteration: scenario evaluations per second.
//   BM_Batch64        Batch::Run() over a 64-scenario Monte Carlo batch (straight, sturn and turn
//                     leaders, wind and gusts, T = 60 s) at 1 and 2 OpenMP threads, real time:
//                     scenarios per second. Its CPU column is the whole process's CPU time, so
//                     the summary can say how many cores the run actually got (on a shared
//                     machine, 2 threads may get fewer than 2).
//   BM_Lanes          Batch::Run() on one thread at a SIMD width (scalar, avx2, avx512: the batched
//                     lane simulator, objectives/batch_metrics.h) over 64 and 256 scenarios of
//                     paper_tune's mixed batch (its base and S-turn plus Monte Carlo scenarios,
//                     T = 60 s): ns per scenario-step, metrics included, against BM_Floor. A
//                     width the CPU lacks is skipped.
// Every benchmark runs 5 repetitions (unless --benchmark_repetitions is given). The summary then
// takes the best repetition of each (least time per step, highest rate; the most robust
// estimate of the cost on a shared machine) and also shows the medians. It reports
//   ratio      = ringtune ns/step / floor ns/step       target <= 1.5
//   efficiency = rate(2 threads) / (2 * rate(1 thread))  target >= 0.90
// with PASS/MISS per target, and the load average before and after the measurement.
//
// Before measuring, the setup checks that the floor computes ringtune's trajectory: p_f(T) must
// agree with Simulate() to 1e-9 relative, or the program aborts; and the mixed floor's p_f(T)
// on every completed scenario of the 256 to 1e-6 (it prints the largest difference).
//
// Single-thread figures use CPU time (less sensitive to other processes on a shared machine);
// the batch uses real time, as a parallel speed-up must. Debian's libbenchmark prints "Library
// was built as DEBUG": that is the library's own build, not ringtune's code, which is Release.
//
// Own flags (besides Google Benchmark's): --show_repetitions prints every repetition instead of
// the aggregates only.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include <unistd.h>

#include "bench/benchmarks.h"
#include "bench/setup.h"

namespace {

using ringtune_bench::BM_Batch64;
using ringtune_bench::BM_Floor;
using ringtune_bench::BM_FloorMixed;
using ringtune_bench::BM_Lanes;
using ringtune_bench::BM_RingtuneMixed;
using ringtune_bench::BM_RingtuneStep;
using ringtune_bench::BM_ScenarioEval;
using ringtune_bench::BuildSetup;
using ringtune_bench::g_setup;
using ringtune_bench::kBatchSize;
using ringtune_bench::Setup;

constexpr int kDefaultRepetitions = 5;

/// The per-repetition values the summary needs, by benchmark name ("BM_Batch64/threads:2").
struct Collected {
  std::map<std::string, std::vector<double>> values;
  /// Per repetition, process CPU time / real time: the cores the benchmark actually got.
  std::map<std::string, std::vector<double>> cores;
};

/// Shows the runs on the console (aggregates only, unless --show_repetitions) and keeps each
/// repetition's counter for the summary.
class SummaryReporter : public benchmark::ConsoleReporter {
 public:
  SummaryReporter(Collected* out, bool show_repetitions, bool color)
      : ConsoleReporter(color ? OO_ColorTabular : OO_Tabular),
        out_(out),
        show_repetitions_(show_repetitions) {}

  void ReportRuns(const std::vector<Run>& reports) override {
    std::vector<Run> shown;
    for (const Run& r : reports) {
      if (r.run_type == Run::RT_Iteration && !r.error_occurred) {
        std::string name = r.run_name.function_name;
        if (!r.run_name.args.empty()) name += "/" + r.run_name.args;
        for (const char* c : {"time_per_step", "evals_per_s", "scenarios_per_s"}) {
          const auto it = r.counters.find(c);
          if (it == r.counters.end()) continue;
          // time_per_step is in seconds; the summary works in ns.
          const double scale = std::strcmp(c, "time_per_step") == 0 ? 1e9 : 1.0;
          out_->values[name].push_back(scale * it->second.value);
        }
        if (r.real_accumulated_time > 0.0)
          out_->cores[name].push_back(r.cpu_accumulated_time / r.real_accumulated_time);
      }
      // With repetitions, the library reports each one, then the aggregates.
      if (show_repetitions_ || r.repetitions <= 1 || r.run_type == Run::RT_Aggregate)
        shown.push_back(r);
    }
    if (!shown.empty()) ConsoleReporter::ReportRuns(shown);
  }

 private:
  Collected* out_;
  bool show_repetitions_;
};

struct Stat {
  bool ok = false;
  double best = 0.0;    // min for times, max for rates
  double median = 0.0;
  double best_cores = 0.0;  // CPU cores used in the best repetition
  size_t n = 0;
};

Stat Summarise(const Collected& c, const std::string& name, bool lower_is_better) {
  Stat s;
  const auto it = c.values.find(name);
  if (it == c.values.end() || it->second.empty()) return s;
  const std::vector<double>& raw = it->second;
  const auto best_it = lower_is_better ? std::min_element(raw.begin(), raw.end())
                                       : std::max_element(raw.begin(), raw.end());
  const auto cores = c.cores.find(name);
  if (cores != c.cores.end() && cores->second.size() == raw.size())
    s.best_cores = cores->second[static_cast<size_t>(best_it - raw.begin())];
  std::vector<double> v = raw;
  std::sort(v.begin(), v.end());
  s.ok = true;
  s.n = v.size();
  s.best = *best_it;
  s.median = v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  return s;
}

std::string LoadAverage() {
  double l[3];
  if (getloadavg(l, 3) != 3) return "unknown";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f %.2f %.2f", l[0], l[1], l[2]);
  return buf;
}

void PrintSummary(const Collected& c, const std::string& load_before,
                  const std::string& load_after) {
  const Stat floor = Summarise(c, "BM_Floor", true);
  const Stat floor_mixed = Summarise(c, "BM_FloorMixed", true);
  const Stat step = Summarise(c, "BM_RingtuneStep", true);
  const Stat step_mixed = Summarise(c, "BM_RingtuneMixed", true);
  const Stat evals = Summarise(c, "BM_ScenarioEval", false);
  const Stat b1 = Summarise(c, "BM_Batch64/threads:1", false);
  const Stat b2 = Summarise(c, "BM_Batch64/threads:2", false);
  auto verdict = [](bool pass) { return pass ? "PASS" : "MISS"; };

  std::printf("\n==================== ringtune benchmark summary ====================\n");
  std::printf("best of %zu repetitions (median in brackets), all measured in this run\n",
              std::max({floor.n, step.n, evals.n, b1.n, b2.n}));
  if (floor.ok) std::printf("floor (scalar RK4)       %9.1f ns/step  [%.1f]\n", floor.best, floor.median);
  if (floor_mixed.ok)
    std::printf("mixed floor (256 mixed)  %9.1f ns/scenario-step  [%.1f]\n", floor_mixed.best,
                floor_mixed.median);
  if (step.ok) std::printf("ringtune (with metrics)  %9.1f ns/step  [%.1f]\n", step.best, step.median);
  if (floor.ok && step.ok) {
    const double ratio = step.best / floor.best;
    std::printf("ratio ringtune / floor   %9.3f          [%.3f]  target <= 1.5   %s\n", ratio,
                step.median / floor.median, verdict(ratio <= 1.5));
  } else {
    std::printf("ratio ringtune / floor   n/a (BM_Floor and BM_RingtuneStep must both run)\n");
  }
  if (step_mixed.ok) {
    std::printf("ringtune, 256 mixed      %9.1f ns/scenario-step  [%.1f]", step_mixed.best,
                step_mixed.median);
    if (floor_mixed.ok) std::printf("  / mixed floor %.3f", step_mixed.best / floor_mixed.best);
    std::printf("\n");
  }
  if (evals.ok)
    std::printf("scenario evaluations     %9.1f /s       [%.1f]  (6000 steps + metrics each)\n",
                evals.best, evals.median);
  if (b1.ok)
    std::printf("batch of 64, 1 thread    %9.1f scen/s   [%.1f]  (%.2f CPU cores used)\n", b1.best,
                b1.median, b1.best_cores);
  if (b2.ok)
    std::printf("batch of 64, 2 threads   %9.1f scen/s   [%.1f]  (%.2f CPU cores used)\n", b2.best,
                b2.median, b2.best_cores);
  if (b1.ok && b2.ok) {
    const double eff = b2.best / (2.0 * b1.best);
    std::printf("parallel efficiency      %9.3f          [%.3f]  target >= 0.90  %s\n", eff,
                b2.median / (2.0 * b1.median), verdict(eff >= 0.90));
    // CPU time per batch (all threads): equal at 1 and 2 threads means the parallel run does no
    // extra work (no contention, no false sharing); then only the cores it gets limit it.
    const double cpu1 = 1e3 * b1.best_cores * kBatchSize / b1.best;
    const double cpu2 = 1e3 * b2.best_cores * kBatchSize / b2.best;
    std::printf("CPU time per batch       %9.1f ms at 1 thread, %.1f ms at 2 threads (%+.1f %%)\n",
                cpu1, cpu2, 100.0 * (cpu2 / cpu1 - 1.0));
    if (b2.best_cores < 1.8) {
      std::printf("  note: the 2-thread run got only %.2f CPU cores: the machine was shared with "
                  "other work,\n        so this efficiency measures the load; re-run when the "
                  "machine is quiet\n",
                  b2.best_cores);
    }
  } else {
    std::printf("parallel efficiency      n/a (BM_Batch64 at 1 and 2 threads must both run)\n");
  }
  // The lane simulator per scenario-step, against the floor.
  const char* names[3] = {"scalar", "avx2", "avx512"};
  const double targets[3] = {1.15, 0.35, 0.2};
  for (int w = 0; w < 3; ++w) {
    for (int n : {64, 256}) {
      const Stat l = Summarise(
          c, "BM_Lanes/width:" + std::to_string(w) + "/scenarios:" + std::to_string(n), true);
      if (!l.ok) continue;
      const double r = floor.ok ? l.best / floor.best : 0.0;
      std::printf("lanes %-6s %3d scen.  %9.1f ns/scenario-step [%.1f]  / floor %.3f  target <= "
                  "%.2f  %s",
                  names[w], n, l.best, l.median, r, targets[w],
                  floor.ok ? verdict(r <= targets[w]) : "n/a");
      if (floor_mixed.ok) std::printf("  / mixed floor %.3f", l.best / floor_mixed.best);
      std::printf("\n");
    }
  }
  std::printf("load average (1, 5, 15 min): before %s, after %s\n", load_before.c_str(),
              load_after.c_str());
  std::printf("====================================================================\n");
}

}  // namespace

int main(int argc, char** argv) {
  // Own flags, and a default repetition count unless the user gives one.
  bool show_repetitions = false;
  bool has_repetitions = false;
  // The reporter is ours, so --benchmark_color is applied here: colour only on a terminal,
  // unless asked explicitly.
  bool color = isatty(STDOUT_FILENO) != 0;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--show_repetitions") == 0) {
      show_repetitions = true;
      continue;
    }
    if (std::strncmp(argv[i], "--benchmark_repetitions", 23) == 0) has_repetitions = true;
    if (std::strncmp(argv[i], "--benchmark_color=", 18) == 0) {
      const char* v = argv[i] + 18;
      if (std::strcmp(v, "auto") != 0) {
        color = std::strcmp(v, "true") == 0 || std::strcmp(v, "yes") == 0 ||
                std::strcmp(v, "1") == 0 || std::strcmp(v, "always") == 0;
      }
    }
    args.push_back(argv[i]);
  }
  std::string reps = "--benchmark_repetitions=" + std::to_string(kDefaultRepetitions);
  if (!has_repetitions) args.push_back(reps.data());
  int n = static_cast<int>(args.size());
  args.push_back(nullptr);
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;

  Setup setup;
  BuildSetup(&setup);
  g_setup = &setup;

  benchmark::RegisterBenchmark("BM_Floor", BM_Floor)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_FloorMixed", BM_FloorMixed)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_RingtuneStep", BM_RingtuneStep)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_RingtuneMixed", BM_RingtuneMixed)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_ScenarioEval", BM_ScenarioEval)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_Batch64", BM_Batch64)
      ->ArgName("threads")
      ->Arg(1)
      ->Arg(2)
      ->UseRealTime()
      ->MeasureProcessCPUTime()
      ->Unit(benchmark::kMillisecond);

  benchmark::RegisterBenchmark("BM_Lanes", BM_Lanes)
      ->ArgNames({"width", "scenarios"})
      ->ArgsProduct({{0, 1, 2}, {64, 256}})
      ->Unit(benchmark::kMillisecond);

  const std::string load_before = LoadAverage();
  Collected collected;
  SummaryReporter reporter(&collected, show_repetitions, color);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  const std::string load_after = LoadAverage();
  PrintSummary(collected, load_before, load_after);
  benchmark::Shutdown();
  return 0;
}

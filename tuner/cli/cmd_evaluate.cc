// ringtune evaluate CONFIG --gains mu1=..,mu2=..,k=..,k2=..,k3=.. [--threads N] [--json FILE]
// ringtune evaluate CONFIG --stdin   (one JSON object of gains per line in, one result line out)
// ringtune scenarios CONFIG [--json FILE]
#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>

#include "ringtune/config/config.h"
#include "tuner/config/config_io.h"
#include "ringtune/config/json.h"
#include "ringtune/eval/batch.h"
#include "ringtune/eval/distributor.h"
#include "ringtune/eval/scenarios.h"
#include "ringtune/report/report.h"
#include "tuner/cli/cli.h"
#include "tuner/cli/commands.h"
#include "tuner/cli/pick.h"

namespace ringtune {

Gains ParseGainsList(const std::string& text, const Gains& base) {
  nlohmann::json obj = nlohmann::json::object();
  size_t start = 0;
  while (start <= text.size()) {
    const size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos
                                                                           : comma - start);
    const size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw UsageError("--gains: '" + Clip(item) + "' must be NAME=VALUE (e.g. mu1=10,mu2=2)");
    }
    const std::string name = item.substr(0, eq), value = item.substr(eq + 1);
    const std::string where = "--gains: " + Clip(name + "=" + value);
    if (obj.contains(name)) throw UsageError("--gains: " + Clip(name) + " is given twice");
    // A JSON number: no hex, no "inf", no leading '+', nothing after it. Read by the one JSON
    // reader, whose only complaint about a well-formed number is that it is too large.
    nlohmann::json x;
    if (name == "vref_max" && value == "null") {  // no cap (the gains rule allows it here only)
      obj[name] = nullptr;
      if (comma == std::string::npos) break;
      start = comma + 1;
      continue;
    }
    try {
      x = ParseJsonText(value, where);
    } catch (const JsonSyntaxError&) {
      throw UsageError(where + ": '" + Clip(value) + "' is not a number");
    } catch (const ConfigError&) {
      // Too large for a double: +-inf, which the gains rule names ("inf must be a finite number").
      x = value[0] == '-' ? -kInf : kInf;
    }
    if (!x.is_number()) throw UsageError(where + ": '" + Clip(value) + "' is not a number");
    // JSON parsers read a number too small for a double as 0 (or a subnormal): refuse it.
    const double v = x.get<double>();
    const size_t e = value.find_first_of("eE");
    const bool nonzero_digits =
        value.substr(0, e).find_first_of("123456789") != std::string::npos;
    if (nonzero_digits && std::fabs(v) < std::numeric_limits<double>::min()) {
      throw UsageError(where + ": " + Clip(value) + " is too small for a double (it would be " +
                       "read as " + ShowNumber(v) + ")");
    }
    obj[name] = x;
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  try {
    return GainsFromJson(obj, base, "");
  } catch (const ConfigError& e) {
    throw UsageError(std::string("--gains: ") + e.what());
  }
}

namespace {

struct EvaluateOptions {
  SimdWidth simd = SimdWidth::kAuto;
  std::string config;
  std::string from_report;
  PointSelector selector;
  std::vector<std::string> sets;
  std::string gains;
  int threads = 0;
  std::string json;
  bool stdin_mode = false;
  int ranks_per_run = 0;
};

/// Reads one line (without its '\n') of at most `max` bytes; a longer line is read to its
/// end, dropped and reported through *too_long. False at the end of the input.
bool ReadLine(std::FILE* in, std::string* line, size_t max, bool* too_long) {
  line->clear();
  *too_long = false;
  int c;
  bool any = false;
  while ((c = std::fgetc(in)) != EOF) {
    any = true;
    if (c == '\n') return true;
    if (line->size() < max) {
      line->push_back(static_cast<char>(c));
    } else {
      *too_long = true;
    }
  }
  return any;
}

/// Writes a whole line to stdout and flushes it; IoError if stdout refuses it (a full disk, a
/// closed pipe).
void PutLine(const std::string& text) {
  if (std::fputs(text.c_str(), stdout) == EOF || std::fflush(stdout) != 0) {
    throw IoError(std::string("cannot write to stdout: ") + std::strerror(errno));
  }
}

int RunStdin(const Config& config, const Batch& batch, int threads) {
  std::string line;
  bool too_long = false;
  long n = 0;
  for (;;) {
    // The writer reads; under MPI every rank gets the line ("D" + line, "L" for one too long,
    // "Z0" at the end of the input, "Z1" on a read error) and evaluates it with the others.
    std::string message;
    if (IsWriter()) {
      if (ReadLine(stdin, &line, kMaxJsonInputBytes, &too_long)) {
        message = too_long ? "L" : "D" + line;
      } else {
        message = std::ferror(stdin) ? "Z1" : "Z0";
      }
    }
    const int read_errno = errno;
    if (CliDistributor() != nullptr) {
      message = FromWriter(message);
      too_long = message[0] == 'L';
      line = message[0] == 'D' ? message.substr(1) : std::string();
    }
    if (message[0] == 'Z') {
      if (message == "Z1") {
        throw IoError(std::string("cannot read stdin: ") + std::strerror(read_errno));
      }
      break;
    }
    ++n;  // physical line number, blank lines included
    nlohmann::json result;
    result["line"] = n;
    const std::string where = "stdin line " + std::to_string(n);
    try {
      if (too_long) throw ConfigError(where + ": longer than the limit of 64 MiB");
      // One line in, one line out: a blank line is answered too, so that a caller pairing
      // its requests with the answers never waits for one that does not come.
      if (line.find_first_not_of(" \t\r") == std::string::npos) {
        throw ConfigError(where + ": a blank line (one JSON object of gains per line)");
      }
      const Gains g = GainsFromJsonText(line, config.gains, where);
      result.update(EvaluationLineJson(EvaluateOn(CliDistributor(), batch, config.aggregation, g, threads)));
    } catch (const ConfigError& e) {
      result["error"] = e.what();
    }
    if (IsWriter()) PutLine(result.dump() + "\n");
  }
  return kExitOk;
}

/// --gains text: a JSON object ({"mu1": 10, ...}) or NAME=VALUE,...; unnamed gains from `base`.
Gains ParseGainsOption(const std::string& text, const Gains& base) {
  const size_t first = text.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && text[first] == '{') {
    try {
      return GainsFromJsonText(text, base, "--gains");
    } catch (const ConfigError& e) {
      throw UsageError(e.what());
    }
  }
  return ParseGainsList(text, base);
}

/// A report's point evaluated again gives its objectives bit for bit (the gains are written
/// at full precision). Objectives that differ mean the report was edited (its gains or its
/// config) or comes from another build: said on stderr, naming the first that differs.
void WarnIfObjectivesDiffer(const ChosenPoint& chosen, const Evaluation& e,
                            const std::string& report) {
  int differ = 0;
  std::string first;
  for (size_t i = 0; i < chosen.objectives.size(); ++i) {
    if (TunerMetricIndex(chosen.objectives[i]) < 0) continue;
    const double now = ReportedObjectiveOf(e, chosen.objectives[i]);
    if (now == chosen.values[i]) continue;
    if (differ++ == 0) {
      first = fmt::format("{} is {} here, {} in the report", chosen.objectives[i],
                          nlohmann::json(now).dump(), nlohmann::json(chosen.values[i]).dump());
    }
  }
  if (differ == 0) return;
  std::fprintf(stderr,
               "evaluate: warning: %s of %s: %d of its %zu objectives differ from the report's "
               "(%s): its gains or config were edited since the run, or it was written by "
               "another build\n",
               chosen.label.c_str(), report.c_str(), differ, chosen.objectives.size(),
               first.c_str());
}

int Run(const EvaluateOptions& o) {
  ApplyRanksPerRun(o.ranks_per_run);
  if (o.stdin_mode && !o.gains.empty()) throw UsageError("--stdin and --gains exclude each other");
  if (!o.from_report.empty() && !o.config.empty()) {
    throw UsageError("--from-report takes the config from the report; drop CONFIG '" + o.config +
                     "' (use --set to change a field)");
  }
  if (o.from_report.empty() && o.config.empty()) {
    throw UsageError("evaluate needs CONFIG, or --from-report REPORT");
  }
  if (o.from_report.empty() && o.selector.given()) {
    throw UsageError("--point, --where and --minimise select a point of --from-report REPORT");
  }
  if (!o.from_report.empty() && o.selector.given() && (o.stdin_mode || !o.gains.empty())) {
    throw UsageError(std::string("--point, --where and --minimise pick the gains; they exclude ") +
                     (o.stdin_mode ? "--stdin" : "--gains"));
  }
  if (o.from_report.empty() && !o.stdin_mode && o.gains.empty()) {
    throw UsageError("evaluate needs --gains or --stdin");
  }
  std::vector<std::string> inputs;
  ChosenPoint chosen;
  const Config config = CommandConfig("evaluate", o.config, o.from_report, o.sets, o.selector,
                                      !o.stdin_mode && o.gains.empty(), &inputs, &chosen);
  const int threads = o.threads > 0 ? o.threads : DefaultThreads();
  const Batch batch(config, o.simd);
  if (o.stdin_mode) return RunStdin(config, batch, threads);

  const Gains gains = o.gains.empty() ? config.gains : ParseGainsOption(o.gains, config.gains);
  OnWriter([&] {
    if (!o.json.empty()) CheckWritable(o.json, inputs, "--json");
  });
  const Evaluation e = EvaluateOn(CliDistributor(), batch, config.aggregation, gains, threads);
  if (!IsWriter()) return kExitOk;
  Distributor* d = CliDistributor();
  std::fputs(fmt::format("{}: {} scenarios, {} settled, {} diverged ({} threads)\n", Printable(config.name),
                         batch.size(), e.settled, e.diverged, threads)
                 .c_str(),
             stdout);
  std::fputs(fmt::format("gains: {}\n", GainsJson(gains).dump()).c_str(), stdout);
  std::fputs(AggregateTable(e, config.aggregation).c_str(), stdout);
  std::vector<std::string> names;
  for (const ScenarioSpec& s : batch.scenarios()) names.push_back(s.name);
  std::fputs(WorstScenarioTable(e, names).c_str(), stdout);
  std::fflush(stdout);
  if (chosen.given && o.sets.empty()) WarnIfObjectivesDiffer(chosen, e, o.from_report);
  if (!o.json.empty()) {
    WriteFileAtomic(o.json,
                    EvaluateReportJson(config, batch, e, d != nullptr ? d->size() : 0).dump(2) + "\n");
  }
  return kExitOk;
}

struct ScenariosOptions {
  std::string config;
  std::vector<std::string> sets;
  std::string json;
};

int RunScenarios(const ScenariosOptions& o) {
  const Config config = LoadConfig(o.config, o.sets);
  OnWriter([&] {
    if (!o.json.empty()) CheckWritable(o.json, InputsOf(o.config), "--json");
  });
  if (!IsWriter()) return kExitOk;
  const std::vector<ScenarioSpec> list = ResolveScenarios(config);
  std::fputs(fmt::format("{}: {} scenarios\n", Printable(config.name), list.size()).c_str(), stdout);
  std::fputs(ScenarioTable(list).c_str(), stdout);
  if (!o.json.empty()) WriteFileAtomic(o.json, ScenariosReportJson(config, list).dump(2) + "\n");
  return kExitOk;
}

}  // namespace

void AddEvaluateCommand(CLI::App* app, int* status) {
  auto o = std::make_shared<EvaluateOptions>();
  CLI::App* cmd = app->add_subcommand("evaluate", "Score gains over a config's scenario batch");
  AddSimdOption(cmd, &o->simd);
  cmd->add_option("CONFIG", o->config, "Config file, or builtin:NAME (or use --from-report)");
  AddSetOption(cmd, &o->sets);
  cmd->add_option("--gains", o->gains,
                  "Gains to score: mu1=..,mu2=..,k=..,k2=..,k3=..[,vref_max=..|null], or a JSON "
                  "object {\"mu1\": ..}; unnamed gains keep the config's values");
  cmd->add_option("--from-report", o->from_report,
                  "Take the config, and the gains of the --point, from this Pareto report");
  AddPointSelectorOptions(cmd, &o->selector);
  cmd->add_option("--threads", o->threads, "Threads (default: the number of cores; OMP_NUM_THREADS is not used)")
      ->check(CLI::Range(1, kMaxThreads));
  cmd->add_option("--json", o->json, "Write aggregate and per-scenario metrics to this file");
  cmd->add_flag("--stdin", o->stdin_mode,
                "Read one JSON object of gains per line, write one JSON result per line");
  AddRanksPerRunOption(cmd, &o->ranks_per_run);
  cmd->callback([o, status]() { *status = Run(*o); });

  auto so = std::make_shared<ScenariosOptions>();
  CLI::App* sc = app->add_subcommand("scenarios", "List a config's resolved scenario batch");
  sc->add_option("CONFIG", so->config, "Config file, or builtin:NAME")->required();
  AddSetOption(sc, &so->sets);
  sc->add_option("--json", so->json, "Write the resolved scenarios to this file");
  sc->callback([so, status]() { *status = RunScenarios(*so); });
}

}  // namespace ringtune

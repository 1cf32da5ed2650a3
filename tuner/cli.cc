#include "tuner/cli.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <string>

#include "tuner/commands.h"
#include "tuner/config.h"
#include "tuner/io.h"

namespace ringtune {

nlohmann::json ToolJson() {
  return {{"name", "ringtune"}, {"version", RINGTUNE_VERSION}, {"git", RINGTUNE_GIT_HASH}};
}

nlohmann::json MetricsJson(const Metrics& m) {
  nlohmann::json j = nlohmann::json::object();
  for (int i = 0; i < kNumMetrics; ++i) j[MetricNames()[i]] = MetricAt(m, i);
  j["settled"] = m.settled;
  j["diverged"] = m.diverged;
  j["termination"] = TerminationName(m.termination);
  j["t_end"] = m.t_end;
  return j;
}

int RunCli(int argc, char** argv) {
  CLI::App app{"ringtune: gain tuning for ring-formation flight control"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(RINGTUNE_VERSION) + " (" RINGTUNE_GIT_HASH ")");
  int status = kExitOk;
  AddSimulateCommand(&app, &status);
  AddEvaluateCommand(&app, &status);
  AddTuneCommand(&app, &status);
  AddPlotCommand(&app, &status);
  AddCompareCommand(&app, &status);
  AddSanityCommand(&app, &status);

  try {
    app.parse(argc, argv);
    return status;
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "ringtune: %s\nRun 'ringtune --help' for usage.\n", e.what());
    return kExitUsage;
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "ringtune: config error: %s\n", e.what());
    return kExitUsage;
  } catch (const UsageError& e) {
    std::fprintf(stderr, "ringtune: %s\n", e.what());
    return kExitUsage;
  } catch (const IoError& e) {
    std::fprintf(stderr, "ringtune: %s\n", e.what());
    return kExitFailure;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ringtune: internal error: %s\n", e.what());
    return kExitFailure;
  }
}

}  // namespace ringtune

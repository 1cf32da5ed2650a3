#include "tuner/cli/cli.h"

#include <CLI/CLI.hpp>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "tuner/cli/commands.h"
#include "ringtune/config/config.h"
#include "ringtune/config/errors.h"
#include "ringtune/config/version.h"

namespace ringtune {

std::vector<std::string> InputsOf(const std::string& source) {
  if (source.rfind("builtin:", 0) == 0) return {};
  return {source};
}

int RunCli(int argc, char** argv) {
  CLI::App app{"ringtune: gain tuning for ring-formation flight control"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(Version()) + " (" + GitHash() + ")");
  int status = kExitOk;
  AddSimulateCommand(&app, &status);
  AddEvaluateCommand(&app, &status);
  AddTuneCommand(&app, &status);
  AddPlotCommand(&app, &status);
  AddCompareCommand(&app, &status);
  AddSanityCommand(&app, &status);

  try {
    app.parse(argc, argv);
    // Every command's stdout is checked: a full disk or a closed pipe is a failure, not a
    // silent success.
    if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
      std::fprintf(stderr, "ringtune: cannot write to stdout%s\n",
                   errno != 0 ? (std::string(": ") + std::strerror(errno)).c_str() : "");
      return kExitFailure;
    }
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
  } catch (const IoError& e) {
    std::fprintf(stderr, "ringtune: %s\n", e.what());
    return kExitFailure;
  } catch (const Error& e) {  // OutputError, ResumeError: refused before anything was written
    std::fprintf(stderr, "ringtune: %s\n", e.what());
    return kExitUsage;
  } catch (const UsageError& e) {
    std::fprintf(stderr, "ringtune: %s\n", e.what());
    return kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ringtune: internal error: %s\n", e.what());
    return kExitFailure;
  }
}

}  // namespace ringtune

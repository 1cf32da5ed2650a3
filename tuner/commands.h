// The subcommands of `ringtune`. Each Add*Command registers its options on the app and a
// callback that runs the command and stores its exit status in *status. Errors are thrown
// (ConfigError, UsageError, IoError) and turned into exit statuses by RunCli().
#pragma once

#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "objectives/metrics.h"

namespace ringtune {

/// A command-line mistake that CLI11 cannot see (e.g. a malformed --gains list).
class UsageError : public std::runtime_error {
 public:
  explicit UsageError(const std::string& what) : std::runtime_error(what) {}
};

void AddSimulateCommand(CLI::App* app, int* status);

/// {"name": "ringtune", "version": ..., "git": ...}
nlohmann::json ToolJson();

/// Every metric of MetricNames() by name, plus settled, diverged, termination and t_end.
nlohmann::json MetricsJson(const Metrics& m);

}  // namespace ringtune

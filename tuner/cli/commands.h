// The subcommands of `ringtune`. Each Add*Command registers its options on the app and a
// callback that runs the command and stores its exit status in *status. Errors are thrown
// (ConfigError, UsageError, IoError) and turned into exit statuses by RunCli().
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "ringtune/objectives/metrics.h"

namespace ringtune {

/// A command-line mistake that CLI11 cannot see (e.g. a malformed --gains list).
class UsageError : public std::runtime_error {
 public:
  explicit UsageError(const std::string& what) : std::runtime_error(what) {}
};

/// `--set path=value`, repeatable; each occurrence takes exactly one value (so a positional
/// CONFIG after it is not swallowed).
inline void AddSetOption(CLI::App* cmd, std::vector<std::string>* sets) {
  cmd->add_option("--set", *sets, "Override a config field, path=value (repeatable)")
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->type_name("PATH=VALUE");
}

/// `--digits N`: significant digits in the printed tables (default: full precision).
inline void AddDigitsOption(CLI::App* cmd, int* digits) {
  cmd->add_option("--digits", *digits,
                  "Significant digits of the table's numbers (default: gains at full "
                  "precision, objectives with 6)")
      ->check(CLI::Range(1, 17));
}

/// `--simd auto|scalar|avx2|avx512` (tuner/cli/simd_option.cc): sets the width of every scenario
/// batch; a width the CPU lacks is refused with the widths it has.
void AddSimdOption(CLI::App* cmd);

void AddSimulateCommand(CLI::App* app, int* status);
void AddPickCommand(CLI::App* app, int* status);
void AddConfigCommand(CLI::App* app, int* status);
/// The options tune and compare share.
struct SearchRunOptions {
  std::string config = "builtin:paper_tune";
  std::vector<std::string> sets;
  std::string out;
  int threads = 0;
  long budget = 0;  ///< 0: tuner.budget
  long seed = -1;   ///< -1: tuner.seed
};
/// Registers CONFIG, --set, --out, --threads, --budget and --seed.
void AddSearchRunOptions(CLI::App* cmd, SearchRunOptions* o, const std::string& out_help,
                         const std::string& budget_help);
/// Loads the config with --set applied, then --budget and --seed as typed edits.
struct Config;
Config LoadSearchConfig(const SearchRunOptions& o);
/// The input files of a run reading config `source` (none for builtin:NAME): what no output
/// may overwrite.
std::vector<std::string> InputsOf(const std::string& source);
/// Creates ./results/ if it is missing (the default output directory of tune and compare);
/// IoError if it cannot. Called before any search, so a run never fails after it.
void EnsureResultsDirectory();
/// The thread count to use: --threads, else DefaultThreads().
int ThreadsOf(const SearchRunOptions& o);

void AddTuneCommand(CLI::App* app, int* status);
void AddPlotCommand(CLI::App* app, int* status);
void AddCompareCommand(CLI::App* app, int* status);
void AddSanityCommand(CLI::App* app, int* status);

/// evaluate and scenarios.
void AddEvaluateCommand(CLI::App* app, int* status);

struct Gains;
/// Parses "mu1=10,mu2=2,..." over `base`; UsageError on bad input.
Gains ParseGainsList(const std::string& text, const Gains& base);

}  // namespace ringtune

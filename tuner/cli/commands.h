// The subcommands of `ringtune`. Each Add*Command registers its options on the app and a
// callback that runs the command and stores its exit status in *status. Errors are thrown
// (ConfigError, UsageError, IoError) and turned into exit statuses by RunCli().
#pragma once

#include <exception>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "ringtune/objectives/simd.h"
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

class Distributor;
/// ringtune-mpi's ranks (CliRuntime), or null in ringtune.
Distributor* CliDistributor();
/// True where outputs are written and stdin is read: always in ringtune, on rank 0 in
/// ringtune-mpi.
bool IsWriter();
/// Runs `f` (the checks of the outputs, opening the journal) on the writing rank only, then
/// tells every rank how it went: the writer's exception propagates there, and the other ranks
/// throw an error with the same exit status (so every rank stops at the same point). Plain
/// f() in ringtune.
void OnWriter(const std::function<void()>& f);
/// The writer's `text` on every rank (text itself in ringtune).
std::string FromWriter(const std::string& text);
/// The exit status RunCli gives an exception (printing its message when `print`).
int StatusOfError(const std::exception_ptr& error, bool print);
/// `--ranks-per-run K` on the commands of ringtune-mpi (not registered in ringtune).
void AddRanksPerRunOption(CLI::App* cmd, int* ranks_per_run);
/// Sets the world's group size for independent runs (0: automatic); no-op in ringtune.
void ApplyRanksPerRun(int ranks_per_run);

/// `--digits N`: significant digits in the printed tables. The default is the table's
/// (*digits as given): kFullPrecision or kCompact (ringtune/report/report.h).
inline void AddDigitsOption(CLI::App* cmd, int* digits) {
  cmd->add_option("--digits", *digits,
                  *digits < 0 ? "Significant digits of the table's numbers, on a one-line header "
                                "(default: 6, units on a second header line, to fit 160 columns)"
                              : "Significant digits of the table's numbers (default: gains at "
                                "full precision, objectives with 6)")
      ->check(CLI::Range(1, 17));
}

/// `--simd auto|scalar|avx2|avx512` (tuner/cli/simd_option.cc): sets the width of every scenario
/// batch; a width the CPU lacks is refused with the widths it has.
void AddSimdOption(CLI::App* cmd, SimdWidth* out);

void AddSimulateCommand(CLI::App* app, int* status);
void AddPickCommand(CLI::App* app, int* status);
void AddConfigCommand(CLI::App* app, int* status);
/// The options tune and compare share.
struct SearchRunOptions {
  SimdWidth simd = SimdWidth::kAuto;  ///< --simd
  std::string config = "builtin:paper_tune";
  std::vector<std::string> sets;
  std::string out;
  int threads = 0;
  long budget = 0;  ///< 0: tuner.budget
  long seed = -1;   ///< -1: tuner.seed
  int ranks_per_run = 0;  ///< ringtune-mpi's --ranks-per-run (0: automatic)
};
/// Registers CONFIG, --set, --out, --threads, --budget and --seed (and, in ringtune-mpi,
/// --ranks-per-run).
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
/// ringtune html REPORT: a self-contained interactive page of a report (tuner/cli/cmd_html.cc).
void AddHtmlCommand(CLI::App* app, int* status);
void AddCompareCommand(CLI::App* app, int* status);
void AddSanityCommand(CLI::App* app, int* status);
/// ringtune sensitivity and ringtune verify (tuner/cli/cmd_sensitivity.cc).
void AddSensitivityCommand(CLI::App* app, int* status);
void AddVerifyCommand(CLI::App* app, int* status);
/// Draws a ringtune.sensitivity/1 report as a PNG at `png` (the plot script's sensitivity
/// figure, through a temporary directory next to it); IoError or UsageError on failure.
void PlotSensitivity(const nlohmann::json& report, const std::string& png);

/// evaluate and scenarios.
void AddEvaluateCommand(CLI::App* app, int* status);

struct Gains;
/// Parses "mu1=10,mu2=2,..." over `base`; UsageError on bad input.
Gains ParseGainsList(const std::string& text, const Gains& base);

}  // namespace ringtune

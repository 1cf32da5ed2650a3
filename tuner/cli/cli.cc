#include "tuner/cli/cli.h"

#include <CLI/CLI.hpp>
#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <thread>
#include <csignal>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "tuner/cli/commands.h"
#include "ringtune/config/config.h"
#include "ringtune/config/errors.h"
#include "ringtune/config/version.h"
#include "ringtune/eval/distributor.h"
#include "ringtune/tune/drivers.h"
#include "ringtune/tune/problem.h"

namespace ringtune {

namespace {

/// Set by the SIGINT, SIGTERM and SIGHUP handler; the library sees it through a StopToken.
std::atomic<bool> g_stop{false};
/// The signal that set g_stop.
std::atomic<int> g_signal{0};

extern "C" void OnStopSignal(int sig) {
  g_signal.store(sig);
  g_stop.store(true);
}

constexpr int kStopSignals[3] = {SIGINT, SIGTERM, SIGHUP};

}  // namespace

std::atomic<bool>& StopFlag() { return g_stop; }

StopSignals::StopSignals() {
  g_stop.store(false);
  g_signal.store(0);
  struct sigaction sa {};
  sa.sa_handler = OnStopSignal;
  sigemptyset(&sa.sa_mask);
  for (int i = 0; i < 3; ++i) sigaction(kStopSignals[i], &sa, &previous_[i]);
}

StopSignals::~StopSignals() {
  for (int i = 0; i < 3; ++i) sigaction(kStopSignals[i], &previous_[i], nullptr);
}

int StopSignals::Signal() { return g_signal.load(); }

const char* StopSignals::SignalName() {
  switch (g_signal.load()) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP";
    default: break;
  }
  return "a signal";
}

int StopSignals::ExitStatus() {
  const int sig = g_signal.load();
  return sig > 0 ? 128 + sig : kExitInterrupted;
}

long TestHoldAfter() {
  const char* v = std::getenv("RINGTUNE_TEST_HOLD_AFTER");
  if (v == nullptr) return -1;
  char* end = nullptr;
  const long n = std::strtol(v, &end, 10);
  return end != v && *end == '\0' && n >= 0 ? n : -1;
}

void HoldForASignal() {
  for (int i = 0; i < 12000 && !g_stop.load(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

std::string FreeReportPath(const std::string& base, const std::string& journal_suffix) {
  EnsureResultsDirectory();
  for (int n = 1; n < 1000; ++n) {
    const std::string out = base + (n == 1 ? "" : "-" + std::to_string(n)) + ".json";
    if (::access(out.c_str(), F_OK) == 0) continue;
    const int fd = ::open((out + journal_suffix).c_str(),
                          O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd >= 0) {
      ::close(fd);
      return out;
    }
    if (errno != EEXIST) return out;  // let the writability check report the real error
  }
  throw OutputError("no free default report name under " + base + "-N.json; use --out");
}

Progress::Progress(double every, std::string prefix)
    : tty_(isatty(fileno(stderr)) != 0), every_(every), prefix_(std::move(prefix)) {
  start_ = last_ = std::chrono::steady_clock::now();
}

void Progress::Stage(const std::string& prefix, long later) {
  Finish();
  prefix_ = prefix;
  later_ = later;
  fresh_before_ += fresh_;
  fresh_ = 0;
}

void Progress::Update(const TuningProblem& p) {
  const auto now = std::chrono::steady_clock::now();
  fresh_ = p.evaluations() - p.replayed();
  const double since = std::chrono::duration<double>(now - last_).count();
  const bool done = p.evaluations() >= p.budget();
  if (!done && since < (tty_ ? 0.25 : every_)) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const long fresh = fresh_before_ + fresh_;
  const double rate = fresh > 0 ? static_cast<double>(fresh) / elapsed : 0.0;
  const double eta = rate > 0 ? static_cast<double>(p.remaining() + later_) / rate : 0.0;
  long dominating = 0;
  std::vector<double> best(p.scales().size(), kInf);  // per objective, over the front
  for (const ArchiveEntry& e : p.archive().entries()) {
    if (!e.feasible) continue;
    if (Dominates(e.f, p.baseline().objectives)) ++dominating;
    const std::vector<double> n = p.Normalized(e.f);
    for (size_t i = 0; i < n.size(); ++i) best[i] = std::min(best[i], n[i]);
  }
  std::string best_text;
  for (double b : best) {
    best_text += (best_text.empty() ? "" : "/") +
                 (std::isfinite(b) ? fmt::format("{:.3g}", b) : std::string("-"));
  }
  const std::string line = fmt::format(
      "{}{}/{} evals ({} replayed), best/baseline {}, front {} ({} dominate the "
      "baseline), HV {:.4f}, {:.0f} evals/s, ETA {:.0f} s",
      prefix_, p.evaluations(), p.budget(), p.replayed(), best_text, p.archive().size(),
      dominating, p.Hypervolume(), rate, eta);
  if (tty_) {
    std::fprintf(stderr, "\r\033[K%s", line.c_str());
    drawn_ = true;
  } else {
    std::fprintf(stderr, "%s\n", line.c_str());
  }
  std::fflush(stderr);
}

void Progress::Finish() {
  if (tty_ && drawn_) std::fprintf(stderr, "\n");
  drawn_ = false;
}

void EnsureResultsDirectory() {
  struct stat st {};
  if (::stat("results", &st) == 0) return;  // a non-directory is refused by the path checks
  if (::mkdir("results", 0777) != 0 && errno != EEXIST) {
    throw IoError(std::string("cannot create the default output directory results/: ") +
                  std::strerror(errno) + " (use --out FILE)");
  }
}

std::vector<std::string> InputsOf(const std::string& source) {
  if (source.rfind("builtin:", 0) == 0) return {};
  return {source};
}

namespace {

size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

/// The candidate nearest to `word` (at most 2 edits, or a prefix of it), or "".
std::string Nearest(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  size_t best_d = 3;
  for (const std::string& c : candidates) {
    size_t d = EditDistance(word, c);
    if (d >= best_d && word.size() >= 3 && c.rfind(word, 0) == 0) d = 1;
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

/// The subcommand path of argv ("tune", "config show"), the App it names and the index of
/// the first argument after it.
CLI::App* SelectedCommand(CLI::App* app, int argc, char** argv, int* next) {
  CLI::App* cmd = app;
  int i = 1;
  while (i < argc) {
    const std::string a = argv[i];
    if (a.empty() || a[0] == '-') break;
    CLI::App* sub = nullptr;
    for (CLI::App* s : cmd->get_subcommands([](CLI::App*) { return true; })) {
      if (s->get_name() == a) sub = s;
    }
    if (sub == nullptr) break;
    cmd = sub;
    ++i;
  }
  *next = i;
  return cmd;
}

/// A did-you-mean hint for a mistyped subcommand or flag on this command line, or "".
std::string Suggestion(CLI::App* app, int argc, char** argv) {
  int next = 1;
  CLI::App* cmd = SelectedCommand(app, argc, argv, &next);
  std::vector<std::string> subs;
  for (CLI::App* s : cmd->get_subcommands([](CLI::App*) { return true; })) {
    subs.push_back(s->get_name());
  }
  if (next < argc && argv[next][0] != '-' && !subs.empty()) {
    const std::string word = argv[next];
    const std::string near = Nearest(word, subs);
    std::string list;
    for (const std::string& n : subs) list += (list.empty() ? "" : ", ") + n;
    return "'" + word + "' is not a ringtune command" +
           (near.empty() ? "" : "; did you mean '" + near + "'?") + " (commands: " + list + ")";
  }
  std::vector<std::string> flags;
  for (const CLI::Option* opt : cmd->get_options()) {
    for (const std::string& n : opt->get_lnames()) flags.push_back("--" + n);
  }
  for (int i = next; i < argc; ++i) {
    std::string a = argv[i];
    if (a.rfind("--", 0) != 0 || a.size() == 2) continue;
    a = a.substr(0, a.find('='));
    if (std::find(flags.begin(), flags.end(), a) != flags.end()) continue;
    const std::string near = Nearest(a, flags);
    if (!near.empty()) return "unknown option '" + a + "'; did you mean '" + near + "'?";
  }
  return "";
}

}  // namespace

namespace {
CliRuntime g_runtime;

/// A failure of the writing rank, passed on to the others (OnWriter): exit with its status.
struct RankError {
  int status;
};
}  // namespace

Distributor* CliDistributor() { return g_runtime.distributor; }

bool IsWriter() { return g_runtime.distributor == nullptr || g_runtime.distributor->rank() == 0; }

void AddRanksPerRunOption(CLI::App* cmd, int* ranks_per_run) {
  if (g_runtime.distributor == nullptr) return;
  cmd->add_option("--ranks-per-run", *ranks_per_run,
                  "MPI ranks per independent run (a compare family, a block of candidates); "
                  "default: as many groups as runs, the ranks split evenly")
      ->check(CLI::Range(1, 1 << 20));
}

void ApplyRanksPerRun(int ranks_per_run) {
  if (g_runtime.set_ranks_per_run) g_runtime.set_ranks_per_run(ranks_per_run);
}

int StatusOfError(const std::exception_ptr& error, bool print) {
  const char* program = g_runtime.program;
  auto say = [&](const std::string& text) {
    if (print) std::fprintf(stderr, "%s: %s\n", program, text.c_str());
  };
  try {
    std::rethrow_exception(error);
  } catch (const RankError& e) {
    return e.status;  // the writing rank printed the message
  } catch (const ConfigError& e) {
    say(std::string("config error: ") + e.what());
    return kExitUsage;
  } catch (const IoError& e) {
    say(e.what());
    return kExitFailure;
  } catch (const Error& e) {  // OutputError, ResumeError (a damaged journal too): refused as bad input
    say(e.what());
    return kExitUsage;
  } catch (const UsageError& e) {
    say(e.what());
    return kExitUsage;
  } catch (const std::exception& e) {
    say(std::string("internal error: ") + e.what());
    return kExitFailure;
  }
}

void OnWriter(const std::function<void()>& f) {
  Distributor* d = g_runtime.distributor;
  if (d == nullptr) {
    f();
    return;
  }
  if (d->rank() == 0) {
    try {
      f();
    } catch (...) {
      d->Broadcast(std::to_string(StatusOfError(std::current_exception(), false)));
      throw;
    }
    d->Broadcast("0");
    return;
  }
  const int status = std::stoi(d->Broadcast(""));
  if (status != 0) throw RankError{status};
}

std::string FromWriter(const std::string& text) {
  return g_runtime.distributor == nullptr ? text : g_runtime.distributor->Broadcast(text);
}

namespace {
std::string mpi_title(const CliRuntime& runtime) {
  return runtime.distributor == nullptr
             ? "ringtune: gain tuning for ring-formation flight control"
             : "ringtune-mpi: ringtune's evaluate, tune, compare and sanity over MPI ranks "
               "(results identical to ringtune's)";
}
}  // namespace

namespace {

/// Every option naming a file to read or write refuses an empty value: `--out ''` is a
/// mistake (a shell variable left empty), never a request for the default path.
void RefuseEmptyPaths(CLI::App* app) {
  for (CLI::App* sub : app->get_subcommands([](CLI::App*) { return true; })) {
    for (CLI::Option* opt : sub->get_options()) {
      for (const std::string& n : opt->get_lnames()) {
        if (n != "out" && n != "json" && n != "csv" && n != "junit" && n != "from-report") continue;
        opt->check(CLI::Validator(
            [](std::string& v) {
              return v.empty() ? std::string("an empty path (name a file)") : std::string();
            },
            "", "non-empty"));
      }
    }
    RefuseEmptyPaths(sub);
  }
}

}  // namespace

int RunCli(int argc, char** argv, const CliRuntime& runtime) {
  // One policy for the whole tool: a closed pipe is a failed write (EPIPE), never a death by
  // SIGPIPE. Writes to stdout are checked ("cannot write to stdout", exit 1); a failed write to
  // stderr (progress, warnings) is ignored, so a run still writes its report.
  std::signal(SIGPIPE, SIG_IGN);
  g_runtime = runtime;
  QuietCeresLogging();  // the CLI is glog's host: no log lines and no log files
  CLI::App app{mpi_title(runtime)};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(Version()) + " (" + GitHash() + ")");
  int status = kExitOk;
  // ringtune-mpi has the commands that evaluate batches; the others have nothing to share out.
  const bool mpi = runtime.distributor != nullptr;
  if (!mpi) AddSimulateCommand(&app, &status);
  AddEvaluateCommand(&app, &status);
  AddTuneCommand(&app, &status);
  if (!mpi) AddPlotCommand(&app, &status);
  if (!mpi) AddHtmlCommand(&app, &status);
  AddCompareCommand(&app, &status);
  AddSanityCommand(&app, &status);
  if (!mpi) AddPickCommand(&app, &status);
  if (!mpi) AddSensitivityCommand(&app, &status);
  if (!mpi) AddVerifyCommand(&app, &status);
  if (!mpi) AddConfigCommand(&app, &status);

  RefuseEmptyPaths(&app);
  try {
    errno = 0;
    app.parse(argc, argv);
    // Every command's stdout is checked: a full disk or a closed pipe is a failure, not a
    // silent success.
    if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
      std::fprintf(stderr, "%s: cannot write to stdout%s\n", g_runtime.program,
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
    // A mistyped command or option gets ringtune's own message alone: CLI11's text for the
    // same mistake ("A subcommand is required", "The following argument was not expected")
    // would only repeat it less clearly.
    const std::string hint = Suggestion(&app, argc, argv);
    std::fprintf(stderr, "%s: %s\nRun '%s --help' for usage.\n", g_runtime.program,
                 hint.empty() ? e.what() : hint.c_str(), g_runtime.program);
    return kExitUsage;
  } catch (...) {
    return StatusOfError(std::current_exception(), true);
  }
}

}  // namespace ringtune

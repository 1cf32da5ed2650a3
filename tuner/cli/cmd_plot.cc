// ringtune plot INPUT [INPUT ...] --out DIR
//
// Detects each INPUT's kind by its content (a simulate CSV, a simulate JSON, a Pareto report,
// a compare report or an evaluate report), then runs the matplotlib script the tool ships (tuner/plot/ringtune_plot.py)
// with posix_spawn: `PYTHON SCRIPT KIND --out DIR --unit METRIC=UNIT ... -- INPUT ...`.
//
// The script is looked for in this order: $RINGTUNE_PLOT_SCRIPT; <bin>/../share/ringtune/;
// next to the binary; the source tree's copy (compiled in). The interpreter: $RINGTUNE_PYTHON
// if set, else `python3` on PATH, then /usr/bin/python3. An interpreter whose matplotlib cannot
// be imported (the script exits 3) is skipped for the next one.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include "tuner/cli/cli.h"
#include "tuner/cli/commands.h"
#include "ringtune/config/io.h"
#include "ringtune/config/json.h"
#include "ringtune/eval/trace.h"

extern char** environ;

#ifndef RINGTUNE_PLOT_SCRIPT
#define RINGTUNE_PLOT_SCRIPT ""
#endif

namespace ringtune {

namespace {

constexpr const char* kScriptName = "ringtune_plot.py";
constexpr int kScriptNoMatplotlib = 3;  ///< the script's exit status when the import fails

enum class InputKind { kCsv, kSimulateJson, kPareto, kCompare, kEvaluate, kSensitivity };

const char* KindArg(InputKind k) {
  switch (k) {
    case InputKind::kCsv:
      return "csv";
    case InputKind::kSimulateJson:
      return "simulate";
    case InputKind::kPareto:
      return "pareto";
    case InputKind::kCompare:
      return "compare";
    case InputKind::kEvaluate:
      return "evaluate";
    case InputKind::kSensitivity:
      return "sensitivity";
  }
  return "?";
}

const char* KindName(InputKind k) {
  switch (k) {
    case InputKind::kCsv:
      return "a simulate CSV";
    case InputKind::kSimulateJson:
      return "a simulate JSON";
    case InputKind::kPareto:
      return "a Pareto report";
    case InputKind::kCompare:
      return "a compare report";
    case InputKind::kEvaluate:
      return "an evaluate report";
    case InputKind::kSensitivity:
      return "a sensitivity report";
  }
  return "?";
}

struct PlotOptions {
  std::vector<std::string> inputs;
  std::string out;
  bool quiet = false;  ///< the script's stdout (its "wrote" lines) to /dev/null
};

UsageError NotPlottable(const std::string& path, const std::string& why) {
  return UsageError(fmt::format(
      "plot: '{}' is not a simulate CSV, a Pareto report or a compare report ({})", path, why));
}

/// The largest INPUT plot reads: 256 MiB (a simulate CSV of 6e5 rows; a report is at most 64 MiB).
constexpr size_t kMaxPlotInputBytes = size_t{256} << 20;

/// The whole file, read with the bound; UsageError naming the path if it cannot be read.
std::string ReadInput(const std::string& path) {
  try {
    return ReadInputFile(path, fmt::format("plot: cannot read INPUT '{}': ", path),
                         kMaxPlotInputBytes);
  } catch (const ConfigError& e) {
    throw UsageError(e.what());
  }
}

/// Every entry of a front must be an object with gains and a number for each objective.
void CheckFront(const std::string& path, const nlohmann::json& front,
                const nlohmann::json& objectives, const std::string& where) {
  if (!front.is_array()) {
    throw UsageError(fmt::format("plot: '{}': {} must be an array of front points", path, where));
  }
  for (size_t i = 0; i < front.size(); ++i) {
    const nlohmann::json& p = front[i];
    bool ok = p.is_object() && p.contains("objectives") && p.at("objectives").is_object();
    for (size_t k = 0; ok && k < objectives.size(); ++k) {
      ok = objectives[k].is_string() && p.at("objectives").contains(objectives[k].get<std::string>()) &&
           p.at("objectives").at(objectives[k].get<std::string>()).is_number();
    }
    if (!ok) {
      throw UsageError(fmt::format(
          "plot: '{}': {}[{}] is not a front point (an object with a number in \"objectives\" "
          "for each objective)", path, where, i));
    }
  }
}

/// Every CSV row must have the header's 31 fields, each a number (nan and inf included: a
/// diverged run writes them).
void CheckCsvRows(const std::string& path, const std::string& text, size_t start) {
  const size_t columns = static_cast<size_t>(
      std::count(CsvHeader(), CsvHeader() + std::strlen(CsvHeader()), ',') + 1);
  long line_no = 1;
  while (start < text.size()) {
    ++line_no;
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string row = text.substr(start, end - start);
    start = end + 1;
    if (!row.empty() && row.back() == '\r') row.pop_back();
    if (row.find_first_not_of(" \t") == std::string::npos) continue;
    size_t fields = 0, pos = 0;
    for (;;) {
      const size_t comma = row.find(',', pos);
      const std::string field = row.substr(pos, comma == std::string::npos ? std::string::npos
                                                                              : comma - pos);
      ++fields;
      char* stop = nullptr;
      std::strtod(field.c_str(), &stop);
      if (field.empty() || stop != field.c_str() + field.size()) {
        throw UsageError(fmt::format("plot: '{}' line {}: field {} '{}' is not a number", path,
                                     line_no, fields, Clip(field, 40)));
      }
      if (comma == std::string::npos) break;
      pos = comma + 1;
    }
    if (fields != columns) {
      throw UsageError(fmt::format("plot: '{}' line {}: {} fields, expected {} (the header's)",
                                   path, line_no, fields, columns));
    }
  }
}

/// The kind of an input, from its text (read once, by ReadInput).
InputKind DetectKind(const std::string& path, const std::string& text) {
  const size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) throw NotPlottable(path, "the file is empty");

  if (text[first] == '{' || text[first] == '[') {
    nlohmann::json j;
    try {
      j = ParseJsonText(text, "plot: '" + path + "'");
    } catch (const JsonSyntaxError&) {
      throw NotPlottable(path, "not valid JSON");
    } catch (const ConfigError& e) {
      throw UsageError(e.what());  // a duplicate key, too deep, a NUL byte, a huge number
    }
    if (!j.is_object() || !j.contains("schema") || !j.at("schema").is_string()) {
      throw NotPlottable(path, "a JSON without a \"schema\" string");
    }
    const std::string schema = j.at("schema").get<std::string>();
    auto require_array = [&](const char* key, const char* what) {
      if (!j.contains(key) || !(j.at(key).is_array() || j.at(key).is_object()) ||
          j.at(key).empty()) {
        throw UsageError(fmt::format("plot: '{}' is {} without a non-empty \"{}\"", path, what,
                                     key));
      }
    };
    if (schema == "ringtune.simulate/1") return InputKind::kSimulateJson;
    if (schema == "ringtune.sensitivity/1") {
      require_array("gains", "a sensitivity report");
      return InputKind::kSensitivity;
    }
    if (schema == "ringtune.evaluate/1") {
      require_array("per_scenario", "an evaluate report");
      return InputKind::kEvaluate;
    }
    if (schema == "ringtune.pareto/1") {
      require_array("objectives", "a Pareto report");
      require_array("pareto", "a Pareto report");
      CheckFront(path, j.at("pareto"), j.at("objectives"), "pareto");
      return InputKind::kPareto;
    }
    if (schema == "ringtune.compare/1") {
      require_array("families", "a compare report");
      const nlohmann::json objectives =
          j.contains("objectives") && j.at("objectives").is_array() ? j.at("objectives")
                                                                     : nlohmann::json::array();
      // families: an array, or an object keyed by name; each family's front is "pareto" (or
      // "front").
      const nlohmann::json& families = j.at("families");
      size_t i = 0;
      for (auto it = families.begin(); it != families.end(); ++it, ++i) {
        const std::string where =
            families.is_object() ? "families." + Clip(it.key(), 40) : fmt::format("families[{}]", i);
        const nlohmann::json& f = it.value();
        const char* key = f.is_object() && f.contains("pareto") ? "pareto" : "front";
        if (!f.is_object() || !f.contains(key)) {
          throw UsageError(fmt::format(
              "plot: '{}' is a compare report whose {} is not a family (an object with "
              "\"pareto\")", path, where));
        }
        CheckFront(path, f.at(key), objectives, where + "." + key);
      }
      return InputKind::kCompare;
    }
    throw NotPlottable(path, fmt::format("its \"schema\" is \"{}\"", schema));
  }

  const size_t eol = text.find('\n');
  std::string header = text.substr(0, eol);
  if (!header.empty() && header.back() == '\r') header.pop_back();
  if (header != CsvHeader()) {
    throw NotPlottable(path, "neither JSON nor a CSV with the simulate --csv header");
  }
  if (eol == std::string::npos ||
      text.find_first_not_of(" \t\r\n", eol) == std::string::npos) {
    throw UsageError(fmt::format("plot: '{}' is a simulate CSV with no rows", path));
  }
  return InputKind::kCsv;
}

bool IsFile(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string ExecutableDir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

/// The script's path, or IoError listing where it was looked for.
std::string FindScript() {
  const char* env = std::getenv("RINGTUNE_PLOT_SCRIPT");
  if (env != nullptr && *env != '\0') {
    if (!IsFile(env)) {
      throw IoError(fmt::format("plot: RINGTUNE_PLOT_SCRIPT='{}' is not a file", env));
    }
    return env;
  }
  std::vector<std::string> candidates;
  const std::string dir = ExecutableDir();
  if (!dir.empty()) {
    candidates.push_back(dir + "/../share/ringtune/" + kScriptName);
    candidates.push_back(dir + "/" + kScriptName);
  }
  if (*RINGTUNE_PLOT_SCRIPT != '\0') candidates.push_back(RINGTUNE_PLOT_SCRIPT);
  std::string tried;
  for (const std::string& c : candidates) {
    if (IsFile(c)) return c;
    tried += (tried.empty() ? "" : ", ") + c;
  }
  throw IoError(fmt::format(
      "plot: cannot find the plotting script {} (looked in: {}); set RINGTUNE_PLOT_SCRIPT to its "
      "path",
      kScriptName, tried));
}

// --- signals while the script runs ------------------------------------------------------------
//
// SIGINT, SIGTERM and SIGHUP sent to ringtune while the script runs are forwarded to the script,
// ringtune waits for it to end, and then ends by the same signal (status 128 + signal): no
// script outlives the ringtune that started it.

constexpr int kForwarded[3] = {SIGINT, SIGTERM, SIGHUP};
volatile sig_atomic_t g_child = 0;   ///< the running script's pid, 0 when none
volatile sig_atomic_t g_signal = 0;  ///< the first forwarded signal received, 0 when none

extern "C" void ForwardSignal(int sig) {
  if (g_signal == 0) g_signal = sig;
  const pid_t child = static_cast<pid_t>(g_child);
  if (child > 0) ::kill(child, sig);
}

/// Installs ForwardSignal for the forwarded signals while alive; the previous actions after.
/// A signal ringtune was started with ignored (nohup's SIGHUP, a background job's SIGINT)
/// stays ignored, by ringtune and by the script.
class ForwardSignals {
 public:
  ForwardSignals() {
    sigemptyset(&forwarded_);
    struct sigaction sa {};
    sa.sa_handler = ForwardSignal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    for (int i = 0; i < 3; ++i) {
      sigaction(kForwarded[i], nullptr, &previous_[i]);
      if (previous_[i].sa_handler == SIG_IGN) continue;
      sigaction(kForwarded[i], &sa, nullptr);
      sigaddset(&forwarded_, kForwarded[i]);
    }
  }
  ~ForwardSignals() {
    for (int i = 0; i < 3; ++i) sigaction(kForwarded[i], &previous_[i], nullptr);
  }
  ForwardSignals(const ForwardSignals&) = delete;
  ForwardSignals& operator=(const ForwardSignals&) = delete;

  /// The signals forwarded (those not ignored).
  const sigset_t& forwarded() const { return forwarded_; }

 private:
  struct sigaction previous_[3];
  sigset_t forwarded_;
};

/// After the script ended: if a forwarded signal arrived, ends ringtune by it (the default
/// action, restored), as it would have ended without the script.
void EndBySignalIfReceived() {
  const int sig = g_signal;
  if (sig == 0) return;
  std::fflush(stdout);
  std::fflush(stderr);
  struct sigaction sa {};
  sa.sa_handler = SIG_DFL;
  sigemptyset(&sa.sa_mask);
  sigaction(sig, &sa, nullptr);
  ::raise(sig);
  std::_Exit(128 + sig);  // the signal is ignored by the caller's setup: the conventional status
}

/// Lines of the script's stderr that start with this are progress: shown at once, not kept.
constexpr const char* kProgressPrefix = "progress: ";

struct ChildResult {
  int spawn_error = 0;  ///< errno of a failed spawn (the interpreter was not found), else 0
  int status = -1;      ///< exit status, or 128 + signal
  std::string err;      ///< everything the child wrote to stderr
};

/// Runs argv[0] (searched on PATH if it has no '/') with stdout inherited (or, when `quiet`,
/// sent to /dev/null) and stderr captured.
ChildResult Run(const std::vector<std::string>& argv, bool quiet = false) {
  ChildResult r;
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    throw IoError(fmt::format("plot: pipe: {}", std::strerror(errno)));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDERR_FILENO);
  if (quiet) {
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  }
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  std::fflush(stdout);
  std::fflush(stderr);
  pid_t pid = -1;
  int rc = 0;
  int st = 0;
  {
    // The forwarded signals are blocked from before the spawn until the pid is recorded, so
    // that none arrives while the script runs with no one to forward it.
    sigset_t block, old;
    sigemptyset(&block);
    for (int sig : kForwarded) sigaddset(&block, sig);
    ForwardSignals forward;
    pthread_sigmask(SIG_BLOCK, &block, &old);
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    posix_spawnattr_setsigmask(&attr, &old);  // the script starts with the caller's mask
    // ... and with the forwarded signals at their default action (the handlers of ringtune
    // are not the script's), so that forwarding one ends it.
    posix_spawnattr_setsigdefault(&attr, &forward.forwarded());
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
    rc = ::posix_spawnp(&pid, args[0], &actions, &attr, args.data(), environ);
    posix_spawnattr_destroy(&attr);
    if (rc == 0) {
      g_child = pid;
      if (g_signal != 0) ::kill(pid, g_signal);
    }
    pthread_sigmask(SIG_SETMASK, &old, nullptr);
    posix_spawn_file_actions_destroy(&actions);
    ::close(fds[1]);
    if (rc != 0) {
      ::close(fds[0]);
      r.spawn_error = rc;
      EndBySignalIfReceived();
      return r;
    }
    char buf[4096];
    std::string pending;  // the part of the current line not yet classified
    auto take = [&](bool flush) {
      for (size_t eol; (eol = pending.find('\n')) != std::string::npos ||
                       (flush && !pending.empty());) {
        const size_t end = eol == std::string::npos ? pending.size() : eol + 1;
        const std::string line = pending.substr(0, end);
        pending.erase(0, end);
        if (line.rfind(kProgressPrefix, 0) == 0) {
          std::fputs(("ringtune: plot: " + line.substr(std::strlen(kProgressPrefix))).c_str(),
                     stderr);
          std::fflush(stderr);
        } else {
          r.err += line;
        }
      }
    };
    for (;;) {
      const ssize_t n = ::read(fds[0], buf, sizeof buf);
      if (n > 0) {
        pending.append(buf, static_cast<size_t>(n));
        take(false);
      } else if (n == 0 || errno != EINTR) {
        break;
      }
    }
    take(true);
    ::close(fds[0]);
    while (::waitpid(pid, &st, 0) < 0) {
      if (errno != EINTR) throw IoError(fmt::format("plot: waitpid: {}", std::strerror(errno)));
    }
    g_child = 0;
  }
  EndBySignalIfReceived();
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
  // An exec failure reported by the child itself (older posix_spawn implementations).
  if (r.status == 127 && r.err.empty()) r.spawn_error = ENOENT;
  return r;
}

std::string FirstLine(const std::string& s) {
  std::string line = s.substr(0, s.find('\n'));
  return line;
}

/// True if `dir` holds a non-empty PNG written at or after `since`.
bool WrotePng(const std::string& dir, std::filesystem::file_time_type since) {
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    if (e.path().extension() != ".png" || !e.is_regular_file(ec)) continue;
    const auto t = e.last_write_time(ec);
    if (!ec && t >= since - std::chrono::seconds(1) && e.file_size(ec) > 0) return true;
  }
  return false;
}

int RunPlot(const PlotOptions& o) {
  std::vector<InputKind> kinds;
  std::vector<std::string> texts;
  for (const std::string& in : o.inputs) {
    texts.push_back(ReadInput(in));
    kinds.push_back(DetectKind(in, texts.back()));
  }
  if (o.inputs.size() > 1) {
    for (size_t i = 0; i < kinds.size(); ++i) {
      if (kinds[i] != InputKind::kCsv) {
        throw UsageError(fmt::format(
            "plot: several INPUTs are overlaid only if they are all simulate CSVs; '{}' is {}",
            o.inputs[i], KindName(kinds[i])));
      }
    }
  }
  for (size_t i = 0; i < kinds.size(); ++i) {
    if (kinds[i] != InputKind::kCsv) continue;
    CheckCsvRows(o.inputs[i], texts[i], texts[i].find('\n') + 1);
  }
  const std::string script = FindScript();

  std::error_code ec;
  std::filesystem::create_directories(o.out, ec);
  if (!std::filesystem::is_directory(o.out)) {
    throw IoError(fmt::format("plot: cannot create directory '{}': {}", o.out,
                              ec ? ec.message() : std::string("not a directory")));
  }
  CheckWritable(o.out + "/" + "fig.png");

  std::vector<std::string> interpreters;
  const char* env = std::getenv("RINGTUNE_PYTHON");
  if (env != nullptr && *env != '\0') {
    struct stat st {};
    if (std::strchr(env, '/') != nullptr) {
      // (A missing file falls through to "python3 not found" below.)
      if (::stat(env, &st) == 0 && (!S_ISREG(st.st_mode) || ::access(env, X_OK) != 0)) {
        throw UsageError(fmt::format("plot: RINGTUNE_PYTHON='{}' is {}, not a python3 interpreter",
                                     Clip(env), S_ISDIR(st.st_mode) ? "a directory" : "not an executable file"));
      }
    }
    interpreters.push_back(env);
  } else {
    interpreters = {"python3", "/usr/bin/python3"};
  }
  // A DIR starting with '-' would be taken for an option: pass it as ./-DIR.
  const std::string out_arg = !o.out.empty() && o.out[0] == '-' ? "./" + o.out : o.out;
  std::vector<std::string> args = {"", script, KindArg(kinds[0]), "--out", out_arg};
  for (int i = 0; i < kNumMetrics; ++i) {
    args.push_back("--unit");
    args.push_back(MetricNames()[i] + "=" + MetricUnit(MetricNames()[i]));
  }
  args.push_back("--");
  for (const std::string& in : o.inputs) args.push_back(in);

  const std::filesystem::file_time_type started = std::filesystem::file_time_type::clock::now();
  std::string tried, no_matplotlib, import_error;
  for (const std::string& python : interpreters) {
    args[0] = python;
    const ChildResult r = Run(args, o.quiet);
    tried += (tried.empty() ? "" : ", ") + python;
    if (r.spawn_error != 0) continue;
    if (r.status == kScriptNoMatplotlib) {
      no_matplotlib += (no_matplotlib.empty() ? "" : ", ") + python;
      if (import_error.empty()) import_error = FirstLine(r.err);
      continue;
    }
    if (r.status != 0) {
      std::fprintf(stderr, "ringtune: plot: the plotting script failed (exit status %d):\n%s",
                   r.status, r.err.c_str());
      if (!r.err.empty() && r.err.back() != '\n') std::fputc('\n', stderr);
      return kExitFailure;
    }
    std::fputs(r.err.c_str(), stderr);  // the script's warnings, if any
    if (!WrotePng(o.out, started)) {
      std::fprintf(stderr,
                   "ringtune: plot: %s exited 0 but wrote no PNG into '%s' (is it a python3 "
                   "interpreter?)\n", python.c_str(), o.out.c_str());
      return kExitFailure;
    }
    return kExitOk;
  }
  if (!no_matplotlib.empty()) {
    std::fprintf(stderr,
                 "ringtune: plot: matplotlib cannot be imported by %s (%s); install it "
                 "(Debian: apt-get install python3-matplotlib), or set RINGTUNE_PYTHON to a "
                 "python3 that has it\n",
                 no_matplotlib.c_str(), import_error.c_str());
  } else {
    std::fprintf(stderr,
                 "ringtune: plot: python3 not found (tried %s); install python3 and matplotlib "
                 "(Debian: apt-get install python3 python3-matplotlib), or set RINGTUNE_PYTHON\n",
                 tried.c_str());
  }
  return kExitFailure;
}

}  // namespace

void PlotSensitivity(const nlohmann::json& report, const std::string& png) {
  const std::filesystem::path target(png);
  const std::filesystem::path parent =
      target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
  std::string templ = (parent / ".ringtune-plot-XXXXXX").string();
  if (::mkdtemp(templ.data()) == nullptr) {
    throw IoError(fmt::format("--plot: cannot create a temporary directory in '{}': {}",
                              parent.string(), std::strerror(errno)));
  }
  const std::string dir = templ;
  struct Cleanup {
    std::string dir;
    ~Cleanup() {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  } cleanup{dir};
  const std::string input = dir + "/sensitivity.json";
  WriteFileAtomic(input, report.dump(2) + "\n");
  PlotOptions o;
  o.inputs = {input};
  o.out = dir;
  o.quiet = true;
  if (RunPlot(o) != kExitOk) {
    throw IoError(fmt::format("--plot: '{}' was not drawn (the plotting failed: see above)", png));
  }
  CheckWritable(png, {}, "--plot");
  std::error_code ec;
  std::filesystem::rename(dir + "/sensitivity_tornado.png", target, ec);
  if (ec) {
    throw IoError(fmt::format("--plot: cannot write '{}': {}", png, ec.message()));
  }
}

void AddPlotCommand(CLI::App* app, int* status) {
  auto o = std::make_shared<PlotOptions>();
  CLI::App* cmd = app->add_subcommand(
      "plot", "Draw PNG figures of a simulate CSV/JSON, a Pareto report or a compare report");
  cmd->add_option("INPUT", o->inputs,
                  "simulate --csv file(s) (several are overlaid), a simulate --json file, a "
                  "tune report or a compare report")
      ->required();
  cmd->add_option("--out", o->out, "Directory for the PNGs (created if missing)")->required();
  cmd->footer(
      "The figures are drawn by ringtune_plot.py with matplotlib (python3-matplotlib). "
      "RINGTUNE_PLOT_SCRIPT overrides the script's path, RINGTUNE_PYTHON the interpreter.");
  cmd->callback([o, status]() { *status = RunPlot(*o); });
}

}  // namespace ringtune

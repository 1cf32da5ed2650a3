// peer_pagmo: pagmo2's multi-objective maco (MHACO) and ihs (improved harmony search) on
// ringtune's objectives, for bench/peer_hv.py. Standalone: no ringtune library; every fitness
// call is one line to a child `RINGTUNE evaluate CONFIG --stdin --threads 1 [--set K=V ...]`
// (one JSON object of gains in, one JSON result line out, as bench/peer_hv.py's Evaluator).
//
//   peer_pagmo --algorithm maco|ihs --budget N --out FILE --ringtune PATH --config PATH
//              [--pop P] [--ker K] [--seed S] [--set K=V ...] [--scales S1,S2,...]
//
// The search space is peer_hv.py's search_space(): the config's tuner.bounds of the gains not
// in tuner.fixed (a gain with min = max is held there, a gain without bounds keeps the
// config's value), searched in log coordinates where `log` is true; every other gain is the
// config's (tuner.fixed over gains). The config is read resolved, from
// `RINGTUNE config show CONFIG --resolved [--set ...]`.
//
// Fitness: the config's tuner.objectives from the result's aggregate (settled_fraction as the
// unsettled share 1 - settled/n, minimised, as ringtune does), each divided by its scale:
// --scales, or else the baseline's objectives (tuner.baseline over gains; 1 where that is 0),
// evaluated once before the search and not counted. The scales only matter to maco, whose
// archive ranks by hypervolume contributions with a reference point offset by a constant.
// Constraints (tuner.constraints) are not given to pagmo: maco and ihs take no constraints
// with several objectives. bench/peer_hv.py counts only the feasible evaluations.
//
// The run stops at exactly N fitness calls: the fitness throws once N were made, whether in
// the initial population or in evolve(). Every call is written to --out, in order, as one
// JSON line {"evaluation": i, "gains": {...}, "aggregate": {...}, "settled": s,
// "diverged": d, "wall_s": t} (t: seconds from the search's start to the end of evaluation i).
//
// Settings (pagmo 2.18's constructors):
//   maco: maco(gen, ker, q = 1, threshold = 1, n_gen_mark = 7, evalstop = 100000, focus = 0,
//         memory = false, seed), pagmo's defaults but for gen (enough generations for N) and
//         ker (--ker, <= --pop). Each generation evaluates --pop ants; nothing depends on gen,
//         so the first M evaluations of a run of budget N are those of a run of budget M.
//   ihs:  ihs(gen = N - pop, phmcr = 0.85, ppar_min = 0.35, ppar_max = 0.99, bw_min = 1e-5,
//         bw_max = 1, seed): pagmo's defaults but for gen, one evaluation per generation. The
//         pitch rate and bandwidth schedules run over gen, so a run is planned by its budget.
// The initial population is pagmo's: uniform in the bounds (log coordinates where log), from
// --seed; the algorithm's seed is --seed too.
#include <fcntl.h>
#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/ihs.hpp>
#include <pagmo/algorithms/maco.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/types.hpp>

namespace {

using nlohmann::json;

const char* const kGains[] = {"mu1", "mu2", "k", "k2", "k3", "vref_max"};

/// Thrown by the fitness once the budget is spent: ends the population's construction or
/// evolve() wherever it is.
struct BudgetSpent {};

std::string ErrnoText(const std::string& what) { return what + ": " + std::strerror(errno); }

std::vector<char*> Argv(std::vector<std::string>& args) {
  std::vector<char*> v;
  for (std::string& a : args) v.push_back(a.data());
  v.push_back(nullptr);
  return v;
}

/// Runs argv to its end with stdin from /dev/null and returns its stdout; throws if it
/// cannot be run or exits non-zero (its stderr passes through).
std::string Capture(std::vector<std::string> args) {
  int out[2];
  if (pipe2(out, O_CLOEXEC) != 0) throw std::runtime_error(ErrnoText("pipe"));
  std::vector<char*> argv = Argv(args);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(ErrnoText("fork"));
  if (pid == 0) {
    const int null = open("/dev/null", O_RDONLY);
    if (null < 0 || dup2(null, 0) < 0 || dup2(out[1], 1) < 0) _exit(127);
    execv(argv[0], argv.data());
    std::fprintf(stderr, "peer_pagmo: cannot run %s: %s\n", argv[0], std::strerror(errno));
    _exit(127);
  }
  close(out[1]);
  std::string text;
  char buf[65536];
  for (;;) {
    const ssize_t n = read(out[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw std::runtime_error(ErrnoText("read"));
    if (n == 0) break;
    text.append(buf, static_cast<size_t>(n));
  }
  close(out[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error(ErrnoText("waitpid"));
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw std::runtime_error(args[0] + " " + args[1] + " failed (status " +
                             std::to_string(status) + ")");
  }
  return text;
}

/// One `ringtune evaluate CONFIG --stdin` child: a line of gains in, a result line out.
class Child {
 public:
  explicit Child(std::vector<std::string> args) {
    int to[2], from[2];
    if (pipe2(to, O_CLOEXEC) != 0 || pipe2(from, O_CLOEXEC) != 0) {
      throw std::runtime_error(ErrnoText("pipe"));
    }
    std::vector<char*> argv = Argv(args);
    pid_ = fork();
    if (pid_ < 0) throw std::runtime_error(ErrnoText("fork"));
    if (pid_ == 0) {
      if (dup2(to[0], 0) < 0 || dup2(from[1], 1) < 0) _exit(127);
      execv(argv[0], argv.data());
      std::fprintf(stderr, "peer_pagmo: cannot run %s: %s\n", argv[0], std::strerror(errno));
      _exit(127);
    }
    close(to[0]);
    close(from[1]);
    to_ = to[1];
    from_ = from[0];
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child() { Close(); }

  /// Sends one line and returns the child's answer line (without its '\n').
  std::string Request(const std::string& line) {
    const std::string text = line + "\n";
    size_t done = 0;
    while (done < text.size()) {
      const ssize_t n = write(to_, text.data() + done, text.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) throw std::runtime_error(ErrnoText("write to ringtune evaluate --stdin"));
      done += static_cast<size_t>(n);
    }
    for (;;) {
      const size_t eol = buf_.find('\n');
      if (eol != std::string::npos) {
        std::string answer = buf_.substr(0, eol);
        buf_.erase(0, eol + 1);
        return answer;
      }
      char chunk[65536];
      const ssize_t n = read(from_, chunk, sizeof chunk);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) throw std::runtime_error(ErrnoText("read from ringtune evaluate --stdin"));
      if (n == 0) throw std::runtime_error("ringtune evaluate --stdin ended");
      buf_.append(chunk, static_cast<size_t>(n));
    }
  }

  /// Closes the child's stdin and waits for it; its exit status (0 when already closed).
  int Close() {
    if (pid_ <= 0) return 0;
    close(to_);
    close(from_);
    int status = 0;
    while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
    return status;
  }

 private:
  pid_t pid_ = -1;
  int to_ = -1, from_ = -1;
  std::string buf_;
};

struct Dimension {
  std::string gain;
  double lo, hi;
  bool log;
};

struct Options {
  std::string algorithm = "maco", ringtune, config, out;
  unsigned pop = 40, ker = 40, seed = 1;
  long budget = 0;
  std::vector<std::string> sets;
  std::vector<double> scales;
};

/// The search: the child, the space, the counter and the output file. Shared by every copy
/// of the problem that pagmo makes.
class Session {
 public:
  Session(const Options& o, const json& resolved, long scenarios)
      : o_(o), scenarios_(scenarios), child_(ChildArgs(o)), out_(o.out, std::ios::trunc) {
    if (!out_) throw std::runtime_error("cannot write " + o.out);
    const json& t = resolved.at("tuner");
    objectives_ = t.at("objectives").get<std::vector<std::string>>();
    // search_space() of bench/peer_hv.py.
    fixed_ = resolved.at("gains");
    const json tfixed = t.value("fixed", json::object());
    for (auto it = tfixed.begin(); it != tfixed.end(); ++it) fixed_[it.key()] = it.value();
    const json bounds = t.value("bounds", json::object());
    for (const char* g : kGains) {
      if (tfixed.contains(g) || !bounds.contains(g)) continue;
      const json& b = bounds.at(g);
      const double lo = b.at("min").get<double>(), hi = b.at("max").get<double>();
      if (lo == hi) {
        fixed_[g] = lo;
        continue;
      }
      const bool log = b.value("log", false);
      if (log && !(lo > 0.0)) throw std::runtime_error(std::string("log bounds of ") + g + " need min > 0");
      space_.push_back({g, lo, hi, log});
      fixed_.erase(g);
    }
    if (space_.empty()) throw std::runtime_error("the config searches no gain");
    baseline_ = resolved.at("gains");
    const json tb = t.value("baseline", json::object());
    for (auto it = tb.begin(); it != tb.end(); ++it) baseline_[it.key()] = it.value();
  }

  const std::vector<Dimension>& space() const { return space_; }
  size_t objective_count() const { return objectives_.size(); }
  long evaluations() const { return count_; }

  /// The scales: the baseline's objectives (1 where 0), one uncounted evaluation.
  void SetScales(const std::vector<double>& given) {
    if (!given.empty()) {
      if (given.size() != objectives_.size()) {
        throw std::runtime_error("--scales needs " + std::to_string(objectives_.size()) + " values");
      }
      scales_ = given;
      return;
    }
    const json r = Evaluate(baseline_);
    scales_.clear();
    for (double v : Objectives(r)) scales_.push_back(v > 0.0 ? v : 1.0);
  }

  void Start() { t0_ = std::chrono::steady_clock::now(); }

  pagmo::vector_double Fitness(const pagmo::vector_double& x) {
    if (count_ >= o_.budget) throw BudgetSpent{};
    json gains = fixed_;
    for (size_t i = 0; i < space_.size(); ++i) {
      const Dimension& d = space_[i];
      if (!std::isfinite(x[i])) throw std::runtime_error("pagmo proposed a non-finite point");
      double v = d.log ? std::exp(x[i]) : x[i];
      v = std::min(std::max(v, d.lo), d.hi);
      gains[d.gain] = v;
    }
    const json r = Evaluate(gains);
    ++count_;
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    json record = {{"evaluation", count_}, {"gains", gains}, {"aggregate", r.at("aggregate")},
                   {"settled", r.at("settled")}, {"diverged", r.at("diverged")},
                   {"wall_s", wall}};
    out_ << record.dump() << '\n';
    out_.flush();
    if (!out_) throw std::runtime_error("cannot write " + o_.out);
    pagmo::vector_double f = Objectives(r);
    for (size_t i = 0; i < f.size(); ++i) f[i] /= scales_[i];
    return f;
  }

  int Finish() {
    out_.close();
    return child_.Close();
  }

 private:
  static std::vector<std::string> ChildArgs(const Options& o) {
    std::vector<std::string> a = {o.ringtune, "evaluate", o.config, "--stdin", "--threads", "1"};
    for (const std::string& s : o.sets) {
      a.push_back("--set");
      a.push_back(s);
    }
    return a;
  }

  json Evaluate(const json& gains) {
    const json r = json::parse(child_.Request(gains.dump()));
    if (r.contains("error")) throw std::runtime_error("ringtune: " + r.at("error").get<std::string>());
    return r;
  }

  std::vector<double> Objectives(const json& r) const {
    std::vector<double> f;
    for (const std::string& name : objectives_) {
      if (name == "settled_fraction") {
        f.push_back(1.0 - r.at("settled").get<double>() / static_cast<double>(scenarios_));
      } else {
        f.push_back(r.at("aggregate").at(name).get<double>());
      }
    }
    return f;
  }

  Options o_;
  long scenarios_;
  Child child_;
  std::ofstream out_;
  std::vector<std::string> objectives_;
  std::vector<Dimension> space_;
  json fixed_, baseline_;
  std::vector<double> scales_;
  long count_ = 0;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
};

/// The pagmo problem (a user-defined problem): copies share the session.
struct RingtuneProblem {
  std::shared_ptr<Session> session;

  pagmo::vector_double fitness(const pagmo::vector_double& x) const { return session->Fitness(x); }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    pagmo::vector_double lb, ub;
    for (const Dimension& d : session->space()) {
      lb.push_back(d.log ? std::log(d.lo) : d.lo);
      ub.push_back(d.log ? std::log(d.hi) : d.hi);
    }
    return {lb, ub};
  }
  pagmo::vector_double::size_type get_nobj() const { return session->objective_count(); }
  std::string get_name() const { return "ringtune evaluate --stdin"; }
};

/// The number of scenarios in the batch (for settled_fraction), from `evaluate --json`.
long ScenarioCount(const Options& o) {
  char dir[] = "/tmp/peer_pagmo.XXXXXX";
  if (mkdtemp(dir) == nullptr) throw std::runtime_error(ErrnoText("mkdtemp"));
  const std::string file = std::string(dir) + "/e.json";
  std::vector<std::string> a = {o.ringtune, "evaluate", o.config, "--gains", "{}", "--threads", "1",
                                "--json", file};
  for (const std::string& s : o.sets) {
    a.push_back("--set");
    a.push_back(s);
  }
  Capture(a);
  std::ifstream in(file);
  const json e = json::parse(in);
  std::remove(file.c_str());
  rmdir(dir);
  return static_cast<long>(e.at("per_scenario").size());
}

[[noreturn]] void Usage(const std::string& why) {
  std::fprintf(stderr,
               "peer_pagmo: %s\nusage: peer_pagmo --algorithm maco|ihs --budget N --out FILE "
               "--ringtune PATH --config PATH [--pop P] [--ker K] [--seed S] [--set K=V ...] "
               "[--scales S1,S2,...]\n",
               why.c_str());
  std::exit(2);
}

unsigned long ParseCount(const std::string& opt, const std::string& v, unsigned long min) {
  char* end = nullptr;
  errno = 0;
  const unsigned long n = std::strtoul(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || errno != 0 || v[0] == '-' || n < min || n > 0xffffffffUL) {
    Usage(opt + ": '" + v + "' is not an integer >= " + std::to_string(min));
  }
  return n;
}

Options Parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) Usage(a + " needs a value");
      return argv[++i];
    };
    if (a == "--algorithm") {
      o.algorithm = value();
    } else if (a == "--pop") {
      o.pop = static_cast<unsigned>(ParseCount(a, value(), 1));
    } else if (a == "--ker") {
      o.ker = static_cast<unsigned>(ParseCount(a, value(), 2));
    } else if (a == "--seed") {
      o.seed = static_cast<unsigned>(ParseCount(a, value(), 0));
    } else if (a == "--budget") {
      o.budget = static_cast<long>(ParseCount(a, value(), 1));
    } else if (a == "--ringtune") {
      o.ringtune = value();
    } else if (a == "--config") {
      o.config = value();
    } else if (a == "--out") {
      o.out = value();
    } else if (a == "--set") {
      o.sets.push_back(value());
    } else if (a == "--scales") {
      std::stringstream ss(value());
      std::string item;
      while (std::getline(ss, item, ',')) {
        char* end = nullptr;
        const double s = std::strtod(item.c_str(), &end);
        if (item.empty() || *end != '\0' || !(s > 0.0) || !std::isfinite(s)) {
          Usage("--scales: '" + item + "' is not a positive number");
        }
        o.scales.push_back(s);
      }
    } else if (a == "--help" || a == "-h") {
      Usage("pagmo2's maco and ihs on ringtune evaluate --stdin");
    } else {
      Usage("unknown option '" + a + "'");
    }
  }
  if (o.algorithm != "maco" && o.algorithm != "ihs") Usage("--algorithm must be maco or ihs");
  if (o.budget <= 0) Usage("--budget N is required");
  if (o.ringtune.empty() || o.config.empty() || o.out.empty()) {
    Usage("--ringtune, --config and --out are required");
  }
  if (o.algorithm == "maco" && o.ker > o.pop) Usage("--ker must be <= --pop (pagmo's maco)");
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = Parse(argc, argv);
  signal(SIGPIPE, SIG_IGN);  // a dead child is an EPIPE, reported, not a silent exit
  try {
    std::vector<std::string> show = {o.ringtune, "config", "show", o.config, "--resolved"};
    for (const std::string& s : o.sets) {
      show.push_back("--set");
      show.push_back(s);
    }
    const json resolved = json::parse(Capture(show));
    const auto objectives = resolved.at("tuner").at("objectives").get<std::vector<std::string>>();
    bool need_count = false;
    for (const std::string& n : objectives) need_count = need_count || n == "settled_fraction";
    if (objectives.size() < 2) throw std::runtime_error("maco and ihs need 2 or more objectives");
    const long scenarios = need_count ? ScenarioCount(o) : 0;

    auto session = std::make_shared<Session>(o, resolved, scenarios);
    session->SetScales(o.scales);
    session->Start();
    const auto pop_size = static_cast<pagmo::population::size_type>(o.pop);
    const long budget = o.budget;
    try {
      pagmo::problem prob{RingtuneProblem{session}};
      pagmo::population pop{prob, pop_size, o.seed};
      if (o.algorithm == "maco") {
        const long left = budget - static_cast<long>(o.pop);
        const auto gen = static_cast<unsigned>(left / o.pop + 2);  // more than enough
        pagmo::algorithm algo{pagmo::maco(gen, o.ker, 1.0, 1u, 7u, 100000u, 0.0, false, o.seed)};
        // maco ends early only by its evalstop (100000 generations without a change of the
        // ideal point); evolve again, from its archive, until the budget is spent.
        while (session->evaluations() < budget) pop = algo.evolve(pop);
      } else {
        const long left = budget - static_cast<long>(o.pop);
        if (left > 0) {
          pagmo::algorithm algo{
              pagmo::ihs(static_cast<unsigned>(left), 0.85, 0.35, 0.99, 1e-5, 1.0, o.seed)};
          pop = algo.evolve(pop);
        }
      }
    } catch (const BudgetSpent&) {
    }
    const long made = session->evaluations();
    const int status = session->Finish();
    if (status != 0) {
      std::fprintf(stderr, "peer_pagmo: ringtune evaluate --stdin exited with status %d\n", status);
      return 1;
    }
    if (made != budget) {
      std::fprintf(stderr, "peer_pagmo: %ld evaluations made, budget %ld\n", made, budget);
      return 1;
    }
    std::fprintf(stderr, "peer_pagmo: %s pop %u%s seed %u: %ld evaluations -> %s\n",
                 o.algorithm.c_str(), o.pop,
                 o.algorithm == "maco" ? (" ker " + std::to_string(o.ker)).c_str() : "", o.seed,
                 made, o.out.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "peer_pagmo: %s\n", e.what());
    return 1;
  }
  return 0;
}

#!/usr/bin/python3
"""Search quality against peers at an equal budget: hypervolume of ringtune's front and of
Optuna's NSGA-II (and, optionally, Optuna's TPE, uniform random search and pagmo2's maco and
ihs), all in one normalisation.

A peer is run once per seed at the largest budget, and its figure at budget N is the
hypervolume of its first N evaluations: neither Optuna's samplers, the random stream nor
pagmo's maco know the total, so that prefix is exactly what a run of budget N evaluates.
ringtune is run at each budget, since it plans its search by the budget, and so is pagmo's
ihs, whose pitch-rate and bandwidth schedules run over its generations (the budget).

pagmo2's peers run through bench/peer_pagmo (--pagmo PATH; the optional CMake target
peer_pagmo, built when Debian's libpagmo-dev is installed), which drives its own
`ringtune evaluate --stdin --threads 1` and writes every evaluation:
  maco    pagmo's maco (MHACO), population 40, kernel (solution archive) 40;
  maco63  maco, population 63, kernel 63 (pagmo's default kernel, which must be <= the
          population);
  ihs     pagmo's ihs with its default settings (phmcr 0.85, ppar 0.35 to 0.99, bandwidth 1
          to 1e-5) and generations = budget - population; population 20 (pagmo has no default
          population size; 20 is that of pagmo's own ihs tests).
pagmo's objectives are divided by the same scales as the hypervolume's (below), which only
matters to maco (its archive's hypervolume contributions use a reference point offset by a
constant).

Every method evaluates gains with the same ringtune binary over the same batch: ringtune
through `tune`, the peers through one long-lived `ringtune evaluate CONFIG --stdin` (one JSON
line of gains in, one result line out). The search space is the config's: tuner.bounds (log
where log), tuner.fixed and the config's gains for the rest.

Normalisation (ringtune's own, see the README's tuning section): objective i is divided by the
baseline gains' value of it on the batch (1 where that is 0); the hypervolume is exact (WFG),
with reference point 1.1 in every coordinate, over the points that are strictly inside the box.
settled_fraction, as an objective, is the unsettled share 1 - settled_fraction, as in ringtune.

Constraints (tuner.constraints) count the same for every method: a point enters the
hypervolume only if it satisfies every constraint (min <= value <= max, on the aggregate or on
settled_fraction), as ringtune's report counts only its feasible front points. The peers'
searches do not see the constraints (the figures count each peer's feasible evaluations).

    /usr/bin/python3 bench/peer_hv.py --ringtune build/bin/ringtune \
        --budgets 200 400 800 --seeds 1 2 3 [--methods ringtune nsga2 random tpe maco maco63 ihs] \
        [--pagmo build/bin/peer_pagmo] [--json OUT]

Needs Debian's python3-optuna (3.1) and python3-numpy. Prints a table (per-seed values, median,
worst) and, with --json, writes every figure.
"""

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

try:
    import optuna
    from optuna._hypervolume import WFG
except ImportError as e:  # pragma: no cover - reported to the user
    sys.exit("peer_hv.py: needs Debian's python3-optuna (apt-get install python3-optuna): %s" % e)

GAINS = ["mu1", "mu2", "k", "k2", "k3", "vref_max"]
REFERENCE = 1.1
SETTLED_FRACTION = "settled_fraction"
# pagmo's methods: (bench/peer_pagmo --algorithm, population, kernel or None).
PAGMO_METHODS = {"maco": ("maco", 40, 40), "maco63": ("maco", 63, 63), "ihs": ("ihs", 20, None)}


class Evaluator:
    """One `ringtune evaluate CONFIG --stdin` process: gains dict -> aggregate dict."""

    def __init__(self, ringtune, config, sets, threads):
        args = [ringtune, "evaluate", config, "--stdin", "--threads", str(threads)]
        for s in sets:
            args += ["--set", s]
        self.proc = subprocess.Popen(args, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                     text=True, bufsize=1)
        self.count = 0

    def __call__(self, gains):
        return self.result(gains)["aggregate"]

    def result(self, gains):
        """The whole result line: aggregate, settled and diverged counts."""
        self.proc.stdin.write(json.dumps(gains) + "\n")
        self.proc.stdin.flush()
        line = self.proc.stdout.readline()
        if not line:
            raise RuntimeError("ringtune evaluate --stdin ended")
        result = json.loads(line)
        if "error" in result:
            raise RuntimeError(result["error"])
        self.count += 1
        return result

    def close(self):
        self.proc.stdin.close()
        self.proc.wait()


def resolved_config(ringtune, config, sets):
    """The resolved config and the batch's scenario count, from `evaluate --json`."""
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "e.json")
        args = [ringtune, "evaluate", config, "--gains", "mu1=1", "--json", out]
        for s in sets:
            args += ["--set", s]
        subprocess.run(args, check=True, stdout=subprocess.DEVNULL)
        with open(out) as f:
            e = json.load(f)
    return e["config"], len(e["per_scenario"])


def search_space(resolved):
    """[(name, lo, hi, log)] of the searched gains, and the fixed part of every point."""
    t = resolved["tuner"]
    fixed = {g: v for g, v in resolved["gains"].items()}
    fixed.update(t.get("fixed", {}))
    space = []
    for g in GAINS:
        if g in t.get("fixed", {}):
            continue
        b = t.get("bounds", {}).get(g)
        if b is None:
            continue
        if b["min"] == b["max"]:
            fixed[g] = b["min"]
            continue
        space.append((g, float(b["min"]), float(b["max"]), bool(b.get("log", False))))
        fixed.pop(g, None)
    return space, fixed


def normalised_hv(points, scales):
    """Exact hypervolume of the points (objective vectors) divided by the scales."""
    ref = np.full(len(scales), REFERENCE)
    used = [np.asarray(p, dtype=float) / scales for p in points]
    used = [p for p in used if np.all(p < ref)]
    if not used:
        return 0.0
    pts = np.unique(np.vstack(used), axis=0)
    # Only the non-dominated points add volume; dropping the rest first keeps WFG fast.
    keep = [i for i in range(len(pts))
            if not np.any(np.all(pts <= pts[i], axis=1) & np.any(pts < pts[i], axis=1))]
    return float(WFG().compute(pts[keep], ref))


def metric_value(result, name, scenarios):
    """An aggregated metric of a result line, or settled_fraction (settled / scenarios)."""
    if name == SETTLED_FRACTION:
        return result["settled"] / scenarios
    return float(result["aggregate"][name])


def objectives_of(result, names, scenarios):
    """The minimised objectives of a result line (settled_fraction as 1 - settled_fraction)."""
    return [1.0 - metric_value(result, n, scenarios) if n == SETTLED_FRACTION
            else metric_value(result, n, scenarios) for n in names]


def feasible(result, constraints, scenarios):
    """True if the result line meets every constraint: ringtune's rule (a positive relative
    excess over max or under min is a violation, see Scoring::Excess)."""
    for c in constraints:
        v = metric_value(result, c["metric"], scenarios)
        if c.get("max") is not None and v > c["max"]:
            return False
        if c.get("min") is not None and v < c["min"]:
            return False
    return True


class Problem:
    """What every method is scored by: objective names, scales, constraints, batch size."""

    def __init__(self, names, scales, constraints, scenarios):
        self.names, self.scales = names, scales
        self.constraints, self.scenarios = constraints, scenarios

    def score(self, result):
        """(objectives, feasible) of one result line."""
        return (objectives_of(result, self.names, self.scenarios),
                feasible(result, self.constraints, self.scenarios))


def run_ringtune(args, budget, seed, problem):
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "r.json")
        cmd = [args.ringtune, "tune", args.config, "--budget", str(budget), "--seed", str(seed),
               "--threads", str(args.threads), "--out", out]
        for s in args.set:
            cmd += ["--set", s]
        t0 = time.time()
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        wall = time.time() - t0
        with open(out) as f:
            report = json.load(f)
    # The report's hypervolume counts its feasible front points only, as this script does.
    front = [p for p in report["pareto"] if p["feasible"]]
    if args.report_hv:  # quick comparisons of ringtune settings: skip the cross-check
        return {"hv": report["hypervolume"]["value"], "evaluations": report["evaluations"],
                "wall_s": wall, "feasible_front": len(front)}
    # A report shows settled_fraction itself; the hypervolume's is the unsettled share.
    points = [[1.0 - float(p["objectives"][n]) if n == SETTLED_FRACTION
               else float(p["objectives"][n]) for n in problem.names] for p in front]
    hv = normalised_hv(points, problem.scales)
    # The report's own figure, in the same normalisation: a check of this script.
    if abs(hv - report["hypervolume"]["value"]) > 1e-9 * max(1.0, hv):
        sys.exit("peer_hv.py: the recomputed HV %.9g differs from the report's %.9g: the two "
                 "normalisations disagree" % (hv, report["hypervolume"]["value"]))
    return {"hv": hv, "evaluations": report["evaluations"], "wall_s": wall,
            "feasible_front": len(front)}


def prefix_results(points, stamps, budgets, scales, ok=None):
    """A peer's figures at every budget from one run of the largest: its first N points are
    exactly what a run of budget N would have evaluated (neither the samplers nor the random
    stream know the total). ok[i]: point i meets the constraints (only those count)."""
    ok = ok if ok is not None else [True] * len(points)
    return {b: {"hv": normalised_hv([p for p, f in zip(points[:b], ok[:b]) if f], scales),
                "evaluations": min(b, len(points)), "feasible": sum(ok[:b]),
                "wall_s": stamps[min(b, len(stamps)) - 1] if stamps else 0.0} for b in budgets}


def run_optuna(args, sampler, budgets, problem, space, fixed):
    evaluate = Evaluator(args.ringtune, args.config, args.set, args.threads)
    points, ok, stamps = [], [], []
    t0 = time.time()

    def objective(trial):
        gains = dict(fixed)
        for g, lo, hi, log in space:
            gains[g] = trial.suggest_float(g, lo, hi, log=log)
        f, fits = problem.score(evaluate.result(gains))
        points.append(f)
        ok.append(fits)
        stamps.append(time.time() - t0)  # wall time to this evaluation, sampler included
        return f

    study = optuna.create_study(directions=["minimize"] * len(problem.names), sampler=sampler)
    study.optimize(objective, n_trials=max(budgets))
    evaluate.close()
    return prefix_results(points, stamps, budgets, problem.scales, ok)


def run_random(args, budgets, seed, problem, space, fixed):
    evaluate = Evaluator(args.ringtune, args.config, args.set, args.threads)
    rng = np.random.default_rng(seed)
    points, ok, stamps = [], [], []
    t0 = time.time()
    for _ in range(max(budgets)):
        gains = dict(fixed)
        for g, lo, hi, log in space:
            u = rng.random()
            gains[g] = math.exp(math.log(lo) + u * (math.log(hi) - math.log(lo))) if log \
                else lo + u * (hi - lo)
        f, fits = problem.score(evaluate.result(gains))
        points.append(f)
        ok.append(fits)
        stamps.append(time.time() - t0)
    evaluate.close()
    return prefix_results(points, stamps, budgets, problem.scales, ok)


def run_pagmo_once(args, method, budget, seed, problem):
    """One bench/peer_pagmo run of `budget` evaluations: (points, ok, stamps, wall)."""
    algorithm, pop, ker = PAGMO_METHODS[method]
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "p.jsonl")
        cmd = [args.pagmo, "--algorithm", algorithm, "--pop", str(pop), "--seed", str(seed),
               "--budget", str(budget), "--ringtune", args.ringtune, "--config", args.config,
               "--out", out, "--scales", ",".join(repr(float(s)) for s in problem.scales)]
        if ker is not None:
            cmd += ["--ker", str(ker)]
        for s in args.set:
            cmd += ["--set", s]
        t0 = time.time()
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        wall = time.time() - t0
        with open(out) as f:
            records = [json.loads(line) for line in f]
    if len(records) != budget:
        sys.exit("peer_hv.py: %s made %d evaluations, not %d" % (method, len(records), budget))
    scored = [problem.score(r) for r in records]
    return ([f for f, _ in scored], [fits for _, fits in scored],
            [r["wall_s"] for r in records], wall)


def run_pagmo(args, method, budgets, seed, problem):
    if method != "ihs":  # maco does not know the total: prefixes of one run
        points, ok, stamps, _ = run_pagmo_once(args, method, max(budgets), seed, problem)
        return prefix_results(points, stamps, budgets, problem.scales, ok)
    by_budget = {}  # ihs plans its schedules by the budget: one run per budget
    for b in budgets:
        points, ok, stamps, wall = run_pagmo_once(args, method, b, seed, problem)
        r = prefix_results(points, stamps, [b], problem.scales, ok)[b]
        r["wall_s"] = wall
        by_budget[b] = r
    return by_budget


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--ringtune", default="build/bin/ringtune")
    p.add_argument("--config", default="builtin:paper_tune")
    p.add_argument("--set", action="append", default=[], metavar="PATH=VALUE")
    p.add_argument("--budgets", type=int, nargs="+", default=[200, 400, 800])
    p.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    p.add_argument("--methods", nargs="+", default=["ringtune", "nsga2", "random"],
                   choices=["ringtune", "nsga2", "random", "tpe"] + list(PAGMO_METHODS))
    p.add_argument("--pagmo", default="build/bin/peer_pagmo",
                   help="bench/peer_pagmo, for the methods " + ", ".join(PAGMO_METHODS))
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--json", help="write every figure here")
    p.add_argument("--report-hv", action="store_true",
                   help="take ringtune's hypervolume from its report instead of recomputing it "
                        "(faster; skips the cross-check of the two normalisations)")
    args = p.parse_args(argv)
    optuna.logging.set_verbosity(optuna.logging.WARNING)

    resolved, scenarios = resolved_config(args.ringtune, args.config, args.set)
    names = resolved["tuner"]["objectives"]
    constraints = resolved["tuner"].get("constraints", [])
    space, fixed = search_space(resolved)
    baseline = dict(resolved["gains"])
    baseline.update(resolved["tuner"]["baseline"])
    evaluate = Evaluator(args.ringtune, args.config, args.set, args.threads)
    base = objectives_of(evaluate.result(baseline), names, scenarios)
    evaluate.close()
    scales = np.array([b if b > 0 else 1.0 for b in base])
    problem = Problem(names, scales, constraints, scenarios)
    if any(m in PAGMO_METHODS for m in args.methods) and not os.access(args.pagmo, os.X_OK):
        sys.exit("peer_hv.py: --pagmo %s is not an executable (build the peer_pagmo target, "
                 "which needs libpagmo-dev)" % args.pagmo)

    results = {}
    budgets = sorted(set(args.budgets))
    for method in args.methods:
        for seed in args.seeds:
            if method == "ringtune":
                by_budget = {b: run_ringtune(args, b, seed, problem) for b in budgets}
            elif method == "nsga2":
                by_budget = run_optuna(args, optuna.samplers.NSGAIISampler(population_size=40,
                                                                           seed=seed),
                                       budgets, problem, space, fixed)
            elif method == "tpe":
                by_budget = run_optuna(args, optuna.samplers.TPESampler(seed=seed,
                                                                        multivariate=True),
                                       budgets, problem, space, fixed)
            elif method in PAGMO_METHODS:
                by_budget = run_pagmo(args, method, budgets, seed, problem)
            else:
                by_budget = run_random(args, budgets, seed, problem, space, fixed)
            for budget, r in by_budget.items():
                results.setdefault(method, {}).setdefault(str(budget), {})[str(seed)] = r
                count = ("%d feasible front points" % r["feasible_front"] if "feasible_front" in r
                         else "%d feasible" % r["feasible"])
                print("%-8s budget %4d seed %d: HV %.4f (%d evaluations, %s, %.1f s)"
                      % (method, budget, seed, r["hv"], r["evaluations"], count, r["wall_s"]),
                      file=sys.stderr, flush=True)

    print("hypervolume (normalised by the baseline's objectives, reference %.1f, exact, "
          "feasible points only: %s); config %s"
          % (REFERENCE, "; ".join(constraint_text(c) for c in constraints) or "no constraints",
             args.config))
    header = "%-9s" % "method" + "".join("  budget %-4d %-22s" % (b, "(seeds; median, worst)")
                                           for b in args.budgets)
    print(header)
    for method in args.methods:
        row = "%-9s" % method
        for b in args.budgets:
            hvs = [results[method][str(b)][str(s)]["hv"] for s in args.seeds]
            row += "  %-35s" % ("%s; %.3f, %.3f" % (",".join("%.3f" % h for h in hvs),
                                                   statistics.median(hvs), min(hvs)))
        print(row)
    for b in args.budgets:
        medians = {m: statistics.median(results[m][str(b)][str(s)]["hv"] for s in args.seeds)
                   for m in args.methods}
        best = max(medians, key=lambda m: medians[m])
        print("budget %d: highest median %s (%.4f); medians %s; worst %s"
              % (b, best, medians[best],
                 ", ".join("%s %.4f" % (m, medians[m]) for m in args.methods),
                 ", ".join("%s %.4f" % (m, min(results[m][str(b)][str(s)]["hv"]
                                               for s in args.seeds)) for m in args.methods)))
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"config": args.config, "sets": args.set, "scales": scales.tolist(),
                       "objectives": names, "constraints": constraints, "scenarios": scenarios,
                       "reference": REFERENCE, "seeds": args.seeds, "budgets": budgets,
                       "methods": {m: method_settings(m) for m in args.methods},
                       "results": results}, f, indent=1)
    return 0


def constraint_text(c):
    parts = []
    if c.get("min") is not None:
        parts.append("%s >= %g" % (c["metric"], c["min"]))
    if c.get("max") is not None:
        parts.append("%s <= %g" % (c["metric"], c["max"]))
    return ", ".join(parts)


def method_settings(method):
    if method == "ringtune":
        return "ringtune tune --budget B --seed S, one run per budget"
    if method == "nsga2":
        return "Optuna NSGAIISampler(population_size=40, seed=S), prefixes of one run"
    if method == "tpe":
        return "Optuna TPESampler(seed=S, multivariate=True), prefixes of one run"
    if method == "random":
        return "uniform in the bounds (log where log), numpy default_rng(S), prefixes of one run"
    algorithm, pop, ker = PAGMO_METHODS[method]
    if algorithm == "maco":
        return ("pagmo maco(ker=%d, q=1, threshold=1, n_gen_mark=7, evalstop=100000, focus=0, "
                "memory=false, seed=S), population %d, prefixes of one run" % (ker, pop))
    return ("pagmo ihs(gen=B-%d, phmcr=0.85, ppar_min=0.35, ppar_max=0.99, bw_min=1e-5, "
            "bw_max=1, seed=S), population %d, one run per budget" % (pop, pop))


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

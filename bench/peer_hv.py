#!/usr/bin/python3
"""Search quality against peers at an equal budget: hypervolume of ringtune's front and of
Optuna's NSGA-II (and, optionally, Optuna's TPE and uniform random search), all in one
normalisation.

A peer is run once per seed at the largest budget, and its figure at budget N is the
hypervolume of its first N evaluations: neither Optuna's samplers nor the random stream know
the total, so that prefix is exactly what a run of budget N evaluates. ringtune is run at each
budget, since it plans its search by the budget.

Every method evaluates gains with the same ringtune binary over the same batch: ringtune
through `tune`, the peers through one long-lived `ringtune evaluate CONFIG --stdin` (one JSON
line of gains in, one result line out). The search space is the config's: tuner.bounds (log
where log), tuner.fixed and the config's gains for the rest.

Normalisation (ringtune's own, see the README's tuning section): objective i is divided by the
baseline gains' value of it on the batch (1 where that is 0); the hypervolume is exact (WFG),
with reference point 1.1 in every coordinate, over the points that are strictly inside the box.

    /usr/bin/python3 bench/peer_hv.py --ringtune build/bin/ringtune \
        --budgets 200 400 800 --seeds 1 2 3 [--methods ringtune nsga2 random tpe] [--json OUT]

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
        self.proc.stdin.write(json.dumps(gains) + "\n")
        self.proc.stdin.flush()
        line = self.proc.stdout.readline()
        if not line:
            raise RuntimeError("ringtune evaluate --stdin ended")
        result = json.loads(line)
        if "error" in result:
            raise RuntimeError(result["error"])
        self.count += 1
        return result["aggregate"]

    def close(self):
        self.proc.stdin.close()
        self.proc.wait()


def resolved_config(ringtune, config, sets):
    """The resolved config and the baseline's aggregate, from `evaluate --json`."""
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "e.json")
        args = [ringtune, "evaluate", config, "--gains", "mu1=1", "--json", out]
        for s in sets:
            args += ["--set", s]
        subprocess.run(args, check=True, stdout=subprocess.DEVNULL)
        with open(out) as f:
            resolved = json.load(f)["config"]
    return resolved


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


def objectives_of(aggregate, names):
    return [float(aggregate[n]) for n in names]


def run_ringtune(args, budget, seed, names, scales):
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
    if args.report_hv:  # quick comparisons of ringtune settings: skip the cross-check
        return {"hv": report["hypervolume"]["value"], "evaluations": report["evaluations"],
                "wall_s": wall}
    points = [objectives_of(p["objectives"], names) for p in report["pareto"] if p["feasible"]]
    hv = normalised_hv(points, scales)
    # The report's own figure, in the same normalisation: a check of this script.
    if abs(hv - report["hypervolume"]["value"]) > 1e-9 * max(1.0, hv):
        sys.exit("peer_hv.py: the recomputed HV %.9g differs from the report's %.9g: the two "
                 "normalisations disagree" % (hv, report["hypervolume"]["value"]))
    return {"hv": hv, "evaluations": report["evaluations"], "wall_s": wall}


def prefix_results(points, stamps, budgets, scales):
    """A peer's figures at every budget from one run of the largest: its first N points are
    exactly what a run of budget N would have evaluated (neither the samplers nor the random
    stream know the total)."""
    return {b: {"hv": normalised_hv(points[:b], scales), "evaluations": min(b, len(points)),
                "wall_s": stamps[min(b, len(stamps)) - 1] if stamps else 0.0} for b in budgets}


def run_optuna(args, sampler, budgets, names, scales, space, fixed):
    evaluate = Evaluator(args.ringtune, args.config, args.set, args.threads)
    points, stamps = [], []
    t0 = time.time()

    def objective(trial):
        gains = dict(fixed)
        for g, lo, hi, log in space:
            gains[g] = trial.suggest_float(g, lo, hi, log=log)
        f = objectives_of(evaluate(gains), names)
        points.append(f)
        stamps.append(time.time() - t0)  # wall time to this evaluation, sampler included
        return f

    study = optuna.create_study(directions=["minimize"] * len(names), sampler=sampler)
    study.optimize(objective, n_trials=max(budgets))
    evaluate.close()
    return prefix_results(points, stamps, budgets, scales)


def run_random(args, budgets, seed, names, scales, space, fixed):
    evaluate = Evaluator(args.ringtune, args.config, args.set, args.threads)
    rng = np.random.default_rng(seed)
    points, stamps = [], []
    t0 = time.time()
    for _ in range(max(budgets)):
        gains = dict(fixed)
        for g, lo, hi, log in space:
            u = rng.random()
            gains[g] = math.exp(math.log(lo) + u * (math.log(hi) - math.log(lo))) if log \
                else lo + u * (hi - lo)
        points.append(objectives_of(evaluate(gains), names))
        stamps.append(time.time() - t0)
    evaluate.close()
    return prefix_results(points, stamps, budgets, scales)


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--ringtune", default="build/bin/ringtune")
    p.add_argument("--config", default="builtin:paper_tune")
    p.add_argument("--set", action="append", default=[], metavar="PATH=VALUE")
    p.add_argument("--budgets", type=int, nargs="+", default=[200, 400, 800])
    p.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    p.add_argument("--methods", nargs="+", default=["ringtune", "nsga2", "random"],
                   choices=["ringtune", "nsga2", "random", "tpe"])
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--json", help="write every figure here")
    p.add_argument("--report-hv", action="store_true",
                   help="take ringtune's hypervolume from its report instead of recomputing it "
                        "(faster; skips the cross-check of the two normalisations)")
    args = p.parse_args(argv)
    optuna.logging.set_verbosity(optuna.logging.WARNING)

    resolved = resolved_config(args.ringtune, args.config, args.set)
    names = resolved["tuner"]["objectives"]
    space, fixed = search_space(resolved)
    baseline = dict(resolved["gains"])
    baseline.update(resolved["tuner"]["baseline"])
    evaluate = Evaluator(args.ringtune, args.config, args.set, args.threads)
    base = objectives_of(evaluate(baseline), names)
    evaluate.close()
    scales = np.array([b if b > 0 else 1.0 for b in base])

    results = {}
    budgets = sorted(set(args.budgets))
    for method in args.methods:
        for seed in args.seeds:
            if method == "ringtune":
                by_budget = {b: run_ringtune(args, b, seed, names, scales) for b in budgets}
            elif method == "nsga2":
                by_budget = run_optuna(args, optuna.samplers.NSGAIISampler(population_size=40,
                                                                           seed=seed),
                                       budgets, names, scales, space, fixed)
            elif method == "tpe":
                by_budget = run_optuna(args, optuna.samplers.TPESampler(seed=seed,
                                                                        multivariate=True),
                                       budgets, names, scales, space, fixed)
            else:
                by_budget = run_random(args, budgets, seed, names, scales, space, fixed)
            for budget, r in by_budget.items():
                results.setdefault(method, {}).setdefault(str(budget), {})[str(seed)] = r
                print("%-8s budget %4d seed %d: HV %.4f (%d evaluations, %.1f s)"
                      % (method, budget, seed, r["hv"], r["evaluations"], r["wall_s"]),
                      file=sys.stderr, flush=True)

    print("hypervolume (normalised by the baseline's objectives, reference %.1f, exact); "
          "config %s" % (REFERENCE, args.config))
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
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"config": args.config, "sets": args.set, "scales": scales.tolist(),
                       "objectives": names, "reference": REFERENCE, "results": results},
                      f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

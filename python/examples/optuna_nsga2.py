#!/usr/bin/python3
"""Optuna's NSGA-II tuning ringtune's gains in process, one generation per cfg.evaluate call.

Optuna (3.1, Debian's python3-optuna) proposes the gains; ringtune scores them over the
config's scenario batch. Each generation of `--population` trials is asked for at once and
evaluated by one cfg.evaluate() call on an (n, 6) array, which runs the gain vectors in
parallel (no subprocess, no JSON) and then told back. The search space is the config's own:
tuner.bounds (log where log), tuner.fixed and the config's gains for the rest.

    PYTHONPATH=build/python /usr/bin/python3 python/examples/optuna_nsga2.py --trials 400

Prints the non-dominated trials and the one nearest the ideal point in ringtune's
normalisation (each objective over the baseline gains' value); --json writes them.
"""
import argparse
import json
import math

import numpy as np
import optuna

import ringtune


def search_space(resolved):
    """[(name, lo, hi, log)] of the searched gains and the value of every other gain."""
    tuner = resolved["tuner"]
    fixed = dict(resolved["gains"])
    fixed.update(tuner.get("fixed", {}))
    space = []
    for g in ringtune.GAIN_NAMES:
        b = tuner.get("bounds", {}).get(g)
        if g in tuner.get("fixed", {}) or b is None:
            continue
        if b["min"] == b["max"]:
            fixed[g] = b["min"]
            continue
        space.append((g, float(b["min"]), float(b["max"]), bool(b.get("log", False))))
    return space, fixed


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--config", default="builtin:paper_tune")
    ap.add_argument("--trials", type=int, default=400)
    ap.add_argument("--population", type=int, default=40)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--threads", type=int, default=None)
    ap.add_argument("--json", help="write the front to this file")
    args = ap.parse_args()

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    cfg = ringtune.load_config(args.config)
    names = cfg.objectives
    space, fixed = search_space(cfg.resolved)
    baseline = cfg.evaluate(cfg.resolved["tuner"]["baseline"])["aggregate"]
    scales = [baseline[n] if baseline[n] != 0 else 1.0 for n in names]

    sampler = optuna.samplers.NSGAIISampler(population_size=args.population, seed=args.seed)
    study = optuna.create_study(directions=["minimize"] * len(names), sampler=sampler)
    done = 0
    while done < args.trials:
        trials = [study.ask() for _ in range(min(args.population, args.trials - done))]
        rows = np.empty((len(trials), len(ringtune.GAIN_NAMES)))
        for i, trial in enumerate(trials):
            gains = dict(fixed)
            for g, lo, hi, log in space:
                gains[g] = trial.suggest_float(g, lo, hi, log=log)
            rows[i] = [math.inf if gains[g] is None else gains[g] for g in ringtune.GAIN_NAMES]
        result = cfg.evaluate(rows, threads=args.threads)  # the whole generation, in parallel
        for i, trial in enumerate(trials):
            study.tell(trial, [float(result["aggregate"][n][i]) for n in names])
        done += len(trials)

    front = []
    for t in study.best_trials:
        gains = dict(fixed)
        gains.update(t.params)
        values = dict(zip(names, t.values))
        distance = math.sqrt(sum((v / s) ** 2 for v, s in zip(t.values, scales)))
        front.append({"trial": t.number, "gains": gains, "values": values, "distance": distance})
    front.sort(key=lambda p: (p["distance"], p["trial"]))
    print("Optuna NSGA-II on %s: %d trials, population %d, %d non-dominated"
          % (cfg.name, done, args.population, len(front)))
    print("objectives: " + ", ".join(names))
    print("baseline:   " + ", ".join("%.4g" % baseline[n] for n in names))
    for p in front[:10]:
        print("trial %4d: %s   (normalised distance %.3f)"
              % (p["trial"], ", ".join("%.4g" % p["values"][n] for n in names), p["distance"]))
    best = front[0]
    print("nearest the ideal point: " +
          ", ".join("%s=%.4g" % (g, best["gains"][g]) for g, _, _, _ in space))
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"config": cfg.name, "trials": done, "population": args.population,
                       "seed": args.seed, "objectives": names, "front": front}, f, indent=2)


if __name__ == "__main__":
    main()

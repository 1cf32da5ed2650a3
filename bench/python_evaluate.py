#!/usr/bin/python3
"""In-process cfg.evaluate against the subprocess `ringtune evaluate --stdin` route.

The same N gain vectors (seeded, uniform over the config's search space, log where log) are
scored four ways over the config's batch, each with --threads threads:
  batch      one cfg.evaluate(array) call: the vectors run in parallel, one per thread;
  per-call   cfg.evaluate(dict) once per vector (an optimiser that asks one point at a time);
  stdin      one `ringtune evaluate CONFIG --stdin` process, one line written and its result
             read per vector (the README's subprocess snippet);
  stdin-all  the same process fed every line before reading (its best throughput).
Every route must give bit-identical aggregates, or the script fails. Each route's CPU time
(this process's threads, plus the ringtune process's for the stdin routes) is printed beside
its wall time: on a loaded machine it is the steadier measure of the work a route costs.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_evaluate.py \
        --ringtune build/bin/ringtune --config builtin:paper_tune --n 800 --threads 2
"""
import argparse
import json
import os
import subprocess
import sys
import threading
import time

import numpy as np

import ringtune


def search_rows(cfg, n, seed):
    """n gain vectors (n x 6) uniform over tuner.bounds (log where log); the rest the config's."""
    tuner = cfg.resolved["tuner"]
    rng = np.random.default_rng(seed)
    base = [float("inf") if cfg.gains[g] is None else cfg.gains[g] for g in ringtune.GAIN_NAMES]
    rows = np.tile(np.array(base), (n, 1))
    for j, g in enumerate(ringtune.GAIN_NAMES):
        b = tuner.get("bounds", {}).get(g)
        if b is None or g in tuner.get("fixed", {}) or b["min"] == b["max"]:
            continue
        u = rng.random(n)
        if b.get("log"):
            rows[:, j] = np.exp(np.log(b["min"]) + u * (np.log(b["max"]) - np.log(b["min"])))
        else:
            rows[:, j] = b["min"] + u * (b["max"] - b["min"])
    return rows


def as_dict(row):
    return {g: (None if np.isinf(x) else float(x)) for g, x in zip(ringtune.GAIN_NAMES, row)}


def stdin_process(args):
    cmd = [args.ringtune, "evaluate", args.config, "--stdin", "--threads", str(args.threads)]
    for s in args.set:
        cmd += ["--set", s]
    return subprocess.Popen(cmd, stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True,
                            bufsize=1)


def child_cpu(p):
    """Waits for the ringtune process; its user + system CPU time, s."""
    _, _, usage = os.wait4(p.pid, 0)
    p.returncode = 0
    return usage.ru_utime + usage.ru_stime


def run_stdin(args, rows):
    p = stdin_process(args)
    out = []
    c0 = time.process_time()
    t0 = time.perf_counter()
    for row in rows:
        p.stdin.write(json.dumps(as_dict(row)) + "\n")
        p.stdin.flush()
        out.append(json.loads(p.stdout.readline()))
    wall = time.perf_counter() - t0
    own = time.process_time() - c0
    p.stdin.close()
    return wall, own + child_cpu(p), out


def run_stdin_all(args, rows):
    p = stdin_process(args)
    text = "".join(json.dumps(as_dict(row)) + "\n" for row in rows)
    c0 = time.process_time()
    t0 = time.perf_counter()
    writer = threading.Thread(target=lambda: (p.stdin.write(text), p.stdin.close()))
    writer.start()
    out = [json.loads(line) for line in p.stdout]
    wall = time.perf_counter() - t0
    own = time.process_time() - c0
    writer.join()
    return wall, own + child_cpu(p), out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--ringtune", default="build/bin/ringtune")
    ap.add_argument("--config", default="builtin:paper_tune")
    ap.add_argument("--set", action="append", default=[], help="path=value, as --set")
    ap.add_argument("--n", type=int, default=800)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--routes", nargs="+", default=["batch", "per-call", "stdin", "stdin-all"])
    ap.add_argument("--json", help="write the figures to this file")
    args = ap.parse_args()

    cfg = ringtune.load_config(args.config, args.set)
    rows = search_rows(cfg, args.n, args.seed)
    names = ringtune.METRIC_NAMES
    results = {}
    for route in args.routes:
        if route == "batch":
            c0, t0 = time.process_time(), time.perf_counter()
            r = cfg.evaluate(rows, threads=args.threads)
            wall, cpu = time.perf_counter() - t0, time.process_time() - c0
            agg = np.column_stack([r["aggregate"][m] for m in names])
        elif route == "per-call":
            c0, t0 = time.process_time(), time.perf_counter()
            rs = [cfg.evaluate(as_dict(row), threads=args.threads) for row in rows]
            wall, cpu = time.perf_counter() - t0, time.process_time() - c0
            agg = np.array([[x["aggregate"][m] for m in names] for x in rs])
        elif route in ("stdin", "stdin-all"):
            wall, cpu, lines = (run_stdin if route == "stdin" else run_stdin_all)(args, rows)
            bad = [l for l in lines if "error" in l]
            if bad:
                sys.exit("python_evaluate.py: %s: %s" % (route, bad[0]["error"]))
            agg = np.array([[l["aggregate"][m] for m in names] for l in lines])
        else:
            sys.exit("python_evaluate.py: unknown route %r" % route)
        results[route] = {"wall_s": wall, "evals_per_s": args.n / wall, "cpu_s": cpu,
                          "aggregate": agg}

    first = args.routes[0]
    for route in args.routes[1:]:
        if not np.array_equal(results[route]["aggregate"], results[first]["aggregate"]):
            sys.exit("python_evaluate.py: %s and %s disagree" % (route, first))
    ref = results.get("stdin", results[first])["wall_s"]
    ref_cpu = results.get("stdin", results[first])["cpu_s"]
    load = os.getloadavg()[0]
    print("%s, %d gain vectors, %d threads (%s); 1-minute load at the end %.2f"
          % (cfg.name, args.n, args.threads, " ".join(args.set) or "no --set", load))
    print("%-10s %9s %9s %9s %9s %9s" % ("route", "wall (s)", "evals/s", "vs stdin", "cpu (s)",
                                         "vs stdin"))
    for route in args.routes:
        r = results[route]
        print("%-10s %9.2f %9.1f %8.2fx %9.2f %8.2fx" % (
            route, r["wall_s"], r["evals_per_s"], ref / r["wall_s"], r["cpu_s"],
            ref_cpu / r["cpu_s"] if r["cpu_s"] > 0 else float("inf")))
    print("aggregates: bit-identical across routes")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"config": cfg.name, "set": args.set, "n": args.n,
                       "threads": args.threads, "seed": args.seed, "load": load,
                       "routes": {k: {"wall_s": v["wall_s"], "evals_per_s": v["evals_per_s"],
                                      "cpu_s": v["cpu_s"]}
                                  for k, v in results.items()}}, f, indent=2)


if __name__ == "__main__":
    main()

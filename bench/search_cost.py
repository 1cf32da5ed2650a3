#!/usr/bin/python3
"""The search's own cost beside the simulations it directs, per evaluation, by budget.

For each budget B it runs, on one thread:
  tune    `ringtune tune CONFIG --budget B --threads 1`: the whole run (search + simulations);
  search  the same command with --resume on the complete journal that run left: every
          evaluation is replayed from the journal, so what remains is the search's own work
          (plus loading the batch, the baseline's simulation and the residuals Ceres asks for
          of points it did not evaluate itself);
  replay  `ringtune evaluate CONFIG --stdin --threads 1` fed the journal's gains: the
          simulations alone, at the batch's own speed.
and prints CPU seconds (user + system of the child), each per evaluation, and the ratio
tune / replay.

    /usr/bin/python3 bench/search_cost.py --ringtune build/bin/ringtune \\
        [--config builtin:paper_tune] [--budgets 800 1600 3200 6400] [--json OUT]
"""

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile


def cpu_of(args, stdin=None):
    """CPU seconds (user + system) of one child process, and its exit status."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    with open(os.devnull, "w") as null:
        status = subprocess.run(args, stdin=stdin, stdout=null, stderr=subprocess.PIPE,
                                text=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if status.returncode != 0:
        sys.exit("search_cost.py: %s failed (%d): %s" % (" ".join(args), status.returncode,
                                                         status.stderr.strip()))
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--ringtune", required=True)
    p.add_argument("--config", default="builtin:paper_tune")
    p.add_argument("--budgets", type=int, nargs="+", default=[800, 1600, 3200, 6400])
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--json", help="write the figures to this file")
    a = p.parse_args(argv)
    rows = []
    with tempfile.TemporaryDirectory() as d:
        for b in a.budgets:
            out = os.path.join(d, "r%d.json" % b)
            base = [a.ringtune, "tune", a.config, "--threads", "1", "--set",
                    "tuner.budget=%d" % b, "--set", "tuner.seed=%d" % a.seed, "--out", out]
            tune = cpu_of(base + ["--force"])
            search = cpu_of(base + ["--resume"])
            gains = os.path.join(d, "g%d.jsonl" % b)
            with open(out + ".journal") as journal, open(gains, "w") as g:
                next(journal)  # the header
                for line in journal:
                    g.write(json.dumps(json.loads(line)["gains"]) + "\n")
            with open(gains) as g:
                replay = cpu_of([a.ringtune, "evaluate", a.config, "--stdin", "--threads", "1"],
                                stdin=g)
            row = {"budget": b, "tune_s": tune, "search_s": search, "replay_s": replay,
                   "ratio": tune / replay}
            rows.append(row)
            print("budget %5d: tune %7.2f s (%.2f ms/eval), search alone %6.2f s (%.3f ms/eval), "
                  "replay %6.2f s (%.2f ms/eval), tune/replay %.2f" %
                  (b, tune, 1e3 * tune / b, search, 1e3 * search / b, replay, 1e3 * replay / b,
                   tune / replay), flush=True)
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"config": a.config, "seed": a.seed, "rows": rows}, f, indent=1)
            f.write("\n")


if __name__ == "__main__":
    main(sys.argv[1:])

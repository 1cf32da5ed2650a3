#!/usr/bin/env python3
"""Strong scaling of ringtune-mpi on one batch: wall time per evaluation at R ranks.

    bench/mpi_scaling.py --ringtune-mpi build/bin/ringtune-mpi [--ranks 1 2 4]
        [--scenarios 256] [--evaluations 8] [--tune-budget 0] [--repeats 3] [--json FILE]

Each run is `mpirun --oversubscribe -n R ringtune-mpi evaluate builtin:paper_tune --stdin` on
the paper_tune batch grown to --scenarios scenarios (its Monte-Carlo generator's count), with
one thread per rank, fed --evaluations gains lines. The same command with no lines measures the
fixed cost (MPI start-up, config, batch build); the cost per evaluation is the difference over
the number of lines. The best of --repeats is kept (the least disturbed by other load). The
output lines of every rank count are compared: they must be byte-identical, or the script
fails. With --tune-budget N > 0, `tune --budget N` on the same batch is timed too (the search
runs on every rank in lockstep; its own cost does not shrink with R).

Efficiency is speed-up / R. On a machine with fewer cores than R, the ranks share cores
("oversubscribed") and the efficiency falls accordingly; the report says how many cores there
were. As root, OpenMPI needs OMPI_ALLOW_RUN_AS_ROOT=1 and OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1:
the script sets both for its own mpirun commands only.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time


def gains_lines(n):
    """n deterministic gains vectors spread over paper_tune's box (no randomness)."""
    out = []
    for i in range(n):
        f = (i + 0.5) / n
        out.append(json.dumps({"mu1": 10 ** (-4 + 5 * f), "mu2": 8 * (1 - f), "k": 0.05 + 2 * f,
                               "k2": 10 ** (-3 + 3 * ((i * 7 % n) + 0.5) / n), "k3": 4 * f}))
    return "\n".join(out) + ("\n" if out else "")


def run(cmd, stdin_text, env):
    t0 = time.perf_counter()
    p = subprocess.run(cmd, input=stdin_text, capture_output=True, text=True, env=env)
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        sys.exit("failed (%d): %s\n%s" % (p.returncode, " ".join(cmd), p.stderr[-2000:]))
    return wall, p.stdout


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--ringtune-mpi", required=True)
    ap.add_argument("--mpirun", default=shutil.which("mpirun") or "mpirun")
    ap.add_argument("--ranks", type=int, nargs="+", default=[1, 2, 4])
    ap.add_argument("--scenarios", type=int, default=256)
    ap.add_argument("--evaluations", type=int, default=8)
    ap.add_argument("--tune-budget", type=int, default=0)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--json")
    a = ap.parse_args()
    if a.scenarios < 3:
        sys.exit("--scenarios must be >= 3 (paper_tune has 2 scenarios besides its generator)")
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    config = ["builtin:paper_tune", "--set", "scenarios.generators.0.count=%d" % (a.scenarios - 2),
              "--threads", "1"]
    lines = gains_lines(a.evaluations)
    rows, reference = [], None
    tmp = tempfile.mkdtemp(prefix="ringtune-mpi-scaling-")
    for r in a.ranks:
        mpi = [a.mpirun, "--oversubscribe", "-n", str(r), a.ringtune_mpi]
        fixed = min(run(mpi + ["evaluate"] + config + ["--stdin"], "", env)[0]
                    for _ in range(a.repeats))
        best, out = None, None
        for _ in range(a.repeats):
            wall, out = run(mpi + ["evaluate"] + config + ["--stdin"], lines, env)
            best = wall if best is None else min(best, wall)
        if reference is None:
            reference = out
        elif out != reference:
            sys.exit("the evaluate lines at %d ranks differ from those at %d" % (r, a.ranks[0]))
        row = {"ranks": r, "fixed_s": fixed, "wall_s": best,
               "per_evaluation_s": (best - fixed) / a.evaluations,
               "per_scenario_ms": 1e3 * (best - fixed) / a.evaluations / a.scenarios * r}
        if a.tune_budget > 0:
            report = os.path.join(tmp, "tune-%d.json" % r)
            twall = min(run(mpi + ["tune"] + config + ["--budget", str(a.tune_budget), "--force",
                                                       "--out", report], "", env)[0]
                        for _ in range(a.repeats))
            row["tune_wall_s"] = twall
        rows.append(row)
    base = rows[0]
    print("ringtune-mpi strong scaling: %d scenarios (paper_tune, 60 s horizon), %d gains per "
          "run, 1 thread per rank, %d cores here" % (a.scenarios, a.evaluations, os.cpu_count()))
    head = "%5s %10s %12s %9s %10s" % ("ranks", "fixed s", "s per eval", "speed-up", "efficiency")
    if a.tune_budget > 0:
        head += " %12s %9s" % ("tune %d s" % a.tune_budget, "speed-up")
    print(head)
    for row in rows:
        sp = base["per_evaluation_s"] / row["per_evaluation_s"]
        row["speedup"], row["efficiency"] = sp, sp / (row["ranks"] / base["ranks"])
        text = "%5d %10.2f %12.4f %9.2f %10.2f" % (row["ranks"], row["fixed_s"],
                                                   row["per_evaluation_s"], sp, row["efficiency"])
        if a.tune_budget > 0:
            row["tune_speedup"] = base["tune_wall_s"] / row["tune_wall_s"]
            text += " %12.2f %9.2f" % (row["tune_wall_s"], row["tune_speedup"])
        print(text)
    print("per-scenario cost at 1 rank: %.3f ms (one RK4 run with metrics, 60 s horizon)"
          % base["per_scenario_ms"])
    print("evaluate lines byte-identical at ranks %s" % " ".join(str(r) for r in a.ranks))
    shutil.rmtree(tmp, ignore_errors=True)
    if a.json:
        with open(a.json + ".tmp", "w") as f:
            json.dump({"scenarios": a.scenarios, "evaluations": a.evaluations,
                       "cores": os.cpu_count(), "rows": rows}, f, indent=2)
        os.replace(a.json + ".tmp", a.json)


if __name__ == "__main__":
    main()

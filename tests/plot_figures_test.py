#!/usr/bin/env python3
"""pareto_pairs.png and pareto_parallel.png of `ringtune plot`, checked through what the
plotting functions return: log axes for the gains searched on a log scale, a colour bar for
the lines' colours, id labels that do not overlap, and penalised outliers drawn at the border
of axes fitted to the points that settle everywhere.

Usage: plot_figures_test.py RINGTUNE_BIN SOURCE_DIR (run by ctest with /usr/bin/python3)."""
import copy
import json
import os
import subprocess
import sys
import tempfile

RINGTUNE, SOURCE = sys.argv[1], sys.argv[2]
sys.path.insert(0, os.path.join(SOURCE, "tuner", "cli", "plot"))
os.environ["RINGTUNE_SCHEMA_DIR"] = os.path.join(SOURCE, "schemas")
import ringtune_plot as rp  # noqa: E402

failures = []


def check(ok, what):
    if not ok:
        failures.append(what)


def plot_edited(tmp, name, edited):
    """plot_pareto of the report `edited`, written as TMP/NAME.json, into the new TMP/NAME:
    the layout it returns and the figures' directory."""
    path = os.path.join(tmp, name + ".json")
    with open(path, "w") as f:
        json.dump(edited, f)
    out = os.path.join(tmp, name)
    os.makedirs(out)
    return rp.plot_pareto(path, out), out


with tempfile.TemporaryDirectory() as tmp:
    report = os.path.join(tmp, "r.json")
    subprocess.run([RINGTUNE, "tune", "builtin:paper_tune", "--budget", "60", "--threads", "2",
                    "--set", "sim.T=30", "--out", report], check=True, capture_output=True)
    with open(report) as f:
        doc = json.load(f)
    n = doc["scenarios"]
    bounds = doc["config"]["tuner"]["bounds"]

    # Every point settles: nothing is off-scale, and the axes hold every point.
    settled = copy.deepcopy(doc)
    for p in settled["pareto"]:
        p["settled"] = n
    layout, out = plot_edited(tmp, "settled", settled)
    par = layout["parallel"]
    for g in ["mu1", "mu2", "k", "k2", "k3"]:
        check((g in par["log_axes"]) == bounds[g]["log"],
              "%s: log axis %s, tuner.bounds.%s.log %s" % (g, g in par["log_axes"], g,
                                                          bounds[g]["log"]))
    check(par["colorbar"].startswith("line colour: " + doc["objectives"][0]), par["colorbar"])
    check(0 < len(par["labels"]) <= 20, "labels: %d" % len(par["labels"]))
    h = sorted(par["label_heights"])
    check(all(b - a >= 0.045 - 1e-12 for a, b in zip(h, h[1:])), "labels overlap: %s" % h)
    check(layout["pairs"]["off_scale"] == 0, "off-scale with every point settled: %s" % layout)
    for pair in layout["pairs"]["pairs"]:
        values = [p["objectives"][pair["x"]] for p in doc["pareto"]]
        lo, hi = pair["xlim"]
        check(lo <= min(values) and max(values) <= hi, "%s: %s outside %s" % (pair["x"], values, pair["xlim"]))

    # One penalised outlier (settling 5000 s, a scenario not settled): the axes fit the others,
    # and it is counted off-scale.
    outlier = copy.deepcopy(settled)
    victim = max(range(len(outlier["pareto"])),
                 key=lambda i: outlier["pareto"][i]["objectives"]["settling_time"])
    if outlier["knee"] is not None and outlier["knee"]["index"] == victim:
        victim = 0 if victim != 0 else 1
    outlier["pareto"][victim]["objectives"]["settling_time"] = 5000.0
    outlier["pareto"][victim]["settled"] = n - 1
    layout, out = plot_edited(tmp, "outlier", outlier)
    others = [p["objectives"]["settling_time"] for i, p in enumerate(outlier["pareto"]) if i != victim]
    others.append(outlier["baseline"]["objectives"]["settling_time"])
    for pair in layout["pairs"]["pairs"]:
        if pair["x"] == "settling_time":
            lo, hi = pair["xlim"]
            check(hi < 5000.0, "the outlier sets the axis: %s" % (pair["xlim"],))
            check(lo <= min(others) and max(others) <= hi, "%s does not hold %s" % (pair["xlim"], others))
            check(pair["off_scale"] == 1, "off-scale in %s: %d" % (pair["y"], pair["off_scale"]))
    check(layout["pairs"]["off_scale"] >= 1, "no point off-scale: %s" % layout["pairs"])
    for name in ["pareto_pairs.png", "pareto_parallel.png"]:
        check(os.path.getsize(os.path.join(out, name)) > 0, name)

if failures:
    for f in failures:
        print("FAIL: " + f)
    sys.exit(1)
print("ok")

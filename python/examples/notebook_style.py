#!/usr/bin/python3
"""What a notebook cell does with ringtune: simulate two gain sets and plot them.

The paper's case 1 (the gradient reference, mu2 = 0, |v_ref| <= 20) against its case 2 (the
damped reference, mu1 = 10, mu2 = 2) on the same scenario, from cfg.simulate()'s NumPy arrays.

    PYTHONPATH=build/python /usr/bin/python3 python/examples/notebook_style.py --out /tmp/nb

Writes OUT/paths.png (both followers' paths and the leader's) and OUT/residuals.png
(sqrt|f1| and sqrt|f2| against time), and prints each run's metrics.
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import ringtune  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=".")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)

    cfg = ringtune.load_config("builtin:paper_case2_damped")
    runs = {
        "case 1 (mu2 = 0, |v_ref| <= 20)": cfg.simulate({"mu2": 0.0, "vref_max": 20.0}, every=5),
        "case 2 (mu1 = 10, mu2 = 2)": cfg.simulate(every=5),
    }
    for label, run in runs.items():
        m = run["metrics"]
        print("%s: settled %s, overshoot %.3g m, saturated %.3g s, f2 energy %.4g m^4 s"
              % (label, run["settled"], m["overshoot"], m["saturation_duration"],
                 m["f2_oscillation_energy"]))

    fig = plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(projection="3d")
    for (label, run), style in zip(runs.items(), [":", "-"]):
        ax.plot(*run["pf"].T, style, label="follower, " + label)
    first = next(iter(runs.values()))
    ax.plot(*first["pl"].T, "k--", linewidth=0.8, label="leader")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "paths.png"), dpi=110)
    plt.close(fig)

    fig, axes = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    for (label, run), style in zip(runs.items(), [":", "-"]):
        axes[0].plot(run["t"], np.sqrt(np.abs(run["f1"])), style, label=label)
        axes[1].plot(run["t"], np.sqrt(np.abs(run["f2"])), style, label=label)
    axes[0].set_ylabel("sqrt|f1| (m)")
    axes[1].set_ylabel("sqrt|f2| (m)")
    axes[1].set_xlabel("t (s)")
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "residuals.png"), dpi=110)
    plt.close(fig)
    print("wrote %s and %s" % (os.path.join(args.out, "paths.png"),
                               os.path.join(args.out, "residuals.png")))


if __name__ == "__main__":
    main()

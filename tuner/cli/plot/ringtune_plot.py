#!/usr/bin/env python3
"""The figures of `ringtune plot`, drawn with matplotlib (Agg backend, headless).

`ringtune plot` checks its inputs itself and then runs this script as

    python3 ringtune_plot.py KIND --out DIR [--unit METRIC=UNIT ...] -- INPUT [INPUT ...]

KIND is what ringtune detected:
  csv       one or more `ringtune simulate --csv` files (overlaid: the first dotted, the
            second solid, then dashed and dash-dotted; legend labels are the file stems)
            -> fig3_paths.png    1200x600  3-D inertial paths of follower and leader with the
                                           ring at t = start, middle, end, and the follower in
                                           the ring's plane (q_y, q_z) with the ring circle
               fig4_sqrt_f.png    800x600  sqrt|f1| and sqrt|f2| against t
               fig5_xi_s_u.png   (400(N+1))x900  xi, s and u against t, one column per input
               ring_error.png     800x500  e(t) (log scale) with the default settling band
                                           0.05 Rr and each run's settling time marked
  simulate  a `ringtune simulate --json` file (no time series)
            -> simulate_metrics.png 800x600  the metrics and the range of u against +-ubar
  pareto    a `ringtune tune` report (schema ringtune.pareto/1)
            -> pareto_pairs.png 1200x800  pairwise scatter of the objectives, baseline and knee;
                                           the axes fit the points that settle in every
                                           scenario, the penalised others drawn as
                                           triangles at the border
               pareto_parallel.png 1200x600  parallel coordinates over the gains and the
                                           objectives (log axes for gains searched on a
                                           log scale), lines coloured by the first
                                           objective (a colour bar), up to 20 ids spread
                                           at the right end, the baseline and the knee
                                           drawn over them
               hv_history.png 900x500  (when REPORT.journal is next to the report) the
                                           hypervolume of the feasible front against
                                           evaluations, each run's stretch shaded
  evaluate  an `ringtune evaluate --json` report (schema ringtune.evaluate/1)
            -> evaluate_scenarios.png 1200x800  one bar per scenario for each metric,
                                           unsettled scenarios hatched, the aggregate as a line
  compare   a compare report (schema ringtune.compare/1)
            -> compare_fronts.png 1200x800  every family's front on the same axes
  sensitivity  a `ringtune sensitivity --json` report (schema ringtune.sensitivity/1)
            -> sensitivity_tornado.png 1200x(200+150 per objective)  per objective and for
                                           the settled count, each gain's relative change at
                                           -step and +step (the first step) as horizontal
                                           bars, the sharpest gain on top

Every JSON input is read as the ringtune CLI reads JSON (at most 64 MiB, no repeated key, no
NaN or Infinity, at most 64 levels of nesting) and validated against the repository's schema
of its kind (schemas/*.schema.json, with python3-jsonschema; ringtune_reports.py) before any
figure is drawn: a report that is not what ringtune writes is refused with one line naming
the file, the field, the value and the rule. The schemas are looked for in
$RINGTUNE_SCHEMA_DIR, then schemas/ next to this script, then the source tree's schemas/.
CSV rows holding nan or inf (a diverged run writes them) are left out with a warning, before
any figure is drawn; a CSV with no finite row is refused.

hv_history.png is drawn only from a journal that belongs to the report: its header's config
and tool are the report's, its records are ids 0, 1, ... in order, and every front point's
gains are those of the record with its id. The hypervolume is computed at no more than
HV_CHECKPOINTS evaluation counts (plus each run's end), with the front kept incrementally,
and a "progress: " line on stderr for each (ringtune plot shows them as they come).

Every figure has a fixed size at 100 dpi, so its PNG size is known in advance.
--unit gives the unit of a metric (ringtune passes its metric registry); the table below is
the fallback when the script is run by hand.

Exit status: 0 success, 1 an error (one message on stderr, never a traceback), 3 numpy,
matplotlib or jsonschema cannot be imported (ringtune then tries the next interpreter, or
says what to install).
"""

import argparse
import json
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import ringtune_reports as reports  # noqa: E402  (next to this script)

EXIT_NO_MATPLOTLIB = 3

try:
    import numpy as np
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.cm
    import matplotlib.colors
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D
    import jsonschema  # noqa: F401  (ringtune_reports validates with it)
except ImportError as exc:  # pragma: no cover - depends on the machine
    sys.stderr.write("ringtune_plot.py: %s%s\n"
                     % (exc, " (python3-jsonschema)" if "jsonschema" in str(exc) else ""))
    sys.exit(EXIT_NO_MATPLOTLIB)

DPI = 100
UNITS = {
    "settling_time": "s",
    "overshoot": "m",
    "overshoot_axial": "m",
    "overshoot_radial": "m",
    "saturation_duration": "s",
    "f2_oscillation_energy": "m^4 s",
    "final_ring_error": "m",
    "control_effort": "m^2/s^3",
    "peak_xi": "m/s",
}
AXES = "xyz"
AXIS_COLORS = ["tab:blue", "tab:orange", "tab:green"]
FOLLOWER_COLOR = "tab:blue"
LEADER_COLOR = "tab:red"
RING_COLOR = "tab:green"


class PlotError(Exception):
    """An input this script cannot draw; the message goes to stderr, exit status 1."""


_SCHEMAS = []


def load_report(path, kind):
    """The report at `path`, read under the CLI's JSON rules and validated against the schema
    of `kind` (and the checks a schema cannot state); PlotError naming the field otherwise."""
    try:
        if not _SCHEMAS:
            _SCHEMAS.append(reports.Schemas(reports.find_schemas(
                os.environ.get("RINGTUNE_SCHEMA_DIR"), os.path.join(HERE, "schemas"),
                os.path.join(HERE, "..", "..", "..", "schemas"))))
        doc = reports.parse(reports.read_text(path), path)
        _SCHEMAS[0].check(doc, path, kinds=[kind])
    except reports.ReportError as e:
        raise PlotError(str(e)) from None
    return doc


def unit_label(name):
    unit = UNITS.get(name)
    pretty = {"m^4 s": "m$^4$ s", "m^2/s^3": "m$^2$/s$^3$"}.get(unit, unit)
    return "%s [%s]" % (name, pretty) if unit else name


def run_styles(n):
    """The paper's convention for two runs: case 1 dotted, case 2 solid."""
    if n == 1:
        return ["-"]
    cycle = [":", "-", "--", "-."]
    return [cycle[i % len(cycle)] for i in range(n)]


def line_width(style):
    return 2.0 if style == ":" else 1.4


def new_figure(width_px, height_px, **kwargs):
    return plt.figure(figsize=(width_px / DPI, height_px / DPI), dpi=DPI, **kwargs)


def save(fig, out_dir, name):
    """Writes the figure as a 256-colour PNG (a third of the RGBA size, no visible change),
    through a temporary file and a rename, and prints its path and size."""
    path = os.path.join(out_dir, name)
    tmp = os.path.join(out_dir, ".%s.%d.tmp" % (name, os.getpid()))
    fig.canvas.draw()
    w, h = fig.canvas.get_width_height()
    try:
        try:
            from PIL import Image
        except ImportError:
            fig.savefig(tmp, dpi=DPI, format="png")
        else:
            rgba = Image.frombuffer("RGBA", (w, h), fig.canvas.buffer_rgba(), "raw", "RGBA", 0, 1)
            rgba.convert("RGB").quantize(256).save(tmp, "PNG", optimize=True)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    plt.close(fig)
    print("wrote %s (%dx%d px)" % (path, w, h))


# ---- simulate CSV ---------------------------------------------------------------------------


class Run:
    """One simulate CSV: the columns as arrays, plus the ring reconstructed from them."""

    def __init__(self, path):
        self.path = path
        self.label = os.path.splitext(os.path.basename(path))[0]
        with open(path, "r", encoding="utf-8") as f:
            header = f.readline().strip().split(",")
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
        if data.shape[0] == 0 or data.shape[1] != len(header):
            raise PlotError("%s: no rows, or rows that do not match the header" % path)
        finite = np.all(np.isfinite(data), axis=1)
        if not np.all(finite):
            bad = np.nonzero(~finite)[0]
            if not np.any(finite):
                raise PlotError("%s: every row holds nan or inf (the run diverged at its start); "
                                "nothing to plot" % path)
            sys.stderr.write("ringtune_plot.py: warning: %s: %d of %d rows hold nan or inf "
                             "(first at line %d, t = %s) and are left out\n"
                             % (path, len(bad), data.shape[0], bad[0] + 2,
                                "%g" % data[bad[0], 0] if np.isfinite(data[bad[0], 0])
                                else "?"))
            data = data[finite]
        self.col = {name: data[:, i] for i, name in enumerate(header)}
        self.t = self.col["t"]
        self.pl = self.vec("pl")
        self.pf = self.vec("pf")
        self.q = self.vec("q")
        self.f1 = self.col["f1"]
        self.f2 = self.col["f2"]
        q0 = self.q[0]
        self.radius = math.sqrt(max(q0[1] ** 2 + q0[2] ** 2 - self.f2[0], 0.0))
        self._ring_frame()

    def vec(self, prefix):
        return np.column_stack([self.col["%s_%s" % (prefix, a)] for a in AXES])

    def _ring_frame(self):
        """Ring centre and in-plane axes in the inertial frame, per row.

        Inertial ring frame (the paper's): q = p_d - R c^L, so the centre is p_f - q and the
        ring lies in the plane normal to the inertial x axis. Then |p_f - q - p_l| = |c^L| is
        constant. If it is not, the CSV comes from the leader ring frame, q = R^T p_d - c^L:
        R = Rz(chi) Ry(gamma) is rebuilt from the leader's velocity direction (R e1), the
        centre is p_f - R q and the ring's axes are R e2, R e3.
        """
        offset = np.linalg.norm(self.pf - self.q - self.pl, axis=1)
        n = len(self.t)
        if np.ptp(offset) <= 1e-6 * max(1.0, float(np.max(offset))) or n < 2:
            self.frame = "inertial"
            self.center = self.pf - self.q
            self.e2 = np.tile([0.0, 1.0, 0.0], (n, 1))
            self.e3 = np.tile([0.0, 0.0, 1.0], (n, 1))
            return
        self.frame = "leader"
        vel = np.gradient(self.pl, self.t, axis=0)
        speed = np.linalg.norm(vel, axis=1)
        speed[speed == 0.0] = 1.0
        e1 = vel / speed[:, None]
        chi = np.arctan2(e1[:, 1], e1[:, 0])
        e2 = np.column_stack([-np.sin(chi), np.cos(chi), np.zeros(n)])
        e3 = np.cross(e1, e2)
        self.center = self.pf - (self.q[:, :1] * e1 + self.q[:, 1:2] * e2 + self.q[:, 2:] * e3)
        self.e2, self.e3 = e2, e3

    def ring_points(self, row, samples=120):
        th = np.linspace(0.0, 2.0 * np.pi, samples)
        return (self.center[row][None, :]
                + self.radius * (np.cos(th)[:, None] * self.e2[row][None, :]
                                 + np.sin(th)[:, None] * self.e3[row][None, :]))

    def ubar(self):
        """Per-axis limits where the CSV shows saturation (|u_d| > |u| = ubar), else None."""
        limits = []
        for a in AXES:
            u, ud = self.col["u_" + a], self.col["ud_" + a]
            sat = np.abs(ud) > np.abs(u) * (1.0 + 1e-9) + 1e-12
            limits.append(float(np.max(np.abs(u[sat]))) if np.any(sat) else None)
        return limits


def same_leader(a, b):
    if a.pl.shape != b.pl.shape:
        return False
    scale = max(1.0, float(np.max(np.abs(a.pl))))
    return (np.max(np.abs(a.pl - b.pl)) <= 1e-9 * scale
            and np.max(np.abs(a.center - b.center)) <= 1e-9 * scale
            and abs(a.radius - b.radius) <= 1e-9 * max(1.0, a.radius))


def instants(run):
    """Rows at the start, the middle and the end."""
    n = len(run.t)
    rows = sorted({0, int(np.argmin(np.abs(run.t - 0.5 * run.t[-1]))), n - 1})
    return rows


def fig_paths(runs, out_dir):
    fig = new_figure(1200, 600)
    ax = fig.add_axes([0.0, 0.04, 0.56, 0.86], projection="3d")
    ax2 = fig.add_axes([0.64, 0.11, 0.33, 0.73])
    styles = run_styles(len(runs))
    leaders = []  # runs whose leader and ring are drawn (one per distinct leader)
    for run in runs:
        if not any(same_leader(run, other) for other in leaders):
            leaders.append(run)
    handles = []
    for i, run in enumerate(leaders):
        tag = "" if len(leaders) == 1 else " (%s)" % run.label
        ls = "-" if len(leaders) == 1 else styles[runs.index(run)]
        ax.plot(run.pl[:, 0], run.pl[:, 1], run.pl[:, 2], color=LEADER_COLOR, ls=ls, lw=1.2)
        handles.append(Line2D([], [], color=LEADER_COLOR, ls=ls, marker="^",
                              label="leader" + tag))
        rows = instants(run)
        for row in rows:
            ring = run.ring_points(row)
            ax.plot(ring[:, 0], ring[:, 1], ring[:, 2], color=RING_COLOR, lw=1.6)
            ax.scatter(*run.pl[row], color=LEADER_COLOR, marker="^", s=40, depthshade=False)
            top = run.center[row] + 1.2 * run.radius * run.e3[row]
            if i == 0:
                ax.text(top[0], top[1], top[2], "t = %g s" % run.t[row], fontsize=8,
                        ha="center")
        times = ", ".join("%g" % run.t[r] for r in rows)
        handles.append(Line2D([], [], color=RING_COLOR, lw=1.6,
                              label="ring (R = %g m) at t = %s s%s" % (run.radius, times, tag)))
    for run, ls in zip(runs, styles):
        tag = "" if len(runs) == 1 else " (%s)" % run.label
        ax.plot(run.pf[:, 0], run.pf[:, 1], run.pf[:, 2], color=FOLLOWER_COLOR, ls=ls,
                lw=line_width(ls))
        rows = instants(run)
        ax.scatter(run.pf[rows, 0], run.pf[rows, 1], run.pf[rows, 2], color=FOLLOWER_COLOR,
                   marker="o", s=22, depthshade=False)
        handles.append(Line2D([], [], color=FOLLOWER_COLOR, ls=ls, lw=line_width(ls),
                              marker="o", markersize=4, label="follower" + tag))
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.view_init(elev=22, azim=-58)
    ax.set_title("inertial frame (axes not to scale)", fontsize=10)
    ax.legend(handles=handles, loc="upper left", fontsize=8, bbox_to_anchor=(0.0, 1.02))

    # The follower seen in the ring's plane, relative to the ring centre.
    th = np.linspace(0.0, 2.0 * np.pi, 200)
    radii = sorted({round(r.radius, 9) for r in runs})
    for k, r in enumerate(radii):
        ax2.plot(r * np.cos(th), r * np.sin(th), color=RING_COLOR, lw=1.6,
                 label="ring (R = %g m)" % r if k == 0 or len(radii) > 1 else None)
    for run, ls in zip(runs, styles):
        tag = "" if len(runs) == 1 else " (%s)" % run.label
        ax2.plot(run.q[:, 1], run.q[:, 2], color=FOLLOWER_COLOR, ls=ls, lw=line_width(ls),
                 label="follower" + tag)
    first = runs[0]
    ax2.scatter([first.q[0, 1]], [first.q[0, 2]], color="black", marker="o", s=25, zorder=3,
                label="start (t = %g s)" % first.t[0])
    ax2.set_aspect("equal", adjustable="datalim")
    frame = "leader frame" if first.frame == "leader" else "inertial axes"
    ax2.set_xlabel("q_y [m] (%s)" % frame)
    ax2.set_ylabel("q_z [m] (%s)" % frame)
    ax2.set_title("in the ring's plane, relative to its centre", fontsize=10)
    ax2.grid(True, alpha=0.3)
    ax2.legend(fontsize=8, loc="lower left")
    fig.suptitle("Paths of the follower and the leader: %s" % ", ".join(r.label for r in runs),
                 fontsize=11)
    save(fig, out_dir, "fig3_paths.png")


def fig_sqrt_f(runs, out_dir):
    fig = new_figure(800, 600, layout="constrained")
    axes = fig.subplots(2, 1, sharex=True)
    styles = run_styles(len(runs))
    for ax, key, tex, color in ((axes[0], "f1", r"$\sqrt{|f_1|}$", "tab:blue"),
                                (axes[1], "f2", r"$\sqrt{|f_2|}$", "tab:orange")):
        for run, ls in zip(runs, styles):
            tag = "" if len(runs) == 1 else " (%s)" % run.label
            ax.plot(run.t, np.sqrt(np.abs(run.col[key])), color=color, ls=ls,
                    lw=line_width(ls), label=tex + tag)
        ax.set_ylabel(tex + " [m]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=9, loc="upper right")
        ax.set_ylim(bottom=0.0)
    axes[0].set_title(r"$\sqrt{|f_1|} = |q_x|$ (axial) and $\sqrt{|f_2|}$ "
                      r"$= \sqrt{|q_y^2 + q_z^2 - R^2|}$ (radial)", fontsize=10)
    axes[1].set_xlabel("t [s]")
    axes[1].set_xlim(min(r.t[0] for r in runs), max(r.t[-1] for r in runs))
    fig.suptitle("Ring residuals: %s" % ", ".join(r.label for r in runs), fontsize=11)
    save(fig, out_dir, "fig4_sqrt_f.png")


def fig_xi_s_u(runs, out_dir):
    n = len(runs)
    fig = new_figure(400 * (n + 1), 900, layout="constrained")
    axes = np.array(fig.subplots(3, n, sharex="col", sharey="row", squeeze=False))
    rows = (("xi", r"$\xi$ [m/s]"), ("s", "s [m/s]"), ("u", "u [m/s$^2$]"))
    for c, run in enumerate(runs):
        ubar = run.ubar()
        for r, (key, ylabel) in enumerate(rows):
            ax = axes[r, c]
            for a, color in zip(AXES, AXIS_COLORS):
                ax.plot(run.t, run.col["%s_%s" % (key, a)], color=color, lw=1.3,
                        label="%s_%s" % (key if key != "xi" else r"$\xi$", a))
            if key == "u":
                for a, color, lim in zip(AXES, AXIS_COLORS, ubar):
                    if lim is None:
                        continue
                    ax.axhline(lim, color=color, ls="--", lw=0.9, alpha=0.7)
                    ax.axhline(-lim, color=color, ls="--", lw=0.9, alpha=0.7,
                               label=r"$\pm\bar u_%s$ = %g" % (a, lim))
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize=8, loc="upper right", ncol=2 if key == "u" else 1)
            if c == 0:
                ax.set_ylabel(ylabel)
        axes[0, c].set_title(run.label, fontsize=10)
        axes[2, c].set_xlabel("t [s]")
        axes[2, c].set_xlim(run.t[0], run.t[-1])
    fig.suptitle(r"$\xi$ (anti-windup), s (sliding variable) and u (control input)",
                 fontsize=11)
    save(fig, out_dir, "fig5_xi_s_u.png")


def settling_time_of(run, tol):
    """The first row time after which the ring error stays within tol (None if e(T) > tol).
    From the CSV's rows: with --every N it is the time of a kept row, so it can come up to
    N-1 steps after the metric's."""
    e = run.col["ring_error"]
    outside = np.nonzero(~(e <= tol))[0]
    if len(outside) == 0:
        return float(run.t[0])
    last = outside[-1]
    if last == len(e) - 1:
        return None
    return float(run.t[last + 1])


def fig_ring_error(runs, out_dir):
    fig = new_figure(800, 500, layout="constrained")
    ax = fig.subplots()
    styles = run_styles(len(runs))
    colors = ["tab:blue", "tab:orange", "tab:green", "tab:purple"]
    for i, (run, ls) in enumerate(zip(runs, styles)):
        color = colors[i % len(colors)]
        e = np.maximum(run.col["ring_error"], 1e-12)
        ax.plot(run.t, e, color=color, ls=ls, lw=line_width(ls), label="e(t), %s" % run.label)
        tol = 0.05 * run.radius
        ax.axhline(tol, color=color, lw=0.8, alpha=0.6, ls=":")
        ts = settling_time_of(run, tol)
        if ts is None:
            ax.annotate("%s: not settled (e(T) = %.3g m > %.3g m)" % (run.label, e[-1], tol),
                        xy=(run.t[-1], e[-1]), xytext=(-10, 12 + 14 * i),
                        textcoords="offset points", ha="right", fontsize=9, color=color)
        else:
            ax.axvline(ts, color=color, lw=1.2, ls="--")
            ax.annotate("%s settles at t = %.2f s" % (run.label, ts), xy=(ts, tol),
                        xytext=(6, 10 + 14 * i), textcoords="offset points", fontsize=9,
                        color=color)
    ax.axhspan(1e-12, 0.05 * runs[0].radius, color="tab:green", alpha=0.08,
               label="settling band e <= 0.05 Rr (the default metrics.settle_tol)")
    ax.set_yscale("log")
    ax.set_xlim(min(r.t[0] for r in runs), max(r.t[-1] for r in runs))
    lo = min(float(np.min(np.maximum(r.col["ring_error"], 1e-12))) for r in runs)
    ax.set_ylim(max(lo * 0.5, 1e-6), None)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("ring error e [m] (distance to the nearest point of the ring)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=9, loc="upper right")
    fig.suptitle("Ring error and settling: %s" % ", ".join(r.label for r in runs), fontsize=11)
    save(fig, out_dir, "ring_error.png")


def plot_csv(paths, out_dir):
    runs = [Run(p) for p in paths]
    fig_paths(runs, out_dir)
    fig_sqrt_f(runs, out_dir)
    fig_xi_s_u(runs, out_dir)
    fig_ring_error(runs, out_dir)


# ---- simulate JSON --------------------------------------------------------------------------


def plot_simulate_json(path, out_dir):
    report = load_report(path, "ringtune.simulate/1")
    metrics = report.get("metrics") or {}
    name = (report.get("config") or {}).get("name", os.path.splitext(os.path.basename(path))[0])
    fig = new_figure(800, 600)
    ax_t = fig.add_axes([0.05, 0.42, 0.9, 0.48])
    ax_t.axis("off")
    rows = []
    for key, unit in UNITS.items():
        if isinstance(metrics.get(key), (int, float)):
            rows.append([key, "%.6g" % metrics[key], unit])
    for key in ("settled", "diverged", "termination", "t_end"):
        if key in metrics:
            value = metrics[key]
            text = (str(value).lower() if isinstance(value, bool)
                    else "%g" % value if isinstance(value, (int, float)) else str(value))
            rows.append([key, text, "s" if key == "t_end" else ""])
    if rows:
        table = ax_t.table(cellText=rows, colLabels=["metric", "value", "unit"], loc="center",
                           cellLoc="left", colWidths=[0.45, 0.3, 0.2])
        table.auto_set_font_size(False)
        table.set_fontsize(9)
        table.scale(1.0, 1.15)
    ax_t.set_title("metrics of %s (a simulate JSON holds no time series: for Figs. 3-5 pass "
                   "the --csv file)" % name, fontsize=10)
    ax = fig.add_axes([0.1, 0.08, 0.85, 0.28])
    ext = report.get("extremes") or {}
    ubar = ((report.get("config") or {}).get("controller") or {}).get("ubar")
    u_min, u_max = ext.get("u_min"), ext.get("u_max")
    if u_min and u_max:
        for i, a in enumerate(AXES):
            ax.plot([u_min[i], u_max[i]], [i, i], color=AXIS_COLORS[i], lw=8,
                    solid_capstyle="butt", label="range of u_%s" % a)
        if ubar:
            ax.plot([-b for b in ubar] + list(ubar), [0, 1, 2, 0, 1, 2], ls="none", marker="|",
                    markersize=22, color="black", label=r"limits $\pm\bar u$")
        ax.set_title("the range of u over the run, against its limits", fontsize=10)
        ax.set_yticks(range(3))
        ax.set_yticklabels(["u_x", "u_y", "u_z"])
        ax.set_ylim(-0.7, 2.7)
        ax.set_xlabel("u [m/s$^2$]")
        ax.grid(True, axis="x", alpha=0.3)
        ax.legend(fontsize=8, loc="center left", bbox_to_anchor=(1.0, 0.5))
        fig.axes[-1].set_position([0.1, 0.08, 0.7, 0.28])
    else:
        ax.axis("off")
        ax.text(0.5, 0.5, "no extremes in this file", ha="center", va="center")
    save(fig, out_dir, "simulate_metrics.png")
    print("note: a simulate JSON holds no time series; for fig3-fig5 pass the --csv file")


# ---- Pareto and compare reports -------------------------------------------------------------


def objective_vector(entry, names):
    """[value per objective] from {"objectives": {...}} or a bare {name: value} dict."""
    if not isinstance(entry, dict):
        return None
    obj = entry.get("objectives", entry)
    if not isinstance(obj, dict):
        return None
    out = []
    for n in names:
        v = obj.get(n)
        out.append(float(v) if isinstance(v, (int, float)) and not isinstance(v, bool)
                   else float("nan"))
    return out


def points(entries, names):
    rows = [objective_vector(e, names) for e in entries or []]
    rows = [r for r in rows if r is not None]
    return np.array(rows, dtype=float).reshape(-1, len(names))


def pair_layout(n):
    pairs = [(i, j) for i in range(n) for j in range(i + 1, n)]
    if not pairs:
        pairs = [(0, None)]
    cols = min(3, len(pairs))
    return pairs, int(math.ceil(len(pairs) / cols)), cols


def set_scale(ax, axis, values):
    """Log scale for positive values over more than 3 decades. With zeros among them, symlog
    whose linear part reaches the decade below the smallest positive value, the axis starting
    just below 0: every tick is >= 0 (the metrics are durations, energies, distances)."""
    v = values[np.isfinite(values)]
    pos = v[v > 0]
    if v.size < 2 or pos.size == 0 or np.min(v) < 0 or np.max(pos) / np.min(pos) <= 1e3:
        floor_at_zero(ax, axis, v)
        return
    setter = ax.set_xscale if axis == "x" else ax.set_yscale
    if np.min(v) > 0:
        setter("log")
    else:
        linthresh = 10.0 ** math.floor(math.log10(float(np.min(pos))))
        setter("symlog", linthresh=linthresh, linscale=0.5)
        (ax.set_xlim if axis == "x" else ax.set_ylim)(-0.1 * linthresh,
                                                      float(np.max(pos)) * 10.0 ** 0.15)


def floor_at_zero(ax, axis, v):
    """On a linear axis of values >= 0, no negative margin (no tick below 0)."""
    if v.size == 0 or np.min(v) < 0:
        return
    lo, hi = (ax.get_xlim if axis == "x" else ax.get_ylim)()
    if lo < 0:
        # A margin shorter than a tick step: the markers at 0 show whole, no tick below 0.
        (ax.set_xlim if axis == "x" else ax.set_ylim)(-0.02 * hi, hi)


def padded_limits(values, log):
    """[lo, hi] of finite `values` widened by 5 % of their span (of their log span on a log
    axis), or None when there are none."""
    v = values[np.isfinite(values)]
    if log:
        v = v[v > 0]
    if v.size == 0:
        return None
    lo, hi = float(np.min(v)), float(np.max(v))
    if log:
        a, b = math.log10(lo), math.log10(hi)
        pad = 0.05 * (b - a) if b > a else 0.1
        return 10 ** (a - pad), 10 ** (b + pad)
    pad = 0.05 * (hi - lo) if hi > lo else max(abs(lo) * 0.1, 0.5)
    return lo - pad, hi + pad


def nonnegative_limits(lim, values):
    """`lim` with no margin below 0 when `values` are all >= 0 (no tick below 0)."""
    v = values[np.isfinite(values)]
    if v.size and np.min(v) >= 0 and lim[0] < 0:
        return -0.02 * lim[1], lim[1]
    return lim


def pairs_figure(names, series, title, out_dir, file_name, useful=None):
    """series: list of (values Nx#obj, scatter kwargs with label). With `useful` (one boolean
    array per series: the points whose values carry no penalty), each axis's scale and limits
    come from the useful points alone, and the other points outside those limits are drawn at
    the border as triangles pointing the way they lie off-scale. Returns what was drawn: per
    pair, the axis scales and limits and how many points are off-scale; and the count of
    points off-scale in any pair."""
    pairs, rows, cols = pair_layout(len(names))
    fig = new_figure(1200, 800)
    axes = np.array(fig.subplots(rows, cols, squeeze=False)).ravel()
    if useful is None:
        useful = [np.ones(len(v), dtype=bool) for v, _ in series]
    clipping = not all(bool(np.all(u)) for u in useful)
    off_any = [np.zeros(len(v), dtype=bool) for v, _ in series]
    layout = {"pairs": [], "off_scale": 0}
    for ax, (i, j) in zip(axes, pairs):
        def chosen(k):
            return np.concatenate([v[u, k] for (v, _), u in zip(series, useful) if v.size]
                                  or [np.zeros(0)])
        set_scale(ax, "x", chosen(i))
        xlim = padded_limits(chosen(i), ax.get_xscale() == "log") if clipping else None
        ylim = None
        if j is not None:
            set_scale(ax, "y", chosen(j))
            ylim = padded_limits(chosen(j), ax.get_yscale() == "log") if clipping else None
        off_here = 0
        for k, ((values, kw), u) in enumerate(zip(series, useful)):
            if values.size == 0:
                continue
            x = values[:, i].copy()
            y = values[:, j].copy() if j is not None else np.zeros(len(values))
            off = np.zeros(len(values), dtype=bool)
            marker = np.full(len(values), "", dtype=object)
            for lim, coord, low_m, high_m in ((xlim, x, "<", ">"), (ylim, y, "v", "^")):
                if lim is None:
                    continue
                below, above = coord < lim[0], coord > lim[1]
                marker[below & ~off] = low_m
                marker[above & ~off] = high_m
                off |= below | above
                np.clip(coord, lim[0], lim[1], out=coord)
            ax.scatter(x[~off], y[~off], **kw)
            for m in ("<", ">", "v", "^"):
                pick = off & (marker == m)
                if not np.any(pick):
                    continue
                edge = dict(kw)
                edge.pop("label", None)
                edge.update(marker=m, s=max(40, kw.get("s", 30)), clip_on=False, zorder=7)
                ax.scatter(x[pick], y[pick], **edge)
            off_here += int(np.sum(off))
            off_any[k] |= off
        if xlim is not None:
            ax.set_xlim(*nonnegative_limits(xlim, chosen(i)))
        elif ax.get_xscale() == "linear":
            floor_at_zero(ax, "x", chosen(i))
        if ylim is not None:
            ax.set_ylim(*nonnegative_limits(ylim, chosen(j)))
        elif j is not None and ax.get_yscale() == "linear":
            floor_at_zero(ax, "y", chosen(j))
        ax.set_xlabel(unit_label(names[i]))
        if j is not None:
            ax.set_ylabel(unit_label(names[j]))
        else:
            ax.set_yticks([])
        ax.grid(True, alpha=0.3)
        layout["pairs"].append({"x": names[i], "y": names[j] if j is not None else None,
                                "xscale": ax.get_xscale(), "yscale": ax.get_yscale(),
                                "xlim": ax.get_xlim(), "ylim": ax.get_ylim(),
                                "off_scale": off_here})
    for ax in axes[len(pairs):]:
        ax.axis("off")
    layout["off_scale"] = int(sum(int(np.sum(o)) for o in off_any))
    handles, labels = axes[0].get_legend_handles_labels()
    if layout["off_scale"]:
        handles.append(Line2D([], [], ls="none", marker=">", color="gray", markersize=7))
        labels.append("%d penalised point%s off-scale, at the border"
                      % (layout["off_scale"], "" if layout["off_scale"] == 1 else "s"))
        title += ("\naxes fit the points that settle in every scenario; %d penalised point%s "
                  "off-scale, drawn as triangles at the border" % (
                      layout["off_scale"], "" if layout["off_scale"] == 1 else "s"))
    # The legend above the axes, under the title: it covers no data and no axis label.
    lines = title.count("\n") + 1
    fig.subplots_adjust(left=0.07, right=0.98, top=0.87 - 0.03 * lines, bottom=0.08,
                        wspace=0.3, hspace=0.35)
    fig.legend(handles, labels, loc="upper center",
               ncol=min(5 if layout["off_scale"] else 4, len(labels)), fontsize=9,
               bbox_to_anchor=(0.5, 0.975 - 0.025 * lines))
    fig.suptitle(title, fontsize=11, y=0.99)
    save(fig, out_dir, file_name)
    return layout


def report_objectives(report, fallback_entries):
    names = report.get("objectives")
    if isinstance(names, list) and names and all(isinstance(n, str) for n in names):
        return names
    for e in fallback_entries:
        obj = e.get("objectives", e) if isinstance(e, dict) else None
        if isinstance(obj, dict) and obj:
            return sorted(k for k, v in obj.items() if isinstance(v, (int, float)))
    raise PlotError("no objective names: neither \"objectives\" nor any point's objectives")


def config_name(report, path):
    cfg = report.get("config")
    if isinstance(cfg, dict) and isinstance(cfg.get("name"), str):
        return cfg["name"]
    return os.path.splitext(os.path.basename(path))[0]


def unpenalised(entries, report):
    """Whether each entry's objectives carry no penalty: it settles in every scenario (a
    scenario that does not settle adds a penalised settling time, and a diverged one
    penalises every metric). When fewer than 2 front points do, every point counts."""
    n = report.get("scenarios")
    front = [e for e in (report.get("pareto") or []) if isinstance(e, dict)]
    if not isinstance(n, int) or sum(1 for e in front if e.get("settled") == n) < 2:
        return np.ones(len(entries), dtype=bool)
    return np.array([isinstance(e, dict) and e.get("settled") == n for e in entries], dtype=bool)


def plot_pareto(path, out_dir):
    """Draws the report's figures; returns what pareto_pairs.png and pareto_parallel.png show
    (their axes' scales and limits, the points off-scale, the colour scale)."""
    report = load_report(path, "ringtune.pareto/1")
    front = report.get("pareto") or []
    names = report_objectives(report, front)
    feasible = [e for e in front if not (isinstance(e, dict) and e.get("feasible") is False)]
    infeasible = [e for e in front if isinstance(e, dict) and e.get("feasible") is False]
    dom = [e for e in feasible if isinstance(e, dict) and e.get("dominates_baseline") is True]
    rest = [e for e in feasible if not (isinstance(e, dict) and e.get("dominates_baseline"))]
    series = []
    useful = []
    size = 16 if len(front) > 50 else 30
    if rest:
        series.append((points(rest, names), dict(s=size, color="tab:blue", alpha=0.6, zorder=2,
                                                 label="front (%d)" % len(rest))))
        useful.append(unpenalised(rest, report))
    if dom:
        series.append((points(dom, names), dict(s=size, color="tab:green", alpha=0.8, zorder=2,
                                                 label="front, dominates the baseline (%d)"
                                                 % len(dom))))
        useful.append(unpenalised(dom, report))
    if infeasible:
        series.append((points(infeasible, names),
                       dict(s=size, facecolors="none", edgecolors="tab:gray", zorder=2,
                            label="front, infeasible (%d)" % len(infeasible))))
        useful.append(unpenalised(infeasible, report))
    # The baseline and the knee are the references: always inside the axes.
    base = report.get("baseline")
    if isinstance(base, dict):
        series.append((points([base], names), dict(s=90, marker="X", color="black",
                                                    zorder=5, label="baseline")))
        useful.append(np.ones(1, dtype=bool))
    knee = report.get("knee")
    if isinstance(knee, dict):
        series.append((points([knee], names), dict(s=260, marker="*", facecolors="none",
                                                    edgecolors="tab:red", linewidths=1.8,
                                                    zorder=6, label="knee")))
        useful.append(np.ones(1, dtype=bool))
    if not any(v.size for v, _ in series):
        raise PlotError("%s: the report has no points to plot" % path)
    layout = {}
    layout["pairs"] = pairs_figure(names, series, "Pareto front of %s: %d points, pairwise"
                                   % (config_name(report, path), len(front)), out_dir,
                                   "pareto_pairs.png", useful=useful)
    layout["parallel"] = fig_parallel(report, names, path, out_dir)
    journal = path + ".journal"
    if os.path.isfile(journal):
        fig_hv_history(report, names, path, journal, out_dir)
    return layout


METRIC_ORDER = ["settling_time", "overshoot", "overshoot_axial", "overshoot_radial",
                "saturation_duration", "f2_oscillation_energy", "final_ring_error",
                "control_effort", "peak_xi"]


def hv2(pts, ref):
    """Area dominated by 2-D points (minimised) below ref."""
    if len(pts) == 0:
        return 0.0
    order = np.argsort(pts[:, 0], kind="stable")
    xs, ys = pts[order, 0], np.minimum.accumulate(pts[order, 1])
    widths = np.diff(np.append(xs, ref[0]))
    return float(np.sum(widths * (ref[1] - ys)))


def hv3(pts, ref):
    """Exact volume dominated by 3-D points (minimised) below ref: a sweep along the last
    objective over a 2-D staircase kept sorted, whose area is updated at each insertion
    (O(n log n) comparisons plus the staircase's edits)."""
    from bisect import bisect_left
    order = np.argsort(pts[:, 2], kind="stable")
    p = pts[order].tolist()
    rx, ry, rz = float(ref[0]), float(ref[1]), float(ref[2])
    xs, ys = [], []
    area = 0.0
    total = 0.0
    for i, (px, py, pz) in enumerate(p):
        k = bisect_left(xs, px)
        m = len(xs)
        dominated = (k > 0 and ys[k - 1] <= py) or (k < m and xs[k] == px and ys[k] <= py)
        if not dominated:
            e = k
            while e < m and ys[e] >= py:
                e += 1
            h0 = ys[k - 1] if k > 0 else ry
            nxt = xs[k] if k < m else rx
            delta = (nxt - px) * (h0 - py)
            for j in range(k, e):
                right = xs[j + 1] if j + 1 < m else rx
                delta += (right - xs[j]) * (ys[j] - py)
            xs[k:e] = [px]
            ys[k:e] = [py]
            area += delta
        top = p[i + 1][2] if i + 1 < len(p) else rz
        if top > pz:
            total += area * (top - pz)
    return total


def hypervolume(pts, ref):
    """Exact hypervolume (minimised objectives, below ref) by slicing along the last objective
    down to hv3."""
    if len(pts) == 0:
        return 0.0
    d = pts.shape[1]
    if d == 1:
        return float(ref[0] - np.min(pts[:, 0]))
    if d == 2:
        return hv2(pts, ref)
    if d == 3:
        return hv3(pts, ref)
    order = np.argsort(pts[:, -1], kind="stable")
    pts = pts[order]
    total = 0.0
    for i in range(len(pts)):
        top = pts[i + 1, -1] if i + 1 < len(pts) else ref[-1]
        if top > pts[i, -1]:
            total += hypervolume(pts[: i + 1, :-1], ref[:-1]) * (top - pts[i, -1])
    return total


def nondominated(pts):
    """The rows of pts no other row dominates (minimised), in their order."""
    if len(pts) < 2:
        return pts
    le = np.all(pts[:, None, :] <= pts[None, :, :], axis=2)  # le[j, i]: row j <= row i
    lt = np.any(pts[:, None, :] < pts[None, :, :], axis=2)
    dominated = np.any(le & lt, axis=0)
    return pts[~dominated]


# The most evaluation counts hv_history computes the hypervolume at (plus each run's end).
HV_CHECKPOINTS = 40


def journal_records(report, path, journal):
    """The journal's records if it belongs to the report, else None with a warning: its
    header's config and tool are the report's, its records are ids 0, 1, ... in order (a
    torn last line is dropped), there are as many as the report's evaluations, and every
    front point's gains are those of the record with its id."""
    def refuse(why):
        sys.stderr.write("ringtune_plot.py: warning: %s does not belong to %s (%s); "
                         "hv_history.png is not drawn\n" % (journal, path, why))
        return None
    try:
        text = reports.read_text(journal)
    except (OSError, reports.ReportError) as e:
        return refuse(str(e))
    lines = text.split(b"\n")
    if len(lines) < 2:
        return refuse("no header line")
    lines.pop()  # after the last newline: empty, or a torn last line
    try:
        header = reports.parse(lines[0], journal + " line 1")
    except reports.ReportError as e:
        return refuse(str(e))
    if not isinstance(header, dict) or header.get("journal") != "ringtune.journal/1":
        return refuse("line 1 is not a ringtune.journal/1 header")
    if header.get("config") != report.get("config"):
        return refuse("its header's config is not the report's")
    if header.get("tool") != report.get("tool"):
        return refuse("its header's tool is not the report's")
    records = []
    for n, line in enumerate(lines[1:], start=2):
        try:
            r = reports.parse(line, "%s line %d" % (journal, n))
        except reports.ReportError as e:
            return refuse(str(e))
        if not (isinstance(r, dict) and r.get("id") == len(records)
                and not isinstance(r.get("id"), bool)
                and isinstance(r.get("aggregate"), list)
                and len(r["aggregate"]) == len(METRIC_ORDER)
                and all(isinstance(v, (int, float)) and not isinstance(v, bool)
                        for v in r["aggregate"])
                and isinstance(r.get("settled"), int) and isinstance(r.get("gains"), dict)):
            return refuse("line %d is not record id %d" % (n, len(records)))
        records.append(r)
    if len(records) != report.get("evaluations"):
        return refuse("%d records, the report has %s evaluations"
                      % (len(records), report.get("evaluations")))
    for i, p in enumerate(report.get("pareto") or []):
        if not 0 <= p["id"] < len(records):
            return refuse("pareto[%d] has id %d, beyond its %d records"
                          % (i, p["id"], len(records)))
        if records[p["id"]]["gains"] != p["gains"]:
            return refuse("pareto[%d] (id %d) has other gains than record %d"
                          % (i, p["id"], p["id"]))
    return records


def fig_hv_history(report, names, path, journal, out_dir):
    """Hypervolume of the feasible archive against evaluations, from the report's journal
    (REPORT.journal, every evaluation in id order), normalised as the report is; the stretch
    of evaluations of each run (report["runs"], in order) in its own colour."""
    scales = ((report.get("hypervolume") or {}).get("normalization") or {}).get("scales")
    scenarios = report.get("scenarios")
    if not isinstance(scales, dict) or not isinstance(scenarios, int) or len(names) > 4:
        return
    ref = np.full(len(names), 1.1)
    constraints = report.get("constraints") or []
    records = journal_records(report, path, journal)
    if not records:
        return

    def metric(r, name):
        if name == "settled_fraction":
            return r.get("settled", 0) / scenarios if scenarios > 0 else 0.0
        return float(r["aggregate"][METRIC_ORDER.index(name)])

    def feasible(r):
        for c in constraints:
            v = metric(r, c["metric"])
            if "max" in c and (v - c["max"]) / max(c["max"], 1e-9) > 0:
                return False
            if "min" in c and (c["min"] - v) / max(c["min"], 1e-9) > 0:
                return False
        return True

    n = len(records)
    scale = np.array([scales[m] for m in names], dtype=float)
    normalized = np.array([[(1.0 - metric(r, m)) if m == "settled_fraction" else metric(r, m)
                            for m in names] for r in records], dtype=float) / scale
    usable = np.array([feasible(r) for r in records]) & np.all(normalized < ref, axis=1)
    checkpoints = set(int(round(x)) for x in np.linspace(1, n, min(n, HV_CHECKPOINTS)))
    checkpoints.add(n)
    runs = [r for r in (report.get("runs") or []) if isinstance(r, dict)]
    bounds = np.cumsum([int(r.get("evaluations", 0)) for r in runs]) if runs else np.array([n])
    for b in bounds:
        if 0 < b <= n:
            checkpoints.add(int(b))
    checkpoints = sorted(checkpoints)
    front = np.zeros((0, len(names)))
    values = []
    done = 0
    hv = 0.0
    for k, c in enumerate(checkpoints):
        new = normalized[done:c][usable[done:c]]
        done = c
        if len(new):
            front = nondominated(np.vstack([front, new]))
            hv = hypervolume(front, ref)
        values.append(hv)
        sys.stderr.write("progress: hv_history: %d/%d (%d of %d evaluations, front %d)\n"
                         % (k + 1, len(checkpoints), c, n, len(front)))
        sys.stderr.flush()
    fig = new_figure(900, 500, layout="constrained")
    ax = fig.subplots()
    x = np.array(checkpoints)
    y = np.array(values)
    ax.plot(x, y, color="black", lw=1.0, zorder=3)
    colors = {"design": "tab:gray", "nlopt": "tab:blue", "ceres": "tab:orange",
              "refine": "tab:green"}
    start = 0
    labelled = set()
    for r, end in zip(runs, bounds):
        driver = str(r.get("driver", "?"))
        label = None if driver in labelled else driver
        labelled.add(driver)
        ax.axvspan(start + 0.5, end + 0.5, color=colors.get(driver, "tab:purple"), alpha=0.15,
                   label=label, lw=0)
        start = end
    final = (report.get("hypervolume") or {}).get("value")
    title = "Hypervolume of the feasible front against evaluations (%d evaluations" % n
    if isinstance(final, (int, float)):
        title += "; the report's final value %.6g" % final
    ax.set_title(title + ")", fontsize=10)
    ax.set_xlabel("evaluations")
    ax.set_ylabel("hypervolume (normalised objectives, reference 1.1)")
    ax.set_xlim(0.5, n + 0.5)
    ax.set_ylim(bottom=0.0)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=9, loc="lower right", title="run (driver)")
    save(fig, out_dir, "hv_history.png")
    print("hv_history: final hypervolume %.17g (from %s)" % (values[-1], journal))


GAIN_NAMES = ["mu1", "mu2", "k", "k2", "k3", "vref_max"]


def gain_vector(entry, gains):
    g = entry.get("gains") if isinstance(entry, dict) else None
    if not isinstance(g, dict):
        return None
    out = []
    for name in gains:
        v = g.get(name)
        out.append(float(v) if isinstance(v, (int, float)) else float("nan"))
    return out


def log_searched(report, gain):
    """Whether the report's search space has `gain` on a log scale (tuner.bounds.G.log)."""
    cfg = report.get("config") if isinstance(report.get("config"), dict) else {}
    tuner = cfg.get("tuner") if isinstance(cfg.get("tuner"), dict) else {}
    bounds = tuner.get("bounds") if isinstance(tuner.get("bounds"), dict) else {}
    b = bounds.get(gain)
    return isinstance(b, dict) and b.get("log") is True


def spread_labels(ys, gap, lo, hi):
    """Label heights near `ys` (sorted order kept) at least `gap` apart, within [lo, hi] when
    they fit: each is pushed up past the one below, then the column is shifted down if it
    overflows the top."""
    order = sorted(range(len(ys)), key=lambda k: ys[k])
    out = [0.0] * len(ys)
    prev = None
    for k in order:
        y = ys[k] if prev is None else max(ys[k], prev + gap)
        out[k] = y
        prev = y
    if order:
        over = out[order[-1]] - hi
        if over > 0:
            for k in order:
                out[k] -= over
            # then push up again from the bottom where the shift went below lo
            prev = None
            for k in order:
                y = max(out[k], lo) if prev is None else max(out[k], prev + gap)
                out[k] = y
                prev = y
    return out


def fig_parallel(report, names, path, out_dir):
    """Parallel coordinates: one vertical axis per gain and objective, each scaled to the
    range of the front and the baseline (logarithmically for a gain searched on a log scale,
    and for an objective of positive values over more than 3 decades); every front point is
    a polyline coloured by its first objective (the colour bar), and up to 20 of them are
    labelled with their evaluation ids at the right end, spread so that no two overlap.
    Returns what was drawn: the axes on a log scale, the colour bar's label and the labels'
    heights."""
    front = [e for e in (report.get("pareto") or []) if isinstance(e, dict)]
    if not front:
        return None
    gains = [g for g in GAIN_NAMES
             if any(isinstance((e.get("gains") or {}).get(g), (int, float)) for e in front)]
    base = report.get("baseline") if isinstance(report.get("baseline"), dict) else None
    knee = report.get("knee") if isinstance(report.get("knee"), dict) else None

    def row(entry):
        gv = gain_vector(entry, gains) or [float("nan")] * len(gains)
        ov = list(objective_vector(entry, names))
        return gv + ov

    rows = np.array([row(e) for e in front], dtype=float)
    extra = [row(x) for x in (base, knee) if x is not None]
    everything = np.vstack([rows] + ([np.array(extra, dtype=float)] if extra else []))
    lo = np.nanmin(everything, axis=0)
    hi = np.nanmax(everything, axis=0)
    axis_names = gains + list(names)
    log = []
    for k, name in enumerate(axis_names):
        positive = bool(np.isfinite(lo[k]) and lo[k] > 0)
        if k < len(gains):
            log.append(positive and log_searched(report, name) and hi[k] > lo[k])
        else:
            log.append(positive and hi[k] / lo[k] > 1e2)
    log = np.array(log, dtype=bool)
    tlo = np.where(log, np.log10(np.where(log, lo, 1.0)), lo)
    thi = np.where(log, np.log10(np.where(log, hi, 1.0)), hi)
    span = np.where(thi > tlo, thi - tlo, 1.0)

    def scaled(r):
        r = np.asarray(r, dtype=float)
        with np.errstate(divide="ignore", invalid="ignore"):
            t = np.where(log, np.log10(np.where(log & (r > 0), r, np.nan)), r)
        return (t - tlo) / span

    def wrapped(name):
        """A long metric name broken at the underscore nearest its middle."""
        if len(name) <= 14 or "_" not in name:
            return name
        cuts = [k for k, ch in enumerate(name) if ch == "_"]
        k = min(cuts, key=lambda c: abs(c - len(name) / 2.0))
        return name[:k + 1] + "\n" + name[k + 1:]

    labels = [g + ("\n(log)" if log[k] else "") for k, g in enumerate(gains)]
    labels += [wrapped(n) + "\n" + unit_label(n)[len(n) + 1:] + (" (log)" if log[len(gains) + k] else "")
               if UNITS.get(n) else wrapped(n) + ("\n(log)" if log[len(gains) + k] else "")
               for k, n in enumerate(names)]
    x = np.arange(len(labels))
    fig = new_figure(1200, 600, layout="constrained")
    ax = fig.subplots()
    cmap = plt.get_cmap("viridis")
    # The colour: the first objective, on a log scale when it spans more than a decade.
    c0 = len(gains)
    cvalues = rows[:, c0]
    if np.isfinite(lo[c0]) and lo[c0] > 0 and hi[c0] / lo[c0] > 10:
        norm = matplotlib.colors.LogNorm(vmin=lo[c0], vmax=hi[c0] if hi[c0] > lo[c0] else lo[c0] * 10)
    else:
        norm = matplotlib.colors.Normalize(vmin=lo[c0], vmax=hi[c0] if hi[c0] > lo[c0] else lo[c0] + 1)
    for entry, r, c in zip(front, rows, cvalues):
        color = cmap(norm(c)) if np.isfinite(c) else "gray"
        ax.plot(x, scaled(r), color=color, lw=0.9, alpha=0.55, zorder=2)
    # Up to 20 id labels, evenly through the front's order, spread apart at the right end.
    step = 1 if len(front) <= 20 else int(math.ceil(len(front) / 20.0))
    chosen = [i for i in range(0, len(front), step) if "id" in front[i]]
    ends = [float(scaled(rows[i])[-1]) for i in chosen]
    ends = [e if np.isfinite(e) else 0.0 for e in ends]
    heights = spread_labels(ends, 0.045, -0.05, 1.05)
    for i, y_end, y_label in zip(chosen, ends, heights):
        c = cvalues[i]
        color = cmap(norm(c)) if np.isfinite(c) else "gray"
        ax.annotate(str(front[i]["id"]), xy=(x[-1], y_end), xytext=(x[-1] + 0.22, y_label),
                    textcoords="data", fontsize=7, color=color, va="center",
                    arrowprops=dict(arrowstyle="-", color=color, lw=0.5, alpha=0.7))
    if base is not None:
        ax.plot(x, scaled(row(base)), color="black", lw=2.4, ls="--", zorder=5, label="baseline")
    if knee is not None:
        ax.plot(x, scaled(row(knee)), color="tab:red", lw=2.6, zorder=6,
                label="knee (id %s)" % knee.get("id", "?"))
    for xi, (a, b) in enumerate(zip(lo, hi)):
        ax.axvline(xi, color="gray", lw=0.8, zorder=1)
        ax.annotate("%.3g" % b, xy=(xi, 1.0), xytext=(0, 4), textcoords="offset points",
                    ha="center", fontsize=8)
        ax.annotate("%.3g" % a, xy=(xi, 0.0), xytext=(0, -12), textcoords="offset points",
                    ha="center", fontsize=8)
    ax.set_xticks(x)
    ax.set_xticklabels(labels, fontsize=9)
    ax.tick_params(axis="x", pad=16)
    ax.set_yticks([])
    ax.set_xlim(-0.3, len(labels) - 0.4)
    ax.set_ylim(-0.08, 1.08)
    ax.axvspan(len(gains) - 0.5, len(labels) - 0.4, color="tab:blue", alpha=0.05)
    ax.legend(fontsize=9, loc="upper left", bbox_to_anchor=(0.0, -0.16), ncol=2, frameon=False)
    mappable = matplotlib.cm.ScalarMappable(norm=norm, cmap=cmap)
    mappable.set_array([])
    colour_label = "line colour: " + unit_label(names[0])
    bar = fig.colorbar(mappable, ax=ax, pad=0.01, fraction=0.03)
    bar.set_label(colour_label, fontsize=9)
    ax.set_title("Gains (left) and objectives (right) of the %d front points of %s\n"
                 "each axis runs from its minimum (bottom) to its maximum (top), (log): on a log "
                 "scale; labels are evaluation ids%s"
                 % (len(front), config_name(report, path),
                    "" if step == 1 else " (every %d-th point)" % step),
                 fontsize=10)
    save(fig, out_dir, "pareto_parallel.png")
    return {"axes": axis_names, "log_axes": [n for n, l in zip(axis_names, log) if l],
            "colorbar": colour_label, "labels": [str(front[i]["id"]) for i in chosen],
            "label_heights": heights}


def plot_evaluate(path, out_dir):
    report = load_report(path, "ringtune.evaluate/1")
    per = [p for p in (report.get("per_scenario") or []) if isinstance(p, dict)]
    if not per:
        raise PlotError("%s: the evaluate report has no per_scenario metrics" % path)
    metrics = [m for m in ["settling_time", "overshoot", "saturation_duration",
                           "f2_oscillation_energy", "final_ring_error", "control_effort",
                           "peak_xi", "overshoot_axial", "overshoot_radial"]
               if all(isinstance(p.get(m), (int, float)) for p in per)]
    aggregate = report.get("aggregate") if isinstance(report.get("aggregate"), dict) else {}
    aggregation = report.get("aggregation") if isinstance(report.get("aggregation"), dict) else {}
    names = [str(p.get("name", i)) for i, p in enumerate(per)]
    settled = [bool(p.get("settled")) for p in per]
    fig = new_figure(1200, 800, layout="constrained")
    cols = 3
    rows = int(math.ceil(len(metrics) / cols))
    axes = np.array(fig.subplots(rows, cols, squeeze=False)).ravel()
    x = np.arange(len(per))
    for ax, m in zip(axes, metrics):
        values = np.array([float(p[m]) for p in per])
        worst = int(np.argmax(values))
        colors = ["tab:blue" if s else "tab:orange" for s in settled]
        bars = ax.bar(x, values, color=colors, edgecolor="black", linewidth=0.4)
        for b, s in zip(bars, settled):
            if not s:
                b.set_hatch("//")
        bars[worst].set_edgecolor("tab:red")
        bars[worst].set_linewidth(1.6)
        if isinstance(aggregate.get(m), (int, float)):
            ax.axhline(float(aggregate[m]), color="black", lw=1.0, ls="--",
                       label="%s = %.3g" % (aggregation.get(m, "aggregate"), aggregate[m]))
            ax.legend(fontsize=8, loc="best", framealpha=0.6)
        ax.set_title("%s (worst: %s)" % (unit_label(m), names[worst]), fontsize=9)
        ax.set_xticks(x)
        ax.set_xticklabels(names if len(per) <= 16 else [str(i) for i in x], rotation=60,
                           fontsize=7, ha="right")
        ax.grid(True, axis="y", alpha=0.3)
    for ax in axes[len(metrics):]:
        ax.set_visible(False)
    gains = report.get("gains") if isinstance(report.get("gains"), dict) else {}
    gtext = ", ".join("%s=%s" % (k, "-" if v is None else "%.4g" % v) for k, v in gains.items())
    fig.suptitle("Per-scenario metrics of %s (%d scenarios, %d settled; orange hatched: not "
                 "settled; red edge: worst)\ngains %s"
                 % (config_name(report, path), len(per), sum(settled), gtext), fontsize=10)
    save(fig, out_dir, "evaluate_scenarios.png")


FAMILY_STYLE = {"gradient": ("tab:orange", "s"), "damped": ("tab:blue", "o"),
                "damped_ff": ("tab:green", "^"), "gradient_ff": ("tab:red", "v")}
OTHER_STYLES = [("tab:green", "^"), ("tab:purple", "D"), ("tab:brown", "v"), ("tab:pink", "P")]


def compare_families(report):
    """[(name, front, baseline, knee, configured)] from "families" (a list, or an object keyed
    by name); a point list may be called "pareto" or "front"."""
    fams = report.get("families")
    if isinstance(fams, dict):
        fams = [dict(v, name=v.get("name", k)) if isinstance(v, dict) else {"name": k}
                for k, v in fams.items()]
    if not isinstance(fams, list) or not fams:
        raise PlotError("the compare report has no \"families\"")
    out = []
    for k, fam in enumerate(fams):
        if not isinstance(fam, dict):
            continue
        name = str(fam.get("name", "family %d" % (k + 1)))
        front = fam.get("pareto", fam.get("front")) or []
        out.append((name, front, fam.get("baseline"), fam.get("knee"), fam.get("configured")))
    return out


def plot_compare(path, out_dir):
    report = load_report(path, "ringtune.compare/1")
    fams = compare_families(report)
    names = report_objectives(report, [e for fam in fams for e in fam[1]])
    series, baselines = [], []
    top_base = report.get("baseline")
    other = iter(OTHER_STYLES * 4)
    styles = {}
    for fam in fams:
        styles[fam[0]] = FAMILY_STYLE.get(fam[0]) or next(other)
    size = 18 if sum(len(fam[1]) for fam in fams) > 100 else 30
    for name, front, _, _, _ in fams:
        color, marker = styles[name]
        ok = [e for e in front if not (isinstance(e, dict) and e.get("feasible") is False)]
        bad = [e for e in front if isinstance(e, dict) and e.get("feasible") is False]
        series.append((points(ok, names),
                       dict(s=size, color=color, marker=marker, alpha=0.7, zorder=2,
                            edgecolors="black", linewidths=0.3,
                            label="%s front (%d)" % (name, len(ok)))))
        if bad:
            series.append((points(bad, names),
                           dict(s=size, marker=marker, facecolors="none", edgecolors=color,
                                zorder=2, label="%s front, infeasible (%d)" % (name, len(bad)))))
    for name, _, base, _, _ in fams:
        base = base if isinstance(base, dict) else top_base
        if isinstance(base, dict):
            v = points([base], names)
            if v.size and not any(np.allclose(v, b, equal_nan=True) for b, _ in baselines):
                baselines.append((v, name))
    for v, name in baselines:
        label = "baseline" if len(baselines) == 1 else "baseline (%s)" % name
        series.append((v, dict(s=90, marker="X", color="black", zorder=5, label=label)))
    for name, _, _, _, configured in fams:
        if isinstance(configured, dict):
            color, _ = styles[name]
            series.append((points([configured], names),
                           dict(s=170, marker="P", color=color, edgecolors="black",
                                linewidths=0.8, zorder=3, label="configured gains (%s)" % name)))
    for name, _, _, knee, _ in fams:
        if isinstance(knee, dict):
            color, _ = styles[name]
            series.append((points([knee], names), dict(s=280, marker="*", facecolors="none",
                                                        edgecolors=color, linewidths=2.0,
                                                        zorder=6, label="knee (%s)" % name)))
    if not any(v.size for v, _ in series):
        raise PlotError("%s: the compare report has no points to plot" % path)
    pairs_figure(names, series, "Fronts of %s: %s" % (
        config_name(report, path), " vs ".join(fam[0] for fam in fams)), out_dir,
        "compare_fronts.png")


# ---- main -----------------------------------------------------------------------------------


def plot_sensitivity(path, out_dir):
    report = load_report(path, "ringtune.sensitivity/1")
    names = list(report["objectives"]) + ["settled"]
    gains = [g for g in report["gains"] if g["down"] and g["up"]]
    if not gains:
        raise PlotError("%s: the sensitivity report has no gain with samples" % path)
    gains.sort(key=lambda g: g["sharpness"])  # barh draws from the bottom: sharpest on top
    step = float(report["steps"][0])
    height = 200 + 150 * len(names)
    fig = new_figure(1200, height, layout="constrained")
    axes = np.array(fig.subplots(len(names), 1, squeeze=False)).ravel()
    y = np.arange(len(gains))
    for ax, name in zip(axes, names):
        down, up = [], []
        for g in gains:
            for side, out in ((g["down"][0], down), (g["up"][0], up)):
                e = side["settled_elasticity"] if name == "settled" else side["elasticity"][name]
                out.append(np.nan if e is None else 100.0 * float(e) * float(side["step"]))
        d = np.array(down)
        u = np.array(up)
        ax.barh(y - 0.2, np.nan_to_num(d), height=0.4, color="tab:blue",
                label="gain -%.3g %%" % (100 * step))
        ax.barh(y + 0.2, np.nan_to_num(u), height=0.4, color="tab:orange",
                label="gain +%.3g %%" % (100 * step))
        for yi, (a, b) in enumerate(zip(d, u)):
            if np.isnan(a) or np.isnan(b):
                ax.text(0, yi, " n/a", va="center", fontsize=7)
        finite = np.abs(np.concatenate([d[~np.isnan(d)], u[~np.isnan(u)]]))
        reach = float(finite.max()) if finite.size else 0.0
        if reach > 100.0:
            ax.set_xscale("symlog", linthresh=1.0)
        if reach == 0.0:
            ax.set_xlim(-1.0, 1.0)
            ax.text(0.5, 0.5, "no change at this step", transform=ax.transAxes, ha="center",
                    va="center", fontsize=9, color="dimgray")
        else:
            ax.set_xlim(-1.08 * reach, 1.08 * reach)  # symmetric: the sides compare at a glance
        ax.axvline(0.0, color="black", lw=0.8)
        ax.set_yticks(y)
        ax.set_yticklabels([g["name"] for g in gains])
        label = "the settled count" if name == "settled" else name
        ax.set_xlabel("relative change of %s [%%]" % label)
        ax.grid(True, axis="x", alpha=0.3)
        ax.legend(fontsize=8, loc="best", framealpha=0.6)
    point = report["point"]
    sharpest = report.get("sharpest")
    fig.suptitle("Sensitivity of %s (%d scenarios, %d settled): relative change per objective at "
                 "gain x (1 -/+ %.3g %%)%s"
                 % (point["label"], report["scenarios"], report["settled"], 100 * step,
                    "; sharpest in %s" % sharpest if sharpest else ""), fontsize=10)
    save(fig, out_dir, "sensitivity_tornado.png")


def main(argv):
    parser = argparse.ArgumentParser(prog="ringtune_plot.py",
                                     description="The figures of `ringtune plot`.")
    parser.add_argument("kind", choices=["csv", "simulate", "pareto", "compare", "evaluate",
                                         "sensitivity"])
    parser.add_argument("inputs", nargs="+")
    parser.add_argument("--out", required=True)
    parser.add_argument("--unit", action="append", default=[], metavar="METRIC=UNIT")
    args = parser.parse_args(argv)
    for item in args.unit:
        name, _, unit = item.partition("=")
        UNITS[name] = unit
    os.makedirs(args.out, exist_ok=True)
    plt.rcParams.update({"font.size": 10, "axes.titlesize": 10, "legend.framealpha": 0.85})
    try:
        if args.kind == "csv":
            plot_csv(args.inputs, args.out)
        elif len(args.inputs) != 1:
            raise PlotError("kind %s takes one input" % args.kind)
        elif args.kind == "simulate":
            plot_simulate_json(args.inputs[0], args.out)
        elif args.kind == "pareto":
            plot_pareto(args.inputs[0], args.out)
        elif args.kind == "evaluate":
            plot_evaluate(args.inputs[0], args.out)
        elif args.kind == "sensitivity":
            plot_sensitivity(args.inputs[0], args.out)
        else:
            plot_compare(args.inputs[0], args.out)
    except (PlotError, OSError, ValueError, KeyError) as exc:
        sys.stderr.write("ringtune_plot.py: %s\n" % (exc,))
        return 1
    except KeyboardInterrupt:
        sys.stderr.write("ringtune_plot.py: interrupted\n")
        return 130
    except Exception as exc:  # noqa: BLE001  (one line, never a traceback)
        sys.stderr.write("ringtune_plot.py: cannot draw %s: %s: %s\n"
                         % (", ".join(args.inputs), type(exc).__name__, reports.clip(exc, 200)))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

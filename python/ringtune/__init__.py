"""ringtune in Python: load a config, simulate, evaluate and tune gains in process.

    import ringtune
    cfg = ringtune.load_config("builtin:paper_case2_damped", {"gains.k": 1.0})
    run = cfg.simulate()                      # NumPy arrays named as the CSV's columns
    res = cfg.evaluate(np.array([[10, 2, 0.5, 2, 1], [10, 2, 1.0, 2, 1]]))  # in parallel
    report = ringtune.load_config("builtin:ci_sanity").tune(budget=60)      # the report dict
    front = ringtune.read_report(report)     # the front as arrays

The numbers are the C++ library's (the same calls as the ringtune CLI); see the README's
"Using ringtune from Python".
"""

import json as _json
import os as _os

import numpy as _np

from ._ringtune import (  # noqa: F401  (the public API)
    GAIN_NAMES,
    METRIC_NAMES,
    Config,
    ConfigError,
    Error,
    IoError,
    OutputError,
    ResumeError,
    __version__,
    builtin_configs,
    default_threads,
    git_hash,
    load_config,
)

__all__ = [
    "Config", "ConfigError", "Error", "GAIN_NAMES", "IoError", "METRIC_NAMES", "OutputError",
    "ResumeError", "builtin_configs", "default_threads", "load_config", "read_report",
]

_PARETO = "ringtune.pareto/1"
_COMPARE = "ringtune.compare/1"


def _gains_row(gains, where):
    """A report's gains object as the six numbers of GAIN_NAMES (vref_max None: inf)."""
    if not isinstance(gains, dict):
        raise ValueError("%s: %r must be an object of gains" % (where, gains))
    row = []
    for name in GAIN_NAMES:
        if name not in gains:
            raise ValueError("%s: missing %s" % (where, name))
        v = gains[name]
        if v is None and name == "vref_max":
            v = float("inf")
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise ValueError("%s.%s: %r must be a number" % (where, name, v))
        row.append(float(v))
    return row


def _objective_row(values, names, where):
    if not isinstance(values, dict):
        raise ValueError("%s: %r must be an object of objectives" % (where, values))
    row = []
    for name in names:
        v = values.get(name)
        if v is None:
            row.append(float("nan"))  # written as null when it was not finite
        elif isinstance(v, bool) or not isinstance(v, (int, float)):
            raise ValueError("%s.%s: %r must be a number or null" % (where, name, v))
        else:
            row.append(float(v))
    return row


def _front(section, names, where):
    """One family's front: 'pareto', 'knee', 'baseline' and 'hypervolume' of a report."""
    points = section.get("pareto")
    if not isinstance(points, list):
        raise ValueError("%s.pareto: must be an array" % where)
    m = len(names)
    n = len(points)
    gains = _np.empty((n, len(GAIN_NAMES)))
    objectives = _np.empty((n, m))
    normalized = _np.empty((n, m))
    ids = _np.empty(n, dtype=_np.int64)
    settled = _np.empty(n, dtype=_np.int64)
    feasible = _np.empty(n, dtype=bool)
    dominates = _np.empty(n, dtype=bool)
    violation = _np.empty(n)
    flags = []
    for i, p in enumerate(points):
        w = "%s.pareto[%d]" % (where, i)
        if not isinstance(p, dict):
            raise ValueError("%s: must be an object" % w)
        try:
            gains[i] = _gains_row(p["gains"], w + ".gains")
            objectives[i] = _objective_row(p["objectives"], names, w + ".objectives")
            normalized[i] = _objective_row(p["normalized"], names, w + ".normalized")
            ids[i] = p["id"]
            settled[i] = p["settled"]
            feasible[i] = p["feasible"]
            dominates[i] = p["dominates_baseline"]
            violation[i] = p["violation"]
            flags.append(list(p["flags"]))
        except KeyError as e:
            raise ValueError("%s: missing %s" % (w, e.args[0])) from None
    knee = section.get("knee")
    if knee is not None and not (isinstance(knee, dict) and isinstance(knee.get("index"), int)
                                 and 0 <= knee["index"] < n):
        raise ValueError("%s.knee: must be null or an object whose index is a row of pareto"
                         % where)
    baseline = section.get("baseline")
    if not isinstance(baseline, dict) or "gains" not in baseline or "objectives" not in baseline:
        raise ValueError("%s.baseline: must be an object with gains and objectives" % where)
    hv = section.get("hypervolume")
    return {
        "objective_names": list(names),
        "gain_names": list(GAIN_NAMES),
        "gains": gains,
        "objectives": objectives,
        "normalized": normalized,
        "id": ids,
        "settled": settled,
        "feasible": feasible,
        "dominates_baseline": dominates,
        "violation": violation,
        "flags": flags,
        "knee": None if knee is None else int(knee["index"]),
        "baseline": {
            "gains": _np.array(_gains_row(baseline["gains"], where + ".baseline.gains")),
            "objectives": _np.array(
                _objective_row(baseline["objectives"], names, where + ".baseline.objectives")),
            "settled": baseline.get("settled"),
        },
        "hypervolume": None if not isinstance(hv, dict) else hv.get("value"),
    }


def read_report(report):
    """The front of a tune or sanity report ("ringtune.pareto/1") as NumPy arrays.

    `report` is a path (str or os.PathLike) to a report written by `ringtune tune` or
    `ringtune sanity`, or the dict Config.tune() returns. Returns a dict: objective_names,
    gain_names, gains (P x 6: mu1, mu2, k, k2, k3, vref_max; inf for no cap), objectives
    (P x m, the reported values), normalized (P x m), id, settled, feasible,
    dominates_baseline, violation, flags, knee (an index into the rows, or None), baseline
    (gains, objectives, settled), hypervolume, partial, and report (the whole parsed report).

    A comparison report ("ringtune.compare/1") gives {"families": {name: front}, "report": ...}
    with one such front per family. A file that is not one of these raises ValueError naming
    what is wrong.
    """
    if isinstance(report, dict):
        doc = report
        where = "report"
    elif isinstance(report, (str, _os.PathLike)):
        where = _os.fspath(report)
        with open(where, "rb") as f:
            text = f.read()
        try:
            doc = _json.loads(text)
        except ValueError as e:
            raise ValueError("%s: not valid JSON: %s" % (where, e)) from None
    else:
        raise TypeError("report must be a path or a report dict, not %s" % type(report).__name__)
    if not isinstance(doc, dict):
        raise ValueError("%s: must be a JSON object (a ringtune report)" % where)
    schema = doc.get("schema")
    if schema not in (_PARETO, _COMPARE):
        raise ValueError("%s: schema %r is not %r or %r" % (where, schema, _PARETO, _COMPARE))
    names = doc.get("objectives")
    if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
        raise ValueError("%s.objectives: must be an array of names" % where)
    if schema == _PARETO:
        out = _front(doc, names, where)
        out["partial"] = bool(doc.get("partial", False))
        out["report"] = doc
        return out
    families = doc.get("families")
    if not isinstance(families, list) or not all(isinstance(f, dict) for f in families):
        raise ValueError("%s.families: must be an array of objects" % where)
    out = {}
    for i, fam in enumerate(families):
        out[fam.get("name", str(i))] = _front(fam, names, "%s.families[%d]" % (where, i))
    return {"families": out, "report": doc}

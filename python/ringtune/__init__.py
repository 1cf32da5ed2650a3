"""ringtune in Python: load a config, simulate, evaluate and tune gains in process.

    import ringtune
    cfg = ringtune.load_config("builtin:paper_case2_damped", {"gains.k": 1.0})
    run = cfg.simulate()                      # NumPy arrays named as the CSV's columns
    res = cfg.evaluate(np.array([[10, 2, 0.5, 2, 1], [10, 2, 1.0, 2, 1]]))  # in parallel
    report = ringtune.load_config("builtin:ci_sanity").tune(budget=60)      # the report dict
    front = ringtune.read_report(report)     # the front as arrays

The numbers are the C++ library's (the same calls as the ringtune CLI); docs/python.md is the
manual. help() on each name below is its reference.

Functions: load_config, read_report, sensitivity, verify, builtin_configs, default_threads.
Classes: Config (simulate, evaluate, tune, sensitivity, verify); the errors Error, ConfigError (a ValueError),
IoError and OutputError (OSErrors) and ResumeError.
Constants: GAIN_NAMES (the six gains, in the order of a gains vector: mu1, mu2, k, k2, k3,
vref_max), METRIC_NAMES (the nine metrics, in the order of a journal's aggregate),
__version__ (ringtune's version) and git_hash (the commit it was built from).
"""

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
    "sensitivity", "verify",
]

from . import _reports

_PARETO = "ringtune.pareto/1"
_COMPARE = "ringtune.compare/1"
_SCHEMAS = None


def _schemas():
    global _SCHEMAS
    if _SCHEMAS is None:
        here = _os.path.dirname(_os.path.abspath(__file__))
        _SCHEMAS = _reports.Schemas(_reports.find_schemas(
            _os.environ.get("RINGTUNE_SCHEMA_DIR"), _os.path.join(here, "schemas")))
    return _SCHEMAS


def _gains_row(gains):
    """A report's gains object (schema-checked) as the six numbers of GAIN_NAMES."""
    return [float("inf") if gains.get(n) is None else float(gains[n]) for n in GAIN_NAMES]


def _objective_row(values, names):
    return [float("nan") if values.get(n) is None else float(values[n]) for n in names]


def _front(section, names):
    """One family's front: 'pareto', 'knee', 'baseline' and 'hypervolume' of a report."""
    points = section["pareto"]
    n = len(points)
    out = {
        "objective_names": list(names),
        "gain_names": list(GAIN_NAMES),
        "gains": _np.array([_gains_row(p["gains"]) for p in points], dtype=float)
        .reshape(n, len(GAIN_NAMES)),
        "objectives": _np.array([_objective_row(p["objectives"], names) for p in points],
                                dtype=float).reshape(n, len(names)),
        "normalized": _np.array([_objective_row(p["normalized"], names) for p in points],
                                dtype=float).reshape(n, len(names)),
        "id": _np.array([p["id"] for p in points], dtype=_np.int64),
        "settled": _np.array([p["settled"] for p in points], dtype=_np.int64),
        "feasible": _np.array([p["feasible"] for p in points], dtype=bool),
        "dominates_baseline": _np.array([p["dominates_baseline"] for p in points], dtype=bool),
        "violation": _np.array([float(p["violation"]) for p in points], dtype=float),
        "flags": [list(p["flags"]) for p in points],
    }
    knee = section.get("knee")
    out["knee"] = None if knee is None or "index" not in knee else int(knee["index"])
    baseline = section["baseline"]
    out["baseline"] = {
        "gains": _np.array(_gains_row(baseline.get("gains") or {}), dtype=float),
        "objectives": _np.array(_objective_row(baseline.get("objectives") or {}, names),
                                dtype=float),
        "settled": baseline.get("settled"),
    }
    hv = section.get("hypervolume")
    out["hypervolume"] = None if not isinstance(hv, dict) else hv.get("value")
    return out


def read_report(report):
    """The front of a tune, sanity or compare report as NumPy arrays.

    Parameters
    ----------
    report : str, os.PathLike or dict
        A path to a report written by ``ringtune tune``, ``ringtune sanity --out`` or
        ``ringtune compare`` (schema "ringtune.pareto/1" or "ringtune.compare/1"), or the dict
        ``Config.tune()`` returns.

    Returns
    -------
    dict
        For a Pareto report: objective_names, gain_names, gains (P x 6: mu1, mu2, k, k2, k3,
        vref_max; inf for no cap), objectives (P x m, the reported values), normalized
        (P x m), id and settled (int64 arrays), feasible and dominates_baseline (bool arrays),
        violation, flags (lists of str), knee (an index into the rows, or None), baseline
        (gains, objectives, settled), hypervolume, partial, and report (the whole parsed
        report). For a comparison report: {"families": {name: front}, "report": ...}.

    Raises
    ------
    ringtune.ConfigError
        (a ValueError) if the report is not what ringtune writes, with a one-line message
        naming the file, the field (its JSON path), the value and the rule: a file larger than
        64 MiB (read in bounded chunks, so /dev/zero is refused), text that is not JSON, a key
        repeated in one object, NaN or Infinity, nesting deeper than 64 levels, a field that
        breaks the repository's schema (schemas/pareto.schema.json, compare.schema.json), or
        a point that lacks one of the report's objectives.
    OSError
        if the file cannot be read.
    TypeError
        if `report` is neither a path nor a dict.

    Example
    -------
    >>> front = ringtune.read_report("results/paper_tune.json")   # doctest: +SKIP
    >>> front["objectives"][front["knee"]]                        # doctest: +SKIP
    """
    doc, _, schema = _load_report(report, [_PARETO, _COMPARE])
    names = doc["objectives"]
    if schema == _PARETO:
        out = _front(doc, names)
        out["partial"] = bool(doc.get("partial", False))
        out["report"] = doc
        return out
    out = {}
    for i, fam in enumerate(doc["families"]):
        out[fam.get("name", str(i))] = _front(fam, names)
    return {"families": out, "report": doc}


def _load_report(report, kinds):
    """The report (a path, read bounded and parsed, or a dict), checked against the schemas of
    `kinds`: (doc, origin, schema). ConfigError naming the file and field, TypeError for
    another type."""
    if isinstance(report, dict):
        doc, origin = report, "report"
    elif isinstance(report, (str, bytes, _os.PathLike)):
        origin = _os.fsdecode(report)
        try:
            doc = _reports.parse(_reports.read_text(origin), origin)
        except _reports.ReportError as e:
            raise ConfigError(str(e)) from None
    else:
        raise TypeError("report must be a path or a report dict, not %s" % type(report).__name__)
    try:
        schema = _schemas().check(doc, origin, kinds=kinds)
    except _reports.ReportError as e:
        raise ConfigError(str(e)) from None
    return doc, origin, schema


def _report_point(report, point):
    """The report (parsed and schema-checked), the chosen point and its label."""
    doc, origin, _ = _load_report(report, [_PARETO])
    knee = doc.get("knee")
    knee_index = None if knee is None or "index" not in knee else int(knee["index"])
    if point is None or point == "knee":
        if knee_index is None:
            raise ConfigError("%s: point: the report has no knee (name a point by its id or "
                              "'baseline')" % origin)
        index = knee_index
    elif point == "baseline":
        index = -1
    elif isinstance(point, int) and not isinstance(point, bool):
        ids = [p["id"] for p in doc["pareto"]]
        if point not in ids:
            raise ConfigError("%s: point: no front point has the evaluation id %d (ids: %s)"
                              % (origin, point, ", ".join(str(i) for i in sorted(ids))))
        index = ids.index(point)
    else:
        raise TypeError("point must be 'knee', 'baseline', an evaluation id (int) or None, not %r"
                        % (point,))
    if index < 0:
        entry, label, pid = doc["baseline"], "the baseline", None
    else:
        entry = doc["pareto"][index]
        pid = entry["id"]
        label = "pareto[%d] (evaluation %d%s)" % (index, pid,
                                                  ", the knee" if index == knee_index else "")
    config = load_config(dict(doc["config"], gains=entry["gains"]))
    return doc, origin, entry, label, pid, config


def _from(out, origin, label, pid):
    out["report"] = origin
    out["point"]["label"] = label
    out["point"]["id"] = pid
    return out


def sensitivity(report, point=None, steps=None, threads=None):
    """The local sensitivity of a report point to each searched gain (``ringtune sensitivity``).

    Parameters
    ----------
    report : str, os.PathLike or dict
        A tune report (schema "ringtune.pareto/1"): a path, or the dict ``Config.tune()``
        returns.
    point : str, int or None, optional
        "knee" (the default), "baseline", or a front point's evaluation id.
    steps : float, sequence of float or None, optional
        The relative steps of the elasticities, each in (0, 1) (default: 0.1).
    threads : int or None, optional
        Threads to use (default: the number of cores); the result is the same at every count.

    Returns
    -------
    dict
        The report ``ringtune sensitivity REPORT --json`` writes (schema
        "ringtune.sensitivity/1"), the same values: see ``Config.sensitivity``.

    Raises
    ------
    ringtune.ConfigError
        (a ValueError) if the report is not what ringtune writes, has no knee (for the
        default point) or no point of that id, or if a step is not in (0, 1).
    OSError
        if the report cannot be read.
    TypeError
        if `report` or `point` has the wrong type.
    """
    _, origin, entry, label, pid, config = _report_point(report, point)
    out = config.sensitivity(entry["gains"], steps=steps, threads=threads)
    return _from(out, origin, label, pid)


def verify(report, scenarios, seed, point=None, threads=None):
    """Checks a report point on a fresh batch from the config's generators (``ringtune verify``).

    Parameters
    ----------
    report : str, os.PathLike or dict
        A tune report (schema "ringtune.pareto/1"): a path, or the dict ``Config.tune()``
        returns.
    scenarios : int
        Scenarios of the fresh batch, 1 to 100000, shared among the generators.
    seed : int
        Seed of the fresh batch (generator g draws with seed + g).
    point : str, int or None, optional
        "knee" (the default), "baseline", or a front point's evaluation id.
    threads : int or None, optional
        Threads to use (default: the number of cores); the result is the same at every count.

    Returns
    -------
    dict
        The report ``ringtune verify REPORT --json`` writes (schema "ringtune.verify/1"); its
        "holds" is True when the point settles at least the share of scenarios it settled in
        the report, dominates the baseline and meets every constraint (``verify`` exits 0).

    Raises
    ------
    ringtune.ConfigError
        (a ValueError) if the report is not what ringtune writes, has no such point, or its
        config has no scenario generator.
    ValueError, TypeError
        for `scenarios`, `seed` or `point` out of range or of the wrong type.
    OSError
        if the report cannot be read.
    """
    doc, origin, entry, label, pid, config = _report_point(report, point)
    out = config.verify(entry["gains"], scenarios, seed, reported_settled=entry["settled"],
                        reported_scenarios=doc["scenarios"], threads=threads)
    return _from(out, origin, label, pid)

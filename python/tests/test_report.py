"""ringtune.read_report: a report's front as arrays."""
import json
import os

import numpy as np
import pytest

import ringtune
from conftest import SOURCE_DIR, run_cli


@pytest.fixture(scope="module")
def cli_report(tmp_path_factory):
    out = tmp_path_factory.mktemp("report") / "t.json"
    run_cli("tune", "builtin:ci_sanity", "--budget", 40, "--threads", 2, "--out", out)
    return out


def test_front_arrays_hold_the_report(cli_report):
    doc = json.loads(cli_report.read_text())
    front = ringtune.read_report(cli_report)
    names = doc["objectives"]
    n = len(doc["pareto"])
    assert front["objective_names"] == names
    assert front["gains"].shape == (n, 6) and front["objectives"].shape == (n, len(names))
    for i, p in enumerate(doc["pareto"]):
        for j, g in enumerate(ringtune.GAIN_NAMES):
            want = float("inf") if p["gains"][g] is None else p["gains"][g]
            assert front["gains"][i, j] == want
        assert front["objectives"][i].tolist() == [p["objectives"][k] for k in names]
        assert front["normalized"][i].tolist() == [p["normalized"][k] for k in names]
        assert front["id"][i] == p["id"] and front["settled"][i] == p["settled"]
        assert front["feasible"][i] == p["feasible"]
        assert front["dominates_baseline"][i] == p["dominates_baseline"]
        assert front["flags"][i] == p["flags"]
    assert front["knee"] == doc["knee"]["index"]
    assert front["hypervolume"] == doc["hypervolume"]["value"]
    assert front["baseline"]["objectives"].tolist() == \
        [doc["baseline"]["objectives"][k] for k in names]
    assert front["partial"] is False and front["report"] == doc
    # Re-evaluating the knee's gains reproduces its objectives exactly.
    cfg = ringtune.load_config("builtin:ci_sanity")
    knee = front["gains"][front["knee"]]
    res = cfg.evaluate(knee)
    for j, name in enumerate(names):
        assert res["aggregate"][name] == front["objectives"][front["knee"], j]


def test_a_tune_dict_reads_like_its_file(cli_report):
    report = ringtune.load_config("builtin:ci_sanity").tune(budget=40, threads=2)
    from_dict = ringtune.read_report(report)
    from_file = ringtune.read_report(str(cli_report))
    for key in ("gains", "objectives", "normalized", "id", "feasible"):
        assert np.array_equal(from_dict[key], from_file[key])


def test_a_compare_report_gives_each_family():
    path = os.path.join(SOURCE_DIR, "results", "paper_tune-compare.json")
    doc = json.load(open(path))
    out = ringtune.read_report(path)
    assert set(out["families"]) == {"gradient", "damped"}
    for fam in doc["families"]:
        front = out["families"][fam["name"]]
        assert len(front["id"]) == len(fam["pareto"])
        assert front["hypervolume"] == fam["hypervolume"]["value"]
    # The gradient family has mu2 = 0 and a cap on every point.
    g = out["families"]["gradient"]["gains"]
    assert np.all(g[:, 1] == 0) and np.all(np.isfinite(g[:, 5]))


def test_bad_reports(tmp_path, cli_report):
    # Each is refused naming the file, the field and the rule: the report's schema
    # (schemas/pareto.schema.json) and the rules a schema cannot state.
    with pytest.raises(TypeError, match="^report must be a path or a report dict, not int"):
        ringtune.read_report(3)
    p = tmp_path / "x.json"
    p.write_text("{not json")
    with pytest.raises(ValueError, match="not valid JSON"):
        ringtune.read_report(p)
    p.write_text('{"schema": "ringtune.simulate/1"}')
    with pytest.raises(ValueError, match=r'schema: "ringtune.simulate/1" must be one of '
                                         r'"ringtune.pareto/1", "ringtune.compare/1"$'):
        ringtune.read_report(p)
    p.write_text('{"schema": "ringtune.pareto/1", "objectives": ["overshoot"], '
                 '"pareto": [{"gains": {}}], "baseline": {}}')
    with pytest.raises(ValueError, match=r'pareto\[0\]\.gains: missing "mu1" \(required by '
                                         r'pareto\.schema\.json\)$'):
        ringtune.read_report(p)
    doc = json.loads(cli_report.read_text())
    doc["knee"]["index"] = 3 + len(doc["pareto"])
    p.write_text(json.dumps(doc))
    with pytest.raises(ValueError, match=r"knee\.index: \d+ must be in \[0, \d+\] \(a row of "
                                         r"pareto\)$"):
        ringtune.read_report(p)
    p.write_text('{"schema": "ringtune.pareto/1", "objectives": ["overshoot"], '
                 '"pareto": [], "knee": null, "baseline": {}}')
    with pytest.raises(ValueError, match=r'baseline: missing "gains" \(required by '
                                         r'pareto\.schema\.json\)$'):
        ringtune.read_report(p)
    with pytest.raises(FileNotFoundError):
        ringtune.read_report(tmp_path / "absent.json")

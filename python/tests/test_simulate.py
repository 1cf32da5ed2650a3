"""Config.simulate: the CSV's series and the simulate report's metrics, bit for bit."""
import json

import numpy as np
import pytest

import ringtune
from conftest import PAPER_CONFIGS, run_cli

VECTORS = ["pl", "pf", "vf", "q"]
AFTER = ["vref", "s", "xi", "ud", "u"]


def csv_text(run):
    """The arrays formatted as `ringtune simulate --csv` formats its rows ({:.12g})."""
    header = ["t"] + ["%s_%s" % (v, a) for v in VECTORS for a in "xyz"] + \
        ["f1", "f2", "ring_error"] + ["%s_%s" % (v, a) for v in AFTER for a in "xyz"]
    cols = [run["t"][:, None]] + [run[v] for v in VECTORS] + \
        [run[k][:, None] for k in ("f1", "f2", "ring_error")] + [run[v] for v in AFTER]
    table = np.hstack(cols)
    lines = [",".join(header)]
    for row in table:
        lines.append(",".join("%.12g" % x for x in row))
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize("name", PAPER_CONFIGS)
@pytest.mark.parametrize("every", [1, 7])
def test_bit_identical_to_the_cli_csv_and_json(tmp_path, name, every):
    csv, js = tmp_path / "run.csv", tmp_path / "run.json"
    run_cli("simulate", "builtin:" + name, "--csv", csv, "--every", every, "--json", js)
    run = ringtune.load_config("builtin:" + name).simulate(every=every)
    assert csv_text(run) == csv.read_text()
    report = json.loads(js.read_text())
    # JSON numbers are shortest round-trip doubles: == compares every bit.
    assert run["metrics"] == report["metrics"]
    assert run["extremes"] == report["extremes"]
    assert run["settled"] == report["metrics"]["settled"]
    assert run["diverged"] == report["metrics"]["diverged"]
    assert run["termination"] == report["metrics"]["termination"]
    steps = round(report["config"]["sim"]["T"] / report["config"]["sim"]["dt"])
    assert len(run["t"]) == steps // every + 1 + (1 if steps % every else 0)
    assert run["pf"].shape == (len(run["t"]), 3)
    assert run["t"][-1] == report["metrics"]["t_end"]


def test_gains_argument_matches_set(tmp_path):
    js = tmp_path / "run.json"
    run_cli("simulate", "builtin:paper_case2_damped", "--set", "gains.k=1.25",
            "--set", "gains.vref_max=15", "--json", js)
    cfg = ringtune.load_config("builtin:paper_case2_damped")
    by_dict = cfg.simulate({"k": 1.25, "vref_max": 15})
    assert by_dict["metrics"] == json.loads(js.read_text())["metrics"]
    by_vector = cfg.simulate([10, 2, 1.25, 2, 1, 15])
    assert by_vector["metrics"] == by_dict["metrics"]
    assert np.array_equal(by_vector["u"], by_dict["u"])
    assert by_dict["gains"]["k"] == 1.25
    # The default gains are the config's; a rerun is bit-identical.
    a, b = cfg.simulate(), cfg.simulate(gains=None)
    for key in ("t", "pf", "f2", "u", "xi"):
        assert np.array_equal(a[key], b[key])
    assert a["metrics"] != by_dict["metrics"]


def test_scenario_by_index_and_name():
    cfg = ringtune.load_config("builtin:paper_tune", {"sim.T": 10})
    names = cfg.scenarios
    assert names[0] == "base" and len(names) == 16
    third = cfg.simulate(scenario=3)
    assert third["scenario"] == names[3]
    by_name = cfg.simulate(scenario=names[3])
    assert np.array_equal(third["pf"], by_name["pf"])
    assert not np.array_equal(third["pf"], cfg.simulate(scenario=0)["pf"])
    # The per-scenario metrics of evaluate() are the same simulation's.
    ev = cfg.evaluate(cfg.gains, threads=1)
    for m in ringtune.METRIC_NAMES:
        assert ev["per_scenario"][m][3] == third["metrics"][m]


def test_a_diverging_run_stops_early_with_its_last_sample():
    cfg = ringtune.load_config("builtin:paper_case2_damped", {"sim.T": 10})
    run = cfg.simulate({"k2": 1e4})
    assert run["diverged"] and run["termination"] != "completed"
    assert len(run["t"]) < 1001
    assert np.all(np.isfinite(run["pf"]))
    assert run["t"][-1] == run["metrics"]["t_end"]


def test_bad_arguments():
    cfg = ringtune.load_config("builtin:paper_case2_damped")
    with pytest.raises(TypeError, match=r"^every must be an int, not str"):
        cfg.simulate(every="2")
    with pytest.raises(TypeError, match=r"^every must be an int, not float"):
        cfg.simulate(every=2.0)
    with pytest.raises(ValueError, match=r"^every: 0 must be in \[1, "):
        cfg.simulate(every=0)
    with pytest.raises(ValueError, match=r"^scenario: 1 must be in \[0, 0\]"):
        cfg.simulate(scenario=1)
    with pytest.raises(TypeError, match=r"^scenario must be an int, not bool"):
        cfg.simulate(scenario=True)
    with pytest.raises(ValueError, match="no scenario named 'nope'"):
        cfg.simulate(scenario="nope")
    with pytest.raises(TypeError, match=r"^gains\['mu1'\] must be a number, not str"):
        cfg.simulate({"mu1": "10"})
    with pytest.raises(TypeError, match=r"^gains must be a dict"):
        cfg.simulate(gains=3)
    with pytest.raises(ringtune.ConfigError, match=r"^gains\.mu1: -1 must be > 0$"):
        cfg.simulate({"mu1": -1})
    with pytest.raises(ringtune.ConfigError, match=r"^gains\.kk: unknown key"):
        cfg.simulate({"kk": 1})
    with pytest.raises(ValueError, match=r"^gains: shape \(4,\) must be"):
        cfg.simulate([1, 2, 3, 4])
    with pytest.raises(ValueError, match="simulate takes one gains vector"):
        cfg.simulate([[10, 2, 0.5, 2, 1], [10, 2, 0.5, 2, 1]])

"""Config.compare and Config.sanity: the report dicts are the CLI's reports; progress,
KeyboardInterrupt and errors."""
import json

import pytest

import ringtune
from conftest import run_cli

SETS = ["--set", "sim.T=15", "--set", 'tuner.drivers=["nlopt"]',
        "--set", "tuner.scalarization.divisions=1"]
OVERRIDES = ["sim.T=15", 'tuner.drivers=["nlopt"]', "tuner.scalarization.divisions=1"]


def without_machine_fields(j):
    """The report without what depends on the machine (threads, wall times)."""
    if isinstance(j, dict):
        return {k: without_machine_fields(v) for k, v in j.items()
                if k not in ("threads", "wall_time_s")}
    if isinstance(j, list):
        return [without_machine_fields(v) for v in j]
    return j


def test_compare_returns_the_cli_report(tmp_path):
    out = tmp_path / "c.json"
    run_cli("compare", "builtin:ci_sanity", *SETS, "--budget", 12, "--seed", 2, "--threads", 2,
            "--out", out)
    cli = json.loads(out.read_text())
    cfg = ringtune.load_config("builtin:ci_sanity", OVERRIDES)
    report = cfg.compare(budget=12, seed=2, threads=1)
    assert report["schema"] == "ringtune.compare/1"
    assert [f["name"] for f in report["families"]] == [f["name"] for f in cli["families"]]
    assert without_machine_fields(report) == without_machine_fields(cli)
    assert set(report["knee_comparison"]["families"]) == {f["name"] for f in cli["families"]}
    # read_report takes the dict as it takes the file.
    fronts = ringtune.read_report(report)
    assert fronts


def test_compare_progress_names_each_family_in_order():
    seen = []
    cfg = ringtune.load_config("builtin:ci_sanity", OVERRIDES)
    report = cfg.compare(budget=8, threads=2, progress=seen.append)
    names = [f["name"] for f in report["families"]]
    assert [i["family"] for i in seen] == [n for n in names for _ in range(8)]
    assert [i["evaluations"] for i in seen] == list(range(1, 9)) * len(names)


def test_compare_keyboard_interrupt_is_raised():
    cfg = ringtune.load_config("builtin:ci_sanity", OVERRIDES)

    def progress(info):
        if info["evaluations"] == 3:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        cfg.compare(budget=8, threads=2, progress=progress)


def test_compare_errors_name_the_argument():
    cfg = ringtune.load_config("builtin:ci_sanity", OVERRIDES)
    with pytest.raises(ValueError, match="budget"):
        cfg.compare(budget=0)
    with pytest.raises(TypeError, match="progress"):
        cfg.compare(budget=4, progress=3)

    def fails(info):
        raise RuntimeError("from progress")

    with pytest.raises(RuntimeError, match="from progress"):
        cfg.compare(budget=4, progress=fails)


def test_sanity_returns_the_cli_report(tmp_path):
    out = tmp_path / "s.json"
    run_cli("sanity", "builtin:ci_sanity", "--threads", 2, "--out", out)
    cli = json.loads(out.read_text())
    report = ringtune.load_config("builtin:ci_sanity").sanity(threads=2)
    assert report["schema"] == "ringtune.pareto/1"
    assert report["sanity"]["passed"] is True
    # The wall-time check's detail and margin are the run's own times.
    for r in (report, cli):
        r["sanity"]["checks"] = [c for c in r["sanity"]["checks"] if c["name"] != "wall_time"]
    assert without_machine_fields(report) == without_machine_fields(cli)


def test_sanity_failure_is_in_the_report_not_an_exception():
    cfg = ringtune.load_config("builtin:ci_sanity", [
        'sanity.thresholds=[{"metric": "settling_time", "max": 0.5}]'])
    report = cfg.sanity(budget=20, threads=2)
    assert report["sanity"]["passed"] is False
    assert any("thresholds" in f for f in report["sanity"]["failures"])

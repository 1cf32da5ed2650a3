"""Config.tune: the report dict is the CLI's report; progress, KeyboardInterrupt and errors."""
import json
import signal
import textwrap

import pytest

import ringtune
from conftest import run_cli, run_python

BUDGET = 40


def without_machine_fields(report):
    r = dict(report)
    r.pop("wall_time_s")
    return r


def test_the_report_dict_is_the_cli_report(tmp_path):
    out = tmp_path / "t.json"
    run_cli("tune", "builtin:ci_sanity", "--budget", BUDGET, "--seed", 3, "--threads", 2,
            "--out", out)
    cli = json.loads(out.read_text())
    cfg = ringtune.load_config("builtin:ci_sanity")
    report = cfg.tune(budget=BUDGET, seed=3, threads=2)
    assert report["schema"] == "ringtune.pareto/1"
    assert report["evaluations"] == BUDGET and report["partial"] is False
    assert without_machine_fields(report) == without_machine_fields(cli)
    # Another thread count gives the same report but for the thread count.
    one = cfg.tune(budget=BUDGET, seed=3, threads=1)
    assert one["threads"] == 1
    one["threads"] = 2
    assert without_machine_fields(one) == without_machine_fields(cli)


def test_progress_sees_every_evaluation():
    seen = []
    cfg = ringtune.load_config("builtin:ci_sanity")
    report = cfg.tune(budget=30, threads=2, progress=seen.append)
    assert [s["evaluations"] for s in seen] == list(range(1, 31))
    assert [s["id"] for s in seen] == list(range(30))
    assert all(s["budget"] == 30 for s in seen)
    assert set(seen[-1]["objectives"]) == set(report["objectives"])
    assert seen[-1]["front"] >= 1
    assert set(seen[0]["gains"]) == set(ringtune.GAIN_NAMES)


def test_progress_gives_the_hypervolume_and_an_eta_as_the_cli_does():
    seen = []
    cfg = ringtune.load_config("builtin:ci_sanity")
    report = cfg.tune(budget=30, threads=2, progress=seen.append)
    # The last call's hypervolume is the report's, bit for bit.
    assert seen[-1]["hypervolume"] == report["hypervolume"]["value"]
    assert all(0.0 <= s["hypervolume"] <= 1.1 ** len(report["objectives"]) for s in seen)
    assert seen[-1]["eta_s"] == 0.0  # nothing left
    for s in seen:
        assert s["elapsed_s"] >= 0.0
        assert s["evals_per_s"] >= 0.0
        assert s["eta_s"] is None or s["eta_s"] >= 0.0
        assert 0 <= s["dominate_baseline"] <= s["front"]
    # The ETA is the remaining budget at the rate so far.
    for s in seen:
        if s["eta_s"] is not None and s["evals_per_s"] > 0:
            remaining = s["budget"] - s["evaluations"]
            assert abs(s["eta_s"] - remaining / s["evals_per_s"]) <= 1e-9 * max(1.0, s["eta_s"])
    dominating = sum(1 for p in report["pareto"] if p["dominates_baseline"])
    assert seen[-1]["dominate_baseline"] == dominating


def test_keyboard_interrupt_from_progress_returns_the_partial_report():
    cfg = ringtune.load_config("builtin:ci_sanity")
    count = []

    def progress(info):
        count.append(info)
        if info["evaluations"] == 12:
            raise KeyboardInterrupt

    report = cfg.tune(budget=60, threads=2, progress=progress)
    assert report["partial"] is True
    assert report["stop"] == "interrupted"
    assert report["evaluations"] == 12
    assert len(count) == 12
    assert len(report["pareto"]) >= 1
    # The same run interrupted by the CLI at the same evaluation would hold the same front:
    # every point of the partial front is one of the first 12 evaluations.
    assert all(p["id"] < 12 for p in report["pareto"])


def test_another_exception_from_progress_stops_and_is_raised():
    cfg = ringtune.load_config("builtin:ci_sanity")
    calls = []

    def progress(info):
        calls.append(info["evaluations"])
        if info["evaluations"] == 5:
            raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        cfg.tune(budget=60, threads=2, progress=progress)
    assert calls == [1, 2, 3, 4, 5]


def test_sigint_stops_the_search_cleanly():
    code = textwrap.dedent("""
        import json, os, signal, threading
        import ringtune
        cfg = ringtune.load_config("builtin:ci_sanity")
        started = threading.Event()
        def progress(info):
            if info["evaluations"] == 3:
                started.set()
        def interrupt():
            started.wait()
            os.kill(os.getpid(), signal.SIGINT)
        threading.Thread(target=interrupt, daemon=True).start()
        report = cfg.tune(budget=100000, threads=2, progress=progress)
        print(json.dumps({"partial": report["partial"], "stop": report["stop"],
                          "evaluations": report["evaluations"]}))
        print("after tune")
    """)
    r = run_python(code, timeout=300)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert lines[-1] == "after tune"
    summary = json.loads(lines[0])
    assert summary["partial"] is True and summary["stop"] == "interrupted"
    assert 3 <= summary["evaluations"] < 100000


def test_bad_arguments():
    cfg = ringtune.load_config("builtin:ci_sanity")
    with pytest.raises(TypeError, match=r"^budget must be an int, not str"):
        cfg.tune(budget="10")
    with pytest.raises(ValueError, match=r"^budget: 0 must be in \[1, 1000000000\]"):
        cfg.tune(budget=0)
    with pytest.raises(TypeError, match=r"^seed must be an int, not float"):
        cfg.tune(budget=10, seed=1.5)
    with pytest.raises(ValueError, match=r"^seed: -1 must be in"):
        cfg.tune(budget=10, seed=-1)
    with pytest.raises(TypeError, match=r"^progress must be callable or None, not int"):
        cfg.tune(budget=10, progress=3)
    with pytest.raises(ValueError, match=r"^threads: 5000 must be in \[1, 4096\]"):
        cfg.tune(budget=10, threads=5000)
    # The smallest budget is one evaluation, as with --budget 1.
    assert cfg.tune(budget=1, threads=1)["evaluations"] == 1

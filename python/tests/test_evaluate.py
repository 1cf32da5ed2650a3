"""Config.evaluate: one gains dict or many gains vectors, bit-identical to the CLI's evaluate."""
import json
import textwrap
import threading
import time

import numpy as np
import pytest

import ringtune
from conftest import PAPER_CONFIGS, run_cli, run_python

GAINS = np.array([
    [10.0, 2.0, 0.5, 2.0, 1.0],
    [3.0, 0.5, 1.2, 4.0, 0.0],
    [0.7, 7.5, 0.09, 0.3, 2.5],
    [25.0, 0.0, 2.0, 10.0, 1.0],
    [1.0, 1.0, 1.0, 1.0, 1.0],
    [5.0, 3.0, 0.25, 1.5, 0.5],
])


def gains_arg(row):
    return ",".join("%s=%r" % (n, float(x)) for n, x in zip(ringtune.GAIN_NAMES, row))


@pytest.mark.parametrize("name", PAPER_CONFIGS + ["paper_tune"])
def test_one_gains_dict_is_bit_identical_to_evaluate_json(tmp_path, name):
    js = tmp_path / "e.json"
    row = GAINS[1]
    run_cli("evaluate", "builtin:" + name, "--gains", gains_arg(row), "--threads", 2,
            "--json", js)
    report = json.loads(js.read_text())
    cfg = ringtune.load_config("builtin:" + name)
    res = cfg.evaluate(dict(zip(ringtune.GAIN_NAMES, row)), threads=2)
    assert res["aggregate"] == report["aggregate"]
    assert res["gains"] == report["gains"]
    assert res["scenarios"] == [s["name"] for s in report["per_scenario"]]
    for m in ringtune.METRIC_NAMES + ("settled", "diverged", "t_end"):
        assert res["per_scenario"][m].tolist() == [s[m] for s in report["per_scenario"]], m
    assert res["settled"] == sum(s["settled"] for s in report["per_scenario"])
    assert res["diverged"] == sum(s["diverged"] for s in report["per_scenario"])


def test_many_gains_are_bit_identical_to_the_stdin_route():
    cfg = ringtune.load_config("builtin:paper_tune", {"sim.T": 40})
    lines = "".join(json.dumps(dict(zip(ringtune.GAIN_NAMES, map(float, g)))) + "\n"
                    for g in GAINS)
    out = run_cli("evaluate", "builtin:paper_tune", "--set", "sim.T=40", "--stdin",
                  "--threads", 1, stdin=lines).stdout.splitlines()
    cli = [json.loads(l) for l in out]
    res = cfg.evaluate(GAINS, threads=2)
    assert res["gains"].shape == (len(GAINS), 6)
    assert np.array_equal(res["gains"][:, :5], GAINS)
    assert np.all(np.isinf(res["gains"][:, 5]))  # no cap: the config's vref_max
    for i, line in enumerate(cli):
        for m in ringtune.METRIC_NAMES:
            assert res["aggregate"][m][i] == line["aggregate"][m], (i, m)
        assert res["settled"][i] == line["settled"]
        assert res["diverged"][i] == line["diverged"]
    assert res["per_scenario"]["overshoot"].shape == (len(GAINS), 16)
    assert res["per_scenario"]["settled"].dtype == bool


def test_every_thread_count_and_every_input_form_agree():
    cfg = ringtune.load_config("builtin:paper_tune", {"sim.T": 20})
    ref = cfg.evaluate(GAINS, threads=1)
    for threads in (2, 3, 8):
        res = cfg.evaluate(GAINS, threads=threads)
        for m in ringtune.METRIC_NAMES:
            assert np.array_equal(res["aggregate"][m], ref["aggregate"][m])
            assert np.array_equal(res["per_scenario"][m], ref["per_scenario"][m])
        assert res["threads"] == threads
    dicts = [dict(zip(ringtune.GAIN_NAMES, g)) for g in GAINS]
    as_list = cfg.evaluate(dicts, threads=2)
    as_ints = cfg.evaluate(GAINS.tolist(), threads=2)
    for i, d in enumerate(dicts):
        one = cfg.evaluate(d, threads=2)
        for m in ringtune.METRIC_NAMES:
            assert one["aggregate"][m] == ref["aggregate"][m][i]
            assert as_list["aggregate"][m][i] == ref["aggregate"][m][i]
            assert as_ints["aggregate"][m][i] == ref["aggregate"][m][i]
            assert np.array_equal(one["per_scenario"][m], ref["per_scenario"][m][i])
    # A sixth column is vref_max (inf: no cap); a partial dict keeps the config's gains.
    capped = np.hstack([GAINS, np.full((len(GAINS), 1), 12.0)])
    res6 = cfg.evaluate(capped, threads=2)
    assert np.all(res6["gains"][:, 5] == 12.0)
    assert not np.array_equal(res6["aggregate"]["overshoot"], ref["aggregate"]["overshoot"])
    partial = cfg.evaluate({"k": 1.0})
    assert partial["gains"] == dict(cfg.gains, k=1.0)


def test_evaluate_releases_the_gil():
    """The main thread keeps running Python while another thread is inside evaluate(). Its
    time stamps are counted only well inside the call (10 ms, twice Python's switch interval,
    from either end): with the GIL held through the call there would be none."""
    cfg = ringtune.load_config("builtin:paper_tune", {"sim.T": 60})
    many = np.tile(GAINS, (4, 1))
    done = threading.Event()
    span = {}

    def work():
        span["in"] = time.perf_counter()
        span["r"] = cfg.evaluate(many, threads=2)
        span["out"] = time.perf_counter()
        done.set()

    stamps = []
    t = threading.Thread(target=work)
    t.start()
    while not done.is_set():
        stamps.append(time.perf_counter())
    t.join()
    assert span["out"] - span["in"] > 0.1
    inside = [x for x in stamps if span["in"] + 0.01 < x < span["out"] - 0.01]
    assert len(inside) > 1000
    assert span["r"]["aggregate"]["settling_time"].shape == (len(many),)


def test_bad_arguments():
    cfg = ringtune.load_config("builtin:ci_sanity")
    with pytest.raises(TypeError, match=r"^gains must be a dict"):
        cfg.evaluate("mu1=1")
    with pytest.raises(TypeError, match=r"^gains must be a dict or an array of numbers, not None"):
        cfg.evaluate(None)
    with pytest.raises(TypeError, match=r"^gains must be an array of numbers, not an array of dtype"):
        cfg.evaluate(np.array([["a"] * 5]))
    with pytest.raises(TypeError, match=r"^gains\[1\] must be a dict"):
        cfg.evaluate([{"k": 1}, 3])
    with pytest.raises(TypeError, match=r"^gains\[1\]\['k'\] must be a number, not bool"):
        cfg.evaluate([{"k": 1}, {"k": True}])
    with pytest.raises(ValueError, match=r"^gains: shape \(2, 4\) must be"):
        cfg.evaluate(np.ones((2, 4)))
    with pytest.raises(ValueError, match=r"^gains: shape \(0, 5\) holds no gain vector"):
        cfg.evaluate(np.ones((0, 5)))
    bad = GAINS.copy()
    bad[2, 3] = -1.0
    with pytest.raises(ringtune.ConfigError, match=r"^gains\[2\]\.k2: -1 must be > 0$"):
        cfg.evaluate(bad)
    bad[2, 3] = np.nan
    with pytest.raises(ringtune.ConfigError, match=r"^gains\[2\]\.k2: .* must be a finite number"):
        cfg.evaluate(bad)
    with pytest.raises(TypeError, match=r"^threads must be an int, not str"):
        cfg.evaluate(GAINS, threads="2")
    with pytest.raises(ValueError, match=r"^threads: 0 must be in \[1, 4096\]"):
        cfg.evaluate(GAINS, threads=0)


def test_many_gains_run_on_a_team_of_threads():
    """Many vectors run in parallel: evaluate(array, threads=3) on a one-scenario config starts
    an OpenMP team (2 threads besides the caller's); one vector of that config does not (a
    batch never runs more threads than it has scenarios)."""
    code = textwrap.dedent("""
        import threading
        import numpy as np
        import ringtune
        def count():
            with open("/proc/self/status") as f:
                return int([l for l in f if l.startswith("Threads:")][0].split()[1])
        cfg = ringtune.load_config("builtin:paper_case2_damped", {"sim.T": 20})
        def peak(gains):
            # libgomp keeps a team's threads after the parallel loop: counted once the call
            # has returned, while its Python thread still lives.
            done, release = threading.Event(), threading.Event()
            def work():
                cfg.evaluate(gains, threads=3)
                done.set()
                release.wait()
            t = threading.Thread(target=work)
            t.start()
            done.wait()
            n = count()
            release.set()
            t.join()
            return n
        before = count()
        single = peak({"k": 1.0})  # one scenario: no team
        many = peak(np.tile([10, 2, 0.5, 2, 1], (300, 1)))
        print(before, single, many)
    """)
    r = run_python(code)
    assert r.returncode == 0, r.stderr
    before, single, many = map(int, r.stdout.split())
    assert single == before + 1           # the Python worker thread only
    assert many == before + 1 + 2         # and the team's two OpenMP threads

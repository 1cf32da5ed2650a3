"""Hostile inputs to the Python package: what a user can pass that the CLI cannot, and the
long calls a user stops. Each test names the rule it holds.

- Conversions: a dict or list nested deeper than 64 levels, or one that contains itself, is a
  ConfigError in the JSON reader's words, at once (no stack overflow, no runaway memory).
- simulate() refuses a series larger than its documented bound before it allocates it.
- Ctrl-C stops evaluate() and simulate() promptly, and the KeyboardInterrupt carries the
  results made so far.
- A fork child of a process that ran threads runs single-threaded with a warning, not hangs.
- Python refuses the configs the CLI refuses, with the same messages.
"""
import json
import os
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

import ringtune
from conftest import run_cli, run_python


def nested_list(depth):
    v = []
    for _ in range(depth - 1):
        v = [v]
    return v


DEEP_PATH = "description" + "[0]" * 16  # Clip(path, 60) of the 65th level's path
DEEP_MESSAGE_TAIL = ": nested deeper than 64 levels"


# --- bounded recursion ---------------------------------------------------------------------


@pytest.mark.parametrize("depth", [65, 1000, 50000])
def test_deep_nesting_in_a_dict_is_the_cli_message(tmp_path, depth):
    value = nested_list(depth)
    with pytest.raises(ringtune.ConfigError) as e:
        ringtune.load_config({"description": value})
    msg = str(e.value)
    assert msg.startswith("<dict>: description[0][0]") and msg.endswith(DEEP_MESSAGE_TAIL), msg
    # The CLI reads the same document as a file: the same message, its origin the file.
    path = tmp_path / "deep.json"
    path.write_text(json.dumps({"description": value}) if depth < 900
                    else '{"description": ' + "[" * depth + "]" * depth + "}")
    r = run_cli("simulate", path, check=False)
    assert r.returncode == 2
    assert r.stderr == "ringtune: config error: " + msg.replace("<dict>", str(path), 1) + "\n"


def test_deep_nesting_in_an_override_is_the_set_message():
    depth = 50000
    with pytest.raises(ringtune.ConfigError) as e:
        ringtune.load_config("builtin:paper_case2_damped", {"description": nested_list(depth)})
    text = "[" * depth + "]" * depth
    r = run_cli("simulate", "builtin:paper_case2_damped", "--set", "description=" + text,
                check=False)
    assert r.returncode == 2
    assert r.stderr == "ringtune: config error: " + str(e.value) + "\n"
    assert str(e.value).startswith("--set description: description[0]")
    assert str(e.value).endswith(DEEP_MESSAGE_TAIL)


def test_deep_dicts_are_bounded_too():
    d = {}
    inner = d
    for _ in range(100000):
        inner["a"] = {}
        inner = inner["a"]
    with pytest.raises(ringtune.ConfigError,
                       match=r"^<dict>: description\.a\.a\.a.*\.\.\.: nested deeper than 64"):
        ringtune.load_config({"description": d})


@pytest.mark.parametrize("make", ["dict", "list", "override_list", "override_dict"])
def test_a_value_that_contains_itself_is_refused_at_once(make):
    start = time.monotonic()
    with pytest.raises(ringtune.ConfigError) as e:
        if make == "dict":
            d = {"name": "x"}
            d["description"] = d
            ringtune.load_config(d)
        elif make == "list":
            l = [1]
            l.append(l)
            ringtune.load_config({"description": [l]})
        elif make == "override_list":
            l = []
            l.append(l)
            ringtune.load_config("builtin:paper_case2_damped", {"description": l})
        else:
            d = {}
            d["x"] = [d]
            ringtune.load_config("builtin:paper_case2_damped", {"description": d})
    assert time.monotonic() - start < 2.0
    assert "contains itself (a JSON value is a tree" in str(e.value), str(e.value)
    if make == "dict":
        assert str(e.value).startswith("<dict>: description: contains itself")


def test_a_shared_but_acyclic_value_is_not_a_cycle():
    # The same list twice in one document is a tree once written as JSON: accepted.
    ubar = [10, 5, 5]
    doc = ringtune.load_config("builtin:paper_case2_damped").resolved
    doc["controller"]["ubar"] = ubar
    cfg = ringtune.load_config(doc, {"controller.ubar": ubar})
    assert cfg.resolved["controller"]["ubar"] == ubar


def test_a_list_that_is_huge_as_json_is_refused_before_it_is_built():
    one = {"a": "x" * 1000}
    start = time.monotonic()
    with pytest.raises(ringtune.ConfigError, match="more than the limit of 64 MiB as JSON"):
        ringtune.load_config({"description": [one] * 100000})
    assert time.monotonic() - start < 5.0


# --- unclear messages ----------------------------------------------------------------------


def test_a_huge_int_names_the_field_and_the_rule(tmp_path):
    big = 10 ** 400
    with pytest.raises(ringtune.ConfigError) as e:
        ringtune.load_config({"sim": {"T": big}})
    msg = str(e.value)
    assert msg.startswith("sim.T: 1000") and msg.endswith(
        "must be a finite number (too large for a double)"), msg
    path = tmp_path / "big.json"
    path.write_text('{"sim": {"T": %d}}' % big)
    r = run_cli("simulate", path, check=False)
    assert r.stderr == "ringtune: config error: " + msg + "\n"
    # In an override, as the --set text of the same number.
    with pytest.raises(ringtune.ConfigError) as e:
        ringtune.load_config("builtin:paper_case2_damped", {"sim.T": big})
    r = run_cli("simulate", "builtin:paper_case2_damped", "--set", "sim.T=%d" % big,
                check=False)
    assert r.stderr == "ringtune: config error: " + str(e.value) + "\n"
    # An int Python cannot even print (over 4300 digits) is named by its size.
    with pytest.raises(ringtune.ConfigError, match=r"^sim\.T: an int of \d+ digits must be"):
        ringtune.load_config({"sim": {"T": 10 ** 100000}})


def test_a_64_bit_int_is_kept_exactly():
    # Beyond 2^63 an int still converts (as the JSON reader's unsigned), and the rule names it.
    with pytest.raises(ringtune.ConfigError, match=r"^tuner\.seed: 18446744073709551615 must"):
        ringtune.load_config({"tuner": {"seed": 2 ** 64 - 1}})


@pytest.mark.parametrize("where", ["value", "key", "override_key", "override_value", "list"])
def test_a_lone_surrogate_is_a_clear_value_error(where):
    bad = "ab\udc80"
    with pytest.raises(ringtune.ConfigError) as e:
        if where == "value":
            ringtune.load_config({"name": bad})
        elif where == "key":
            ringtune.load_config({"sim": {bad: 1}})
        elif where == "override_key":
            ringtune.load_config("builtin:paper_tune", {bad: 1})
        elif where == "override_value":
            ringtune.load_config("builtin:paper_tune", {"description": bad})
        else:
            ringtune.load_config("builtin:paper_tune", ["name=" + bad])
    msg = str(e.value)
    quoted = "'name=ab\\udc80'" if where == "list" else "'ab\\udc80'"
    assert quoted + " is not valid UTF-8 (a str with a lone surrogate cannot be JSON text)" \
        in msg, msg
    assert isinstance(e.value, ValueError)
    if where == "value":
        assert msg.startswith("name: ")


@pytest.mark.parametrize("value,shown", [(float("nan"), "nan"), (float("inf"), "inf"),
                                         (float("-inf"), "-inf")])
def test_a_non_finite_override_is_named_as_such(value, shown):
    with pytest.raises(ringtune.ConfigError) as e:
        ringtune.load_config("builtin:paper_case2_damped", {"sim.T": value})
    assert str(e.value) == "sim.T: %s must be a finite number" % shown
    assert "null" not in str(e.value)
    with pytest.raises(ringtune.ConfigError) as e:
        ringtune.load_config({"sim": {"T": value}})
    assert "null" not in str(e.value) and "must be a finite number" in str(e.value)


# --- the same refusals as the CLI ----------------------------------------------------------

# Bad configs as JSON text: the CLI reads each as a file, Python as the dict json.loads gives
# (and as the file's path). The messages are the same, with the dict's origin "<dict>".
BAD_CONFIGS = [
    '{"sim": {"dt": -0.01}}',
    '{"sim": {"dt": "fast"}}',
    '{"sim": {"T": 1e300, "dt": 1e-300}}',
    '{"sim": {"dtt": 0.1}}',
    '{"gains": {"mu1": true}}',
    '{"gains": {"k": 1e400}}',
    '{"tuner": {"seed": 1.5}}',
    '{"tuner": {"budget": 123456789012345678901234567890}}',
    '{"controller": {"ubar": [1, 2]}}',
    '{"leader": {"kind": "sturm"}}',
    '{"scenarios": {"explicit": [{"name": "a", "wind": {"constant": [1, 2, "x"]}}]}}',
    '{"description": ' + "[" * 70 + "]" * 70 + "}",
    '{"name": ' + "[" * 65 + "]" * 65 + "}",
    '{"sim": {"T": -1}}',
    '["not", "an", "object"]',
]


@pytest.mark.parametrize("text", BAD_CONFIGS, ids=range(len(BAD_CONFIGS)))
def test_python_and_the_cli_refuse_the_same_configs_with_the_same_messages(tmp_path, text):
    path = tmp_path / "bad.json"
    path.write_text(text)
    r = run_cli("simulate", path, check=False)
    assert r.returncode == 2, r.stderr
    prefix = "ringtune: config error: "
    assert r.stderr.startswith(prefix), r.stderr
    cli = r.stderr[len(prefix):-1]
    with pytest.raises(ringtune.ConfigError) as e:
        ringtune.load_config(str(path))
    assert str(e.value) == cli
    doc = json.loads(text)
    # (json.loads reads 1e400 as inf: the dict then holds another value than the text.)
    if isinstance(doc, dict) and "1e400" not in text:
        with pytest.raises(ringtune.ConfigError) as e:
            ringtune.load_config(doc)
        assert str(e.value) == cli.replace(str(path), "<dict>"), (str(e.value), cli)


# --- simulate's memory bound ---------------------------------------------------------------


def test_simulate_refuses_a_series_beyond_its_bound_before_allocating():
    cfg = ringtune.load_config("builtin:paper_case2_damped", {"sim.T": 1e5})
    start = time.monotonic()
    with pytest.raises(ValueError) as e:
        cfg.simulate()
    assert time.monotonic() - start < 1.0
    assert str(e.value) == (
        "simulate: sim.T = 100000 s at sim.dt = 0.01 s is 10000000 steps: 10000001 rows of 31 "
        "numbers (2365 MiB), more than the limit of 1082401 rows (256 MiB); pass every=10 or "
        "more to keep one row every that many steps")
    assert not isinstance(e.value, ringtune.ConfigError)
    # every= within the bound is accepted: the series is thinned, not refused.
    cfg = ringtune.load_config("builtin:paper_case2_damped", {"sim.T": 2e4})
    with pytest.raises(ValueError, match="pass every=2 or more"):
        cfg.simulate()


def test_simulate_under_a_memory_limit_refuses_instead_of_being_killed():
    # 1e8 steps need 25 GB of arrays: under a 2 GiB address-space limit the call must say
    # so, not die.
    code = textwrap.dedent("""
        import resource, ringtune
        cfg = ringtune.load_config("builtin:paper_case2_damped", {"sim.T": 1e6})
        resource.setrlimit(resource.RLIMIT_AS, (2 << 30, 2 << 30))
        try:
            cfg.simulate()
        except ValueError as e:
            print("refused:", e)
    """)
    r = run_python(code, timeout=120)
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith("refused: simulate: sim.T = 1000000 s"), r.stdout


# --- stopping long calls -------------------------------------------------------------------

INTERRUPT = textwrap.dedent("""
    import json, os, signal, sys, threading, time
    import numpy as np
    import ringtune
    what = sys.argv[1]
    if what == "evaluate":
        cfg = ringtune.load_config("builtin:paper_tune")
        rng = np.random.default_rng(1)
        gains = np.column_stack([rng.uniform(1, 20, 20000), rng.uniform(0, 5, 20000),
                                 rng.uniform(0.2, 2, 20000), rng.uniform(0.5, 5, 20000),
                                 rng.uniform(0, 2, 20000)])
        call = lambda: cfg.evaluate(gains, threads=2)
    else:
        cfg = ringtune.load_config("builtin:paper_case2_damped", {"sim.T": 5e5})
        call = lambda: cfg.simulate(every=1000)
    sent = []
    def interrupt():
        sent.append(time.monotonic())
        os.kill(os.getpid(), signal.SIGINT)
    threading.Timer(0.5, interrupt).start()
    start = time.monotonic()
    try:
        call()
        print(json.dumps({"finished": time.monotonic() - start}))
    except KeyboardInterrupt as e:
        latency = time.monotonic() - sent[0]
        out = {"latency": latency}
        p = getattr(e, "partial", None)
        if what == "evaluate" and p is not None:
            n = len(p["gains"])
            out["rows"] = n
            assert np.array_equal(p["gains"][:, :5], gains[:n])
            again = cfg.evaluate(gains[:n][-3:], threads=1)
            out["same"] = all(np.array_equal(again["aggregate"][m], p["aggregate"][m][-3:])
                              for m in ringtune.METRIC_NAMES)
        elif p is not None:
            out["rows"] = len(p["t"])
            out["t_last"] = float(p["t"][-1])
            out["keys"] = sorted(p)
        print(json.dumps(out))
""")


def test_ctrl_c_stops_evaluate_promptly_and_keeps_what_was_done():
    r = run_python(INTERRUPT, "evaluate", timeout=600)
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert "latency" in out, out  # not "finished": the call was stopped
    assert out["latency"] < 1.5, out
    assert out["rows"] > 0 and out["rows"] % 8 == 0 and out["same"], out


def test_ctrl_c_stops_simulate_promptly_and_keeps_the_rows():
    r = run_python(INTERRUPT, "simulate", timeout=600)
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert "latency" in out, out
    assert out["latency"] < 1.5, out
    assert out["rows"] > 0 and out["t_last"] == pytest.approx((out["rows"] - 1) * 10.0)
    assert "metrics" not in out["keys"]
    assert {"t", "pf", "u", "gains", "scenario"} <= set(out["keys"])


# --- fork after threads --------------------------------------------------------------------

FORK = textwrap.dedent("""
    import json, multiprocessing, sys, warnings
    import numpy as np
    import ringtune
    GAINS = np.array([[10, 2, 0.5, 2, 1], [3, 0.5, 1.2, 4, 0], [5, 1, 1, 1, 1],
                      [8, 1, 2, 2, 0]])

    def child(q):
        cfg = ringtune.load_config("builtin:ci_sanity", {"sim.T": 5})
        with warnings.catch_warnings(record=True) as w:
            warnings.simplefilter("always")
            res = cfg.evaluate(GAINS, threads=2)
        q.put({"threads": res["threads"],
               "settling_time": res["aggregate"]["settling_time"].tolist(),
               "warnings": [str(x.message) for x in w if x.category is RuntimeWarning]})

    if __name__ == "__main__":
        cfg = ringtune.load_config("builtin:ci_sanity", {"sim.T": 5})
        parent = cfg.evaluate(GAINS, threads=2)
        ctx = multiprocessing.get_context(sys.argv[1])
        q = ctx.Queue()
        p = ctx.Process(target=child, args=(q,))
        p.start()
        p.join(120)
        if p.is_alive():
            p.kill()
            print(json.dumps({"hung": True}))
        else:
            out = q.get(timeout=10)
            out["same"] = out.pop("settling_time") == parent["aggregate"]["settling_time"].tolist()
            out["exitcode"] = p.exitcode
            print(json.dumps(out))
""")


def run_fork_script(tmp_path, method):
    script = tmp_path / "fork_child.py"
    script.write_text(FORK)
    e = dict(os.environ)
    return subprocess.run([sys.executable, str(script), method], capture_output=True, text=True,
                          env=e, timeout=300)


def test_a_fork_child_after_threads_runs_on_one_thread_instead_of_hanging(tmp_path):
    r = run_fork_script(tmp_path, "fork")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert out.get("hung") is not True, "the fork child hung in OpenMP"
    assert out["exitcode"] == 0 and out["threads"] == 1 and out["same"], out
    assert len(out["warnings"]) == 1 and "forked after its parent ran ringtune on several " \
        "threads" in out["warnings"][0], out


def test_a_spawn_child_keeps_its_threads(tmp_path):
    r = run_fork_script(tmp_path, "spawn")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert out["exitcode"] == 0 and out["threads"] == 2 and out["same"], out
    assert out["warnings"] == []


# --- read_report validates like the CLI ----------------------------------------------------


@pytest.fixture(scope="module")
def report_text(tmp_path_factory):
    out = tmp_path_factory.mktemp("hostile") / "t.json"
    run_cli("tune", "builtin:ci_sanity", "--budget", 16, "--threads", 2, "--set", "sim.T=10",
            "--out", out)
    return out.read_text()


def tampered(report_text, tmp_path, edit):
    doc = json.loads(report_text)
    text = edit(doc)
    path = tmp_path / "r.json"
    path.write_text(text if isinstance(text, str) else json.dumps(doc))
    return path


@pytest.mark.parametrize("edit,message", [
    (lambda d: d["pareto"][0].update(dominates_baseline="false"),
     r": pareto\[0\]\.dominates_baseline: \"false\" must be true or false "
     r"\(pareto\.schema\.json\)$"),
    (lambda d: d["pareto"][0].update(id=3.9),
     r": pareto\[0\]\.id: 3\.9 must be an integer \(pareto\.schema\.json\)$"),
    (lambda d: d["pareto"][0].update(settled=2.9),
     r": pareto\[0\]\.settled: 2\.9 must be an integer \(pareto\.schema\.json\)$"),
    (lambda d: d["pareto"][0].update(id=2 ** 64 - 1),
     r": pareto\[0\]\.id: 18446744073709551615 must be in \[0, 9223372036854775807\]$"),
    (lambda d: d["pareto"][0]["objectives"].pop(d["objectives"][1]),
     r": pareto\[0\]\.objectives: missing \"overshoot\" \(every point has every objective"),
    (lambda d: d["baseline"]["objectives"].pop(d["objectives"][1]),
     r": baseline\.objectives: missing \"overshoot\" \(the baseline has every objective"),
    (lambda d: d["pareto"][0]["gains"].pop("k2"),
     r": pareto\[0\]\.gains: missing \"k2\" \(required by pareto\.schema\.json\)$"),
    (lambda d: d["pareto"][0].update(extra=1),
     r": pareto\[0\]: unknown key \"extra\" \(not in pareto\.schema\.json\)$"),
    (lambda d: d.update(config=None),
     r": config: null must be an object \(pareto\.schema\.json\)$"),
    (lambda d: json.dumps(d).replace('"partial": false', '"partial": NaN'),
     r": not valid JSON: NaN \(NaN and Infinity are not JSON numbers"),
    (lambda d: json.dumps(d).replace('"partial": false', '"partial": -Infinity'),
     r": not valid JSON: -Infinity \(NaN and Infinity"),
    (lambda d: json.dumps(d).replace('"partial": false', '"partial": false, "partial": true'),
     r": duplicate key \"partial\" \(a key may appear only once in an object\)$"),
    (lambda d: json.dumps(d).replace('"partial": false', '"partial": 1e400'),
     r": partial: inf must be a finite number$"),
    (lambda d: json.dumps(d).replace('"partial": false', '"partial": ' + "[" * 70 + "]" * 70),
     r": partial\[0\]\[0\].*: nested deeper than 64 levels$"),
    (lambda d: d.update(schema="ringtune.simulate/1"),
     r": schema: \"ringtune.simulate/1\" must be one of \"ringtune.pareto/1\", "
     r"\"ringtune.compare/1\"$"),
    (lambda d: d.update(knee={**d["knee"], "index": 99}),
     r": knee.index: 99 must be in \[0, \d+\] \(a row of pareto\)$"),
])
def test_read_report_refuses_a_tampered_report_naming_the_field(report_text, tmp_path, edit,
                                                                message):
    path = tampered(report_text, tmp_path, edit)
    with pytest.raises(ringtune.ConfigError) as e:
        ringtune.read_report(path)
    assert str(e.value).startswith(str(path) + ": "), str(e.value)
    import re
    assert re.search(message, str(e.value)), str(e.value)
    assert "\n" not in str(e.value)


def test_read_report_of_a_dict_refuses_nan(report_text):
    doc = json.loads(report_text)
    doc["pareto"][0]["violation"] = float("nan")
    with pytest.raises(ringtune.ConfigError,
                       match=r"^report: pareto\[0\]\.violation: nan must be a finite number$"):
        ringtune.read_report(doc)


def test_read_report_bounds_its_input(tmp_path):
    start = time.monotonic()
    with pytest.raises(ringtune.ConfigError, match=r"^/dev/zero: larger than the limit of 64 MiB$"):
        ringtune.read_report("/dev/zero")
    big = tmp_path / "big.json"
    with open(big, "wb") as f:
        f.truncate(1 << 30)  # sparse: refused by its size, without reading it
    with pytest.raises(ringtune.ConfigError,
                       match=r"big\.json: 1073741824 bytes, more than the limit of 64 MiB$"):
        ringtune.read_report(big)
    assert time.monotonic() - start < 10.0
    with pytest.raises(ringtune.ConfigError, match="is a directory"):
        ringtune.read_report(tmp_path)

"""Randomized (fixed-seed) tests of the Python conversions and of read_report, as
tests/fuzz/ fuzzes the config, journal and stdin readers: every input either loads or is
refused with one of the documented exceptions and a one-line message, never a crash, a hang
or another exception. For the values JSON can hold, Python's message is the CLI's."""
import copy
import json
import math
import random
import time

import pytest

import ringtune
from conftest import run_cli

SEED = 20261225
PATHS = ["sim.T", "sim.dt", "gains.mu1", "gains.vref_max", "leader.kind", "controller.ubar",
         "controller.ubar.1", "description", "name", "tuner.seed", "tuner.budget",
         "scenarios.explicit", "ring.radius", "metrics.settle_tol", "tuner.objectives"]
KEYS = ["sim", "T", "dt", "gains", "mu1", "k", "vref_max", "leader", "kind", "speed",
        "controller", "ubar", "name", "description", "tuner", "seed", "budget", "scenarios",
        "explicit", "wind", "constant", "ring", "radius", "x", "", "\udc80", "é", "a.b"]


def random_value(rng, depth=0):
    r = rng.random()
    if depth > 6 or r < 0.35:
        return rng.choice([
            None, True, False, 0, -1, 1, 2 ** 53 + 1, 2 ** 63, 2 ** 64, -(2 ** 63) - 1,
            10 ** rng.randint(1, 400), rng.uniform(-1e3, 1e3), 1e308, 5e-324, -0.0,
            float("nan"), float("inf"), float("-inf"), "", "x", "sturn", "\udcff", "a\x00b",
            "é" * rng.randint(0, 50), rng.random() * 10, rng.randint(-10, 10),
        ])
    if r < 0.6:
        return {rng.choice(KEYS): random_value(rng, depth + 1) for _ in range(rng.randint(0, 4))}
    if r < 0.8:
        return [random_value(rng, depth + 1) for _ in range(rng.randint(0, 4))]
    if r < 0.85:
        return tuple(random_value(rng, depth + 1) for _ in range(rng.randint(0, 3)))
    if r < 0.9:
        v = []
        for _ in range(rng.choice([63, 64, 65, 200])):
            v = [v]
        return v
    if r < 0.95:
        d = {"a": 1}
        d[rng.choice(KEYS)] = [d] if rng.random() < 0.5 else d
        return d
    return rng.choice([object(), {1, 2}, b"bytes", {1: 2}, 1j])


EXPECTED = (ringtune.ConfigError, TypeError, ValueError)


def one_line(e):
    msg = str(e)
    assert msg and "\n" not in msg, repr(msg)
    return msg


def jsonable(v):
    """True if json.dumps(v) is JSON text the CLI reads as the same value."""
    try:
        text = json.dumps(v, allow_nan=False)
        text.encode("utf-8")
    except (TypeError, ValueError, RecursionError, UnicodeEncodeError):
        return False
    return "\\u0000" not in text


def test_random_dicts_and_overrides_load_or_are_refused_cleanly(tmp_path):
    rng = random.Random(SEED)
    compared = 0
    start = time.monotonic()
    for i in range(1500):
        value = random_value(rng)
        source = value if isinstance(value, dict) else {"description": value}
        try:
            ringtune.load_config(source)
        except EXPECTED as e:
            msg = one_line(e)
            # The same document as a file: the CLI's message (a handful of cases per run).
            if (isinstance(e, ringtune.ConfigError) and compared < 40 and i % 7 == 0
                    and jsonable(source) and not any(isinstance(x, tuple) for x in [value])):
                path = tmp_path / "fuzz.json"
                path.write_text(json.dumps(source), encoding="utf-8")
                r = run_cli("simulate", path, check=False)
                assert r.returncode == 2, (source, r.stderr)
                assert r.stderr == "ringtune: config error: " + \
                    msg.replace("<dict>", str(path), 1) + "\n", source
                compared += 1
        overrides = {rng.choice(PATHS): random_value(rng) for _ in range(rng.randint(1, 3))}
        try:
            ringtune.load_config("builtin:paper_case2_damped", overrides)
        except EXPECTED as e:
            one_line(e)
    assert compared >= 10
    assert time.monotonic() - start < 300


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("fuzz") / "t.json"
    run_cli("tune", "builtin:ci_sanity", "--budget", 12, "--threads", 2, "--set", "sim.T=10",
            "--out", out)
    return json.loads(out.read_text()), out.read_bytes()


def mutate(rng, doc):
    """One random edit of a JSON document (in place): a key dropped or added, a value of
    another type, a value from another place."""
    nodes = []
    seen = set()
    stack = [(doc, None, None)]
    while stack:
        v, parent, key = stack.pop()
        nodes.append((v, parent, key))
        if isinstance(v, (dict, list)):
            if id(v) in seen:  # a value an earlier edit made contain itself
                continue
            seen.add(id(v))
        if isinstance(v, dict):
            stack.extend((c, v, k) for k, c in v.items())
        elif isinstance(v, list):
            stack.extend((c, v, i) for i, c in enumerate(v))
    v, parent, key = rng.choice(nodes)
    r = rng.random()
    if parent is None:
        return
    if r < 0.3 and isinstance(parent, dict):
        del parent[key]
    elif r < 0.4 and isinstance(parent, dict):
        parent[rng.choice(KEYS + ["id", "gains", "feasible"])] = random_value(rng, 5)
    elif r < 0.5 and isinstance(parent, list):
        parent.append(copy.deepcopy(rng.choice(nodes)[0]))
    else:
        parent[key] = random_value(rng, 4) if rng.random() < 0.7 else \
            copy.deepcopy(rng.choice(nodes)[0])


def test_random_report_edits_are_read_or_refused_naming_the_file(report, tmp_path):
    doc, raw = report
    rng = random.Random(SEED)
    path = tmp_path / "r.json"
    refused = 0
    for i in range(300):
        d = copy.deepcopy(doc)
        for _ in range(rng.randint(1, 3)):
            mutate(rng, d)
        try:
            dumped = json.dumps(d, allow_nan=True, default=repr)
        except ValueError:  # a value that contains itself: only a dict can hold it
            dumped = None
        if i % 3 == 0 and dumped is not None:
            # As text: byte edits (cut, flipped, inserted) of the written report.
            text = bytearray(dumped.encode("utf-8", "surrogatepass"))
            for _ in range(rng.randint(0, 3)):
                at = rng.randrange(len(text))
                op = rng.random()
                if op < 0.3:
                    del text[at:]
                elif op < 0.6:
                    text[at] = rng.randrange(256)
                else:
                    text[at:at] = rng.choice([b"NaN", b"1e999", b"\xff", b"{", b",", b'"id":1,'])
            path.write_bytes(bytes(text))
            target, origin = path, str(path)
        else:
            target, origin = d, "report"
        try:
            out = ringtune.read_report(target)
        except ringtune.ConfigError as e:
            msg = one_line(e)
            assert msg.startswith(origin + ": ") or msg.startswith(origin), msg
            refused += 1
        except TypeError as e:
            # Only for a dict holding a value no JSON has (an object(), a set...).
            assert target is d, e
        else:
            n = len(out["id"]) if "id" in out else None
            assert n is None or out["gains"].shape == (n, 6)
    assert refused > 150
    # The untouched report still reads.
    assert len(ringtune.read_report(doc)["id"]) == len(doc["pareto"])

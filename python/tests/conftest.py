"""Shared helpers: the build tree's ringtune CLI (RINGTUNE_BIN, set by ctest) and the source
tree (RINGTUNE_SOURCE_DIR), so that every Python result can be checked against the CLI's."""
import json
import os
import subprocess
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE_DIR = os.environ.get("RINGTUNE_SOURCE_DIR", os.path.dirname(os.path.dirname(HERE)))
BIN = os.environ.get("RINGTUNE_BIN", os.path.join(SOURCE_DIR, "build", "bin", "ringtune"))
PAPER_CONFIGS = ["paper_case1_gradient", "paper_case2_damped", "paper_sturn"]


def run_cli(*args, stdin=None, check=True):
    """Runs the ringtune CLI; returns the CompletedProcess (text)."""
    r = subprocess.run([BIN] + [str(a) for a in args], input=stdin, capture_output=True,
                       text=True)
    if check and r.returncode != 0:
        raise AssertionError("ringtune %s: status %d\n%s" % (" ".join(map(str, args)),
                                                             r.returncode, r.stderr))
    return r


def run_python(code, *args, env=None, timeout=600):
    """Runs `code` in a fresh interpreter (this one) with the same environment."""
    e = dict(os.environ)
    if env:
        e.update(env)
    return subprocess.run([sys.executable, "-c", code] + list(args), capture_output=True,
                          text=True, env=e, timeout=timeout)


@pytest.fixture
def scratch(tmp_path):
    return tmp_path


def load_json(path):
    with open(path) as f:
        return json.load(f)

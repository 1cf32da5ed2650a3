"""The examples of python/examples/ run, and say what they should."""
import json
import os
import subprocess
import sys

from conftest import SOURCE_DIR

EXAMPLES = os.path.join(SOURCE_DIR, "python", "examples")


def run(script, *args):
    r = subprocess.run([sys.executable, os.path.join(EXAMPLES, script)] + list(args),
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    return r.stdout


def test_optuna_nsga2(tmp_path):
    out_json = tmp_path / "nsga2.json"
    out = run("optuna_nsga2.py", "--trials", "24", "--population", "8", "--threads", "2",
              "--json", str(out_json))
    assert "NSGA-II" in out
    result = json.loads(out_json.read_text())
    assert result["trials"] == 24
    assert len(result["front"]) >= 1
    # Every front point's values are ringtune's own: re-evaluating its gains gives them.
    import ringtune
    cfg = ringtune.load_config("builtin:paper_tune")
    point = result["front"][0]
    res = cfg.evaluate(point["gains"])
    for name, value in point["values"].items():
        assert res["aggregate"][name] == value


def test_notebook_style(tmp_path):
    out = run("notebook_style.py", "--out", str(tmp_path))
    for name in ("paths.png", "residuals.png"):
        f = tmp_path / name
        assert f.exists() and f.stat().st_size > 10000, name
        with open(f, "rb") as fh:
            assert fh.read(8) == b"\x89PNG\r\n\x1a\n"
    assert "case 1" in out and "case 2" in out

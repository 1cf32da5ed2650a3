"""The in-process vs --stdin benchmark (bench/python_evaluate.py) at a tiny size: every route
runs and the aggregates of all four are bit-identical (the script fails otherwise)."""
import json
import os
import subprocess
import sys

from conftest import BIN, SOURCE_DIR


def test_benchmark_smoke(tmp_path):
    out = tmp_path / "b.json"
    r = subprocess.run(
        [sys.executable, os.path.join(SOURCE_DIR, "bench", "python_evaluate.py"),
         "--ringtune", BIN, "--config", "builtin:paper_tune", "--set", "sim.T=10",
         "--set", "scenarios.generators.0.count=3", "--n", "7", "--threads", "2",
         "--json", str(out)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "aggregates: bit-identical across routes" in r.stdout
    figures = json.loads(out.read_text())
    assert set(figures["routes"]) == {"batch", "per-call", "stdin", "stdin-all"}
    assert figures["n"] == 7
    for route in figures["routes"].values():
        assert route["wall_s"] > 0

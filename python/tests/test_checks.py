"""ringtune.sensitivity and ringtune.verify: the CLI's reports, from the same library calls."""
import json

import pytest

import ringtune
from conftest import run_cli

BUDGET = 40


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("checks") / "r.json"
    run_cli("tune", "builtin:ci_sanity", "--budget", BUDGET, "--threads", 2, "--out", out)
    return out


def test_sensitivity_is_the_cli_report(report, tmp_path):
    out = tmp_path / "s.json"
    run_cli("sensitivity", report, "--step", "0.1,0.2", "--threads", 2, "--json", out)
    cli = json.loads(out.read_text())
    py = ringtune.sensitivity(str(report), steps=[0.1, 0.2], threads=1)
    assert py == cli
    assert py["schema"] == "ringtune.sensitivity/1"
    # By evaluation id, and from the report dict: the same point.
    doc = json.loads(report.read_text())
    by_id = ringtune.sensitivity(doc, point=doc["knee"]["id"], steps=[0.1, 0.2], threads=2)
    assert by_id["gains"] == cli["gains"]
    assert by_id["point"]["label"] == cli["point"]["label"]
    # The Config method on the knee's gains gives the same gains block.
    cfg = ringtune.load_config(doc["config"])
    direct = cfg.sensitivity(doc["knee"]["gains"], steps=(0.1, 0.2))
    assert direct["gains"] == cli["gains"]
    assert direct["point"]["label"] == "the given gains"


def test_verify_is_the_cli_report_and_its_exit_status(report, tmp_path):
    out = tmp_path / "v.json"
    r = run_cli("verify", report, "--point", "baseline", "--scenarios", 5, "--seed", 11,
                "--json", out, check=False)
    cli = json.loads(out.read_text())
    assert r.returncode == (0 if cli["holds"] else 1)
    py = ringtune.verify(str(report), 5, 11, point="baseline", threads=2)
    assert py == cli
    assert py["holds"] is False  # the baseline does not dominate itself
    assert py["scenario_names"][0] == "mc-s11-0"


def test_bad_arguments_raise_with_the_rule():
    with pytest.raises(ringtune.ConfigError, match=r"steps: 1\.5 is not a relative step"):
        ringtune.load_config("builtin:ci_sanity").sensitivity({}, steps=1.5)
    with pytest.raises(ValueError, match="scenarios"):
        ringtune.load_config("builtin:ci_sanity").verify({}, 0, 1)
    with pytest.raises(ringtune.ConfigError, match="scenarios.generators"):
        ringtune.load_config("builtin:paper_case2_damped").verify({}, 4, 1)
    with pytest.raises(TypeError, match="report must be"):
        ringtune.sensitivity(3)


def test_an_unknown_point_id_is_refused(report):
    with pytest.raises(ringtune.ConfigError, match="no front point has the evaluation id 99999"):
        ringtune.verify(str(report), 4, 1, point=99999)

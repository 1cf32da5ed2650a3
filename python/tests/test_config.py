"""ringtune.load_config: every source kind, --set overrides, and the CLI's error messages."""
import json
import os
import pathlib

import pytest

import ringtune
from conftest import SOURCE_DIR, run_cli

BAD = os.path.join(SOURCE_DIR, "tests", "data", "bad")


def test_builtin_path_text_and_dict_give_the_same_resolved_config():
    path = os.path.join(SOURCE_DIR, "configs", "paper_case2_damped.json")
    text = open(path).read()
    from_builtin = ringtune.load_config("builtin:paper_case2_damped")
    from_path = ringtune.load_config(path)
    from_pathlib = ringtune.load_config(pathlib.Path(path))
    from_text = ringtune.load_config(text)
    from_dict = ringtune.load_config(json.loads(text))
    assert from_builtin.name == "paper_case2_damped"
    for c in (from_path, from_pathlib, from_text, from_dict):
        assert c.resolved == from_builtin.resolved
    # The CLI's resolved config (simulate --json) is the same document.
    assert from_builtin.scenarios == ["base"]
    assert isinstance(from_builtin, ringtune.Config)


def test_resolved_equals_the_cli_resolved_config(tmp_path):
    out = tmp_path / "s.json"
    run_cli("simulate", "builtin:paper_tune", "--set", "gains.mu1=3", "--json", out)
    cli = json.loads(out.read_text())["config"]
    cfg = ringtune.load_config("builtin:paper_tune", {"gains.mu1": 3})
    assert cfg.resolved == cli
    assert len(cfg.scenarios) == 16


def test_overrides_have_the_set_semantics():
    cfg = ringtune.load_config("builtin:paper_case2_damped",
                               {"gains.mu1": 1.0, "leader.kind": "sturn", "controller.ubar.1": 7,
                                "gains.vref_max": None, "sim.T": "30"})
    assert cfg.gains["mu1"] == 1.0
    assert cfg.resolved["leader"]["kind"] == "sturn"
    assert cfg.resolved["controller"]["ubar"] == [10, 7, 5]
    assert cfg.gains["vref_max"] is None
    assert cfg.resolved["sim"]["T"] == 30  # a str is --set's text: "30" is the number 30
    as_list = ringtune.load_config("builtin:paper_case2_damped",
                                   ["gains.mu1=1", "leader.kind=sturn", "controller.ubar.1=7",
                                    "gains.vref_max=null", "sim.T=30"])
    assert as_list.resolved == cfg.resolved
    # A float goes through bit-exactly.
    x = 0.1 + 0.2
    assert ringtune.load_config("builtin:paper_case2_damped", {"gains.k": x}).gains["k"] == x


def test_a_dict_source_takes_overrides_and_keeps_its_name():
    cfg = ringtune.load_config({"name": "mine", "sim": {"T": 20}}, {"gains.k": 2})
    assert cfg.name == "mine"
    assert cfg.gains["k"] == 2
    assert ringtune.load_config({}).name == "<dict>"
    assert repr(ringtune.load_config({})) == "<ringtune.Config '<dict>': 1 scenario>"
    assert ringtune.load_config('{"sim": {"T": 10}}').name == "<json text>"


def bad_cases():
    for name in sorted(os.listdir(BAD)):
        yield os.path.join(BAD, name)


@pytest.mark.parametrize("path", list(bad_cases()), ids=lambda p: os.path.basename(p))
def test_config_error_message_is_the_cli_message(path):
    r = run_cli("simulate", path, check=False)
    assert r.returncode == 2
    prefix = "ringtune: config error: "
    assert r.stderr.startswith(prefix), r.stderr
    with pytest.raises(ringtune.ConfigError) as e:
        ringtune.load_config(path)
    assert str(e.value) + "\n" == r.stderr[len(prefix):]


@pytest.mark.parametrize("sets", [
    ["gains.mu1=-1"], ["sim.dtt=0.1"], ["leader.kind=sturm"], ["gains.mu1"],
    ["controller.ubar.7=1"], ["tuner.bounds.mu1.min=500"], ["gains..k=1"],
])
def test_override_errors_are_the_cli_messages(sets):
    args = []
    for s in sets:
        args += ["--set", s]
    r = run_cli("simulate", "builtin:paper_case2_damped", *args, check=False)
    assert r.returncode == 2
    with pytest.raises(ringtune.ConfigError) as e:
        ringtune.load_config("builtin:paper_case2_damped", sets)
    assert r.stderr == "ringtune: config error: " + str(e.value) + "\n"


def test_dict_override_errors_match_the_cli():
    r = run_cli("simulate", "builtin:paper_case2_damped", "--set", "gains.mu1=-1", check=False)
    with pytest.raises(ringtune.ConfigError) as e:
        ringtune.load_config("builtin:paper_case2_damped", {"gains.mu1": -1})
    assert r.stderr == "ringtune: config error: " + str(e.value) + "\n"
    assert "gains.mu1: -1 must be > 0" in str(e.value)


def test_unknown_builtin_and_missing_file_are_config_errors():
    with pytest.raises(ringtune.ConfigError, match="unknown builtin config 'nope'"):
        ringtune.load_config("builtin:nope")
    r = run_cli("simulate", "/nonexistent/x.json", check=False)
    with pytest.raises(ringtune.ConfigError) as e:
        ringtune.load_config("/nonexistent/x.json")
    assert r.stderr == "ringtune: config error: " + str(e.value) + "\n"


def test_dict_values_are_validated_like_json():
    with pytest.raises(ringtune.ConfigError, match=r"^sim\.dt: -0\.01 must be > 0$"):
        ringtune.load_config({"sim": {"dt": -0.01}})
    with pytest.raises(ringtune.ConfigError, match="must be a finite number"):
        ringtune.load_config({"sim": {"T": float("nan")}})
    with pytest.raises(ringtune.ConfigError, match='did you mean "speed"'):
        ringtune.load_config({"leader": {"sped": 30}})


def test_exception_classes():
    assert issubclass(ringtune.ConfigError, ringtune.Error)
    assert issubclass(ringtune.ConfigError, ValueError)
    assert issubclass(ringtune.IoError, OSError)
    assert issubclass(ringtune.OutputError, ringtune.Error)
    assert issubclass(ringtune.ResumeError, ringtune.Error)
    assert issubclass(ringtune.Error, Exception)


@pytest.mark.parametrize("call,name", [
    (lambda: ringtune.load_config(3), "source"),
    (lambda: ringtune.load_config(b"builtin:paper_tune"), "source"),
    (lambda: ringtune.load_config("builtin:paper_tune", 3), "overrides"),
    (lambda: ringtune.load_config("builtin:paper_tune", [1]), "overrides[0]"),
    (lambda: ringtune.load_config("builtin:paper_tune", {1: 2}), "overrides"),
    (lambda: ringtune.load_config("builtin:paper_tune", {"gains.k": object()}),
     "overrides['gains.k']"),
    (lambda: ringtune.load_config({"sim": {"T": {1, 2}}}), "source['sim']['T']"),
    (lambda: ringtune.load_config({1: 2}), "source"),
])
def test_bad_types_raise_type_error_naming_the_argument(call, name):
    with pytest.raises(TypeError) as e:
        call()
    assert str(e.value).startswith(name), str(e.value)


def test_module_constants():
    assert ringtune.GAIN_NAMES == ("mu1", "mu2", "k", "k2", "k3", "vref_max")
    assert "settling_time" in ringtune.METRIC_NAMES and len(ringtune.METRIC_NAMES) == 9
    assert "paper_tune" in ringtune.builtin_configs()
    assert ringtune.default_threads() >= 1
    version = run_cli("--version").stdout
    assert ringtune.__version__ in version and ringtune.git_hash in version


def test_config_properties():
    cfg = ringtune.load_config("builtin:paper_tune", {"tuner.objectives": '["overshoot", "settled_fraction"]'})
    assert cfg.objectives == ["overshoot", "settled_fraction"]
    assert cfg.objectives == cfg.resolved["tuner"]["objectives"]
    assert cfg.gains == {"mu1": 10, "mu2": 2, "k": 0.5, "k2": 2, "k3": 1, "vref_max": None}
    assert repr(cfg) == "<ringtune.Config 'paper_tune': 16 scenarios>"
    assert cfg.scenarios[:2] == ["base", "paper-sturn"]
    with pytest.raises(AttributeError):
        cfg.name = "other"  # immutable

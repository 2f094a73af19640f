"""``taig-learn sweep`` over gymnasium tasks and named grids (issue 21 item 7): the serial path
(the default), the Ray backend chosen by ``--address`` (with a stand-in for Ray), and the
argument errors, each refused before any trial trains."""
from __future__ import annotations

import json
import sys
import types

import pytest

from cqi_learning.cli import main
from cqi_learning.experiments.sweep import (
    APPENDIX_D,
    default_grid,
    grid_points,
    load_grids,
    run_sweep,
    sweep_configs,
)

TINY = ["--seeds", "1", "--steps", "2000", "--eval-steps", "300", "--quiet"]


def test_the_named_grids_load_and_every_point_is_a_valid_config():
    grids = load_grids()
    assert {"gym", "gym-pcqi", "gym-pyeatt", "quick", "size"} <= set(grids)
    for name, g in grids.items():
        for method in g["methods"]:
            configs = sweep_configs("CartPole-v1", method, [0], None, grid_name=name,
                                    steps=1000)
            n = 1
            for values in g["values"].values():
                n *= len(values)
            assert len(configs) == n, name
    assert default_grid("CartPole-v1", "cqi") == "gym"
    assert default_grid("CartPole-v1", "pyeatt") == "gym-pyeatt"
    assert default_grid("rn-b", "cqi") == APPENDIX_D
    # a named grid applies to a built-in environment too, at its scaled thesis budget
    cfgs = sweep_configs("rn-b", "cqi2", [0, 1], 0.01, grid_name="quick")
    assert [c["alpha"] for c in cfgs] == [0.01, 0.01, 0.05, 0.05]
    assert all(c["steps"] == 20_000 for c in cfgs)


def test_a_serial_sweep_over_a_gymnasium_task(tmp_path):
    seen = []
    out = run_sweep("CartPole-v1", "cqi", str(tmp_path), seeds=[0], scale=None,
                    eval_steps=300, grid_name="quick", steps=2000, on_result=seen.append)
    assert [r["hp_alpha"] for r in out["rows"]] == [0.01, 0.05] == [r["hp_alpha"] for r in seen]
    assert all(r["env"] == "CartPole-v1" and r["hp_steps"] == 2000 for r in out["rows"])
    assert out["best"]["R"]["reward_mean"] == max(r["avg_reward"] for r in out["rows"])
    doc = json.loads((tmp_path / "sweep_CartPole-v1_cqi_quick.json").read_text())
    assert (doc["meta"]["grid"], doc["meta"]["backend"], doc["meta"]["steps"]) == \
        ("quick", "serial", 2000)
    assert doc["meta"]["grid_keys"] == ["alpha"] and len(doc["summaries"]) == 2
    assert (tmp_path / "sweep_CartPole-v1_cqi_quick.csv").exists()


def test_the_command_runs_serially_by_default(tmp_path, capsys):
    assert main(["sweep", "--env", "CartPole-v1", "--method", "cqi", "--grid", "quick",
                 "--out-dir", str(tmp_path), *TINY]) == 0
    out = capsys.readouterr().out
    assert "grid quick: 2 points x 1 seed(s), serial backend" in out
    assert "best (R): {'alpha': " in out
    assert main(["sweep", "--list-grids"]) == 0
    listed = capsys.readouterr().out
    assert listed.startswith("appendix-d:") and "\nquick:" in listed


def test_address_picks_the_ray_backend(tmp_path, monkeypatch, capsys):
    calls = {}

    class Ref:
        def __init__(self, value):
            self.value = value

    fake = types.SimpleNamespace(
        is_initialized=lambda: False,
        init=lambda **kw: calls.setdefault("init", kw),
        shutdown=lambda: calls.setdefault("shutdown", True),
        remote=lambda **kw: (lambda fn: types.SimpleNamespace(remote=lambda *a: Ref(fn(*a)))),
        wait=lambda refs, num_returns, timeout: (refs[:num_returns], refs[num_returns:]),
        get=lambda ref: ref.value,
    )
    monkeypatch.setitem(sys.modules, "ray", fake)
    assert main(["sweep", "--env", "CartPole-v1", "--method", "pcqi", "--grid", "quick",
                 "--address", "ray://head:10001", "--limit", "1", "--out-dir", str(tmp_path),
                 *TINY]) == 0
    assert calls["init"]["address"] == "ray://head:10001" and calls["shutdown"]
    assert "1 points x 1 seed(s), ray backend" in capsys.readouterr().out


def _grids_file(tmp_path, text: str) -> str:
    path = tmp_path / "grids.yaml"
    path.write_text(text)
    return str(path)


@pytest.mark.parametrize("argv, code, says", [
    (["--env", "CartPole-v1", "--method", "cqi", "--grid", "nope"], 2, "unknown grid 'nope'"),
    (["--env", "CartPole-v1", "--method", "cqi", "--grid", "appendix-d"], 1,
     "cover only the built-in environments"),
    (["--env", "CartPole-v1", "--method", "cqi", "--scale", "0.5"], 1, "--scale scales"),
    (["--env", "rn-b", "--method", "cqi", "--scale", "0.5", "--steps", "100"], 1,
     "--scale or --steps"),
    (["--env", "CartPole-v1", "--method", "pyeatt", "--grid", "quick"], 1,
     "is for pcqi, cqi, cqi2, not 'pyeatt'"),
    (["--env", "CartPole-v1", "--method", "cqi", "--backend", "serial", "--address", "auto"],
     2, "--address names a Ray cluster"),
    (["--env", "NoSuchTask-v9", "--method", "cqi"], 1, "unknown environment"),
    (["--env", "CartPole-v1", "--method", "cqi", "--fix", "alpha=oops"], 2,
     "not a JSON value"),
    (["--env", "CartPole-v1", "--method", "cqi", "--grid", "quick", "--fix", "history_min=5"],
     1, "cannot fix ['history_min']"),
    (["--method", "cqi"], 2, "--env and --method are required"),
])
def test_argument_errors_are_refused_before_training(argv, code, says, tmp_path, capsys):
    assert main(["sweep", *argv, "--out-dir", str(tmp_path / "o"), *TINY]) == code
    assert says in capsys.readouterr().err
    assert not (tmp_path / "o").exists() or not any((tmp_path / "o").iterdir())


def test_a_grid_file_is_checked(tmp_path, capsys):
    bad_key = _grids_file(tmp_path, "g:\n  methods: [cqi]\n  values: {learning_rate: [0.1]}\n")
    assert main(["sweep", "--env", "CartPole-v1", "--method", "cqi", "--grids-file", bad_key,
                 "--out-dir", str(tmp_path / "o"), *TINY]) == 1
    assert "varies 'learning_rate', which is not a hyper-parameter" in capsys.readouterr().err
    refused = _grids_file(tmp_path, "g:\n  methods: [cqi]\n  values: {n_splits: [4, 2]}\n")
    with pytest.raises(ValueError, match=r"grid 'g', point .*n_splits': 2.*is pCQI"):
        sweep_configs("CartPole-v1", "cqi", [0], None, grid_name="g", grids_file=refused,
                      steps=1000)
    empty = _grids_file(tmp_path, "g:\n  values: {alpha: []}\n")
    with pytest.raises(ValueError, match="non-empty list"):
        grid_points("CartPole-v1", "cqi", "g", path=empty)

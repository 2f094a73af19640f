"""The ``taig-learn`` command: train, evaluate, export-tree, export-taig, sweep (tiny scales)."""
from __future__ import annotations

import json
import os
import shutil
import sys
import types

import numpy as np
import pytest

from cqi_learning.cli import main
from cqi_learning.experiments.grid import TABLE_D1, alpha_values, grid, history_values
from cqi_learning.experiments.sweep import best_settings, group_rows, run_sweep, sweep_configs
from taig_core import graph_from_listing, load_graph


@pytest.fixture(scope="module")
def policy_file(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli") / "policy.json"
    code = main(["train", "--env", "rn-b", "--method", "cqi2", "--steps", "30000",
                 "--eps-decay-steps", "8000", "--alpha", "0.05", "--H-S", "0.5", "--n-S", "4",
                 "--eval-steps", "2000", "--no-progress", "--out", str(out)])
    assert code == 0
    return out


def test_train_writes_a_policy_file_with_everything_needed(policy_file, capsys):
    doc = json.loads(policy_file.read_text())
    assert doc["format"] == "cqi_learning.policy" and doc["method"] == "cqi2"
    assert doc["env"] == "RobotNavigationB-v0"
    assert doc["hyper_parameters"]["n_splits"] == 4 and doc["hyper_parameters"]["alpha"] == 0.05
    assert doc["policy"]["fcfs"] == ["sum", "equal", "difference", "greater"]
    assert doc["tree_size"] == len([f for f in doc["policy"]["tree"]["feature"]])
    assert "versions" in doc and "numba" in doc["versions"]


def test_train_shows_progress_with_rate_size_and_return(tmp_path, capsys):
    out = tmp_path / "p.json"
    assert main(["train", "--env", "rn-a", "--method", "pcqi", "--steps", "20000",
                 "--eps-decay-steps", "5000", "--alpha", "0.1", "--H-S", "1",
                 "--eval-steps", "0", "--out", str(out)]) == 0
    err = capsys.readouterr().err
    assert "steps/s" in err and "ETA" in err and "tree=" in err and "return=" in err


def test_train_from_a_table_d3_entry(tmp_path, capsys):
    out = tmp_path / "p.json"
    assert main(["train", "--config", "config/learning/table_d3.yaml", "--entry",
                 "RobotNavigationA-v0/CQI (R)", "--steps", "20000", "--eps-decay-steps", "5000",
                 "--eval-steps", "0", "--no-progress", "--out", str(out)]) == 0
    doc = json.loads(out.read_text())
    assert doc["method"] == "cqi"
    assert doc["hyper_parameters"]["alpha"] == 0.005
    assert doc["hyper_parameters"]["split_threshold_max"] == 1000
    assert doc["hyper_parameters"]["n_splits"] == 4


def test_evaluate_prints_json(policy_file, capsys):
    assert main(["evaluate", str(policy_file), "--steps", "3000", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["episodes"] > 0 and out["tree_size"] > 0 and out["avg_reward"] <= 0


def test_export_tree_text_dot_and_picture(policy_file, tmp_path):
    assert main(["export-tree", str(policy_file), "-o", str(tmp_path / "t.txt")]) == 0
    assert main(["export-tree", str(policy_file), "--out", str(tmp_path / "t.dot")]) == 0
    assert (tmp_path / "t.dot").read_text().startswith("digraph")
    code = main(["export-tree", str(policy_file), "--out", str(tmp_path / "t.svg")])
    if shutil.which("dot"):
        assert code == 0 and "<svg" in (tmp_path / "t.svg").read_text()
    else:
        assert code == 1


def test_export_taig_writes_graph_yaml_and_listing(policy_file, tmp_path, capsys):
    out = tmp_path / "taig"
    assert main(["export-taig", str(policy_file), "--out-dir", str(out), "--episodes", "20"]) == 0
    g = load_graph(str(out / "learned_taig.yaml"))
    listing = (out / "learned_taig.txt").read_text()
    assert [n.type for n in graph_from_listing(listing).nodes] == [n.type for n in g.nodes]
    summary = json.loads((out / "learned_taig.json").read_text())
    assert summary["size"] > 0
    g.compile()


def test_errors_are_clear(tmp_path, capsys):
    assert main(["evaluate", str(tmp_path / "missing.json")]) == 1
    assert "no policy file" in capsys.readouterr().err
    bad = tmp_path / "bad.yaml"
    bad.write_text("alpha: 0.1\nbogus: 3\n")
    assert main(["train", "--config", str(bad), "--steps", "10", "--no-progress",
                 "--out", str(tmp_path / "x.json")]) == 1
    assert "bogus" in capsys.readouterr().err
    assert main(["export-tree", str(tmp_path / "missing.json"), "--out", "x.pdf"]) == 1
    with pytest.raises(SystemExit):
        main(["train", "--method", "dqn"])
    out = str(tmp_path / "never")
    assert main(["reproduce", "table-7.1", "--envs", "vi", "--labels", "CQI3 (R)", "--quiet",
                 "--out-dir", out]) == 1
    err = capsys.readouterr().err
    assert "CQI3 (R)" in err and "'CQI2 (R)'" in err
    assert main(["reproduce", "table-8.1", "--config", "table_d3", "--out-dir", out]) == 1
    assert "table-7.1 only" in capsys.readouterr().err
    assert main(["reproduce", "table-7.1", "--config", str(tmp_path / "none.yaml"),
                 "--out-dir", out]) == 1
    assert "no hyper-parameter file" in capsys.readouterr().err
    assert not (tmp_path / "never").exists()


def test_grid_covers_the_table_d1_and_d2_bounds():
    assert alpha_values(0.0001, 0.3)[0] == 0.0001 and alpha_values(0.0001, 0.3)[-1] == 0.3
    assert 0.005 in alpha_values(0.0001, 0.3)
    g = grid("vi", "cqi2")
    assert {p["n_splits"] for p in g} == set(range(2, 10))
    assert min(p["split_threshold_max"] for p in g) == 0.00001
    assert max(p["split_threshold_max"] for p in g) == 10_000
    assert {p["n_splits"] for p in grid("rn-a", "pcqi")} == {2}
    assert {p["n_splits"] for p in grid("rn-b", "cqi")} == set(range(3, 8))  # n_S 2 is pCQI
    assert history_values(1000, 25_000)[0] == 1000 and history_values(1000, 25_000)[-1] == 25_000
    # reduced scale shrinks the history bounds with the steps
    assert {p["history_min"] for p in grid("rn-b", "pyeatt", scale=0.1)} >= {500, 3000}
    for env, rows in TABLE_D1.items():
        for method in rows:
            assert grid(env, method)
    cfgs = sweep_configs("rn-a", "cqi", seeds=[0, 1], scale=0.01, limit=3, fixed={"n_splits": 4})
    assert len(cfgs) == 6 and all(c["n_splits"] == 4 and c["steps"] == 30_000 for c in cfgs)


def test_ray_is_importable():
    import ray

    assert hasattr(ray, "remote") and hasattr(ray, "init")


def test_sweep_serially_and_through_the_ray_backend(tmp_path, monkeypatch):
    out = run_sweep("rn-a", "cqi", str(tmp_path), seeds=[0], scale=0.005, backend="serial",
                    eval_steps=500, limit=2, fixed={"n_splits": 3})
    assert len(out["rows"]) == 2 and (tmp_path / "sweep_RobotNavigationA-v0_cqi.csv").exists()
    assert best_settings(group_rows(out["rows"]))["R"]["reward_mean"] == max(
        r["avg_reward"] for r in out["rows"])
    # the Ray backend's bookkeeping, with a stand-in for Ray (a real local cluster takes ~25 s)
    calls = {"init": None, "shutdown": 0}

    class Ref:
        def __init__(self, value):
            self.value = value

    fake = types.SimpleNamespace(
        is_initialized=lambda: False,
        init=lambda **kw: calls.__setitem__("init", kw),
        shutdown=lambda: calls.__setitem__("shutdown", calls["shutdown"] + 1),
        remote=lambda **kw: (lambda fn: types.SimpleNamespace(
            remote=lambda *a: Ref(fn(*a)))),
        wait=lambda refs, num_returns, timeout: (refs[::-1][:num_returns], refs[num_returns:]),
        get=lambda ref: ref.value,
    )
    monkeypatch.setitem(sys.modules, "ray", fake)
    out2 = run_sweep("rn-a", "cqi", str(tmp_path / "ray"), seeds=[0], scale=0.005, backend="ray",
                     address="ray://head:10001", eval_steps=500, limit=2, fixed={"n_splits": 3},
                     plot=False)
    assert calls["init"]["address"] == "ray://head:10001" and calls["shutdown"] == 1
    assert [r["avg_reward"] for r in out2["rows"]] == [r["avg_reward"] for r in out["rows"]]


def test_training_checkpoints_and_ctrl_c_keeps_what_was_learned(tmp_path):
    import signal
    import subprocess
    import time

    out = tmp_path / "p.json"
    steps = 100_000_000  # far more than the test lets it run
    proc = subprocess.Popen(
        [sys.executable, "-c", "import sys; from cqi_learning.cli import main; "
                               "sys.exit(main(sys.argv[1:]))",
         "train", "--env", "rn-a", "--method", "cqi", "--steps", str(steps), "--alpha", "0.05",
         "--checkpoint-seconds", "0.3", "--eval-steps", "0", "--no-progress", "--out", str(out)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        # a suite started in the background by a non-interactive shell ignores SIGINT, and the
        # child would inherit that (Python then installs no KeyboardInterrupt handler)
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        deadline = time.monotonic() + 120
        while not out.exists() and time.monotonic() < deadline and proc.poll() is None:
            time.sleep(0.1)
        assert out.exists(), proc.stderr.read() if proc.poll() is not None else "no checkpoint"
        checkpoint = json.loads(out.read_text())  # written atomically: always whole JSON
        assert checkpoint["complete"] is False and 0 < checkpoint["steps_done"] < steps
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130, err
    assert "interrupted after" in err and str(out) in err
    doc = json.loads(out.read_text())
    assert doc["complete"] is False
    assert checkpoint["steps_done"] <= doc["steps_done"] < steps
    assert main(["evaluate", str(out), "--steps", "2000"]) == 0  # the saved policy is usable


def test_a_bad_config_file_is_a_clear_error(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("alpha: [0.1\n")
    assert main(["train", "--config", str(bad), "--no-progress", "--out",
                 str(tmp_path / "p.json")]) == 1
    assert "not valid YAML" in capsys.readouterr().err  # the safe YAML reader's wording
    assert main(["train", "--config", str(tmp_path / "missing.yaml"), "--no-progress"]) == 1
    assert "no hyper-parameter file" in capsys.readouterr().err
    listing = tmp_path / "list.yaml"
    listing.write_text("- 1\n- 2\n")
    assert main(["train", "--config", str(listing), "--no-progress"]) == 1
    assert "expected a mapping" in capsys.readouterr().err
    assert not (tmp_path / "p.json").exists()


@pytest.mark.parametrize("argv, flag, says", [
    (["evaluate", "p.json", "--steps", "-1"], "--steps", "must be >= 1, got -1"),
    (["evaluate", "p.json", "--steps", "0"], "--steps", "must be >= 1, got 0"),
    (["evaluate", "p.json", "--steps", "ten"], "--steps", "expected an integer >= 1"),
    (["evaluate", "p.json", "--epsilon", "1.5"], "--epsilon", "must be in [0.0, 1.0]"),
    (["train", "--alpha", "0"], "--alpha", "must be in (0.0, 1.0]"),
    (["train", "--alpha", "nan"], "--alpha", "expected a number"),
    (["train", "--gamma", "-0.1"], "--gamma", "must be in [0.0, 1.0]"),
    (["train", "--H-S", "0"], "--H-S", "must be > 0.0"),
    (["train", "--n-S", "1"], "--n-S", "must be >= 2"),
    (["train", "--visit-decay", "1"], "--visit-decay", "must be in (0.0, 1.0)"),
    (["train", "--eps-decay-steps", "0"], "--eps-decay-steps", "must be >= 1"),
    (["train", "--max-leaves", "1"], "--max-leaves", "must be >= 2 (or 0)"),
    (["train", "--size-penalty", "-1"], "--size-penalty", "must be >= 0.0"),
    (["train", "--eval-steps", "-5"], "--eval-steps", "must be >= 0"),
    (["train", "--checkpoint-seconds", "-1"], "--checkpoint-seconds", "must be >= 0.0"),
    (["train", "--num-envs", "0"], "--num-envs", "must be >= 1"),
    (["train", "--warmup-steps", "-1"], "--warmup-steps", "must be >= 0"),
    (["export-taig", "p.json", "--out-dir", "d", "--episodes", "0"], "--episodes", ">= 1"),
    (["export-tree", "p.json", "-o", "t.svg", "--visit-steps", "-1"], "--visit-steps", ">= 0"),
    (["reproduce", "table-7.1", "--scale", "0"], "--scale", "must be in (0.0, 10.0]"),
    (["reproduce", "table-7.1", "--trials", "0"], "--trials", "must be >= 1"),
    (["sweep", "--env", "vi", "--method", "cqi", "--seeds", "0"], "--seeds", "must be >= 1"),
])
def test_every_numeric_flag_is_checked_with_a_clear_message(argv, flag, says, capsys):
    with pytest.raises(SystemExit) as exc:
        main(argv)
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert flag in err and says in err


def test_defaults_come_from_table_d3_and_cqi_with_two_splits_is_refused(tmp_path, capsys):
    out = tmp_path / "p.json"
    assert main(["train", "--env", "rn-b", "--method", "cqi", "--steps", "3000", "--eval-steps",
                 "0", "--no-progress", "--out", str(out)]) == 0
    hp = json.loads(out.read_text())["hyper_parameters"]
    assert (hp["alpha"], hp["split_threshold_max"], hp["n_splits"]) == (0.001, 10, 6)
    assert "defaults from Table D.3 (RobotNavigationB-v0/CQI (R))" in capsys.readouterr().err
    # a flag given wins over the table
    assert main(["train", "--env", "vi", "--method", "pyeatt", "--alpha", "0.5", "--steps",
                 "3000", "--eval-steps", "0", "--no-progress", "--out", str(out)]) == 0
    hp = json.loads(out.read_text())["hyper_parameters"]
    assert hp["alpha"] == 0.5 and hp["history_min"] == 10_000
    capsys.readouterr()
    assert main(["train", "--env", "rn-a", "--method", "cqi", "--n-S", "2", "--steps", "3000",
                 "--no-progress", "--out", str(tmp_path / "no.json")]) == 1
    err = capsys.readouterr().err
    assert "n_S) = 2 is pCQI" in err and "'pcqi'" in err
    assert not (tmp_path / "no.json").exists()


def test_export_taig_prints_the_run_command(policy_file, tmp_path, capsys):
    assert main(["export-taig", str(policy_file), "--out-dir", str(tmp_path), "--episodes",
                 "10"]) == 0
    out = capsys.readouterr().out
    line = out.splitlines()[-1].strip()
    assert line.startswith("TAIG_LEARN_RUN=") and "taig run" in line
    assert "--library cqi_learning.taig_run:Library --memory cqi_learning.taig_run:Memory" in line
    run = json.loads((tmp_path / "learned_taig.run.json").read_text())
    # the policy's path is relative to the run file, so the two can move together
    assert not os.path.isabs(run["policy"]) and run["max_steps"] == 500
    assert os.path.samefile(tmp_path / run["policy"], policy_file)


def test_progress_bar_rate_and_eta_leave_the_compiling_chunk_out(monkeypatch, capsys):
    import cqi_learning.cli as cli

    clock = iter([130.0, 132.0])  # the first chunk ends at 130 s (compiling), the next 2 s later
    monkeypatch.setattr(cli.time, "monotonic", lambda: next(clock))
    bar = cli._ProgressBar(1_000_000, "cqi on test")
    bar.advance(10_000, tree=3, ret="-20.0")
    assert "compiling" in bar.bar.postfix
    bar.advance(210_000, tree=5, ret="-19.0")
    # 200,000 steps in 2 s: 100,000 steps/s, 790,000 steps left: 7.9 s
    assert "100,000 steps/s" in bar.bar.postfix and "ETA 00:07" in bar.bar.postfix
    assert bar.bar.n == 210_000
    bar.close()


def test_the_reported_training_rate_leaves_the_compiling_chunk_out(tmp_path, capsys):
    """``train``'s final line and the policy file give the rate after the first chunk (which
    compiles or loads the numba kernels) beside the whole run's, and say which is which."""
    from cqi_learning.training.runner import TrainResult

    res = TrainResult(None, None, None, None, np.zeros(0), np.zeros(0), np.zeros(0),
                      seconds=12.0, steps_done=1_010_000, first_chunk=(10_000, 10.0))
    assert res.steady_steps_per_second == 500_000  # 1,000,000 steps in the last 2 s
    assert res.steps_per_second == pytest.approx(1_010_000 / 12)
    one_chunk = TrainResult(None, None, None, None, np.zeros(0), np.zeros(0), np.zeros(0),
                            seconds=1.0, steps_done=1_000, first_chunk=(1_000, 1.0))
    assert one_chunk.steady_steps_per_second is None

    out = tmp_path / "p.json"
    assert main(["train", "--env", "rn-a", "--method", "pcqi", "--steps", "6000", "--H-S", "1",
                 "--eval-steps", "0", "--no-progress", "--out", str(out)]) == 0
    line = capsys.readouterr().out.splitlines()[0]
    assert "steps/s after the first 1,000-step chunk" in line and "steps/s overall" in line
    doc = json.loads(out.read_text())
    steady, overall = doc["train_steps_per_second"], doc["train_steps_per_second_with_compiling"]
    assert steady == pytest.approx(5_000 / (doc["train_seconds"] - doc["first_chunk_seconds"]))
    assert overall == pytest.approx(6_000 / doc["train_seconds"])

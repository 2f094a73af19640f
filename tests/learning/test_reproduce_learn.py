"""`reproduce` writes results with hyper-parameters, seeds and versions, plus the figures."""
from __future__ import annotations

import csv
import json

from cqi_learning.cli import main
from cqi_learning.experiments.plots import plot_sensitivity
from cqi_learning.experiments.reproduce import reproduce_table_7_1, reproduce_table_8_1


def test_table_7_1_tiny_run_writes_csv_json_markdown_and_figures(tmp_path):
    out = reproduce_table_7_1(out_dir=str(tmp_path), scale=0.004, trials=2,
                              envs=["rn-a", "vi"], labels=["PM", "CQI (R)", "CQI2 (R)"],
                              progress=False)
    with open(tmp_path / "table_7_1_trials.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 2 * 3 * 2  # trials × labels × envs
    assert {r["seed"] for r in rows} == {"0", "1"}
    assert {"hp_alpha", "hp_steps", "tree_size", "avg_reward", "label"} <= set(rows[0])
    data = json.loads((tmp_path / "table_7_1_trials.json").read_text())
    assert data["meta"]["versions"]["numba"] and data["meta"]["command"].startswith("taig-learn")
    assert all(r["curve"] for r in data["rows"])
    summary = json.loads((tmp_path / "table_7_1.json").read_text())["summaries"]
    assert {s["label"] for s in summary} == {"PM", "CQI (R)", "CQI2 (R)"}
    assert "| RobotNavigationA-v0" in (tmp_path / "table_7_1.md").read_text()
    for fig in ("size_reward_RobotNavigationA-v0.png", "figure_7_5_vi_pcqi_vs_cqi2.png",
                "figure_7_6_vi_methods.png"):
        assert (tmp_path / fig).read_bytes()[:4] == b"\x89PNG"
    assert out["text"].startswith("Table 7.1")


def test_table_8_1_tiny_run_through_the_cli(tmp_path, capsys):
    assert main(["reproduce", "table-8.1", "--scale", "0.01", "--trials", "1", "--out-dir",
                 str(tmp_path), "--quiet"]) == 0
    summ = json.loads((tmp_path / "table_8_1.json").read_text())["summaries"]
    assert [s["label"] for s in summ] == ["100%", "90% (R)", "90% (S)", "80%"]
    assert all(0 <= s["transform_pct"] <= 100 for s in summ)
    assert "% transform" in capsys.readouterr().out


def test_table_8_1_function_returns_rows_with_graphs(tmp_path):
    out = reproduce_table_8_1(out_dir=str(tmp_path), scale=0.01, trials=1, eval_episodes=5,
                              progress=False)
    done = [r for r in out["rows"] if r["transformed"]]
    for r in done:
        assert r["graph"].compile() is not None and r["taig_size"] > 0
    if done:
        assert (tmp_path / "example_learned_taig.yaml").exists()


def test_sensitivity_plot(tmp_path):
    base = {"env": "VehicleIntersection-v0", "method": "cqi2", "alpha": 0.3}
    summaries = [{**base, "split_threshold_max": h, "n_splits": n, "reward_mean": -h - n,
                  "reward_min": -h - n - 1, "reward_max": -h - n + 1, "size_mean": 10 / h,
                  "size_min": 9 / h, "size_max": 11 / h}
                 for h in (0.001, 0.01, 0.1) for n in (2, 5, 9)]
    for param in ("n_splits", "split_threshold_max"):
        p = plot_sensitivity(summaries, param, str(tmp_path / f"{param}.png"))
        with open(p, "rb") as fh:
            assert fh.read(4) == b"\x89PNG"

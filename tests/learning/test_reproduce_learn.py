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
    # the thesis's figures beside the measured ones, and the claims block at the end
    assert "Thesis size" in out["text"] and "1917.8 ± 9.10" in out["text"]
    assert out["text"].rstrip().splitlines()[-1].startswith("  ")
    assert "Claimed orderings" in out["text"] and "RN-A: CQI2 (R) earns more than" in out["text"]


def test_table_8_1_tiny_run_through_the_cli(tmp_path, capsys):
    assert main(["reproduce", "table-8.1", "--scale", "0.01", "--trials", "1", "--out-dir",
                 str(tmp_path), "--quiet"]) == 0
    summ = json.loads((tmp_path / "table_8_1.json").read_text())["summaries"]
    assert [s["label"] for s in summ] == ["100%", "90% (R)", "90% (S)", "80%"]
    assert all(0 <= s["transform_pct"] <= 100 for s in summ)
    text = capsys.readouterr().out
    assert "% transform" in text and "(148.8)" in text and "Claimed orderings" in text
    assert main(["reproduce", "table-8.1", "--rerender", "--out-dir", str(tmp_path)]) == 0
    assert "(290.0)" in (tmp_path / "table_8_1.md").read_text()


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


def _summary(env, label, size, reward):
    """Three trials around ``size`` and ``reward`` (the measured marks are tested on them)."""
    return {"env": env, "label": label, "size_mean": size, "reward_mean": reward,
            "size_values": [size - 1, size, size + 1],
            "reward_values": [reward - 0.5, reward, reward + 0.5]}


def test_claims_are_checked_on_the_thesis_and_on_the_measured_figures():
    from cqi_learning.experiments.claims import (
        CLAIMS_7_1,
        check_measured,
        claims_block_7_1,
        measured_7_1,
    )

    rn_b = "RobotNavigationB-v0"
    rows = [_summary(rn_b, "PM", 200, -300), _summary(rn_b, "CQI (R)", 19, -21),
            _summary(rn_b, "CQI2 (R)", 120, -22)]
    block = claims_block_7_1(rows)
    # the thesis's own RN-B figures break "10x smaller" (CQI2 (R) 181.8 vs PM 493.8)
    line = next(ln for ln in block.splitlines() if "RN-B" in ln and "10×" in ln)
    assert line.startswith("  ✗ | ✗") and "✗ CQI2 (R) size 120 < 0.1 × PM (20): Welch t p = " in line
    line = next(ln for ln in block.splitlines() if "RN-B: CQI2 (R) earns more" in ln)
    assert line.startswith("  ✓ | ✓")
    # not run: no mark either way; VI's claims are all "–" here
    assert all(ln.split("|")[1].split()[0] == "–" for ln in block.splitlines() if "VI:" in ln)
    # an illegible thesis figure leaves the thesis's mark open
    claim = next(c for c in CLAIMS_7_1 if c.text.startswith("CQI (R) earns more"))
    mark, notes = check_measured(claim, rn_b,
                                 measured_7_1(rows + [_summary(rn_b, "pCQI (R)", 9, -20)]))
    # CQI (R) -21 against pCQI (R) -20, three trials each of spread 0.5: within noise
    assert mark == "≈" and notes[1].startswith("≈ CQI (R) reward -21 > pCQI (R) (-20): Welch t p")


def test_size_control_tiny_run(tmp_path, capsys):
    assert main(["reproduce", "size-control", "--scale", "0.003", "--trials", "1", "--labels",
                 "CQI (R)", "--out-dir", str(tmp_path), "--quiet"]) == 0
    summ = json.loads((tmp_path / "size_control.json").read_text())["summaries"]
    by = {s["variant"]: s for s in summ}
    assert {"none", "max_leaves 4", "size_penalty 0.03"} <= set(by)
    assert by["max_leaves 4"]["size_mean"] <= 7
    assert all(s["simplified_size_mean"] <= s["size_mean"] for s in summ)
    assert "size-control" in (tmp_path / "size_control.md").read_text()
    assert main(["reproduce", "size-control", "--scale", "0.002", "--trials", "1", "--labels",
                 "CQI (R)", "--variants", "none", "max_leaves=3,size_penalty=0.5", "--out-dir",
                 str(tmp_path / "v"), "--quiet"]) == 0
    md = (tmp_path / "v" / "size_control.md").read_text()
    assert "--variants none max_leaves=3,size_penalty=0.5" in md
    assert "max_leaves 3, size_penalty 0.5" in md
    capsys.readouterr()
    assert main(["reproduce", "size-control", "--variants", "leaves=3", "--out-dir",
                 str(tmp_path / "w")]) == 1
    assert "max_leaves=N" in capsys.readouterr().err and not (tmp_path / "w").exists()


def test_figure_curves_leave_jumps_in_size_undrawn():
    from cqi_learning.experiments.plots import break_gaps

    xs, ys = break_gaps([1, 500, 510, 520, 5000, 5100], [-30, -700, -690, -680, -500, -490])
    assert xs[0] == 500 and xs[3] != xs[3] and xs[4:] == [5000, 5100]  # nan between
    assert ys[:3] == [-700, -690, -680]

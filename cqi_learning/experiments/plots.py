"""Figures 7.5–7.8: reward against tree size during training, and n_S / H_S sensitivity.

matplotlib runs with the non-interactive Agg backend; every function writes one PNG.
"""
from __future__ import annotations

import os


def _pyplot():
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    return plt


def plot_size_reward_curves(curves: dict[str, list], path: str, title: str = "") -> str:
    """Figures 7.5/7.6: for each label, (step, tree size, running mean return) during training,
    drawn as reward against tree size."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for label, curve in curves.items():
        if not curve:
            continue
        sizes = [c[1] for c in curve]
        rets = [c[2] for c in curve]
        ax.plot(sizes, rets, label=label, linewidth=1.2)
    ax.set_xscale("symlog", linthresh=10)
    ax.set_xlabel("tree size (nodes) during training")
    ax.set_ylabel("training reward per episode (running mean)")
    ax.set_title(title or "Reward vs tree size during training")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_sensitivity(summaries: list[dict], param: str, path: str) -> str:
    """Figures 7.7/7.8: mean (line) and min–max over seeds (band) of reward and tree size
    against ``param``, the other hyper-parameters held at the reward-optimal setting."""
    plt = _pyplot()
    best = max(summaries, key=lambda s: s["reward_mean"])
    others = [k for k in ("alpha", "split_threshold_max", "n_splits") if k != param and k in best]
    rows = sorted((s for s in summaries if all(s[k] == best[k] for k in others)),
                  key=lambda s: s[param])
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    x = [s[param] for s in rows]
    for ax, metric, label in ((axes[0], "reward", "avg reward / episode"),
                              (axes[1], "size", "tree size (nodes)")):
        ax.plot(x, [s[f"{metric}_mean"] for s in rows], marker="o")
        ax.fill_between(x, [s[f"{metric}_min"] for s in rows], [s[f"{metric}_max"] for s in rows],
                        alpha=0.25)
        ax.set_xlabel(param)
        ax.set_ylabel(label)
        if param == "split_threshold_max":
            ax.set_xscale("log")
        ax.grid(alpha=0.3)
    fixed = ", ".join(f"{k}={best[k]}" for k in others)
    fig.suptitle(f"{best['method']} on {best['env']}: effect of {param} ({fixed})", fontsize=10)
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path

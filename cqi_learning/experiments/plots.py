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


#: A curve is drawn as a line only between points whose tree sizes are within this factor (plus
#: GAP_SLACK nodes): the recorded points are spread evenly over episodes, and a tree that grows
#: from 1 to hundreds of nodes within its first episodes would otherwise be drawn as a straight
#: line from its first episode's return (a running mean over one episode) to the next point.
GAP_FACTOR, GAP_SLACK = 2.0, 10


def break_gaps(sizes: list[float], rets: list[float]) -> tuple[list[float], list[float]]:
    """The curve with ``nan`` between consecutive points too far apart in size (no line
    across), and without isolated points (a segment of one point shows nothing)."""
    xs, ys = [], []
    n = len(sizes)
    for i in range(n):
        near_prev = i > 0 and sizes[i] <= GAP_FACTOR * sizes[i - 1] + GAP_SLACK
        near_next = i + 1 < n and sizes[i + 1] <= GAP_FACTOR * sizes[i] + GAP_SLACK
        if not (near_prev or near_next):
            continue
        if xs and not near_prev:
            xs.append(float("nan"))
            ys.append(float("nan"))
        xs.append(sizes[i])
        ys.append(rets[i])
    return xs, ys


def plot_size_reward_curves(curves: dict[str, list], path: str, title: str = "") -> str:
    """Figures 7.5/7.6: for each label, (step, tree size, running mean return) during training,
    drawn as reward against tree size (:func:`break_gaps` leaves jumps in size undrawn)."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for label, curve in curves.items():
        if not curve:
            continue
        # the first recorded point is the first episode's return alone (a running mean over
        # one episode), not the policy's level at that size: left out
        curve = curve[1:] if len(curve) > 1 else curve
        sizes, rets = break_gaps([c[1] for c in curve], [c[2] for c in curve])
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

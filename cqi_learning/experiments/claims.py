"""The thesis's figures and claimed orderings, checked against a reproduction's.

``config/learning/thesis_values.yaml`` holds the published Table 7.1 / 8.1 figures (``null``
where the project's copy of the thesis is illegible, with the bounds its footnotes give).
:data:`CLAIMS_7_1` and :data:`CLAIMS_8_1` are the orderings the thesis's text claims, as data:
each is checked on the thesis's own figures and on the measured ones and marked ✓, ✗ or ?
(a figure is missing). A thesis value is an interval: a published figure ``[v, v]``, a footnote
bound ``(−∞, x)``, an illegible one ``(−∞, ∞)``, so a comparison is decided only when the
intervals do not overlap.

A measured ordering is decided on the trials' values, not on their means alone
(:func:`ordering_test`): Welch's two-sample t-test (``scipy.stats.ttest_ind(equal_var=False)``,
two-sided) at the 95% level marks it ✓ when the difference lies the claimed way, ✗ when it is
significantly reversed, and ≈ when it is within noise; every mark is printed with its p-value.
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from ..training.hyperparameters import load_config_file

RN = ("RobotNavigationA-v0", "RobotNavigationB-v0")
VI = ("VehicleIntersection-v0",)
SHORT = {"RobotNavigationA-v0": "RN-A", "RobotNavigationB-v0": "RN-B",
         "VehicleIntersection-v0": "VI"}
PASS, FAIL, UNKNOWN, NOT_RUN = "✓", "✗", "?", "–"
WITHIN_NOISE = "≈"
#: The significance level of a measured ordering (95% confidence).
ALPHA = 0.05
TEST_NAME = "Welch t"


@dataclass(frozen=True)
class OrderingTest:
    """A measured ordering ``a rel factor × b`` decided by Welch's t-test."""

    mark: str
    p: float
    mean_a: float
    mean_b: float  # factor × b's mean
    test: str = TEST_NAME

    def text(self) -> str:
        if math.isnan(self.p):
            return f"{self.test}: too few trials"
        if self.p == 0.0:
            return f"{self.test} p = 0 (no spread in either sample)"
        return f"{self.test} p = {self.p:.2g}"


def welch_p(a, b) -> float:
    """Two-sided p-value of Welch's t-test of ``a`` against ``b`` (scipy's
    ``ttest_ind(equal_var=False)``); with no spread in either sample, 0 when the values differ
    and 1 when they are equal; NaN with fewer than two values in a sample."""
    from scipy.stats import ttest_ind  # deferred: scipy only when claims are checked

    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    if a.size < 2 or b.size < 2:
        return float("nan")
    if a.var() == 0.0 and b.var() == 0.0:
        return 0.0 if a.mean() != b.mean() else 1.0
    with warnings.catch_warnings():  # nearly equal values: scipy's precision note, not an error
        warnings.simplefilter("ignore", RuntimeWarning)
        return float(ttest_ind(a, b, equal_var=False).pvalue)


def ordering_test(a, b, rel: str = ">", factor: float = 1.0, alpha: float = ALPHA
                  ) -> OrderingTest:
    """Does ``mean(a) rel factor × mean(b)`` hold at ``1 − alpha`` confidence? ✓ when the
    difference is significant and lies the claimed way (``>``: a above; ``<=``: a below), ✗ when
    it is significant the other way, ≈ when it is not significant, ? with fewer than two values
    in a sample."""
    if rel not in (">", "<="):
        raise ValueError(f"unknown relation {rel!r}")
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64) * factor
    p = welch_p(a, b)
    ma, mb = float(a.mean()), float(b.mean())
    if math.isnan(p):
        return OrderingTest(UNKNOWN, p, ma, mb)
    if p >= alpha:
        return OrderingTest(WITHIN_NOISE, p, ma, mb)
    holds = ma > mb if rel == ">" else ma < mb
    return OrderingTest(PASS if holds else FAIL, p, ma, mb)


@dataclass(frozen=True)
class Comparison:
    """``metric(a) rel factor × metric(b)``; ``a = "*"`` means every entry of the environment
    other than ``b`` (the *CQI family when ``b`` is PM)."""

    metric: str  # "size" or "reward"
    a: str
    rel: str  # ">" or "<="
    b: str
    factor: float = 1.0


@dataclass(frozen=True)
class Claim:
    text: str
    envs: tuple[str, ...]
    comparisons: tuple[Comparison, ...]


def _c(metric, a, rel, b, factor=1.0):
    return Comparison(metric, a, rel, b, factor)


#: Table 7.1's orderings as the thesis states them (§7.5 intro and §7.5.1).
CLAIMS_7_1 = (
    Claim("every *CQI tree earns more than the Pyeatt Method's", RN,
          (_c("reward", "*", ">", "PM"),)),
    Claim("every *CQI tree is ≥ 10× smaller than the Pyeatt Method's (an order of magnitude)",
          RN, (_c("size", "*", "<=", "PM", 0.1),)),
    Claim("CQI improves on pCQI in reward (R) and size (S)", RN,
          (_c("reward", "CQI (R)", ">", "pCQI (R)"), _c("size", "CQI (S)", "<=", "pCQI (S)"))),
    Claim("CQI (R) earns more than the Pyeatt Method and pCQI (R)", RN + VI,
          (_c("reward", "CQI (R)", ">", "PM"), _c("reward", "CQI (R)", ">", "pCQI (R)"))),
    Claim("CQI2 (R) earns more than the Pyeatt Method", RN + VI,
          (_c("reward", "CQI2 (R)", ">", "PM"),)),
    Claim("CQI2 (R) earns the most of all entries", VI, (_c("reward", "CQI2 (R)", ">", "*"),)),
    Claim("CQI (S) vs PM earns more than the Pyeatt Method (footnote 4)", VI,
          (_c("reward", "CQI (S) vs PM", ">", "PM"),)),
    Claim("CQI (S) vs pCQI beats pCQI (R)'s reward with a smaller tree (footnote 5)", VI,
          (_c("reward", "CQI (S) vs pCQI", ">", "pCQI (R)"),
           _c("size", "CQI (S) vs pCQI", "<=", "pCQI (R)"))),
    Claim("CQI2 (S) vs pCQI beats pCQI (R)'s reward with a smaller tree (footnote 6)", VI,
          (_c("reward", "CQI2 (S) vs pCQI", ">", "pCQI (R)"),
           _c("size", "CQI2 (S) vs pCQI", "<=", "pCQI (R)"))),
    Claim("CQI2 (S) vs CQI beats CQI (R)'s reward with a smaller tree (footnote 7)", VI,
          (_c("reward", "CQI2 (S) vs CQI", ">", "CQI (R)"),
           _c("size", "CQI2 (S) vs CQI", "<=", "CQI (R)"))),
)


def thesis_values() -> dict:
    """``config/learning/thesis_values.yaml``."""
    return load_config_file("thesis_values")


def thesis_table_7_1() -> dict[tuple[str, str], dict[str, tuple[float, float]]]:
    """``{(env, label): {"size": (lo, hi), "reward": (lo, hi)}}`` of Table 7.1's averages."""
    data = thesis_values()
    out = {}
    for env, rows in data["table_7_1"].items():
        for label, row in rows.items():
            out[(env, label)] = {m: _interval(row[m][0]) for m in ("size", "reward")}
    for b in data.get("bounds") or []:
        lo, _ = out[(b["env"], b["label"])]["reward"]
        # strictly below: the entry that surpasses it is the bound itself
        out[(b["env"], b["label"])]["reward"] = (lo, float(np.nextafter(b["reward_below"],
                                                                        -math.inf)))
    return out


def _interval(v) -> tuple[float, float]:
    return (-math.inf, math.inf) if v is None else (float(v), float(v))


def _compare(x: tuple[float, float], y: tuple[float, float], rel: str, factor: float) -> str:
    ylo, yhi = y[0] * factor, y[1] * factor
    if rel == ">":
        if x[0] > yhi:
            return PASS
        if x[1] <= ylo:
            return FAIL
    elif rel == "<=":
        if x[1] <= ylo:
            return PASS
        if x[0] > yhi:
            return FAIL
    else:
        raise ValueError(f"unknown relation {rel!r}")
    return UNKNOWN


def _fmt(v: tuple[float, float]) -> str:
    if v[0] == v[1]:
        return f"{v[0]:.4g}"
    if math.isinf(v[0]) and math.isinf(v[1]):
        return "?"
    return f"< {v[1]:.4g}"


def _pairs(comp: Comparison, labels: list[str]) -> list[tuple[str, str]]:
    """The ``(a, b)`` entries one comparison covers (``*`` expanded over ``labels``)."""
    if comp.a == "*":
        return [(a, comp.b) for a in labels if a != comp.b]
    if comp.b == "*":
        return [(comp.a, b) for b in labels if b != comp.a]
    return [(comp.a, comp.b)]


def _overall(marks: list[str], worst_first: tuple[str, ...]) -> str:
    """One claim's mark from its comparisons': not run when none ran, else the first of
    ``worst_first`` that occurs, else ✓."""
    if all(m == NOT_RUN for m in marks):
        return NOT_RUN
    return next((m for m in worst_first if m in marks), PASS)


def check(claim: Claim, env: str, values: dict) -> tuple[str, list[str]]:
    """``(mark, failed or undecided comparisons as text)`` of one claim in one environment;
    ``values[(env, label)][metric]`` is an interval. Missing entries give ``NOT_RUN``."""
    labels = [lbl for (e, lbl) in values if e == env]
    marks, notes = [], []
    for comp in claim.comparisons:
        for a, b in _pairs(comp, labels):
            if (env, a) not in values or (env, b) not in values:
                marks.append(NOT_RUN)
                continue
            x, y = values[(env, a)][comp.metric], values[(env, b)][comp.metric]
            mark = _compare(x, y, comp.rel, comp.factor)
            marks.append(mark)
            if mark != PASS:
                scale = f"{comp.factor:g} × " if comp.factor != 1 else ""
                notes.append(f"{a} {comp.metric} {_fmt(x)} vs {scale}{b} {_fmt(y)}")
    return _overall(marks, (FAIL, UNKNOWN, NOT_RUN)), notes if marks else []


def measured_7_1(summaries: list[dict]) -> dict:
    """``{(env, label): {"size": values, "reward": values}}``: the trials' values (a summary
    without them, from before they were kept, gives its mean as a single value)."""
    return {(s["env"], s["label"]): {m: list(s.get(f"{m}_values") or [s[f"{m}_mean"]])
                                     for m in ("size", "reward")} for s in summaries}


def check_measured(claim: Claim, env: str, samples: dict) -> tuple[str, list[str]]:
    """``(mark, one note per comparison)`` of one claim in one environment on the trials'
    values (:func:`ordering_test`): ✓ only if every comparison is ✓; else ✗ if one is ✗, else
    ≈ or ?. Each note names the comparison, its means, the test, the p-value and the mark."""
    labels = [lbl for (e, lbl) in samples if e == env]
    marks, notes = [], []
    for comp in claim.comparisons:
        for a, b in _pairs(comp, labels):
            if (env, a) not in samples or (env, b) not in samples:
                marks.append(NOT_RUN)
                continue
            t = ordering_test(samples[(env, a)][comp.metric], samples[(env, b)][comp.metric],
                              comp.rel, comp.factor)
            marks.append(t.mark)
            scale = f"{comp.factor:g} × " if comp.factor != 1 else ""
            notes.append(f"{t.mark} {a} {comp.metric} {t.mean_a:.4g} "
                         f"{'>' if comp.rel == '>' else '<'} {scale}{b} "
                         f"({t.mean_b:.4g}): {t.text()}")
    return _overall(marks, (FAIL, UNKNOWN, WITHIN_NOISE, NOT_RUN)), notes if marks else []


def claims_block_7_1(summaries: list[dict]) -> str:
    """The final block of ``reproduce table-7.1``: each claim, per environment, marked on the
    thesis's figures and on the measured ones, with what contradicts it."""
    thesis, measured = thesis_table_7_1(), measured_7_1(summaries)
    lines = ["Claimed orderings (thesis figures | measured): ✓ holds, ✗ fails (reversed), "
             "≈ within noise, ? a thesis figure is illegible or too few trials, – not run",
             f"Measured marks: Welch's t-test (two-sided, unequal variances: scipy.stats."
             f"ttest_ind(equal_var=False)) on the trials' values at {100 * (1 - ALPHA):.0f}% "
             f"confidence; the p-value beside each comparison"]
    for claim in CLAIMS_7_1:
        for env in claim.envs:
            t_mark, _ = check(claim, env, thesis)
            m_mark, notes = check_measured(claim, env, measured)
            line = f"  {t_mark} | {m_mark}  {SHORT[env]}: {claim.text}"
            if notes:
                line += " — " + "; ".join(notes)
            lines.append(line)
    return "\n".join(lines) + "\n"


#: Table 8.1's claims (§8.4), checked per row (``row`` = index in config/learning/table_8_1.yaml).
CLAIMS_8_1 = (
    "transforms to a TAIG in at least the thesis's share of trials",
    "the stage feature found is dimension 4 (past the hole) whenever it transforms",
    "the TAIG earns its tree's reward (within one standard deviation)",
)


def claims_block_8_1(summaries: list[dict]) -> str:
    """The final block of ``reproduce table-8.1``; ``summaries`` in the rows' order."""
    thesis = thesis_values()["table_8_1"]
    lines = ["Claimed orderings (thesis figures | measured): ✓ holds, ✗ fails; the ordering "
             "of rows: ✓ at 95% confidence (Welch's t-test), ≈ within noise, ✗ reversed"]
    for i, s in enumerate(summaries):
        t = thesis[i] if i < len(thesis) else None
        row = f"α {s['alpha']}, H_S {s['split_threshold_max']}, n_S {s['n_splits']}"
        if t is None:
            continue
        checks = (
            (PASS, PASS if s["transform_pct"] >= t["transform_pct"] else FAIL,
             f"{s['transform_pct']:.0f}% vs {t['transform_pct']}%"),
            (PASS, PASS if s["stage_feature_pct"] >= s["transform_pct"] else FAIL,
             f"dimension 4 in {s['stage_feature_pct']:.0f}% of trials, transformed in "
             f"{s['transform_pct']:.0f}%"),
            (PASS if abs(t["taig_reward"][0] - t["reward"][0]) <= t["reward"][1] else FAIL,
             PASS if abs(s["taig_reward_mean"] - s["reward_mean"]) <= max(s["reward_std"], 1e-9)
             else FAIL, f"TAIG {s['taig_reward_mean']:.2f} vs tree {s['reward_mean']:.2f} ± "
                        f"{s['reward_std']:.2f}"),
        )
        for text, (t_mark, m_mark, note) in zip(CLAIMS_8_1, checks):
            line = f"  {t_mark} | {m_mark}  {row}: {text}"
            if m_mark == FAIL:
                line += f" — measured: {note}"
            lines.append(line)
    if len(summaries) >= 3 and len(thesis) >= 3:
        t_mark = PASS if thesis[1]["taig_reward"][0] > thesis[2]["taig_reward"][0] else FAIL
        a = summaries[1].get("taig_reward_values") or [summaries[1]["taig_reward_mean"]]
        b = summaries[2].get("taig_reward_values") or [summaries[2]["taig_reward_mean"]]
        t = ordering_test(a, b, ">")
        lines.append(f"  {t_mark} | {t.mark}  the 90% group's best TAIG reward is α 0.001, H_S 1, "
                     f"n_S 2's — {t.mean_a:.2f} vs {t.mean_b:.2f}: {t.text()} ({TEST_NAME}, "
                     f"{100 * (1 - ALPHA):.0f}% confidence)")
    return "\n".join(lines) + "\n"

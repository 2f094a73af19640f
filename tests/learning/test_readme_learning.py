"""Every shell line of the learning reference's commands (docs/learning.md, moved there from
the README) runs, as written, with budgets shrunk.

The test reads the section's code blocks and runs each line's command (its console script's
``main`` with the line's arguments and environment assignments) in a scratch directory, in order
(later lines use the files earlier ones wrote). Only budgets change: ``--steps``
becomes small and small budgets are appended (:data:`SHRINK`), and ``sweep`` runs with the
serial backend instead of starting a Ray cluster (about 25 s). A line whose sub-command has no
entry in :data:`SHRINK` fails the test, so a new README line cannot slip through unrun.
"""
from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[2] / "docs" / "learning.md"
SECTION = "## Commands"
STEPS = "4000"
#: Per command (first one or two words): flags appended; ``--steps`` is set to STEPS where given.
SHRINK = {
    ("taig-learn", "train"): ["--eval-steps", "1000", "--no-progress"],
    ("taig-learn", "evaluate"): ["--steps", "2000"],
    ("taig-learn", "export-tree"): ["--visit-steps", "300"],
    ("taig-learn", "export-taig"): ["--episodes", "5"],
    ("taig", "run"): [],
    ("taig-learn", "reproduce", "table-7.1"): ["--scale", "0.002", "--trials", "1", "--envs",
                                               "rn-b", "--quiet"],
    ("taig-learn", "reproduce", "table-8.1"): ["--scale", "0.002", "--trials", "1", "--quiet"],
    ("taig-learn", "reproduce", "size-control"): ["--scale", "0.002", "--trials", "1",
                                                  "--labels", "CQI (R)", "--quiet"],
    ("taig-learn", "sweep"): ["--backend", "serial", "--limit", "1", "--seeds", "1", "--scale",
                              "0.002", "--eval-steps", "500", "--quiet"],
}


def readme_lines() -> list[str]:
    text = README.read_text(encoding="utf-8")
    start = text.index(SECTION)
    end = text.find("\n## ", start + 1)
    section = text[start:end if end > 0 else None]
    lines = []
    for block in re.findall(r"```(?:sh)?\n(.*?)```", section, flags=re.S):
        # the lines name the venv's programs by path (.venv/bin/taig-learn); run by name here
        lines += [ln.replace(".venv/bin/", "") for ln in block.splitlines()
                  if ln.strip() and not ln.lstrip().startswith("#")]
    return lines


def shrink(line: str) -> str:
    words = shlex.split(line, comments=True)
    env = [w for w in words if re.match(r"^[A-Z_]+=", w)]
    cmd = words[len(env):]
    key = next((k for k in SHRINK if tuple(cmd[:len(k)]) == k), None)
    if key is None:
        raise AssertionError(f"README line with no shrink rule (add one to SHRINK): {line}")
    if "--steps" in cmd and key != ("taig-learn", "evaluate"):
        cmd[cmd.index("--steps") + 1] = STEPS
    extra = SHRINK[key]
    if key == ("taig-learn", "sweep"):
        cmd = [w for w in cmd if w not in ("--backend", "ray")]
        if "--list-grids" in cmd:
            extra = []
        elif "--steps" in cmd:  # a gymnasium task: a budget of steps, no thesis scale
            i = extra.index("--scale")
            extra = extra[:i] + extra[i + 2:]
    return shlex.join(env + cmd + extra)


def test_the_section_has_the_commands_users_copy():
    lines = readme_lines()
    assert len(lines) >= 8
    assert any("export-tree" in ln and "-o tree.svg" in ln for ln in lines)
    assert any(ln.startswith("TAIG_LEARN_RUN=") and " taig run " in ln for ln in lines)


#: The console scripts the lines call, run in this process (one import of numba and gymnasium
#: for all lines instead of one per line); tests/learning/test_taig_run.py runs the installed
#: ``taig`` script itself in a subprocess.
ENTRY_POINTS = {"taig-learn": "cqi_learning.cli:main", "taig": "taig_core.cli:main"}


@pytest.mark.timeout(600)
def test_every_readme_learning_line_runs(tmp_path, monkeypatch, capsys):
    from taig_core.loading import import_object

    monkeypatch.chdir(tmp_path)
    for line in readme_lines():
        words = shlex.split(shrink(line))
        with monkeypatch.context() as m:
            while re.match(r"^[A-Z_]+=", words[0]):
                name, _, value = words.pop(0).partition("=")
                m.setenv(name, value)
            main = import_object(ENTRY_POINTS[words[0]])
            code = main(words[1:])
        out = capsys.readouterr()
        assert code == 0, f"README line failed: {line}\n{out.out}\n{out.err[-3000:]}"
    assert (tmp_path / "tree.svg").exists() and (tmp_path / "tree_policy.py").exists()
    assert (tmp_path / "out" / "learned" / "learned_taig.run.json").exists()

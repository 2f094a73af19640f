"""The README and the reference in docs/ say only what works when copy-pasted.

Every shell command in a ``sh`` or ``console`` block of README.md and of the topic files it
moved to docs/ must name a program that exists (in the venv's bin, or a make target of the
Makefile), the scripts, modules and repository files it names must exist, and its ``--flags``
must be ones the program takes (read from the script's source, or from ``--help`` for the
command-line tools; no demo is run). Every relative link in README.md and docs/*.md must point
to an existing file (and, with ``#anchor``, to a heading of it)."""
from __future__ import annotations

import importlib.util
import os
import re
import shlex
import subprocess
import sys
from functools import cache
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"
# The files whose command blocks are checked: the README and the reference moved out of it.
COMMAND_FILES = [README] + [ROOT / "docs" / f"{name}.md" for name in
                            ("core", "ros-nodes", "matching-game", "inspector", "gpsr", "learning")]
LINK_FILES = [README] + sorted((ROOT / "docs").glob("*.md"))
SHELL_INFOS = {"sh", "console"}
# The ros2 CLI exists only on a ROS 2 install; the docs show it there, beside the venv's programs.
ROS_INSTALL_ONLY = {"ros2", "colcon"}
REPO_DIRS = ("config/", "examples/", "benchmarks/", "tests/", "results/", "docs/")


def venv_bin() -> Path:
    """The venv's bin: the repository's .venv, else the venv running the tests (a worktree)."""
    own = ROOT / ".venv" / "bin"
    return own if own.is_dir() else Path(sys.prefix) / "bin"


def fenced_blocks(path: Path) -> list[tuple[str, int, list[str]]]:
    """(info string, line number of the opening fence, body lines) of each fenced block."""
    blocks, info, start, body = [], None, 0, []
    for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
        if line.startswith("```"):
            if info is None:
                info, start, body = line[3:].strip(), number, []
            else:
                blocks.append((info, start, body))
                info = None
        elif info is not None:
            body.append(line)
    assert info is None, f"{path.name}:{start}: a fenced block is not closed"
    return blocks


def block_commands(info: str, body: list[str], where: str, start: int) -> list[tuple[str, str]]:
    """(where, command) for each command of one sh/console block, continuations joined."""
    commands, pending = [], ""
    for offset, line in enumerate(body, 1):
        if info == "console":
            if not line.startswith("$ "):
                continue  # the program's output
            line = line[2:]
        if line.endswith("\\"):
            pending += line[:-1].rstrip() + " "
            continue
        text, pending = (pending + line).strip(), ""
        if text and not text.startswith("#"):
            commands.append((f"{where}:{start + offset}", text))
    return commands


def shell_commands(path: Path) -> list[tuple[str, str]]:
    """(where, command) for each command of the file's sh/console blocks."""
    where = str(path.relative_to(ROOT))
    return [command for info, start, body in fenced_blocks(path) if info in SHELL_INFOS
            for command in block_commands(info, body, where, start)]


def all_commands() -> list[tuple[str, str]]:
    return [command for path in COMMAND_FILES for command in shell_commands(path)]


def make_targets() -> set[str]:
    text = (ROOT / "Makefile").read_text(encoding="utf-8")
    return {m.group(1) for m in re.finditer(r"(?m)^([A-Za-z][\w-]*)\s*:(?!=)", text)}


@cache
def help_text(*argv: str) -> str:
    """The ``--help`` of a venv program (one subprocess per tool and subcommand)."""
    done = subprocess.run([str(venv_bin() / argv[0]), *argv[1:], "--help"], capture_output=True,
                          text=True, timeout=120, cwd=ROOT)
    assert done.returncode == 0, f"{' '.join(argv)} --help failed: {done.stderr[-2000:]}"
    return done.stdout


def long_flags(words: list[str]) -> list[str]:
    """The ``--flag`` names among the words (placeholders' brackets and ``=value`` removed)."""
    flags = []
    for word in words:
        word = word.strip("[]|")
        if word.startswith("--") and len(word) > 2:
            flags.append(word.split("=", 1)[0].rstrip("]"))
    return flags


def repo_paths(words: list[str]) -> list[str]:
    """Words (or ``name:=value`` values) that name a file of the repository, placeholders aside."""
    paths = []
    for word in words:
        value = word.split(":=", 1)[-1].split("=", 1)[-1].strip("[]")
        if value.startswith(REPO_DIRS) and not re.search(r"[<>]|\bDIR\b|\bFILE\b", value):
            paths.append(value)
    return paths


def program_problems(words: list[str]) -> list[str]:
    """What is wrong with one command (split into words, environment assignments removed)."""
    program, args = words[0], words[1:]
    problems = [f"{path} does not exist" for path in repo_paths(args) if not (ROOT / path).exists()]
    if program == "make":
        targets = [w for w in args if not w.startswith("-") and "=" not in w]
        problems += [f"the Makefile has no target {t!r}" for t in targets
                     if t not in make_targets()]
        return problems
    if program in ROS_INSTALL_ONLY:
        if args[:2] == ["run", "taig_ros"] and len(args) > 2 \
                and not (venv_bin() / args[2]).exists():
            problems.append(f"no executable {args[2]!r} in the venv (ros2 run taig_ros ...)")
        return problems
    if not program.startswith(".venv/bin/"):
        return problems + [f"{program!r} is not a venv program or make target: copy-pasted it "
                           f"gives 'command not found' (write .venv/bin/{program})"]
    name = program[len(".venv/bin/"):]
    if not (venv_bin() / name).exists():
        return problems + [f"{program} does not exist"]
    if name == "python":
        return problems + python_problems(args)
    if "--ros-args" in args:
        return problems  # a ROS node: its parameters are checked by its own tests
    subcommand = next((w for w in args if not w.startswith("-")), None)
    top = help_text(name)
    if subcommand is not None and re.search(r"\{[^}]*\}", top):
        if not re.search(rf"(?<![\w-]){re.escape(subcommand)}(?![\w-])", top):
            return problems + [f"{name} has no subcommand {subcommand!r}"]
        usage = help_text(name, subcommand)
    else:
        usage = top
    return problems + [f"{name} {subcommand or ''} takes no {flag}" for flag in long_flags(args)
                       if not re.search(rf"(?<![\w-]){re.escape(flag)}(?![\w-])", usage)]


def python_problems(args: list[str]) -> list[str]:
    """A ``python script.py`` or ``python -m module``: the file exists and takes the flags."""
    if args[:1] == ["-m"]:
        spec = importlib.util.find_spec(args[1])
        if spec is None:
            return [f"no module {args[1]!r}"]
        source = Path(spec.origin) if spec.origin else None
        if source is not None and source.name == "__init__.py":
            source = source.with_name("__main__.py")
        rest = args[2:]
    else:
        source, rest = ROOT / args[0], args[1:]
        if not source.is_file():
            return [f"no script {args[0]}"]
    if source is None or ROOT not in source.resolve().parents:
        return []  # a third-party module (pytest): its options are its own
    text = source.read_text(encoding="utf-8")
    return [f"{source.relative_to(ROOT)} takes no {flag}" for flag in long_flags(rest)
            if f'"{flag}"' not in text and f"'{flag}'" not in text]


def command_words(text: str) -> list[str]:
    words = shlex.split(text, comments=True)
    while words and re.fullmatch(r"[A-Z_][A-Z0-9_]*=\S*", words[0]):
        words.pop(0)  # VAR=value before the program
    return words


def test_readme_starts_with_the_first_five_minutes():
    text = README.read_text(encoding="utf-8")
    headings = re.findall(r"(?m)^## (.+)$", text)
    assert headings and headings[0] == "The first five minutes", headings[:3]
    section = text.split("\n## ", 2)[1]
    first = next(body for info, _, body in fenced_blocks(README) if info == "sh")
    assert [command_words(line)[:2] for line in first] == [["make", "demo"], ["make", "test"]]
    for must in ("out/", "http://127.0.0.1:8080/", 'make demo ARGS="--keep-inspector"'):
        assert must in section, f"the first five minutes do not mention {must}"
    assert len(text.splitlines()) < 200, "the README is meant to be short: move reference to docs/"


def test_every_block_of_the_command_files_says_what_it_is():
    """A block without a language would escape the command check below."""
    for path in COMMAND_FILES:
        unlabelled = [start for info, start, _ in fenced_blocks(path) if not info]
        assert not unlabelled, f"{path.name}: fenced blocks without a language at lines {unlabelled}"


def test_there_are_commands_to_check():
    where = {w.split(":")[0] for w, _ in all_commands()}
    assert len(all_commands()) >= 40 and len(where) == len(COMMAND_FILES), sorted(where)


@pytest.mark.parametrize("where,command", all_commands(), ids=lambda value: value[:60])
def test_command_names_what_exists(where, command):
    problems = program_problems(command_words(command))
    assert not problems, f"{where}: {command}\n  " + "\n  ".join(problems)


def test_the_checker_catches_what_the_readme_used_to_do():
    """The check itself: a bare program, a missing target or flag, a moved file are caught."""
    assert program_problems(command_words("taig-learn evaluate policy.json"))
    assert program_problems(command_words("make no-such-target"))
    assert program_problems(command_words(".venv/bin/python examples/matching_game_demo.py --nope"))
    assert program_problems(command_words(".venv/bin/python examples/no_such_demo.py"))
    assert program_problems(command_words(".venv/bin/taig render x.yaml --no-such-flag"))
    assert program_problems(command_words(".venv/bin/inspector --ros-args -p graph_dir:=config/nope"))
    assert not program_problems(command_words('make demo ARGS="--keep-inspector"'))


@pytest.mark.parametrize("target,script", [("demo", "matching_game_demo.py"),
                                           ("teach", "teach_pepper_demo.py"),
                                           ("gpsr", "gpsr_demo.py")])
def test_make_passes_args_to_the_demo(target, script):
    """``make demo ARGS="--keep-inspector"`` reaches the script (dry run; the venv stamp is taken
    as up to date so nothing is installed)."""
    done = subprocess.run(["make", "-n", "-o", ".venv/.installed", target,
                           "ARGS=--keep-inspector --seed 5"],
                          capture_output=True, text=True, timeout=60, cwd=ROOT)
    assert done.returncode == 0, done.stderr
    line = next(line for line in done.stdout.splitlines() if script in line)
    assert line.endswith("--keep-inspector --seed 5"), line


def heading_anchors(path: Path) -> set[str]:
    """GitHub's anchors of the file's headings."""
    anchors = set()
    for heading in re.findall(r"(?m)^#+ (.+)$", path.read_text(encoding="utf-8")):
        slug = re.sub(r"[^\w\- ]", "", heading.strip().lower().replace("`", ""))
        anchors.add(slug.replace(" ", "-"))
    return anchors


def relative_links(path: Path) -> list[str]:
    text = re.sub(r"(?s)```.*?```", "", path.read_text(encoding="utf-8"))
    targets = re.findall(r"\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)", text)
    return [t for t in targets if not re.match(r"[a-z][a-z0-9+.-]*:", t)]


@pytest.mark.parametrize("path", LINK_FILES, ids=lambda p: str(p.relative_to(ROOT)))
def test_relative_links_point_to_files(path):
    broken = []
    for link in relative_links(path):
        target, _, anchor = link.partition("#")
        file = (path.parent / target).resolve() if target else path
        if not file.exists():
            broken.append(f"{link}: no such file")
        elif anchor and file.suffix == ".md" and anchor not in heading_anchors(file):
            broken.append(f"{link}: no heading #{anchor} in {file.name}")
    assert not broken, f"{path.relative_to(ROOT)}: " + "; ".join(broken)


def test_the_link_check_sees_links():
    assert "docs/inspector.md" in relative_links(README)
    assert "../README.md" in relative_links(ROOT / "docs" / "inspector.md")


def test_the_readme_quick_commands_run(tmp_path):
    """The five lines and the command-line block after them run as printed (in a scratch
    directory that sees the repository's config/ and examples/)."""
    blocks = fenced_blocks(README)
    index = next(i for i, (info, _, _) in enumerate(blocks) if info == "python")
    five_lines, quick = "\n".join(blocks[index][2]), blocks[index + 1]
    assert quick[0] == "sh", "the taig_core lines are followed by their command-line block"
    for name in ("config", "examples"):
        (tmp_path / name).symlink_to(ROOT / name)
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    done = subprocess.run([sys.executable, "-c", five_lines], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0 and "small 10" in done.stdout, done.stderr[-2000:]
    for where, command in block_commands("sh", quick[2], "README.md", quick[1]):
        words = command_words(command)
        argv = [str(venv_bin() / words[0][len(".venv/bin/"):]), *words[1:]]
        done = subprocess.run(argv, cwd=tmp_path, env=env, capture_output=True, text=True,
                              timeout=120)
        assert done.returncode == 0, f"{where}: {command}\n{done.stdout[-1000:]}{done.stderr[-2000:]}"

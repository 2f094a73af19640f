"""Issue 19 item 3: every YAML the project reads goes through the graph files' safe loader.

A few hundred bytes of nested YAML anchors must not expand (the arena reader's error message
used to repr the whole alias tree: MemoryError after 24 s); a file that is not UTF-8 is a clear
error naming the file, not a UnicodeDecodeError traceback.
"""
from __future__ import annotations

import time

import pytest

from tests.gpsr.arenas import TINY, write_arena

LAUGHS = "\n".join(
    ['a: &a ["lol","lol","lol","lol","lol","lol","lol","lol","lol"]']
    + [f"{chr(98 + i)}: &{chr(98 + i)} [" + ",".join([f"*{chr(97 + i)}"] * 9) + "]"
       for i in range(8)]
    + ['"yes": *i', '"no": ["no"]']) + "\n"
"""Nine levels of anchors (9**9 phrases once expanded), as a ``yesno.yaml``."""


def test_nested_anchors_in_an_arena_list_are_refused_at_once(capsys, tmp_path):
    from sim_robots.tasks.gpsr.cli import main

    arena = write_arena(tmp_path / "arena", {**TINY, "yesno.yaml": LAUGHS})
    assert len(LAUGHS) < 400
    started = time.monotonic()
    code = main(["parse", "--arena", str(arena), "yes"])
    _, err = capsys.readouterr()
    assert time.monotonic() - started < 10.0
    assert code == 2 and "yesno.yaml" in err and "alias" in err, err
    assert len(err) < 1000, err[:300]


def test_an_arena_list_that_is_not_utf8_is_a_clear_error(tmp_path):
    from sim_robots.tasks.gpsr.language.arena import ArenaError, load_arena

    arena = write_arena(tmp_path / "arena", TINY)
    (arena / "yesno.yaml").write_bytes(b'"yes": ["s\xed"]\n"no": ["no"]\n')
    with pytest.raises(ArenaError, match=r"yesno\.yaml.*not UTF-8"):
        load_arena(arena)


def test_the_sim_config_loader_refuses_aliases_bad_encoding_and_depth(tmp_path):
    from sim_robots.world.config import SimConfigError, load_yaml

    cases = {"alias.yaml": LAUGHS.encode(), "latin1.yaml": b"name: caf\xe9\n",
             "deep.yaml": b"a: " + b"[" * 5000 + b"]" * 5000 + b"\n",
             "nul.yaml": b"a: b\x00c\n"}
    for name, data in cases.items():
        (tmp_path / name).write_bytes(data)
        with pytest.raises(SimConfigError, match=name) as info:
            load_yaml(tmp_path / name)
        assert len(str(info.value)) < 1000
    (tmp_path / "ok.yaml").write_text("robot: pepper\nspeed: 1.5\n", encoding="utf-8")
    assert load_yaml(tmp_path / "ok.yaml") == {"robot": "pepper", "speed": 1.5}


def test_the_other_yaml_readers_use_the_safe_loader(tmp_path):
    from cqi_learning.training.hyperparameters import load_config_file
    from taig_core import BuilderPhrases, TaigError
    from taig_core.errors import GraphFormatError
    from taig_core.safe_yaml import read_yaml_file
    from taig_ros.tools.launch_file import LaunchError, load_launch

    bomb = tmp_path / "bomb.yaml"
    bomb.write_text(LAUGHS, encoding="utf-8")
    with pytest.raises(ValueError, match="alias"):
        load_config_file(str(bomb))
    with pytest.raises(TaigError, match="alias"):
        BuilderPhrases.from_yaml(bomb)
    with pytest.raises(LaunchError, match="alias"):
        load_launch(bomb)
    with pytest.raises(GraphFormatError, match="larger than 10 bytes"):
        read_yaml_file(bomb, max_bytes=10)

"""Issue 19 item 7: ``taig-learn`` answers hostile values, settings, paths and names with one
clear line and exit status 2, before any training starts."""
from __future__ import annotations

import pytest

import cqi_learning.training
from cqi_learning.cli import MAX_LEAVES, MAX_NUM_ENVS, MAX_STEPS, MAX_WARMUP_STEPS, main


@pytest.fixture(autouse=True)
def no_training(monkeypatch):
    """Training must never start for bad input: it fails the test at once."""
    def train(*args, **kwargs):
        raise AssertionError("training started")

    monkeypatch.setattr(cqi_learning.training, "train", train)


def one_error(capsys, *says: str) -> str:
    err = capsys.readouterr().err
    assert "Traceback" not in err
    lines = [line for line in err.splitlines() if "error:" in line]
    assert len(lines) == 1, err
    for text in says:
        assert text in lines[0], err
    return lines[0]


@pytest.mark.parametrize("argv, says", [
    (["train", "--max-leaves", str(10**30)], f"at most {MAX_LEAVES:,}"),
    (["train", "--steps", str(2**63)], f"at most {MAX_STEPS:,}"),
    (["train", "--steps", str(10**30)], f"at most {MAX_STEPS:,}"),
    (["train", "--warmup-steps", str(10**12)], f"at most {MAX_WARMUP_STEPS:,}"),
    (["train", "--num-envs", str(10**6)], f"at most {MAX_NUM_ENVS:,}"),
    (["train", "--seed", str(2**64)], "at most"),
    (["evaluate", "p.json", "--steps", str(10**30)], f"at most {MAX_STEPS:,}"),
])
def test_numbers_have_upper_bounds(argv, says, capsys, tmp_path):
    with pytest.raises(SystemExit) as exc:
        main([*argv, *(["--no-progress", "--out", str(tmp_path / "p.json")]
                       if argv[0] == "train" else [])])
    assert exc.value.code == 2
    one_error(capsys, argv[-2], says)


@pytest.mark.parametrize("text, key", [("max_leaves: 1.0e+30\n", "max_leaves"),
                                       (f"steps: {2**63}\n", "steps"),
                                       ("num_envs: 1000000\n", "num_envs")])
def test_config_file_values_have_the_same_bounds(text, key, capsys, tmp_path):
    config = tmp_path / "c.yaml"
    config.write_text(f"env: rn-a\n{text}")
    assert main(["train", "--config", str(config), "--no-progress",
                 "--out", str(tmp_path / "p.json")]) == 2
    one_error(capsys, str(config), key, "at most")


@pytest.mark.parametrize("env, setting, says", [
    ("CartPole-v1", "bogus=1", "'bogus'"),
    ("vi", "n_vehicles=-5", "'n_vehicles'"),
    ("vi", "max_vehicles_on_map=-5", "max_vehicles_on_map must be >= 1"),
    ("CartPole-v1", "render_mode=7", "AttributeError"),
])
def test_bad_environment_settings_are_one_line(env, setting, says, capsys, tmp_path):
    assert main(["train", "--env", env, "--env-setting", setting, "--no-progress",
                 "--out", str(tmp_path / "p.json")]) == 2
    one_error(capsys, "--env", setting.split("=")[0], says)


def test_an_unusable_out_is_refused_before_training(capsys, tmp_path):
    (tmp_path / "adir").mkdir()
    assert main(["train", "--env", "rn-a", "--steps", "2000", "--no-progress",
                 "--out", str(tmp_path / "adir")]) == 2
    one_error(capsys, "--out", "is a directory")
    (tmp_path / "afile").write_text("x")
    assert main(["train", "--env", "rn-a", "--steps", "2000", "--no-progress",
                 "--out", str(tmp_path / "afile" / "p.json")]) == 2
    one_error(capsys, "--out", "is not a directory")
    assert (tmp_path / "afile").read_text() == "x"


@pytest.mark.parametrize("command", [["evaluate"], ["export-tree", "-o", "t.txt"],
                                     ["export-taig", "--out-dir", "out"]])
def test_a_directory_is_not_a_policy_file(command, capsys, tmp_path):
    argv = [command[0], str(tmp_path), *command[1:]]
    assert main(argv) == 2
    one_error(capsys, "is a directory, not a policy file")


def test_an_exported_name_cannot_leave_out_dir(capsys, tmp_path):
    out = tmp_path / "a" / "b" / "out"
    policy = tmp_path / "p.json"
    policy.write_text("{}")
    assert main(["export-taig", str(policy), "--out-dir", str(out),
                 "--name", "../../escaped_name"]) == 2
    one_error(capsys, "--name", "'..'")
    assert not list(tmp_path.rglob("escaped_name*"))

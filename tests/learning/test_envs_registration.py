"""Gymnasium registration on ``import cqi_learning`` and gymnasium's own environment checker."""
import subprocess
import sys
import warnings

import gymnasium as gym
import pytest
from gymnasium.utils.env_checker import check_env

import cqi_learning
from cqi_learning.envs.robot_navigation import RobotNavigationEnv
from cqi_learning.envs.vehicle_intersection import VehicleIntersectionEnv


def test_import_registers_the_three_environments_without_loading_them():
    code = (
        "import sys, cqi_learning, gymnasium\n"
        "ids = set(gymnasium.envs.registry)\n"
        "assert {'RobotNavigationA-v0', 'RobotNavigationB-v0', 'VehicleIntersection-v0'} <= ids\n"
        "heavy = [m for m in ('numba', 'sklearn', 'cqi_learning.envs.kernels') if m in sys.modules]\n"
        "assert not heavy, heavy\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True, timeout=120)


def test_register_envs_is_idempotent():
    assert cqi_learning.register_envs() is True
    assert cqi_learning.register_envs() is True


def test_make_passes_keyword_arguments():
    a = gym.make("RobotNavigationA-v0", random_hole=True, max_steps=7).unwrapped
    assert isinstance(a, RobotNavigationEnv) and a.state_variant == "A"
    assert a.random_hole and a.max_steps == 7 and a.observation_space.shape == (4,)
    b = gym.make("RobotNavigationB-v0").unwrapped
    assert b.state_variant == "B" and b.observation_space.shape == (5,) and not b.random_hole
    vi = gym.make(
        "VehicleIntersection-v0", action_set="SetExplicitly", max_vehicles_on_map=2, road_length=16
    ).unwrapped
    assert isinstance(vi, VehicleIntersectionEnv)
    assert vi.action_space.n == 17 and vi.observation_space.shape == (12,)
    assert vi.observation_space.high[5] == 17


@pytest.mark.parametrize(
    "env_id, kwargs",
    [
        ("RobotNavigationA-v0", {}),
        ("RobotNavigationB-v0", {"random_hole": True}),
        ("VehicleIntersection-v0", {"action_set": "SetByLight", "max_vehicles_on_map": 2}),
        ("VehicleIntersection-v0", {}),
    ],
)
def test_gymnasium_env_checker_passes(env_id, kwargs, capsys):
    env = gym.make(env_id, **kwargs)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # any checker warning fails the test
        check_env(env.unwrapped)
    capsys.readouterr()  # the checker renders the "human" mode to stdout

"""More than two stages (§9.2): the three-stage Robot Navigation variant (key, door, goal), the
k-stage detection from feature stability, the exported TAIG's three WHILE loops, and that the
TAIG the core executor runs solves the task; two-stage policies keep the thesis's TAIG."""
from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import cqi_learning  # noqa: F401  (registers the environments)
from cqi_learning.cli import main
from cqi_learning.envs.key_door import COLLISION, WALL_Y, KeyDoorNavigationEnv
from cqi_learning.taig_export import (
    DONE_PID,
    EnvMemory,
    find_stage_features,
    learn_staged_taig,
    learn_taig,
    library_for,
    run_taig_episode,
    run_tree_episode,
    tree_to_staged_taig,
)
from cqi_learning.training import TreePolicy
from cqi_learning.training.policy_file import load_policy, spec_of
from cqi_learning.trees import DecisionTree
from taig_core import NodeType, graph_to_listing, load_graph

HAS_KEY, DOOR_OPEN = 2, 3
ENV_ID = "RobotNavigationKeyDoor-v0"
FEATURES = ["agent_x", "agent_y", "has_key", "door_open"]
ACTIONS = ["move_toward_key", "move_toward_door", "move_toward_goal"]


def scripted_tree() -> DecisionTree:
    """if door_open < 0.5: (if has_key < 0.5: key else door) else: goal"""
    q = np.zeros((5, 3))
    for node, a in ((2, 2), (3, 0), (4, 1)):
        q[node, a] = 1.0
    return DecisionTree([DOOR_OPEN, HAS_KEY, -1, -1, -1], [0.5, 0.5, 0, 0, 0],
                        [1, 3, -1, -1, -1], [2, 4, -1, -1, -1], q, FEATURES, ACTIONS)


def reached_goal(env) -> bool:
    x, y = env.unwrapped.targets["goal"]
    ax, ay = env.unwrapped._info()["agent_pos"]
    return bool(np.hypot(ax - x, ay - y) < 1.0)


def loops(graph) -> list:
    return [n for n in graph.nodes if n.type == NodeType.WHILE]


def test_the_environment_needs_the_key_then_the_door():
    env = KeyDoorNavigationEnv()
    env.reset(seed=3)
    for _ in range(20):  # straight toward the goal: into the wall
        obs, r, term, trunc, _ = env.step(2)
        if term:
            break
    assert (r, term) == (COLLISION, True) and obs[1] < WALL_Y
    env.reset(seed=3)
    for _ in range(20):  # to the locked door without the key
        obs, r, term, trunc, _ = env.step(1)
        if term:
            break
    assert (r, term, obs[DOOR_OPEN]) == (COLLISION, True, 0.0)
    obs, _ = env.reset(seed=3)
    total, flags = 0.0, []
    for _ in range(100):
        a = 2 if obs[DOOR_OPEN] else (1 if obs[HAS_KEY] else 0)
        obs, r, term, trunc, _ = env.step(a)
        total += r
        flags.append((obs[HAS_KEY], obs[DOOR_OPEN]))
        if term or trunc:
            break
    assert term and reached_goal(env) and total > -5.0
    # the flags change once each, key first: the three stages
    assert [f for i, f in enumerate(flags) if i == 0 or f != flags[i - 1]] == \
        [(0, 0), (1, 0), (1, 1)]


def test_k_stage_detection_orders_the_stage_features():
    policy = TreePolicy(scripted_tree())
    env = gym.make(ENV_ID)
    features = find_stage_features(policy, env, episodes=20, max_steps=100)
    assert [f.dimension for f in features] == [HAS_KEY, DOOR_OPEN]
    assert all(f.comp and (f.initial, f.final, f.u) == (0.0, 1.0, 0.5) for f in features)
    assert [f.dimension for f in find_stage_features(policy, env, 20, max_steps=100,
                                                     max_stages=2)] == [HAS_KEY]
    with pytest.raises(ValueError, match="max_stages"):
        find_stage_features(policy, env, 5, max_stages=1)


def test_the_three_stage_taig_has_one_loop_per_stage_and_solves_the_task():
    policy = TreePolicy(scripted_tree())
    env = gym.make(ENV_ID)
    lib = library_for(policy, ACTIONS, "named")
    taig = learn_staged_taig(policy, env, lib.action_pids, episodes=20, max_steps=100,
                             condition_style="named", simplify=True)
    assert taig.stages == 3
    assert graph_to_listing(taig.graph).split("START GRAPH\n", 1)[1] == (
        "HALT CONDITION: task_is_done\n"
        "WHILE has_key_less_than 0.5\n    move_toward_key\nEND LOOP\n"
        "WHILE door_open_less_than 0.5\n    move_toward_door\nEND LOOP\n"
        "WHILE NOT task_is_done\n    move_toward_goal\nEND LOOP\nEND GRAPH\n")
    memory = EnvMemory(env, policy, max_steps=100)
    for seed in range(10):
        out = run_taig_episode(taig.graph, lib, memory, seed)
        assert out["done"] and reached_goal(env), seed
        assert out["return"] == run_tree_episode(policy, env, seed, 100)["return"]


def test_two_stage_policies_keep_the_thesis_taig():
    """With one stage feature, the k-stage path is Algorithm 7's two-loop graph (RN-B's)."""
    # if past < 0.5: (if x < 7: (if y < 1: toward goal else right) else toward goal) else goal
    q = np.zeros((7, 3))
    q[[2, 4, 5], 0] = 1.0
    q[6, 1] = 1.0
    rn_tree = DecisionTree([4, 0, -1, 1, -1, -1, -1], [0.5, 7.0, 0, 1.0, 0, 0, 0],
                           [1, 3, -1, 5, -1, -1, -1], [2, 4, -1, 6, -1, -1, -1], q)
    policy = TreePolicy(rn_tree)
    env = gym.make("RobotNavigationB-v0")
    lib = library_for(policy, ["move_toward_goal", "move_perpendicular_right",
                               "move_perpendicular_left"])
    staged = learn_staged_taig(policy, env, lib.action_pids, episodes=10, max_steps=100)
    two = learn_taig(policy, env, lib.action_pids, episodes=10, max_steps=100)
    assert staged.stages == 2 and len(loops(staged.graph)) == 2
    assert graph_to_listing(staged.graph) == graph_to_listing(two.graph)
    # and with one feature given, the general construction is the same graph
    again = tree_to_staged_taig(policy, [two.feature], lib.action_pids)
    assert graph_to_listing(again.graph) == graph_to_listing(two.graph)
    assert loops(again.graph)[-1].pid == DONE_PID


def test_a_learned_policy_exports_to_three_loops_that_solve_the_task(tmp_path, capsys):
    policy_path = tmp_path / "kd.json"
    assert main(["train", "--env", ENV_ID, "--method", "cqi", "--steps", "200000",
                 "--alpha", "0.05", "--gamma", "0.95", "--n-S", "8", "--seed", "1",
                 "--eval-steps", "0", "--no-progress", "--out", str(policy_path)]) == 0
    capsys.readouterr()
    assert main(["export-taig", str(policy_path), "--out-dir", str(tmp_path / "out"),
                 "--episodes", "30", "--max-steps", "100", "--validation-episodes", "10",
                 "--require-stages"]) == 0
    printed = capsys.readouterr().out
    assert "3 stages, 3 WHILE loops" in printed
    graph = load_graph(str(tmp_path / "out" / "learned_taig.yaml"))
    whiles = loops(graph)
    assert [n.pid for n in whiles] == ["has_key_less_than", "door_open_less_than", DONE_PID]
    policy, doc = load_policy(str(policy_path))
    spec = spec_of(doc)
    env = spec.make_gym()
    lib = library_for(policy, spec.action_names, "named")
    memory = EnvMemory(env, policy, max_steps=100)
    solved = 0
    for seed in range(100, 110):
        out = run_taig_episode(graph, lib, memory, seed)
        solved += bool(out["done"] and reached_goal(env))
    assert solved == 10


class ScriptedEnv(gym.Env):
    """Observations read from a script per seed (rows: time steps); the action is ignored."""

    def __init__(self, scripts):
        self.scripts = [np.asarray(s, dtype=float).T for s in scripts]
        self.observation_space = gym.spaces.Box(-10, 10, (self.scripts[0].shape[1],))
        self.action_space = gym.spaces.Discrete(1)

    def reset(self, *, seed=None, options=None):
        self.rows, self.t = self.scripts[(seed or 0) % len(self.scripts)], 0
        return self.rows[0], {}

    def step(self, action):
        self.t += 1
        return self.rows[self.t], -1.0, self.t == len(self.rows) - 1, False, {}


def test_stage_features_must_be_stable_and_change_one_after_another():
    #        a: stage 1 ends   b: stage 2 ends     c: with a         d: once before a   e: twice
    first = [[0, 0, 0, 1, 1, 1, 1], [0, 0, 0, 0, 0, 1, 1], [0, 0, 0, 5, 5, 5, 5],
             [0, 0, 0, 0, 0, 0, 2], [0, 1, 0, 0, 0, 0, 0]]
    second = [first[0], first[1], first[2], [0, 0, 2, 2, 2, 2, 2], [0, 0, 0, 0, 3, 3, 0]]
    env = ScriptedEnv([first, second])
    q = np.zeros((1, 1))
    policy = TreePolicy(DecisionTree([-1], [0.0], [-1], [-1], q))
    features = find_stage_features(policy, env, episodes=4, max_steps=10)
    assert [f.dimension for f in features] == [0, 1]
    assert [f.single_change_episodes for f in features] == [4, 4]
    # one episode alone: d changed after b there, so it is a third stage feature
    alone = find_stage_features(policy, ScriptedEnv([first]), episodes=2, max_steps=10)
    assert [f.dimension for f in alone] == [0, 1, 3]
    assert alone[2].final == 2.0 and alone[2].u == 1.0

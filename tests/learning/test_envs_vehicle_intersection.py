"""Vehicle Intersection kernels and gymnasium class against hand-computed steps."""
import gymnasium as gym
import numpy as np
import pytest

import cqi_learning  # noqa: F401  (registers the environments)
from cqi_learning.envs import kernels as k
from cqi_learning.envs.vehicle_intersection import VehicleIntersectionEnv
from cqi_learning.envs.vi_action_sets import (
    ACTION_SETS,
    SetByLight,
    SetExplicitly,
    resolve_action_set,
)

L, U, R, D = 0, 1, 2, 3
LEFT, STRAIGHT, RIGHT = -1, 0, 1
ROAD = 14


def params(**kw):
    kw.setdefault("action_set", "SetByLight")
    return k.vi_make_params(**kw)


def make_state(p, lights=(1, 1, 1, 1), vehicles=(), remaining=5, timer=1000):
    """A state with the given vehicles (lane, position, length, turn[, type]) and no spawning."""
    s = k.vi_new_state(p)
    s[k.VS_LIGHTS : k.VS_LIGHTS + 4] = lights
    s[k.VS_TIMER] = timer
    s[k.VS_REMAINING] = remaining
    rows = sorted((tuple(v) + (0,))[:5] for v in vehicles)
    rows.sort(key=lambda v: (v[1], v[0]))
    for i, row in enumerate(rows):
        b = k.VS_VEH + k.VEH_FIELDS * i
        s[b : b + k.VEH_FIELDS] = row
    s[k.VS_N] = len(rows)
    return s


def vehicles(s):
    return [
        tuple(int(x) for x in s[k.VS_VEH + k.VEH_FIELDS * i : k.VS_VEH + k.VEH_FIELDS * i + 4])
        for i in range(int(s[k.VS_N]))
    ]


def step(s, p, action=0, rng=None):
    return k.vi_step(s, p, k.rng_new(0) if rng is None else rng, action)


# ------------------------------------------------------------------------------ movement
def test_unimpeded_vehicle_moves_one_cell_without_penalty():
    p = params()
    s = make_state(p, vehicles=[(L, 5, 4, STRAIGHT)])
    assert step(s, p) == (0.0, False)
    assert vehicles(s) == [(L, 4, 4, STRAIGHT)]


def test_vehicle_speed_setting():
    p = params(vehicle_speed=3)
    s = make_state(p, vehicles=[(U, 10, 4, STRAIGHT)])
    step(s, p)
    assert vehicles(s) == [(U, 7, 4, STRAIGHT)]


def test_red_light_stops_at_the_line_and_the_queue_pays():
    p = params()
    lights = (0, 1, 1, 1)  # left approach red
    s = make_state(p, lights, [(L, 2, 4, STRAIGHT), (L, 6, 4, STRAIGHT), (L, 11, 4, STRAIGHT)])
    reward, done = step(s, p)
    # The first waits at the line, the second is stuck behind it, the third still closes up.
    assert vehicles(s) == [(L, 2, 4, 0), (L, 6, 4, 0), (L, 10, 4, 0)]
    assert (reward, done) == (-2.0, False)
    assert s[k.VS_WAITING] == 2
    reward, _ = step(s, p)  # now all three wait
    assert reward == -3.0 and vehicles(s) == [(L, 2, 4, 0), (L, 6, 4, 0), (L, 10, 4, 0)]


def test_waiting_penalty_setting():
    p = params(waiting_penalty=-2.5)
    s = make_state(p, (0, 0, 0, 0), [(L, 2, 4, STRAIGHT), (D, 2, 6, STRAIGHT)])
    assert step(s, p)[0] == -5.0


def test_lights_change_after_vehicles_move():
    p = params()
    s = make_state(p, (0, 1, 1, 1), [(L, 2, 4, STRAIGHT)])
    reward, _ = step(s, p, action=1)  # SetByLight 1: left approach green, after the move
    assert reward == -1.0 and vehicles(s) == [(L, 2, 4, 0)]
    assert tuple(s[:4]) == (1, 1, 1, 1)
    reward, _ = step(s, p)
    assert reward == 0.0 and vehicles(s) == [(L, 1, 4, 0)]


def test_vehicle_inside_the_intersection_ignores_a_red_light():
    p = params()
    s = make_state(p, (0, 1, 1, 1), [(L, 1, 4, STRAIGHT)])
    assert step(s, p)[0] == 0.0
    assert vehicles(s) == [(L, 0, 4, 0)]


def test_straight_vehicle_shrinks_while_leaving_and_episode_ends():
    p = params()
    s = make_state(p, vehicles=[(R, 0, 2, STRAIGHT)], remaining=0)
    assert step(s, p) == (0.0, False)
    assert vehicles(s) == [(R, 0, 1, 0)]
    assert step(s, p) == (0.0, True)
    assert vehicles(s) == [] and s[k.VS_EXITED] == 1


def test_right_turn_leaves_from_the_first_intersection_cell():
    p = params()
    s = make_state(p, vehicles=[(U, 2, 4, RIGHT)])
    step(s, p)
    assert vehicles(s) == [(U, 1, 4, RIGHT)]
    for remaining in (3, 2, 1):
        step(s, p)
        assert vehicles(s) == [(U, 1, remaining, RIGHT)]
    step(s, p)
    assert vehicles(s) == [] and s[k.VS_EXITED] == 1


def test_left_turn_crosses_both_cells_then_turns():
    p = params()
    s = make_state(p, vehicles=[(L, 1, 4, LEFT, 2)])
    step(s, p)
    assert vehicles(s) == [(L, 0, 4, LEFT)] and s[k.VS_TURNING + L] == 0
    step(s, p)
    assert vehicles(s) == [(L, 0, 3, LEFT)]
    assert s[k.VS_TURNING + L] == 3  # 1 + vehicle type, kept for rendering
    for _ in range(3):
        step(s, p)
    assert vehicles(s) == [] and s[k.VS_TURNING + L] == 3  # the last step still turned


# ------------------------------------------------------------------------------ collisions
def test_crossing_vehicles_collide():
    p = params()
    # The left approach's vehicle enters its first cell (south-west); the upper approach's body
    # fills the west column, that cell included.
    s = make_state(p, vehicles=[(L, 2, 4, STRAIGHT), (U, 1, 4, STRAIGHT)])
    assert step(s, p) == (-1000.0, True)
    assert s[k.VS_COLLISION] == 1


def test_collision_penalty_adds_to_waiting_penalties():
    p = params(collision_penalty=-50)
    s = make_state(p, (1, 1, 1, 0), [(L, 2, 4, STRAIGHT), (U, 1, 4, STRAIGHT), (D, 2, 4, STRAIGHT)])
    assert step(s, p) == (-51.0, True)


def test_crossing_paths_at_different_times_do_not_collide():
    p = params()
    s = make_state(p, vehicles=[(L, 3, 4, STRAIGHT), (U, 1, 4, STRAIGHT)])
    assert step(s, p) == (0.0, False)


def test_parallel_opposite_traffic_does_not_collide():
    p = params()
    s = make_state(p, vehicles=[(L, 1, 4, STRAIGHT), (R, 1, 4, STRAIGHT)])
    for _ in range(5):
        assert step(s, p)[1] is False


def test_left_turn_meets_oncoming_vehicle():
    p = params()
    # The left approach's vehicle turns (front at cell 0) while the right approach's vehicle
    # enters its first cell, which the turn crosses.
    s = make_state(p, vehicles=[(L, 0, 4, LEFT), (R, 2, 4, STRAIGHT)])
    assert step(s, p) == (-1000.0, True)


def test_left_turn_with_oncoming_vehicle_still_outside_is_safe():
    p = params()
    s = make_state(p, vehicles=[(L, 0, 4, LEFT), (R, 3, 4, STRAIGHT)])
    assert step(s, p) == (0.0, False)
    assert s[k.VS_TURNING + L] == 1


# ------------------------------------------------------------------------------ spawning
def spawn_env(**kw):
    kw.setdefault("spawn_interval", (1, 1))
    return VehicleIntersectionEnv(action_set="SetByLight", **kw)


def test_first_spawn_follows_the_timer_and_enters_at_the_far_end():
    env = spawn_env(vehicle_types={"bus": (5, 5)}, vehicle_dist=(1.0,))
    obs, info = env.reset(seed=0)
    assert info["vehicles_on_map"] == 0 and not obs[4:].any()
    env.step(0)  # timer 1 -> 0
    assert env.vehicles() == []
    env.step(0)  # spawns
    (v,) = env.vehicles()
    assert v["position"] == ROAD + 1 and v["length"] == 5 and v["type"] == "bus"
    assert env.kernel_state[k.VS_REMAINING] == 9


def test_max_vehicles_on_map_limits_spawning():
    env = spawn_env(max_vehicles_on_map=1)
    env.reset(seed=0)
    counts = []
    for _ in range(40):
        env.step(0)
        counts.append(len(env.vehicles()))
    assert max(counts) == 1 and env.observation_space.shape == (8,)


def test_turn_signal_distribution_is_in_left_straight_right_order():
    for dist, expected in (((1, 0, 0), LEFT), ((0, 1, 0), STRAIGHT), ((0, 0, 1), RIGHT)):
        env = spawn_env(turn_signal_dist=dist, max_vehicles_on_map=4)
        env.reset(seed=1)
        seen = set()
        for _ in range(60):
            env.step(0)
            seen |= {v["turn"] for v in env.vehicles()}
        assert seen == {expected}


def test_without_turn_signals_all_vehicles_go_straight():
    env = spawn_env(use_turn_signals=False, turn_signal_dist=(1, 0, 0), max_vehicles_on_map=4)
    env.reset(seed=2)
    seen = set()
    for _ in range(60):
        env.step(0)
        seen |= {v["turn"] for v in env.vehicles()}
    assert seen == {STRAIGHT}


def test_vehicle_types_and_distribution():
    env = spawn_env(
        vehicle_types={"short": (4, 4), "long": (9, 11)},
        vehicle_dist=(0.0, 1.0),
        vehicle_colors={"short": "red", "long": "blue"},
        max_vehicles_on_map=4,
    )
    env.reset(seed=3)
    seen = []
    for _ in range(80):
        env.step(0)
        seen += [(v["type"], v["length"]) for v in env.vehicles() if v["position"] == ROAD + 1]
    assert seen and {t for t, _ in seen} == {"long"}
    assert {n for _, n in seen} <= {9, 10, 11}


def test_spawn_only_on_a_lane_with_a_free_spawn_cell():
    p = params(spawn_interval=(1, 1))
    full = ROAD + 1
    # After moving, the left and upper vehicles still cover the spawn cell; the right one does not.
    s = make_state(p, vehicles=[(L, full, 4, 0), (U, full, 4, 0), (R, 12, 4, 0)], timer=0)
    for seed in range(20):
        trial = s.copy()
        k.vi_step(trial, p, k.rng_new(seed), 0)
        spawned = [v for v in vehicles(trial) if v[1] == full]
        assert len(spawned) == 1 and spawned[0][0] in (R, D)


def test_episode_ends_when_all_vehicles_have_left():
    # Spawns 40 steps apart: each vehicle is gone before the next arrives, so nothing collides,
    # and with every light green nobody waits.
    env = spawn_env(vehicles_to_spawn_per_episode=3, spawn_interval=(40, 40))
    env.reset(seed=4)
    total, done, steps = 0.0, False, 0
    while not done:
        _, r, done, trunc, info = env.step(0)
        total += r
        steps += 1
        assert not trunc and steps < 200
    assert total == 0.0 and not info["collision"]
    assert info["vehicles_exited"] == 3 and info["vehicles_on_map"] == 0


# ------------------------------------------------------------------------------ action sets
EXPECTED_LIGHTS = {
    # (action set, action, lights before) -> lights after
    ("ToggleRoad", 1, (1, 1, 0, 0)): (1, 0, 0, 1),
    ("ToggleRoad", 2, (1, 1, 0, 0)): (0, 1, 1, 0),
    ("SetByRoad", 1, (0, 0, 0, 0)): (0, 1, 0, 1),
    ("SetByRoad", 2, (1, 1, 1, 1)): (1, 0, 1, 0),
    ("SetByRoad", 3, (0, 0, 0, 0)): (1, 0, 1, 0),
    ("SetByRoad", 4, (1, 1, 1, 1)): (0, 1, 0, 1),
    ("ToggleLight", 1, (0, 0, 0, 0)): (1, 0, 0, 0),
    ("ToggleLight", 3, (1, 1, 1, 1)): (1, 1, 0, 1),
    ("SetByLight", 1, (0, 0, 0, 0)): (1, 0, 0, 0),
    ("SetByLight", 4, (1, 1, 1, 1)): (1, 0, 1, 1),
    ("SetByLight", 7, (0, 0, 0, 0)): (0, 0, 0, 1),
    ("SetByLight", 8, (1, 1, 1, 1)): (1, 1, 1, 0),
    ("SetExplicitly", 1, (1, 1, 1, 1)): (0, 0, 0, 0),
    ("SetExplicitly", 2, (1, 1, 1, 1)): (0, 0, 0, 1),
    ("SetExplicitly", 6, (0, 0, 0, 0)): (0, 1, 0, 1),
    ("SetExplicitly", 10, (0, 0, 0, 0)): (1, 0, 0, 1),  # thesis item 11: G, R, R, G
    ("SetExplicitly", 11, (0, 0, 0, 0)): (1, 0, 1, 0),
    ("SetExplicitly", 16, (0, 0, 0, 0)): (1, 1, 1, 1),
}


def kernel_lights_after(set_name, action, lights):
    p = params(action_set=set_name)
    s = make_state(p, lights)
    k.vi_step(s, p, k.rng_new(0), action)
    return tuple(int(v) for v in s[:4])


@pytest.mark.parametrize("key", sorted(EXPECTED_LIGHTS))
def test_action_effects_by_hand(key):
    assert kernel_lights_after(*key) == EXPECTED_LIGHTS[key]
    assert resolve_action_set(key[0]).apply(key[1], key[2]) == EXPECTED_LIGHTS[key]


def test_every_action_of_every_set_matches_its_python_description():
    sizes = {"ToggleRoad": 3, "SetByRoad": 5, "ToggleLight": 5, "SetByLight": 9, "SetExplicitly": 17}
    for name, cls in ACTION_SETS.items():
        aset = cls()
        assert aset.n == sizes[name] == VehicleIntersectionEnv(action_set=name).action_space.n
        assert len(aset.describe().splitlines()) == aset.n + 1
        for before in ((0, 0, 0, 0), (1, 0, 1, 1), (1, 1, 1, 1)):
            assert kernel_lights_after(name, 0, before) == before  # 0 is "wait" everywhere
            for a in range(aset.n):
                assert kernel_lights_after(name, a, before) == aset.apply(a, before), (name, a, before)


def test_set_explicitly_reaches_all_sixteen_light_combinations():
    results = {kernel_lights_after("SetExplicitly", a, (0, 1, 0, 1)) for a in range(1, 17)}
    assert len(results) == 16
    names = SetExplicitly().action_names()
    assert names[1] == "set lights to Red, Red, Red, Red"
    assert names[16] == "set lights to Green, Green, Green, Green"
    assert "Left, Up, Right, Down" in SetExplicitly().describe()


def test_action_out_of_range_is_rejected():
    env = VehicleIntersectionEnv(action_set=SetByLight())
    env.reset(seed=0)
    with pytest.raises(ValueError):
        env.step(9)
    p = params(action_set="ToggleRoad")
    with pytest.raises(ValueError):
        k.vi_step(k.vi_new_state(p), p, k.rng_new(0), 3)


def test_action_set_accepts_instance_class_and_name():
    for spec in (SetByLight(), SetByLight, "SetByLight", "SetByLight()"):
        assert VehicleIntersectionEnv(action_set=spec).action_set == SetByLight()
    with pytest.raises(ValueError):
        VehicleIntersectionEnv(action_set="SetEverything")


# ------------------------------------------------------------------------------ observation
def test_observation_layout_and_order():
    p = params(max_vehicles_on_map=3)
    s = make_state(p, (1, 0, 1, 0), [(D, 9, 6, RIGHT), (L, 4, 4, LEFT)])
    out = np.full(k.vi_obs_size(p), -7.0)
    k.vi_obs(s, p, out)
    assert list(out) == [1, 0, 1, 0, L, 4, 4, LEFT, D, 9, 6, RIGHT, 0, 0, 0, 0]
    low, high = k.vi_bounds(p)
    assert list(high[4:8]) == [3, ROAD + 1, 12, 1] and list(low[4:8]) == [0, 0, 0, -1]


def test_settings_defaults_are_the_documented_ones():
    env = VehicleIntersectionEnv()
    st = env.settings
    assert st["action_set"].name == "ToggleRoad"
    assert st["road_length"] == 14 and st["use_turn_signals"] is True
    assert st["turn_signal_dist"] == (0.33, 0.34, 0.33) and st["max_vehicles_on_map"] == 8
    assert dict(st["vehicle_types"]) == {"car": (4, 4), "van": (6, 6), "truck": (8, 12)}
    assert st["vehicle_dist"] == (0.4, 0.35, 0.25) and st["vehicle_speed"] == 1
    assert st["spawn_interval"] == (2, 7) and st["vehicles_to_spawn_per_episode"] == 10
    assert st["lights_init"] == (1, 1, 1, 1)
    assert (st["waiting_penalty"], st["collision_penalty"]) == (-1, -1000)
    assert dict(env.vehicle_colors) == {"car": "yellow", "van": "magenta", "truck": "cyan"}
    assert env.observation_space.shape == (4 + 4 * 8,)
    assert env.max_steps is None


@pytest.mark.parametrize(
    "kwargs",
    [
        {"road_length": 12},  # not longer than the 12-cell truck
        {"vehicle_dist": (0.5, 0.5, 0.5)},
        {"vehicle_dist": (0.5, 0.5)},
        {"turn_signal_dist": (0.5, 0.6, -0.1)},
        {"spawn_interval": (0, 3)},
        {"spawn_interval": (5, 3)},
        {"max_vehicles_on_map": 0},
        {"vehicle_speed": 0},
        {"vehicles_to_spawn_per_episode": 0},
        {"lights_init": (1, 1, 1)},
        {"lights_init": (2, 1, 1, 1)},
        {"vehicle_types": {"car": (5, 4)}, "vehicle_dist": (1.0,)},
        {"vehicle_colors": {"car": "yellow", "van": "magenta", "truck": "plaid"}},
        {"vehicle_types": {"bike": (2, 2)}, "vehicle_dist": (1.0,), "vehicle_colors": {"car": "red"}},
        {"collision_penalty": float("nan")},
        {"max_steps": 0},
    ],
)
def test_bad_settings_are_rejected(kwargs):
    with pytest.raises(ValueError):
        VehicleIntersectionEnv(**kwargs)


# ------------------------------------------------------------------------------ seeding, gym class
def test_gym_class_equals_kernels_for_the_same_seed():
    env = gym.make("VehicleIntersection-v0", action_set="SetByLight", max_vehicles_on_map=2)
    p = params(max_vehicles_on_map=2)
    rng = k.rng_new(21)
    s = k.vi_new_state(p)
    out = np.empty(k.vi_obs_size(p))
    obs, _ = env.reset(seed=21)
    k.vi_reset(s, p, rng)
    actions = np.random.default_rng(1).integers(0, 9, size=3000)
    episodes = 0
    for a in actions:
        k.vi_obs(s, p, out)
        assert np.array_equal(obs, out)
        obs, reward, term, trunc, _ = env.step(int(a))
        assert (reward, term) == k.vi_step(s, p, rng, int(a))
        if term:
            episodes += 1
            obs, _ = env.reset()
            k.vi_reset(s, p, rng)
    assert episodes >= 3


def test_same_seed_same_episode():
    def run(seed):
        env = VehicleIntersectionEnv(action_set="SetByLight", max_vehicles_on_map=2)
        env.reset(seed=seed)
        return np.array([env.step(a % 9)[0] for a in range(60)])

    assert np.array_equal(run(8), run(8))
    assert not np.array_equal(run(8), run(9))


def test_observations_stay_within_bounds_and_max_steps_truncates():
    env = VehicleIntersectionEnv(action_set="SetExplicitly", max_vehicles_on_map=3, max_steps=50)
    env.action_space.seed(2)
    obs, _ = env.reset(seed=2)
    for _ in range(2000):
        assert env.observation_space.contains(obs)
        obs, _, term, trunc, info = env.step(env.action_space.sample())
        if term or trunc:
            assert term or info["steps"] == 50
            obs, _ = env.reset()


# ------------------------------------------------------------------------------ rendering
def test_ansi_render_draws_lights_and_vehicles():
    env = VehicleIntersectionEnv(action_set="SetByLight", render_mode="ansi", lights_init=(0, 1, 1, 1))
    env.reset(seed=0)
    env._state[:] = make_state(env.params, (0, 1, 1, 1), [(L, 5, 4, STRAIGHT, 0), (U, 3, 6, LEFT, 1)])
    plain = env.render_text(color=False).splitlines()
    assert len(plain) == 2 * ROAD + 2 + 1
    row = plain[ROAD + 1]  # the left approach's lane
    assert row[ROAD + 1 - 5] == ">" and row[ROAD + 1 - 8 : ROAD + 1 - 5] == "==="
    col = [line[ROAD] if len(line) > ROAD else " " for line in plain[: 2 * ROAD + 2]]
    assert col[ROAD + 1 - 3] == ">"  # heading down, signalling left (east on the map)
    assert "".join(col[ROAD + 1 - 8 : ROAD + 1 - 3]) == "HHHHH"
    coloured = env.render()
    assert "\x1b[1;41mO" in coloured and "\x1b[1;42mO" in coloured  # red and green lights
    assert "\x1b[33m>" in coloured and "\x1b[35mH" in coloured  # car yellow, van magenta


def test_human_and_rgb_render(capsys):
    env = VehicleIntersectionEnv(render_mode="human", max_vehicles_on_map=2)
    env.reset(seed=0)
    assert env.render() is None
    assert "step 0" in capsys.readouterr().out
    rgb = VehicleIntersectionEnv(render_mode="rgb_array", max_vehicles_on_map=2)
    rgb.reset(seed=0)
    rgb._state[:] = make_state(rgb.params, (1, 1, 1, 1), [(R, 6, 8, STRAIGHT, 2)])
    frame = rgb.render()
    size = 8 * (2 * ROAD + 2)
    assert frame.shape == (size, size, 3) and frame.dtype == np.uint8
    r, c = ROAD, ROAD + 7  # a body cell of the truck on the right approach (north row)
    assert tuple(frame[8 * r + 4, 8 * c + 4]) == (40, 220, 220)  # cyan

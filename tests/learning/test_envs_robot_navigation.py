"""Robot Navigation kernels and gymnasium class against hand-computed steps."""
import math

import gymnasium as gym
import numpy as np
import pytest

import cqi_learning  # noqa: F401  (registers the environments)
from cqi_learning.envs import kernels as k
from cqi_learning.envs.robot_navigation import RobotNavigationEnv

S2 = math.sqrt(0.5)


def state(x, y, hx=4.5, hy=4.5):
    s = k.robot_nav_new_state()
    s[:4] = (x, y, hx, hy)
    return s


# ------------------------------------------------------------------------------ RNG
def test_rng_is_deterministic_and_seed_dependent():
    a, b, c = k.rng_new(5), k.rng_new(5), k.rng_new(6)
    xs = [k.rng_random(a) for _ in range(50)]
    assert xs == [k.rng_random(b) for _ in range(50)]
    assert xs != [k.rng_random(c) for _ in range(50)]
    assert all(0.0 <= x < 1.0 for x in xs)
    ints = [k.rng_integers(a, 3, 7) for _ in range(400)]
    assert set(ints) == {3, 4, 5, 6}


def test_rng_seed_in_place_matches_rng_new():
    r = k.rng_new(0)
    k.rng_random(r)
    k.rng_seed(r, 42)
    assert k.rng_random(r) == k.rng_random(k.rng_new(42))


def test_rng_new_rejects_non_integers():
    with pytest.raises(TypeError):
        k.rng_new(1.5)


# ------------------------------------------------------------------------------ dynamics
def test_toward_goal_is_a_unit_step_along_the_goal_direction():
    s = state(0.0, 0.0)
    reward, done = k.robot_nav_step(s, 0)
    assert (reward, done) == (-1.0, False)
    assert s[k.RN_X] == pytest.approx(S2) and s[k.RN_Y] == pytest.approx(S2)
    assert s[k.RN_STEPS] == 1


def test_perpendicular_right_and_left():
    right = state(1.0, 1.0)
    k.robot_nav_step(right, 1)  # goal direction (1, 1)/sqrt2 rotated clockwise: (1, -1)/sqrt2
    assert right[:2] == pytest.approx([1 + S2, 1 - S2])
    left = state(1.0, 1.0)
    k.robot_nav_step(left, 2)  # counter-clockwise: (-1, 1)/sqrt2
    assert left[:2] == pytest.approx([1 - S2, 1 + S2])


def test_leaving_the_field_costs_100_and_ends():
    s = state(0.5, 0.1)
    reward, done = k.robot_nav_step(s, 1)
    n = math.hypot(8.5, 8.9)
    assert s[:2] == pytest.approx([0.5 + 8.9 / n, 0.1 - 8.5 / n])
    assert s[k.RN_Y] < 0
    assert (reward, done) == (-100.0, True)


def test_falling_into_the_hole_costs_100_and_ends():
    s = state(2.0, 2.0)
    assert k.robot_nav_step(s, 0) == (-1.0, False)  # distance to hole 2.54 > 2
    assert k.robot_nav_step(s, 0) == (-100.0, True)  # distance 1.54 < 2
    assert math.hypot(s[0] - 4.5, s[1] - 4.5) == pytest.approx(2.5 * math.sqrt(2) - 2)


def test_reaching_the_goal_gives_zero_and_ends():
    s = state(8.0, 8.2)
    reward, done = k.robot_nav_step(s, 0)
    assert (reward, done) == (0.0, True)
    assert math.hypot(s[0] - 9, s[1] - 9) == pytest.approx(math.hypot(1, 0.8) - 1)


def test_invalid_action_raises():
    with pytest.raises(ValueError):
        k.robot_nav_step(state(1.0, 1.0), 3)


def test_state_a_angles_and_distances():
    out = np.empty(4)
    k.robot_nav_obs_a(state(1.0, 1.0), out)
    assert out == pytest.approx([math.pi / 4, 8 * math.sqrt(2), math.pi / 4, 3.5 * math.sqrt(2)])
    k.robot_nav_obs_a(state(9.0, 5.0), out)
    assert out == pytest.approx([math.pi / 2, 4.0, math.atan2(-0.5, -4.5), math.hypot(4.5, 0.5)])
    assert out[2] < -math.pi / 2  # third quadrant: angles run counter-clockwise from +x in (-pi, pi]


def test_state_b_positions_and_past_flag():
    out = np.empty(5)
    k.robot_nav_obs_b(state(1.0, 1.5, 4.0, 5.0), out)
    assert list(out) == [1.0, 1.5, 4.0, 5.0, 0.0]
    k.robot_nav_obs_b(state(8.0, 8.0, 4.0, 5.0), out)  # 1.41 from the goal, hole 6.40 from it
    assert out[4] == 1.0


def test_state_b_clips_positions_after_leaving_the_field():
    s = state(0.5, 0.1)
    k.robot_nav_step(s, 1)
    out = np.empty(5)
    k.robot_nav_obs_b(s, out)
    assert out[1] == 0.0 and s[k.RN_Y] < 0
    low, high = k.robot_nav_bounds_b()
    assert np.all(out >= low) and np.all(out <= high)


def test_reset_fixed_and_random_hole():
    rng = k.rng_new(3)
    s = k.robot_nav_new_state()
    for random_hole in (False, True):
        for _ in range(300):
            k.robot_nav_reset(s, rng, random_hole)
            x, y, hx, hy, steps = s
            assert 0 <= x < 2 and 0 <= y < 2 and steps == 0
            assert math.hypot(x - hx, y - hy) >= k.RN_HOLE_RADIUS
            if random_hole:
                assert 3 <= hx < 6 and 3 <= hy < 6
            else:
                assert (hx, hy) == (4.5, 4.5)


def test_random_hole_start_is_resampled_when_inside_the_hole():
    # Find a seed whose first start draw lands in the hole, and check reset drew again.
    for seed in range(2000):
        probe = k.rng_new(seed)
        hx = 3 + 3 * k.rng_random(probe)
        hy = 3 + 3 * k.rng_random(probe)
        x, y = 2 * k.rng_random(probe), 2 * k.rng_random(probe)
        if math.hypot(x - hx, y - hy) < 2:
            break
    else:
        pytest.fail("no seed puts the first start draw in the hole")
    s = k.robot_nav_new_state()
    k.robot_nav_reset(s, k.rng_new(seed), True)
    assert (s[2], s[3]) == (hx, hy)
    assert (s[0], s[1]) != (x, y)
    assert math.hypot(s[0] - hx, s[1] - hy) >= 2


def test_observations_stay_within_declared_bounds_under_random_actions():
    for variant in ("A", "B"):
        env = RobotNavigationEnv(state=variant, random_hole=True)
        env.action_space.seed(0)
        obs, _ = env.reset(seed=0)
        for _ in range(3000):
            assert env.observation_space.contains(obs)
            obs, _, term, trunc, _ = env.step(env.action_space.sample())
            if term or trunc:
                assert env.observation_space.contains(obs)
                obs, _ = env.reset()


# ------------------------------------------------------------------------------ gymnasium class
def test_gym_class_equals_kernels_for_the_same_seed():
    env = gym.make("RobotNavigationA-v0", random_hole=True)
    rng = k.rng_new(11)
    s = k.robot_nav_new_state()
    out = np.empty(4)
    obs, _ = env.reset(seed=11)
    k.robot_nav_reset(s, rng, True)
    actions = np.random.default_rng(0).integers(0, 3, size=400)
    episodes = 0
    for a in actions:
        k.robot_nav_obs_a(s, out)
        assert np.array_equal(obs, out)
        obs, reward, term, trunc, _ = env.step(int(a))
        kr, kd = k.robot_nav_step(s, int(a))
        assert (reward, term, trunc) == (kr, kd, False)
        if term:
            episodes += 1
            obs, _ = env.reset()
            k.robot_nav_reset(s, rng, True)
    assert episodes >= 5


def test_same_seed_same_episode_different_seed_different_start():
    def run(seed):
        env = RobotNavigationEnv(state="B")
        obs, _ = env.reset(seed=seed)
        trace = [obs]
        for a in (0, 1, 0, 2, 0):
            trace.append(env.step(a)[0])
        return np.array(trace)

    assert np.array_equal(run(4), run(4))
    assert not np.array_equal(run(4)[0], run(5)[0])


def test_max_steps_truncates():
    actions = (2, 1, 2)
    for seed in range(100):  # a start from which these three steps stay in the field
        s = k.robot_nav_new_state()
        k.robot_nav_reset(s, k.rng_new(seed), False)
        if not any(k.robot_nav_step(s, a)[1] for a in actions):
            break
    env = RobotNavigationEnv(max_steps=3)
    env.reset(seed=seed)
    results = [env.step(a)[2:4] for a in actions]
    assert results == [(False, False), (False, False), (False, True)]
    assert RobotNavigationEnv().max_steps is None


def test_bad_arguments_and_actions():
    with pytest.raises(ValueError):
        RobotNavigationEnv(state="C")
    with pytest.raises(ValueError):
        RobotNavigationEnv(max_steps=0)
    with pytest.raises(ValueError):
        RobotNavigationEnv(render_mode="video")
    env = RobotNavigationEnv()
    with pytest.raises(RuntimeError):
        env.step(0)
    env.reset(seed=0)
    for bad in (3, -1, 1.0, "0"):
        with pytest.raises(ValueError):
            env.step(bad)


def test_render_modes(capsys):
    env = RobotNavigationEnv(render_mode="ansi")
    env.reset(seed=1)
    text = env.render()
    rows = text.splitlines()
    assert rows[0] == "+" + "-" * 20 + "+"
    grid = rows[1:21]
    assert sum(line.count("A") for line in grid) == 1
    assert "O" in text and "G" in text
    assert grid[0][-3] == "G"  # top-right cell (x in [9, 9.5), y in [9.5, 10)) is in the goal

    human = RobotNavigationEnv(render_mode="human")
    human.reset(seed=1)
    assert human.render() is None
    assert "A" in capsys.readouterr().out

    rgb = RobotNavigationEnv(render_mode="rgb_array")
    rgb.reset(seed=1)
    frame = rgb.render()
    assert frame.shape == (200, 200, 3) and frame.dtype == np.uint8
    x, y = rgb.kernel_state[:2]
    assert tuple(frame[int(200 - y * 20), int(x * 20)]) == (255, 255, 0)  # agent, y axis up
    assert tuple(frame[int(200 - 4.5 * 20), int(4.5 * 20)]) == (128, 0, 0)  # hole centre

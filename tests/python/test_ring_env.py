"""jamlab.RingEnv: the one-AV ring as a Gymnasium-style environment (API contract, reward,
determinism for a seed), on the shipped experiment made short."""

import math

import numpy
import pytest

import jamlab

SHORT = {"duration": 50.0, "fleet.av.human_until": 30.0}  # 30 s of humans only, 20 s of the agent


def test_spaces_come_from_the_experiment():
    env = jamlab.RingEnv(set=SHORT)
    assert env.observation_space.shape == (3,) and env.observation_space.dtype == numpy.float64
    assert list(env.observation_space.low) == [0.0, 0.0, 0.0]
    assert list(env.observation_space.high) == [30.0, 30.0, 260.0]  # speed_limit, speed_limit, the ring
    assert env.action_space.shape == (1,)
    assert list(env.action_space.low) == [-4.5] and list(env.action_space.high) == [1.0]  # -b, a
    assert env.vehicle == 21 and env.warmup == 30.0
    speed_env = jamlab.RingEnv(set=SHORT, action="speed")
    assert list(speed_env.action_space.low) == [0.0] and list(speed_env.action_space.high) == [30.0]
    with pytest.raises(ValueError, match="no \\[\\[fleet\\]\\] named 'robot'"):
        jamlab.RingEnv(set=SHORT, fleet="robot")


def test_an_episode_follows_the_gymnasium_contract():
    env = jamlab.RingEnv(set=SHORT, control_step=0.5)
    observation, info = env.reset(seed=4)
    assert info["time"] == pytest.approx(30.0)
    assert env.observation_space.contains(observation)
    steps, total = 0, 0.0
    while True:
        observation, reward, terminated, truncated, info = env.step(env.action_space.sample())
        assert observation.shape == (3,) and math.isfinite(reward)
        assert isinstance(terminated, bool) and isinstance(truncated, bool)
        steps += 1
        total += reward
        if terminated or truncated:
            break
    assert truncated and not terminated
    assert steps == 40  # 20 s at 0.5 s an action
    env.close()


def test_the_reward_is_the_flow_mean_speed_less_its_spread():
    env = jamlab.RingEnv(set=SHORT, control_step=0.1, speed_weight=2.0, spread_weight=0.5)
    env.reset(seed=1)
    _, reward, _, _, _ = env.step([0.0])
    speeds = env._observations["speed"]  # the state the step brought: all 22 cars
    assert reward == pytest.approx(2.0 * speeds.mean() - 0.5 * speeds.std())
    env.close()


def test_the_action_drives_the_av():
    env = jamlab.RingEnv(set=SHORT, control_step=0.1)
    observation, _ = env.reset(seed=1)
    speed = observation[0]
    observation, *_ = env.step([1.0])  # a = 1 m/s^2 for 0.1 s
    assert observation[0] == pytest.approx(min(speed + 0.1, 30.0), abs=1e-9)
    observation, *_ = env.step([-100.0])  # clipped to -b = -4.5 m/s^2
    assert observation[0] == pytest.approx(max(speed + 0.1 - 0.45, 0.0), abs=1e-9)
    env.close()


def rollout(env, seed, steps=10):
    observation, _ = env.reset(seed=seed)
    trace = [observation]
    for _ in range(steps):
        observation, reward, *_ = env.step([0.2])
        trace.append(numpy.append(observation, reward))
    return numpy.concatenate(trace)


def test_an_episode_is_determined_by_its_seed():
    env = jamlab.RingEnv(set=SHORT)
    first, again, other = rollout(env, 7), rollout(env, 7), rollout(env, 8)
    env.close()
    assert numpy.array_equal(first, again)
    assert not numpy.array_equal(first, other)


def test_the_gap_guard_caps_a_speed_that_would_reach_the_leader():
    # b = b_leader = 4.5 m/s^2, margin 2 m, tau = 0.1 s: v tau + v^2 / 9 <= gap - 2 + v_l^2 / 9.
    guard = jamlab.GapGuard(deceleration=4.5, leader_deceleration=4.5, margin=2.0, reaction=0.1)
    # Leader stopped 4.7 m ahead: room 2.7 m; v = 4.5 m/s takes 0.45 + 2.25 = 2.7 m, the fastest.
    assert guard.safe_speed(4.7, 0.0) == pytest.approx(4.5, abs=1e-12)
    # The leader at 3 m/s 3.7 m ahead stops 1 m further on: the same room, the same 4.5 m/s.
    assert guard.safe_speed(3.7, 3.0) == pytest.approx(4.5, abs=1e-12)
    # Within the margin of a stopped leader: stand.
    assert guard.safe_speed(1.0, 0.0) == 0.0
    # 5 m/s + 1 m/s^2 * 0.1 s toward the stopped leader 4.7 m ahead is capped at 4.5; a slower
    # command, and any command without a leader (gap inf, its speed meaningless), are left alone.
    assert list(guard([5.1, 3.0, 5.1], [4.7, 4.7, math.inf], [0.0, 0.0, math.nan])) == pytest.approx([4.5, 3.0, 5.1])
    with pytest.raises(ValueError, match="reaction must be positive"):
        jamlab.GapGuard(4.5, 4.5, 2.0, 0.0)
    # "gap_guard": the experiment's numbers; a reading 0.3 s late adds to its reaction time.
    late = jamlab.RingEnv(set={**SHORT, "robot.sensing_delay": 0.3}, safety="gap_guard").safety
    assert late.parameters() == pytest.approx({"deceleration": 4.5, "leader_deceleration": 4.5, "margin": 2.0,
                                               "reaction": 0.4})
    with pytest.raises(ValueError, match="safety='guard': 'gap_guard', a filter"):
        jamlab.RingEnv(set=SHORT, safety="guard")


def reckless_episode(safety):
    """The AV at full acceleration throughout, from 30 s of humans only on."""
    env = jamlab.RingEnv(set={"duration": 90.0, "fleet.av.human_until": 30.0}, control_step=0.5, safety=safety)
    env.reset(seed=2)
    guarded = 0
    while True:
        _, _, terminated, truncated, info = env.step([1.0])
        guarded += info["guarded"]
        if terminated or truncated:
            env.close()
            return terminated, info, guarded


def test_the_gap_guard_keeps_a_reckless_agent_off_its_leader():
    terminated, info, _ = reckless_episode(safety=None)
    assert terminated and "collision" in info["error"]  # without the guard it drives into its leader
    guard = jamlab.GapGuard(deceleration=4.5, leader_deceleration=4.5, margin=2.0, reaction=0.1)
    terminated, info, guarded = reckless_episode(safety=guard)
    assert not terminated and "error" not in info and info["time"] == pytest.approx(90.0)
    assert guarded > 100  # it drove the AV, step after step

"""examples/learning: the ARS training improves on the untrained policy on a short budget,
and the trained policy as a python: law drives an ordinary run exactly as the agent drove
in the environment."""

import json
import os
import subprocess
import sys

import numpy
import pytest

import jamlab
from conftest import SOURCE

LEARNING = os.path.join(SOURCE, "examples", "learning")
sys.path.insert(0, LEARNING)
from linear_policy import LinearPolicy  # noqa: E402


def test_a_short_training_improves_on_the_untrained_policy(tmp_path):
    out = tmp_path / "ars"
    # The shipped settings but for 3 of the 20 iterations and episodes of 120 s of the 300.
    subprocess.run([sys.executable, os.path.join(LEARNING, "train_ars.py"), "--out", str(out), "--iterations", "3",
                    "--horizon", "120"], check=True, capture_output=True, text=True)
    policy = json.loads((out / "policy.json").read_text())
    assert policy["final_return"] > policy["untrained_return"]
    assert policy["episodes"] == 1 + 3 * (2 * 6 + 1)  # the evaluation of each iteration's policy, the pairs
    rows = (out / "training.csv").read_text().splitlines()
    assert rows[0].startswith("iteration,") and len(rows) == 1 + 4


@pytest.mark.parametrize("robot", [{}, {"robot.actuation_delay": 0.3}], ids=["plain", "actuation-lag"])
def test_the_policy_as_a_law_drives_as_the_agent_did(tmp_path, robot):
    # A policy that speeds up as its gap opens, under the environment's gap guard, which the
    # law applies by the same parameters; with the robots' actuation lag (s), which acts on
    # the agent's commands as on the law's.
    short = {"duration": 90.0, "fleet.av.human_until": 60.0, "seed": 5, **robot}
    env = jamlab.RingEnv(set=short, control_step=0.5, safety="gap_guard")
    law = {"w_v": -0.2, "w_lead": 0.1, "w_gap": 0.5, "w_bias": 1.5, "mu_v": 1.2, "mu_lead": 1.5, "mu_gap": 40.0,
           "sd_v": 1.6, "sd_lead": 2.6, "sd_gap": 30.0, "a_min": -4.5, "a_max": 1.0, "control_step": 0.5,
           "perimeter": 260.0, "gap_guard": 1.0, **{f"guard_{k}": v for k, v in env.safety.parameters().items()}}
    # The ring's robot.braking_rate, min_safety_distance, and its step plus the lag.
    assert env.safety.parameters() == pytest.approx({"deceleration": 4.5, "leader_deceleration": 4.5, "margin": 2.0,
                                                     "reaction": 0.1 + robot.get("robot.actuation_delay", 0.0)})
    agent = LinearPolicy(law, {"speed_limit": env.speed_limit, "step_length": env.step_length})
    state, info = env.reset(seed=5)
    speeds = {info["time"]: state[0]}
    guarded = 0
    while True:
        state, _, terminated, truncated, info = env.step(agent.act(state[None, :]))
        speeds[round(info["time"], 6)] = state[0]
        guarded += info["guarded"]
        if terminated or truncated:
            break
    assert not terminated
    assert guarded > 100  # the guard capped the policy in most of the 300 steps: the law must cap it alike
    overrides = {**short, "fleet.av.control": f"python:{os.path.join(LEARNING, 'linear_policy.py')}:LinearPolicy"}
    overrides.update({f"fleet.av.law.{key}": value for key, value in law.items()})
    result = jamlab.run(jamlab.load(os.path.join(SOURCE, "experiments", "stern-ring", "ring.toml"), set=overrides),
                        out=tmp_path / "run")
    frame = result.trajectory
    av = frame[frame["robot"] == env.vehicle].set_index("time")["speed"]
    times = sorted(speeds)
    assert len(times) == 61
    # The trajectory holds speeds to 6 decimals; the two runs agree to that, step for step.
    assert numpy.abs(numpy.array([av[t] for t in times]) - [speeds[t] for t in times]).max() <= 5e-7
    assert numpy.ptp([speeds[t] for t in times]) > 0.5  # the policy did drive: its speed changed


def test_the_shipped_policy_damps_the_waves_without_a_collision(tmp_path):
    # Seed 4, on which the policy shipped before the gap guard ran into its leader, none of
    # the training's seeds: the whole 900 s run, the flow's speed s.d. before the switch
    # [60, 300] s against the end [660, 900] s, as docs/python.md reports it.
    result = jamlab.run(jamlab.load(os.path.join(SOURCE, "experiments", "stern-ring", "ars.toml"), set={"seed": 4}),
                        out=tmp_path / "run")
    assert result.summary["results"]["collisions"] == 0
    before = jamlab.analyze(result, window=(60.0, 300.0))["speed_stddev"]
    after = jamlab.analyze(result, window=(660.0, 900.0))["speed_stddev"]
    assert after < 0.5 * before


def test_the_seed_table_names_each_seed_and_refuses_bad_seeds(tmp_path):
    script = os.path.join(SOURCE, "scripts", "stern_ring_seeds.py")
    preset = os.path.join(SOURCE, "experiments", "stern-ring", "ars.toml")
    done = subprocess.run([sys.executable, script, "--jamlab", os.environ["JAMLAB_BINARY"], "--seeds", "9",
                           "--out", str(tmp_path), preset], capture_output=True, text=True, check=True)
    header, rule, row = done.stdout.splitlines()
    assert header.startswith("| seed | speed s.d. before [m/s] | ars: after [m/s], change |") and rule == "|---|---|---|---|---|---|"
    cells = [cell.strip() for cell in row.strip("|").split("|")]
    before, (after, change) = float(cells[1]), cells[2].split(", ")
    assert cells[0] == "9" and cells[5] == "0"  # seed 9 (not a training seed), no collision
    assert float(after) < 0.5 * before and change.endswith(" %") and int(change[:-2]) < -50
    assert (tmp_path / "ars-9" / "summary.json").is_file()
    bad = subprocess.run([sys.executable, script, "--seeds", "3-1", preset], capture_output=True, text=True)
    assert bad.returncode == 2 and "'3-1': an empty range of seeds" in bad.stderr

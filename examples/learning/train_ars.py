#!/usr/bin/python3
"""Augmented random search (Mania, Guy and Recht 2018, "Simple random search provides a
competitive approach to reinforcement learning", ARS V2-t) of a linear policy for the AV of
the one-AV ring, in jamlab.RingEnv, with numpy alone. docs/python.md, "Training a controller".

Each iteration draws `directions` random directions d_k of the weights W, runs one episode
at W + nu d_k and one at W - nu d_k (both on the iteration's seed, so a pair differs only by
its direction), keeps the `top` directions by max(r+, r-) and steps

    W += alpha / (top * sd_R) * sum_k (r+_k - r-_k) d_k

(sd_R: the standard deviation of the 2 * top kept returns). The states are standardized by
their running mean and standard deviation over every episode so far (V2), the policy's
features [(s - mu) / sd, 1]. The agent drives under RingEnv's gap guard (safety="gap_guard",
--no-gap-guard: without it), which the law then applies too. The result, weights and
statistics, is written as JSON and as the [fleet.law] table of linear_policy.py (a python:
law), ready to drive an ordinary run:

    PYTHONPATH=build/python examples/learning/train_ars.py --out results/ars
    build/src/jamlab run experiments/stern-ring/ars.toml     # the shipped policy
"""

import argparse
import json
import os
import sys
import time

import numpy

import jamlab
from linear_policy import LinearPolicy


class RunningStats:
    """Mean and standard deviation of every state seen (Welford), for ARS V2's normalization."""

    def __init__(self, size):
        self.count = 0
        self.mean = numpy.zeros(size)
        self.m2 = numpy.zeros(size)

    def add(self, states):
        for state in states:
            self.count += 1
            delta = state - self.mean
            self.mean += delta / self.count
            self.m2 += delta * (state - self.mean)

    @property
    def sd(self):
        if self.count < 2:
            return numpy.ones_like(self.mean)
        sd = numpy.sqrt(self.m2 / (self.count - 1))
        return numpy.where(sd > 1e-6, sd, 1.0)


def policy(weights, mean, sd, env):
    """The linear policy as the law that will drive it (linear_policy.py), one arithmetic for both."""
    return LinearPolicy(law_table(weights, mean, sd, env), {"speed_limit": env.speed_limit,
                                                          "step_length": env.step_length})


def episode(env, weights, mean, sd, seed):
    """One episode's return and its states."""
    law = policy(weights, mean, sd, env)
    state, _ = env.reset(seed=seed)
    total, states = 0.0, [state]
    while True:
        state, reward, terminated, truncated, _ = env.step(law.act(state[None, :]))
        total += reward
        states.append(state)
        if terminated or truncated:
            return total, states


def law_table(weights, mean, sd, env):
    names = ("v", "lead", "gap")
    table = {f"w_{n}": float(w) for n, w in zip(names, weights[:3])}
    table["w_bias"] = float(weights[3])
    table.update({f"mu_{n}": float(m) for n, m in zip(names, mean)})
    table.update({f"sd_{n}": float(s) for n, s in zip(names, sd)})
    table.update(a_min=float(env.action_space.low[0]), a_max=float(env.action_space.high[0]),
                 control_step=env.control_step, perimeter=env.perimeter)
    # The environment's gap guard, the law's too: it drives as the agent was trained.
    table["gap_guard"] = 0.0 if env.safety is None else 1.0
    if env.safety is not None:
        table.update({f"guard_{k}": v for k, v in env.safety.parameters().items()})
    return table


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", default="results/ars", help="directory for policy.json and training.csv")
    parser.add_argument("--iterations", type=int, default=20)
    parser.add_argument("--directions", type=int, default=6)
    parser.add_argument("--top", type=int, default=3)
    parser.add_argument("--step-size", type=float, default=0.1, help="alpha")
    parser.add_argument("--noise", type=float, default=0.3, help="nu")
    parser.add_argument("--seed", type=int, default=1, help="the directions' random stream; episode seeds follow it")
    parser.add_argument("--warmup", type=float, default=120.0, help="s of humans only before the agent drives")
    parser.add_argument("--horizon", type=float, default=300.0, help="s the agent drives in an episode")
    parser.add_argument("--control-step", type=float, default=0.5, help="s between the agent's actions")
    parser.add_argument("--spread-weight", type=float, default=0.5, help="the reward's weight on the speeds' s.d.")
    parser.add_argument("--experiment", default=None, help="default: experiments/stern-ring/ring.toml")
    parser.add_argument("--no-gap-guard", dest="gap_guard", action="store_false",
                        help="train without RingEnv's gap guard on the AV's command (docs/python.md)")
    options = parser.parse_args()

    env = jamlab.RingEnv(options.experiment, set={"fleet.av.human_until": options.warmup,
                                                 "duration": options.warmup + options.horizon},
                         control_step=options.control_step, spread_weight=options.spread_weight,
                         safety="gap_guard" if options.gap_guard else None)
    random = numpy.random.default_rng(options.seed)
    weights = numpy.zeros(4)
    stats = RunningStats(3)
    os.makedirs(options.out, exist_ok=True)
    started = time.monotonic()
    log = open(os.path.join(options.out, "training.csv"), "w")
    log.write("iteration,episodes,wall_time,return_of_policy,mean_return_of_directions\n")

    def evaluate(iteration, episodes):
        # The current policy on a fixed seed no direction is ever drawn on, without noise.
        total, _ = episode(env, weights, stats.mean, stats.sd, seed=10_000)
        wall = time.monotonic() - started
        print(f"iteration {iteration}: return {total:.2f} ({episodes} episodes, {wall:.0f} s)", flush=True)
        return total, wall

    baseline, _ = evaluate(0, 0)
    log.write(f"0,0,0,{baseline},\n")
    episodes = 1
    seeds = []  # the iterations' episode seeds: an evaluation on others is on unseen runs
    for iteration in range(1, options.iterations + 1):
        seed = int(random.integers(1, 10_000))
        seeds.append(seed)
        mean, sd = stats.mean.copy(), stats.sd.copy()  # fixed within the iteration
        deltas = random.standard_normal((options.directions, weights.size))
        plus, minus = numpy.empty(options.directions), numpy.empty(options.directions)
        for k, delta in enumerate(deltas):
            plus[k], states_plus = episode(env, weights + options.noise * delta, mean, sd, seed)
            minus[k], states_minus = episode(env, weights - options.noise * delta, mean, sd, seed)
            stats.add(states_plus)
            stats.add(states_minus)
        episodes += 2 * options.directions
        kept = numpy.argsort(numpy.maximum(plus, minus))[::-1][: options.top]
        spread = numpy.concatenate([plus[kept], minus[kept]]).std()
        if spread > 0.0:
            weights = weights + options.step_size / (options.top * spread) * ((plus[kept] - minus[kept]) @ deltas[kept])
        total, wall = evaluate(iteration, episodes)
        episodes += 1
        log.write(f"{iteration},{episodes},{wall:.1f},{total},{numpy.concatenate([plus, minus]).mean()}\n")
        log.flush()
    env.close()
    log.close()
    policy = {"weights": weights.tolist(), "state_mean": stats.mean.tolist(), "state_sd": stats.sd.tolist(),
              "law": law_table(weights, stats.mean, stats.sd, env), "options": vars(options),
              "untrained_return": baseline, "final_return": total, "episodes": episodes, "training_seeds": seeds,
              "wall_time": time.monotonic() - started}
    with open(os.path.join(options.out, "policy.json"), "w") as out:
        json.dump(policy, out, indent=2)
    print(f"policy.json: return {baseline:.2f} untrained -> {total:.2f} trained, {episodes} episodes, "
          f"{policy['wall_time']:.0f} s; [fleet.law]:")
    for key, value in policy["law"].items():
        print(f"{key} = {value!r}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

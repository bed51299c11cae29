"""Train-and-evaluate runs over seeds: the one loop that bench_ppo.py, tune.py and the report's
sweeps share.

A run trains `ppo.train(env_id, **config, seed=seed)` without saving anything, then scores the
policy with `ppo.val`-style episodes on a plain env, seeded apart from training.
"""
import time

import gymnasium as gym
import numpy as np

import ppo

EVAL_SEED_OFFSET = 10_000  # evaluation episodes of training seed s are drawn from seed s + this


def first_reaching(history, target):
    """The metrics of the first iteration whose rolling 100-episode mean reached target, or None."""
    return next((metrics for metrics in history if metrics["mean_return"] >= target), None)


def first_crossing(history, target):
    """(env steps, seconds) when the rolling 100-episode mean first reached target, or (None, None)."""
    metrics = first_reaching(history, target)
    return (None, None) if metrics is None else (metrics["env_steps"], metrics["wall_s"])


def run_seed(env_id, config, seed, num_ep=100, callback=None):
    """Train one seed and evaluate it; returns a flat dict of figures."""
    start = time.perf_counter()
    policy = ppo.train(env_id=env_id, **{**config, "seed": seed}, save_dir=None, progress=False,
                       callback=callback)
    train_s = time.perf_counter() - start
    np.random.seed(seed + EVAL_SEED_OFFSET)
    env = gym.make(env_id)
    totals = ppo.episode_returns(policy, env, num_ep)
    env.close()
    steps = policy.history[-1]["env_steps"]
    target = ppo.TARGETS.get(env_id, float("inf"))
    steps_to_target, seconds_to_target = first_crossing(policy.history, target)
    return {
        "seed": seed,
        "score": float(totals.mean()),
        "score_std": float(totals.std()),
        "train_s": train_s,
        "env_steps": steps,
        "steps_per_s": steps / train_s,
        "steps_to_target": steps_to_target,
        "seconds_to_target": seconds_to_target,
        "passed": bool(totals.mean() >= target),
        "history": policy.history,
    }


def summarize(runs):
    """Median and spread over seeds of the figures of `run_seed`."""
    scores = np.array([r["score"] for r in runs])
    crossed = [r["steps_to_target"] for r in runs if r["steps_to_target"] is not None]
    crossed_s = [r["seconds_to_target"] for r in runs if r["seconds_to_target"] is not None]
    return {
        "seeds": len(runs),
        "passed": sum(r["passed"] for r in runs),
        "score_mean": float(scores.mean()),
        "score_min": float(scores.min()),
        "score_median": float(np.median(scores)),
        "train_s_median": float(np.median([r["train_s"] for r in runs])),
        "steps_per_s_median": float(np.median([r["steps_per_s"] for r in runs])),
        "steps_to_target_median": float(np.median(crossed)) if crossed else None,
        "seconds_to_target_median": float(np.median(crossed_s)) if crossed_s else None,
    }


def raw_env_rate(env_id, num_envs, steps=2000, seed=0):
    """Env steps/s of the trainer's SyncVectorEnv with random actions: the simulator alone."""
    envs = gym.vector.SyncVectorEnv([ppo.make_env(env_id) for _ in range(num_envs)])
    envs.reset(seed=seed)
    envs.action_space.seed(seed)
    actions = [envs.action_space.sample() for _ in range(steps)]
    start = time.perf_counter()
    for action in actions:
        envs.step(action)
    seconds = time.perf_counter() - start
    envs.close()
    return steps * num_envs / seconds

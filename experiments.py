"""Train-and-evaluate runs over seeds: the one loop that bench_ppo.py, tune.py and the report's
sweeps share.

A run trains `ppo.train(env_id, **config, seed=seed)` without saving anything, then scores the
policy with `ppo.val`-style episodes on a plain env, seeded apart from training.
"""
import cpu_pin  # first: pins the CPU code paths before numpy and torch load
import hashlib
import inspect
import os
import subprocess
import sys
import time

import gymnasium as gym
import numpy as np
import yaml

import plan
import ppo
import train_npg
from common import atomic_path, first_reaching, read_csv, write_csv

ROOT = os.path.dirname(os.path.abspath(__file__))  # the project's folder
EVAL_SEED_OFFSET = 10_000  # evaluation episodes of training seed s are drawn from seed s + this


TRAIN_DEFAULTS = {name: parameter.default for name, parameter in inspect.signature(ppo.train).parameters.items()}


def block_config(env_id, path=ppo.DEFAULT_CONFIG):
    """env_id's block without its seed: the config that runs over several seeds start from."""
    config = ppo.load_hyperparameters(env_id, path)
    config.pop("seed", None)
    return config


def first_crossing(history, target):
    """(env steps, seconds) when the rolling 100-episode mean first reached target, or (None, None)."""
    metrics = first_reaching(history, target)
    return (None, None) if metrics is None else (metrics["env_steps"], metrics["wall_s"])


def run_seed(env_id, config, seed, num_ep=100, callback=None):
    """Train one seed and evaluate it; returns a flat dict of figures."""
    start, cpu_start = time.perf_counter(), time.process_time()
    policy = ppo.train(env_id=env_id, **{**config, "seed": seed}, save_dir=None, progress=False,
                       callback=callback)
    train_s = time.perf_counter() - start
    # CPU seconds of this process: unlike the wall time, barely moved by other work on the machine
    # (the trainer runs one torch thread), so runs made under different loads stay comparable.
    train_cpu_s = time.process_time() - cpu_start
    totals = ppo.evaluate(policy, env_id, num_ep, seed + EVAL_SEED_OFFSET).totals
    last = policy.history[-1]
    steps = last["env_steps"]
    target = plan.TARGETS.get(env_id, float("inf"))
    grader_threshold = plan.GRADER_THRESHOLDS.get(env_id, float("inf"))
    steps_to_target, seconds_to_target = first_crossing(policy.history, target)
    return {
        "seed": seed,
        "score": float(totals.mean()),
        "score_std": float(totals.std()),
        "train_s": train_s,
        "train_cpu_s": train_cpu_s,
        "env_steps": steps,
        "steps_per_s": steps / train_s,
        "steps_to_target": steps_to_target,
        "seconds_to_target": seconds_to_target,
        "eval_steps": last.get("eval_steps", 0),
        "selected_iteration": ppo.selected_iteration(policy.history),
        "iterations": last["iteration"],
        "passed": bool(totals.mean() >= target),
        "grader_passed": bool(totals.mean() > grader_threshold),
        "history": policy.history,
    }


def run_row(run):
    """A run of `run_seed` as one CSV row: every figure but the learning curve."""
    return {key: value for key, value in run.items() if key != "history"}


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
        "train_cpu_s_median": (float(np.median([r["train_cpu_s"] for r in runs]))
                               if all("train_cpu_s" in r for r in runs) else None),
        "steps_per_s_median": float(np.median([r["steps_per_s"] for r in runs])),
        "steps_to_target_median": float(np.median(crossed)) if crossed else None,
        "seconds_to_target_median": float(np.median(crossed_s)) if crossed_s else None,
    }


SWEEP_DIR = os.path.join(ROOT, "answers", "sweeps")


def sweep_files(env_id, param, folder=SWEEP_DIR):
    """The paths of a sweep's rows, curves and block in folder, named as plan.py names them."""
    return [os.path.join(folder, os.path.basename(path)) for path in plan.sweep_paths(env_id, param)]


def read_sweep(env_id, param, folder=SWEEP_DIR):
    """(rows, curves) of the runs a sweep holds, or (None, None) before its first run.

    A run is in the sweep once both files hold it. `write_sweep` writes the curves first and the
    rows last, so a crash between the two leaves a curve without its row: not a run, left out
    here, and run again by a resumed sweep. A row whose curve is gone is left out alike.
    """
    rows_path, curves_path, _ = sweep_files(env_id, param, folder)
    rows = read_csv(rows_path) if os.path.exists(rows_path) else []
    curves = read_csv(curves_path) if os.path.exists(curves_path) else []
    runs = {(r["value"], r["seed"]) for r in rows} & {(c["value"], c["seed"]) for c in curves}
    rows = [r for r in rows if (r["value"], r["seed"]) in runs]
    if not rows:
        return None, None
    return rows, [c for c in curves if (c["value"], c["seed"]) in runs]


def write_sweep(env_id, param, block, rows, curves, folder=SWEEP_DIR):
    """Replace a sweep's files, each atomically: the block its runs start from, then the two CSVs,
    the rows last, whose rename commits the runs."""
    rows_path, curves_path, block_path = sweep_files(env_id, param, folder)
    with atomic_path(block_path) as tmp, open(tmp, "w") as f:
        yaml.safe_dump(block, f, sort_keys=False)
    write_csv(curves_path, curves)
    write_csv(rows_path, rows)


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


def ppo_fingerprint(env_id="CartPole-v0", iterations=4, seed=0):
    """A short hash of the weights and the log (timing columns aside) of a short training with
    env_id's block: equal fingerprints mean bit-identical runs."""
    config = {**ppo.load_hyperparameters(env_id), "epochs": iterations, "seed": seed}
    policy = ppo.train(env_id=env_id, **config, save_dir=None, progress=False)
    digest = hashlib.sha256()
    for name, tensor in policy.state_dict().items():
        digest.update(name.encode() + tensor.numpy().tobytes())
    for metrics in policy.history:
        digest.update(repr({k: v for k, v in metrics.items() if k not in ppo.TIMING_COLUMNS}).encode())
    return digest.hexdigest()[:16]


def npg_fingerprint(N=20, T=3, delta=0.01, seed=0):
    """A short hash of theta and the rewards of a short NPG training (see `ppo_fingerprint`)."""
    np.random.seed(seed)
    theta, episode_rewards = train_npg.train(N, T, delta)
    return hashlib.sha256(theta.tobytes() + repr(episode_rewards).encode()).hexdigest()[:16]


# Outside settings of the pinned variables, each standing in for a CPU whose libraries would
# dispatch other kernels: a plain AVX2 machine, an AVX-512 one, and an old SSE-only code path.
STAND_IN_CPUS = {
    "as the machine is": {},
    "AVX2 machine": {"ATEN_CPU_CAPABILITY": "avx2", "MKL_CBWR": "AVX2", "OPENBLAS_CORETYPE": "Haswell",
                     "NPY_DISABLE_CPU_FEATURES": cpu_pin.NUMPY_AVX512},
    "AVX-512 machine": {"ATEN_CPU_CAPABILITY": "avx512", "MKL_CBWR": "AVX512", "OPENBLAS_CORETYPE": "SkylakeX"},
    "generic code paths": {"ATEN_CPU_CAPABILITY": "default", "MKL_CBWR": "SSE4_2", "OPENBLAS_CORETYPE": "Nehalem",
                           "NPY_DISABLE_CPU_FEATURES": "AVX2 FMA3 F16C AVX " + cpu_pin.NUMPY_AVX512},
}


def fingerprints_in_subprocess(settings, cpu_pin_setting=None, ppo_iterations=4, npg_iterations=3):
    """(PPO fingerprint, NPG fingerprint) of short trainings in a fresh interpreter whose
    environment holds `settings` in place of any outside value of the pinned variables."""
    env = {k: v for k, v in os.environ.items() if k not in cpu_pin.PINS and k != "CPU_PIN"}
    env.update(settings)
    if cpu_pin_setting is not None:
        env["CPU_PIN"] = cpu_pin_setting
    code = (f"import experiments as e; print(e.ppo_fingerprint(iterations={ppo_iterations}), "
            f"e.npg_fingerprint(T={npg_iterations}))")
    result = subprocess.run([sys.executable, "-c", code], env=env, cwd=ROOT, capture_output=True,
                            text=True, check=True)
    ppo_hash, npg_hash = result.stdout.split()
    return ppo_hash, npg_hash

"""Time train_npg's lockstep sampler against the starter's one-env-at-a-time sampler.

Both variants run the handout's setting (N=100, T=20, delta=0.01, lamb=1e-3, seed 1234) through
the same NPG loop (`train_npg.npg_iterations`); only the sampler differs. The straightforward
one steps a single CartPole-v0 env and calls npg_utils' single-state functions at every step,
as the starter code does. Runs alternate between the variants so that a change of machine
load hits both; each wall time is the median over --repeats runs, measured in this process
(interpreter start-up and imports excluded). The final rewards show that both learn.

    python -m tools.bench_npg --repeats 3
"""
import os

if __name__ == "__main__":
    # The same BLAS setting as `python train_npg.py`, for both variants (see there why).
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import cpu_pin  # noqa: F401,E402  (first: pins the CPU code paths before numpy and torch load)
import argparse  # noqa: E402
import statistics  # noqa: E402
import time  # noqa: E402

import gymnasium as gym  # noqa: E402
import numpy as np  # noqa: E402

import npg_utils as utils  # noqa: E402
from common import HelpFormatter, Progress, positive_int  # noqa: E402
from train_npg import ENV_ID, HORIZON, npg_iterations  # noqa: E402

SETTING = dict(N=100, T=20, delta=0.01, lamb=1e-3)
SEED = 1234


def sample_one_env(theta, env, N):
    """The starter's `sample`: one env, one trajectory after another, one step at a time.

    Same contract as `train_npg.sample`, for a single gymnasium env.
    """
    num_actions = env.action_space.n
    total_grads, total_rewards = [], []
    for _ in range(N):
        state, _ = env.reset(seed=int(np.random.randint(2**31)))
        grads, rewards = [], []
        for _ in range(HORIZON):
            phis = utils.extract_features(state, num_actions)
            probs = utils.compute_action_distribution(theta, phis)
            action = np.random.choice(num_actions, p=probs[0])
            grads.append(utils.compute_log_softmax_grad(theta, phis, action))
            state, reward, terminated, truncated, _ = env.step(action)
            rewards.append(float(reward))
            if terminated or truncated:
                break
        total_grads.append(grads)
        total_rewards.append(rewards)
    return total_grads, total_rewards


def lockstep_run():
    """The default `python train_npg.py` training: `sample` on N lockstep envs."""
    return list(npg_iterations(**SETTING))


def one_env_run():
    return list(npg_iterations(**SETTING, sampler=sample_one_env, env=gym.make(ENV_ID)))


VARIANTS = {
    "lockstep (train_npg.py)": lockstep_run,
    "one env at a time (starter)": one_env_run,
}


def main():
    parser = argparse.ArgumentParser(
        description="Wall time of the default NPG training (N=100, T=20, delta=0.01, seed "
                    "1234) with train_npg's lockstep sampler and with the starter's "
                    "one-env-at-a-time sampler, their ratio, and each one's final reward.",
        formatter_class=HelpFormatter)
    parser.add_argument("--repeats", type=positive_int, default=3,
                        help="runs of each variant; the median wall time is reported "
                             "(default: 3)")
    args = parser.parse_args()

    times = {name: [] for name in VARIANTS}
    final_reward = {}
    # Each run takes seconds: captured output gets a line per run.
    runs = [name for _ in range(args.repeats) for name in VARIANTS]
    bar = Progress(runs, "bench", unit="run", every=1)
    for name in bar:
        np.random.seed(SEED)
        start = time.perf_counter()
        iterations = VARIANTS[name]()
        times[name].append(time.perf_counter() - start)
        final_reward[name] = iterations[-1][1]
        bar.set_postfix(variant=name, wall_s=f"{times[name][-1]:.2f}")

    medians = {name: statistics.median(t) for name, t in times.items()}
    print(f"{'variant':<30}{'median wall s':>14}{'runs (s)':>26}{'final reward':>14}")
    for name in VARIANTS:
        runs = " ".join(f"{t:.2f}" for t in times[name])
        print(f"{name:<30}{medians[name]:>14.2f}{runs:>26}{final_reward[name]:>14.1f}")
    fast, slow = medians.values()
    print(f"the lockstep sampler is {slow / fast:.1f}x faster "
          f"(median of {args.repeats} runs each, training only, this process)")


if __name__ == "__main__":
    main()

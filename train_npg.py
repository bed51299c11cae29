"""Natural Policy Gradient on CartPole-v0 (handout Section 1.5).

Each iteration rolls out N trajectories with the current policy, estimates the Fisher matrix
and the policy gradient from them, picks the trust-region step size eta and takes the step
theta <- theta + eta F^-1 grad V.

For speed, `sample` steps its N environments in lockstep: at every time step the features,
action probabilities and log-policy gradients of all still-running trajectories come from one
NumPy call, while each trajectory is still an ordinary, separately seeded gymnasium episode.
All randomness (theta's initialisation, the episodes' reset seeds, the actions) comes from
NumPy's global RNG, so `np.random.seed(s)` followed by `train(...)` is reproducible bit for bit.

    python train_npg.py                 # the handout's run: N=100, T=20, delta=0.01, seed 1234
    python train_npg.py --eval          # 100 fresh episodes of the saved theta
    python train_npg.py --seeds 0-19    # one run per seed, rewards to answers/npg_seeds.csv
"""
import os

if __name__ == "__main__":
    # OpenBLAS's worker threads buy nothing on these small products and, while another job
    # holds the second core, slow the run by a third. Set before NumPy loads, and only when
    # run as a script, so that an importing process (and its PyTorch) keeps its own setting.
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import cpu_pin  # noqa: F401,E402  (first: pins the CPU code paths before numpy and torch load)
import argparse  # noqa: E402
import statistics  # noqa: E402
import sys  # noqa: E402

import gymnasium as gym  # noqa: E402
import numpy as np  # noqa: E402

import npg_utils as utils  # noqa: E402
from common import (  # noqa: E402
    HelpFormatter, Progress, atomic_path, fail, first_above, nonnegative_int, note_overwrite, plot_curve,
    positive_float, positive_int, record_gif, run_command, seed_list, write_csv)
from plan import NPG_TARGET  # noqa: E402

ENV_ID = "CartPole-v0"
HORIZON = 200  # CartPole-v0's time limit, also enforced here for envs without a TimeLimit
TARGET = NPG_TARGET  # the handout: "average reward of over 190 in about 15 steps"
EVAL_EPISODES = 100

HERE = os.path.dirname(os.path.abspath(__file__))
THETA_PATH = os.path.join(HERE, "learned_policy", "NPG", "expert_theta.npy")
REWARDS_PATH = os.path.join(HERE, "learned_policy", "NPG", "rewards.csv")
CURVE_PATH = os.path.join(HERE, "answers", "npg_curve.png")
SEEDS_PATH = os.path.join(HERE, "answers", "npg_seeds.csv")


def make_envs(env, N):
    """The N environments `sample` steps in lockstep.

    Args:
        env: a gymnasium env (used as the first of N, the others are made from its spec),
            or a sequence of N envs.
        N: number of trajectories.

    Returns:
        list of N envs.
    """
    if isinstance(env, gym.Env):
        return [env] + [gym.make(env.spec) for _ in range(N - 1)]
    envs = list(env)
    if len(envs) != N:
        raise ValueError(f"env: got a sequence of {len(envs)} envs for N={N} trajectories")
    return envs


def sample_actions(probs):
    """Draw one action per row of `probs` (N, A) by inverting its CDF at np.random.rand(N)."""
    u = np.random.rand(len(probs), 1)
    # Rounding can leave the last cumulative probability a hair below u; clip to a valid index.
    return np.minimum((np.cumsum(probs, axis=1) < u).sum(axis=1), probs.shape[1] - 1)


def policy_actor(theta, num_actions):
    """act(state) -> an action drawn from pi_theta(. | state), for one state at a time."""
    def act(state):
        probs = utils.compute_action_distribution(theta, utils.extract_features(state, num_actions))
        return int(sample_actions(probs)[0])
    return act


def sample(theta, env, N):
    """Roll out N trajectories of pi_theta, each until termination or HORIZON steps.

    Args:
        theta: (d, 1) policy parameters.
        env: a gymnasium env, or a sequence of N of them (see `make_envs`); passing the
            sequence saves making N-1 copies on every call.
        N: number of trajectories.

    Returns:
        total_grads: list over N trajectories of lists of H_i (d, 1) arrays,
            grad_theta ln pi_theta(a_h | s_h).
        total_rewards: list over N trajectories of lists of H_i floats, r_h.
    """
    envs = make_envs(env, N)
    num_actions = envs[0].action_space.n
    seeds = np.random.randint(2**31, size=N)
    states = np.array([e.reset(seed=int(seed))[0] for e, seed in zip(envs, seeds)])
    total_grads = [[] for _ in range(N)]
    total_rewards = [[] for _ in range(N)]
    running = np.arange(N)
    for _ in range(HORIZON):
        phis = utils.extract_features_batch(states[running], num_actions)
        probs = utils.compute_action_distribution_batch(theta, phis)
        actions = sample_actions(probs)
        grads = utils.compute_log_softmax_grad_batch(theta, phis, actions)
        still_running = []
        for i, action, grad in zip(running, actions, grads):
            states[i], reward, terminated, truncated, _ = envs[i].step(int(action))
            total_grads[i].append(grad[:, None])
            total_rewards[i].append(float(reward))
            if not (terminated or truncated):
                still_running.append(i)
        if not still_running:
            break
        running = np.array(still_running)
    return total_grads, total_rewards


def npg_iterations(N, T, delta, lamb=1e-3, sampler=sample, env=None):
    """Run T NPG iterations, yielding after each one.

    Args:
        N, T, delta, lamb: as in `train`.
        sampler: function (theta, env, N) -> (total_grads, total_rewards), `sample` by default.
        env: what `sampler` is given; by default N copies of CartPole-v0 made once.

    Yields:
        (theta, mean_reward, eta): theta after the step, the mean total reward of the N
        trajectories the step was computed from, and the step size.
    """
    theta = np.random.rand(utils.NUM_FEATURES, 1)
    if env is None:
        env = make_envs(gym.make(ENV_ID), N)
    for _ in range(T):
        total_grads, total_rewards = sampler(theta, env, N)
        fisher = utils.compute_fisher_matrix(total_grads, lamb)
        v_grad = utils.compute_value_gradient(total_grads, total_rewards)
        eta = utils.compute_eta(delta, fisher, v_grad)
        theta = theta + eta * np.linalg.solve(fisher, v_grad)
        yield theta, float(np.mean([np.sum(r) for r in total_rewards])), eta


def train(N, T, delta, lamb=1e-3):
    """Natural Policy Gradient on CartPole-v0.

    Args:
        N: trajectories per iteration.
        T: number of iterations.
        delta: trust-region size.
        lamb: Fisher regularisation.

    Returns:
        theta: (d, 1) final parameters, starting from np.random.rand(d, 1).
        episode_rewards: list of T floats, episode_rewards[t] = mean total reward of the N
            trajectories of pi_theta_t.
    """
    theta = None
    episode_rewards = []
    for theta, mean_reward, _ in npg_iterations(N, T, delta, lamb):
        episode_rewards.append(mean_reward)
    return theta, episode_rewards


def parse_args(argv=None):
    parser = argparse.ArgumentParser(
        description="Natural Policy Gradient with random Fourier features on CartPole-v0 "
                    "(handout Section 1). Without --eval or --seeds: trains, saves theta to "
                    "learned_policy/NPG/expert_theta.npy, the per-iteration rewards to "
                    "learned_policy/NPG/rewards.csv and the curve to answers/npg_curve.png.",
        formatter_class=HelpFormatter)
    parser.add_argument("--N", type=positive_int, default=100,
                        help="trajectories sampled per NPG iteration (default: 100)")
    parser.add_argument("--T", type=positive_int, default=20,
                        help="number of NPG iterations (default: 20)")
    parser.add_argument("--delta", type=positive_float, default=0.01,
                        help="trust-region size delta bounding (theta'-theta)^T F "
                             "(theta'-theta) (default: 0.01)")
    parser.add_argument("--lamb", type=positive_float, default=1e-3,
                        help="lambda added to the Fisher matrix's diagonal (default: 1e-3)")
    parser.add_argument("--seed", type=nonnegative_int, default=1234,
                        help="np.random.seed for training or --eval (default: 1234)")
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--eval", action="store_true",
                      help=f"do not train: run {EVAL_EPISODES} fresh episodes with the saved "
                           f"theta, print mean +- std and PASS/FAIL against {TARGET}")
    mode.add_argument("--seeds", type=seed_list, metavar="RANGE",
                      help="train once per seed (e.g. 0-19 or 0,4,7) and write every "
                           "iteration's reward to answers/npg_seeds.csv; saves no theta "
                           "(default: one run, with --seed)")
    parser.add_argument("--gif", metavar="PATH",
                        help="with --eval: also save one whole episode of the policy as a GIF at "
                             "PATH, reset with --seed (default: no GIF)")
    args = parser.parse_args(argv)
    if args.gif and not args.eval:
        parser.error("--gif needs --eval")
    return args


def run_training(args):
    note_overwrite([THETA_PATH, REWARDS_PATH, CURVE_PATH])
    np.random.seed(args.seed)
    episode_rewards, etas = [], []
    bar = Progress(npg_iterations(args.N, args.T, args.delta, args.lamb), "NPG", total=args.T,
                   unit="iter")
    for theta, mean_reward, eta in bar:
        bar.set_postfix(mean_reward=f"{mean_reward:.1f}", eta=f"{eta:.4f}")
        episode_rewards.append(mean_reward)
        etas.append(eta)
    with atomic_path(THETA_PATH) as tmp:
        np.save(tmp, theta)
    write_csv(REWARDS_PATH, [{"iteration": t, "mean_reward": r, "eta": e}
                             for t, (r, e) in enumerate(zip(episode_rewards, etas))])
    plot_curve(episode_rewards, CURVE_PATH, f"NPG on {ENV_ID} (N={args.N}, delta={args.delta})",
               "iteration t", r"mean total reward of $\pi_{\theta_t}$", target=TARGET)
    t = first_above(episode_rewards, TARGET)
    verdict = (f"first above {TARGET} at iteration {t}" if t is not None
               else f"never above {TARGET}: below the handout's target")
    print(f"saved theta to {os.path.relpath(THETA_PATH)}, rewards to "
          f"{os.path.relpath(REWARDS_PATH)}, curve to {os.path.relpath(CURVE_PATH)}; "
          f"mean reward {verdict}, final {episode_rewards[-1]:.1f}")


def run_seeds(args):
    note_overwrite([SEEDS_PATH])
    rows, firsts, finals = [], [], []
    # A seed is a whole run: captured output gets a line per seed, with what that seed did.
    bar = Progress(args.seeds, "NPG seeds", unit="seed", every=1)
    for seed in bar:
        np.random.seed(seed)
        rewards = [mean_reward for _, mean_reward, _ in
                   npg_iterations(args.N, args.T, args.delta, args.lamb)]
        rows += [{"seed": seed, "iteration": t, "mean_reward": r}
                 for t, r in enumerate(rewards)]
        firsts.append(first_above(rewards, TARGET))
        finals.append(rewards[-1])
        bar.set_postfix(seed=seed, first_above_target=firsts[-1], final=f"{finals[-1]:.1f}")
    write_csv(SEEDS_PATH, rows)
    reached = [t for t in firsts if t is not None]
    # A seed that never gets above the target counts as later than any that did.
    median_first = statistics.median([args.T if t is None else t for t in firsts])
    print(f"saved {os.path.relpath(SEEDS_PATH)}; {len(reached)}/{len(firsts)} seeds above "
          f"{TARGET}, median first iteration {median_first:g}, final rewards "
          f"{min(finals):.1f} to {max(finals):.1f}")


def run_eval(args):
    try:
        theta = np.load(THETA_PATH)
    except FileNotFoundError:
        fail(f"no trained theta at {os.path.relpath(THETA_PATH)}; run `python train_npg.py` "
             "first")
    if theta.shape != (utils.NUM_FEATURES, 1):
        fail(f"{os.path.relpath(THETA_PATH)} holds shape {theta.shape}, expected "
             f"({utils.NUM_FEATURES}, 1); run `python train_npg.py` again")
    np.random.seed(args.seed)
    env = gym.make(ENV_ID)
    _, total_rewards = sample(theta, env, EVAL_EPISODES)
    totals = [np.sum(r) for r in total_rewards]
    verdict = "PASS" if np.mean(totals) > TARGET else "FAIL"
    print(f"{os.path.relpath(THETA_PATH)} on {EVAL_EPISODES} fresh {ENV_ID} episodes: "
          f"{np.mean(totals):.1f} +- {np.std(totals):.1f} ({verdict}, target > {TARGET})")
    if args.gif:
        act = policy_actor(theta, env.action_space.n)
        total, steps = record_gif(ENV_ID, act, args.gif, seed=args.seed)
        print(f"recorded one whole episode (reset seed {args.seed}, {steps} steps, total reward "
              f"{total:.0f}) to {args.gif}")


def main():
    args = parse_args()

    def body():
        if args.eval:
            run_eval(args)
        elif args.seeds:
            run_seeds(args)
        else:
            run_training(args)
        return 0
    return run_command(body, interrupted="interrupted; a run stopped part-way saved nothing")


if __name__ == "__main__":
    sys.exit(main())

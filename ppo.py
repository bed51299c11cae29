"""Proximal Policy Optimization with an actor-critic, GAE and the clipped loss (handout Section 2).

Train with an env's block of hyperparameters.yaml, evaluate a saved model, or record a GIF:

    python ppo.py --env LunarLander-v2              # train, save learned_policy/LunarLander-v2/
    python ppo.py --env LunarLander-v2 --lr 1e-3    # any flag overrides one value of the block
    python ppo.py --env LunarLander-v2 --eval       # 100 fresh episodes, PASS/FAIL vs the target

The file reads in the order a student meets it, in six sections: 1. the loss and GAE, 2. the
rollout and update stages, 3. `train`, 4. evaluation and `val`, 5. save and load, 6. the command
line. `train`'s loop reads top to bottom: collect num_steps x num_envs transitions -> bootstrap
the last state -> GAE -> flatten -> update_epochs passes over shuffled minibatches.
"""
import cpu_pin  # noqa: F401  (first: pins the CPU code paths before numpy and torch load)
import argparse
import collections
import copy
import inspect
import io
import os
import pickle
import random
import re
import sys
import time
import warnings
import zipfile

import gymnasium as gym
import numpy as np
import torch
import yaml

from common import (
    HelpFormatter, Progress, atomic_path, note_overwrite, plot_curve, positive_int, record_gif, run_command,
    write_csv)
from models import ActorCritic, ContinuousActorCritic, RunningMeanStd
from plan import EVAL_SEED, RUN_FILES, TARGETS

DEFAULT_CONFIG = os.path.join(os.path.dirname(os.path.abspath(__file__)), "hyperparameters.yaml")
DEFAULT_OUT = "learned_policy"  # the handout's folder of <env>/model.pt, relative to the working directory
RESULTS_KEY = "tuning_record"  # top-level key of hyperparameters.yaml that is not an env block
EVAL_STREAM = 1  # the in-training evaluation's generator is seeded with [seed, EVAL_STREAM]
# Columns of the training log that measure the machine, not the run. They go to TIMINGS_FILE, which
# git does not track, so that a retraining that reproduces a run leaves the committed files unchanged.
TIMING_COLUMNS = ("steps_per_s", "collect_s", "update_s", "eval_s", "wall_s")
TIMINGS_FILE = "timings.csv"


# --- 1. The loss and GAE (handout 2.3, 2.4) ---------------------------------------------------

def compute_gae_returns(rewards, values, dones, gamma, gae_lambda):
    """Generalized Advantage Estimation, then returns = advantages + values.

    | argument | shape                   | meaning                                          |
    |----------|-------------------------|--------------------------------------------------|
    | rewards  | (num_steps, num_envs)   | r_t                                              |
    | values   | (num_steps+1, num_envs) | V(s_t); the last row is the bootstrap V(s_T)     |
    | dones    | (num_steps, num_envs)   | 1 if the episode ended after step t, else 0      |

    delta_t = r_t + gamma V(s_{t+1}) (1 - done_t) - V(s_t)
    A_t     = delta_t + gamma lambda (1 - done_t) A_{t+1}
    R_t     = A_t + V(s_t)

    Returns (advantages, returns), both (num_steps, num_envs) torch tensors.
    """
    num_steps = rewards.shape[0]
    if values.shape[0] != num_steps + 1 or dones.shape != rewards.shape:
        raise ValueError(f"compute_gae_returns: rewards {tuple(rewards.shape)} and dones "
                         f"{tuple(dones.shape)} need values of {num_steps + 1} rows, got {tuple(values.shape)}")
    not_done = 1.0 - dones.to(values.dtype)
    advantages = torch.zeros_like(values[:-1])
    next_advantage = torch.zeros_like(values[0])
    for t in reversed(range(num_steps)):
        delta = rewards[t] + gamma * values[t + 1] * not_done[t] - values[t]
        next_advantage = delta + gamma * gae_lambda * not_done[t] * next_advantage
        advantages[t] = next_advantage
    return advantages, advantages + values[:-1]


def ppo_loss_terms(agent, states, actions, advantages, logprobs, returns,
                   clip_ratio=0.2, ent_coef=0.01, vf_coef=0.5):
    """The loss of `ppo_loss` and the diagnostics the trainer logs, from one forward pass."""
    _, new_logprobs, entropy, new_values = agent.action_value(states, actions)
    log_ratio = new_logprobs - logprobs
    ratio = log_ratio.exp()
    policy_loss = -torch.min(ratio * advantages,
                             torch.clamp(ratio, 1 - clip_ratio, 1 + clip_ratio) * advantages).mean()
    value_loss = ((new_values - returns) ** 2).mean()
    entropy_bonus = entropy.mean()
    loss = policy_loss + vf_coef * value_loss - ent_coef * entropy_bonus
    with torch.no_grad():
        # Low-variance estimator of KL(old || new): E[(r - 1) - log r] (Schulman, "Approximating KL").
        approx_kl = ((ratio - 1) - log_ratio).mean()
        clip_fraction = ((ratio - 1).abs() > clip_ratio).float().mean()
    return {"loss": loss, "policy_loss": policy_loss, "value_loss": value_loss,
            "entropy": entropy_bonus, "approx_kl": approx_kl, "clip_fraction": clip_fraction}


def ppo_loss(agent, states, actions, advantages, logprobs, returns,
             clip_ratio=0.2, ent_coef=0.01, vf_coef=0.5) -> torch.Tensor:
    """L = L_CLIP + vf_coef * L_VF - ent_coef * L_S, a scalar tensor (handout Section 2.4).

    L_CLIP = -mean(min(r A, clip(r, 1 - eps, 1 + eps) A)) with r = exp(log pi - log pi_old),
    L_VF = mean((V(s) - R)^2), L_S = mean entropy. `advantages` are used as given.
    Batched inputs: states (B, state_dim), actions (B,) or (B, action_dim), the rest (B,).
    """
    return ppo_loss_terms(agent, states, actions, advantages, logprobs, returns,
                          clip_ratio, ent_coef, vf_coef)["loss"]


# --- 2. The rollout and update stages (handout 2.5) -------------------------------------------

def make_env(env_id, **kwargs):
    """A thunk that builds one env, for gym.vector.SyncVectorEnv."""
    def env_fn():
        env = gym.make(env_id, **kwargs)
        if isinstance(env.action_space, gym.spaces.Box):
            # The env gets a clipped action while the buffer keeps the raw Gaussian sample.
            env = gym.wrappers.ClipAction(env)
        return env
    return env_fn


def check_env_id(env_id):
    """Raise ValueError with a helpful message for an env id gymnasium does not know."""
    if env_id not in gym.registry:
        known = ", ".join(sorted(TARGETS))
        raise ValueError(f"unknown env id {env_id!r}; this project trains {known}")


def make_policy(env, hidden_sizes=(64, 64), obs_norm=False, init_log_std=0.0):
    """The actor-critic that fits the (single) observation and action spaces of `env`."""
    vector = isinstance(env, gym.vector.VectorEnv)
    obs_space = env.single_observation_space if vector else env.observation_space
    act_space = env.single_action_space if vector else env.action_space
    state_dim = obs_space.shape[0]
    if isinstance(act_space, gym.spaces.Discrete):
        return ActorCritic(state_dim, int(act_space.n), hidden_sizes, obs_norm)
    return ContinuousActorCritic(state_dim, act_space.shape[0], hidden_sizes, obs_norm,
                                 init_log_std, act_space.low, act_space.high)


def seed_everything(seed):
    """Seed Python's, NumPy's and torch's global generators."""
    random.seed(seed)
    np.random.seed(seed)
    torch.manual_seed(seed)


class RolloutBuffer:
    """One rollout of num_steps x num_envs transitions, as preallocated (num_steps, num_envs, ...)
    tensors; `values` has the extra row num_steps for the bootstrap V(s_T)."""

    def __init__(self, num_steps, num_envs, obs_shape, act_shape, discrete):
        self.states = torch.zeros((num_steps, num_envs) + obs_shape)
        self.actions = torch.zeros((num_steps, num_envs) + act_shape,
                                   dtype=torch.long if discrete else torch.float32)
        self.logprobs = torch.zeros((num_steps, num_envs))
        self.rewards = torch.zeros((num_steps, num_envs))
        self.dones = torch.zeros((num_steps, num_envs))
        self.values = torch.zeros((num_steps + 1, num_envs))

    def flatten(self, advantages, returns):
        """The rollout as one batch of num_steps * num_envs rows, for the update."""
        n = self.rewards.numel()
        return {"states": self.states.reshape((n,) + self.states.shape[2:]),
                "actions": self.actions.reshape((n,) + self.actions.shape[2:]),
                "logprobs": self.logprobs.reshape(-1), "advantages": advantages.reshape(-1),
                "returns": returns.reshape(-1), "values": self.values[:-1].reshape(-1)}


class EpisodeTracker:
    """Total reward of the episodes running in each env, and of the last 100 that ended."""

    def __init__(self, num_envs):
        self.running = np.zeros(num_envs)
        self.recent = collections.deque(maxlen=100)
        self.ended = 0

    def step(self, reward, done):
        self.running += reward
        self.recent.extend(self.running[done])
        self.ended += int(done.sum())
        self.running[done] = 0.0

    def mean_return(self):
        return float(np.mean(self.recent)) if self.recent else float("nan")


class RewardScaler:
    """Divides rewards by the running std of each env's discounted return (reward_scale)."""

    def __init__(self, num_envs, gamma):
        self.gamma, self.statistics = gamma, RunningMeanStd()
        self.discounted_return = np.zeros(num_envs)

    def __call__(self, reward, done):
        self.discounted_return = self.discounted_return * self.gamma + reward
        self.statistics.update(self.discounted_return)
        self.discounted_return[done] = 0.0
        return reward / np.sqrt(self.statistics.var.item() + 1e-8)


def collect_rollout(policy, envs, next_obs, buffer, episodes, gamma, reward_scaler=None):
    """Fill `buffer` with num_steps transitions of every env, then its bootstrap row.

    next_obs is the observation each env is in (num_envs, *obs_shape); the one after the
    rollout is returned. rewards[t] holds r_t, scaled if reward_scaler is given, plus
    gamma V(s_final) where an episode was cut by its time limit; dones[t] is 1 where an episode
    ended after step t; values[num_steps] is V of the returned observation.
    """
    for step in range(buffer.rewards.shape[0]):
        obs = torch.as_tensor(next_obs, dtype=torch.float32)
        with torch.no_grad():
            action, logprob, _, value = policy.action_value(obs)
        buffer.states[step], buffer.actions[step], buffer.logprobs[step], buffer.values[step] = (
            obs, action, logprob, value)

        next_obs, reward, terminated, truncated, info = envs.step(action.numpy())
        done = terminated | truncated
        episodes.step(reward, done)
        if reward_scaler is not None:
            reward = reward_scaler(reward, done)
        # A time-limit truncation is not a terminal state: the return goes on past the cut,
        # so bootstrap with the value of the true final observation (autoreset replaced it).
        truncated_only = truncated & ~terminated
        if truncated_only.any():
            final_obs = np.stack(info["final_observation"][truncated_only])
            with torch.no_grad():
                final_values = policy.value(torch.as_tensor(final_obs, dtype=torch.float32))
            reward = reward.astype(np.float64)
            reward[truncated_only] += gamma * final_values.numpy()
        buffer.rewards[step] = torch.as_tensor(reward)
        buffer.dones[step] = torch.as_tensor(done)
    with torch.no_grad():
        buffer.values[-1] = policy.value(torch.as_tensor(next_obs, dtype=torch.float32))
    return next_obs


class Adam:
    """Adam (Kingma and Ba, 2015), with eps added outside the square root as torch.optim.Adam does.

    m <- b1 m + (1 - b1) g;  v <- b2 v + (1 - b2) g^2;
    theta <- theta - lr (m / (1 - b1^t)) / (sqrt(v / (1 - b2^t)) + eps)

    Written out because the first torch.optim optimizer a process builds imports torch._dynamo,
    about 2 s of every training's start-up on these machines. The parameters and their gradients
    become views into one flat tensor each, so that a step and the gradient-norm clip are a few
    operations on all parameters at once instead of a few per layer (the network is small enough
    that the per-operation cost is what counts).
    """

    def __init__(self, params, lr, betas=(0.9, 0.999), eps=1e-8):
        self.params = list(params)
        self.lr, self.betas, self.eps, self.t = lr, betas, eps, 0
        self.flat = torch.cat([p.detach().reshape(-1) for p in self.params])
        self.grad = torch.zeros_like(self.flat)
        offset = 0
        for p in self.params:
            view = slice(offset, offset + p.numel())
            p.data = self.flat[view].view_as(p)
            # backward adds into an existing .grad in place, so these stay views of self.grad.
            p.grad = self.grad[view].view_as(p)
            offset += p.numel()
        self.m, self.v = torch.zeros_like(self.flat), torch.zeros_like(self.flat)

    def zero_grad(self):
        self.grad.zero_()

    @torch.no_grad()
    def clip_grad_norm(self, max_norm):
        """Scale the gradient to a norm of at most max_norm, as torch.nn.utils.clip_grad_norm_
        does (its 1e-6 included); returns the norm before clipping."""
        norm = self.grad.norm()
        self.grad.mul_(torch.clamp(max_norm / (norm + 1e-6), max=1.0))
        return norm

    @torch.no_grad()
    def step(self):
        self.t += 1
        b1, b2 = self.betas
        bias1, bias2 = 1 - b1**self.t, 1 - b2**self.t
        self.m.mul_(b1).add_(self.grad, alpha=1 - b1)
        self.v.mul_(b2).addcmul_(self.grad, self.grad, value=1 - b2)
        self.flat.addcdiv_(self.m, (self.v / bias2).sqrt_().add_(self.eps), value=-self.lr / bias1)


def update_policy(policy, optimizer, batch, update_epochs, minibatch_size, clip_ratio, ent_coef,
                  vf_coef, max_grad_norm, norm_adv=True, target_kl=None):
    """update_epochs passes of Adam steps on ppo_loss over shuffled minibatches of `batch`
    (`RolloutBuffer.flatten`); returns each loss term and diagnostic averaged over the steps."""
    batch_size = len(batch["returns"])
    minibatches = -(-batch_size // minibatch_size)  # per epoch; the last may be smaller
    stats = collections.defaultdict(list)
    for _ in range(update_epochs):
        order = torch.randperm(batch_size)
        for begin in range(0, batch_size, minibatch_size):
            idx = order[begin:begin + minibatch_size]
            mb_advantages = batch["advantages"][idx]
            if norm_adv and len(idx) > 1:
                mb_advantages = (mb_advantages - mb_advantages.mean()) / (mb_advantages.std() + 1e-8)
            terms = ppo_loss_terms(policy, batch["states"][idx], batch["actions"][idx], mb_advantages,
                                   batch["logprobs"][idx], batch["returns"][idx], clip_ratio, ent_coef, vf_coef)
            optimizer.zero_grad()
            terms["loss"].backward()
            optimizer.clip_grad_norm(max_grad_norm)
            optimizer.step()
            for name, term in terms.items():
                stats[name].append(term.detach())
        if target_kl is not None and torch.stack(stats["approx_kl"][-minibatches:]).mean() > target_kl:
            break
    # One reduction per iteration: a .item() per minibatch would wait on every step.
    return {name: torch.stack(values).mean().item() for name, values in stats.items() if name != "loss"}


Stages = collections.namedtuple("Stages", "envs policy optimizer buffer episodes reward_scaler")


def make_stages(env_id, num_envs, num_steps, lr, gamma, hidden_sizes=(64, 64), obs_norm=False,
                init_log_std=0.0, reward_scale=False):
    """What `train`'s two stages work on, as `train` builds it (after seeding: the policy's
    initial weights are torch's first draws): the vector env, the policy, its optimizer, the
    rollout buffer, the episode tracker and the reward scaler (None without reward_scale)."""
    envs = gym.vector.SyncVectorEnv([make_env(env_id) for _ in range(num_envs)])
    policy = make_policy(envs, tuple(hidden_sizes), obs_norm, init_log_std)
    optimizer = Adam(policy.parameters(), lr=lr, eps=1e-5)
    buffer = RolloutBuffer(num_steps, num_envs, envs.single_observation_space.shape,
                           envs.single_action_space.shape,
                           isinstance(envs.single_action_space, gym.spaces.Discrete))
    return Stages(envs, policy, optimizer, buffer, EpisodeTracker(num_envs),
                  RewardScaler(num_envs, gamma) if reward_scale else None)


def explained_variance(predicted, target):
    """1 - Var(target - predicted) / Var(target); 1 is perfect, 0 is no better than a constant."""
    var_target = target.var()
    return float("nan") if var_target == 0 else float(1 - (target - predicted).var() / var_target)


# --- 3. train: the loop over both stages (handout 2.5, 2.6) -----------------------------------

def train(
    env_id="CartPole-v0",
    epochs=500,
    num_envs=4,
    gamma=0.99,
    gae_lambda=0.9,
    lr=3e-4,
    num_steps=128,
    minibatch_size=32,
    clip_ratio=0.2,
    ent_coef=0.01,
    vf_coef=0.5,
    update_epochs=3,
    seed=42,
    checkpoint=False,
    max_grad_norm=0.5,
    hidden_sizes=(64, 64),
    anneal_lr=False,
    norm_adv=True,
    obs_norm=False,
    reward_scale=False,
    init_log_std=0.0,
    target_kl=None,
    eval_every=0,
    eval_episodes=100,
    eval_from=None,
    stop_score=None,
    confirm_stop=False,
    num_threads=1,
    save_dir="learned_policy",
    progress=True,
    callback=None,
):
    """Train PPO on `env_id` and return the policy (in eval mode: statistics frozen).

    `epochs` is the number of training iterations; each collects num_steps x num_envs
    transitions and makes update_epochs passes over them in minibatches of minibatch_size.
    Without evaluation (eval_every=0, the handout's loop) the last policy is returned. With it,
    the returned policy is the best one an evaluation scored, and training stops early once one
    reaches stop_score, so a returned policy has passed on episodes nobody trained on:
      eval_every     evaluate at every eval_every-th iteration whose rolling mean of the
                     training episodes is at or above eval_from, and at the last iteration
                     (0: never evaluate)
      eval_episodes  episodes per evaluation, each freshly seeded from `seed` and run to its
                     end with the stochastic policy, as `val` runs them
      eval_from      rolling training mean at or above which iterations are evaluated (None: the target)
      stop_score     stop at the first evaluation whose mean reaches it (None: run all epochs)
      confirm_stop   before stopping, evaluate again on as many fresh episodes, and stop only
                     if the mean over both still reaches stop_score
    Beyond the handout's arguments:
      hidden_sizes   widths of the actor's and the critic's hidden layers
      anneal_lr      decay the learning rate linearly to 0 over the iterations
      norm_adv       normalise advantages to mean 0, std 1 in each minibatch
      obs_norm       normalise observations by running statistics kept inside the model
      reward_scale   divide rewards by the running std of the discounted return
      init_log_std   initial log standard deviation of a Gaussian policy
      target_kl      stop an iteration's epochs early once approx-KL exceeds it
      num_threads    torch CPU threads; 1 is fastest for these small networks on 2 cores,
                     where a second thread only competes with the simulator
      save_dir       where learned_policy/<env_id>/ goes (None: save nothing)
      callback       called with each iteration's metrics dict (tune.py prunes with it)
    With save_dir set, writes <save_dir>/<env_id>/model.pt, metrics.csv, learning_curve.png.

    The returned policy carries `history`, one dict per iteration: iteration, env_steps
    (training steps so far), episodes, mean_return (last 100 training episodes), eval_score
    (mean over eval_episodes, NaN where not evaluated), eval_steps (evaluation steps so far),
    steps_per_s, collect_s, update_s, eval_s, wall_s (everything so far), lr, the loss terms,
    approx_kl, clip_fraction and explained_variance. `selected_iteration(history)` says which
    iteration's policy was returned.
    """
    check_env_id(env_id)
    batch_size = num_steps * num_envs
    sizes = dict(epochs=epochs, num_envs=num_envs, num_steps=num_steps,
                 minibatch_size=minibatch_size, update_epochs=update_epochs, eval_episodes=eval_episodes)
    for name, size in sizes.items():
        if size < 1:
            raise ValueError(f"{name} must be >= 1, got {size}")
    if eval_every < 0:
        raise ValueError(f"eval_every must be >= 0 (0: never evaluate), got {eval_every}")
    if minibatch_size > batch_size:
        raise ValueError(f"minibatch_size {minibatch_size} exceeds num_steps x num_envs = {batch_size}")
    seed_everything(seed)
    torch.set_num_threads(num_threads)

    envs, policy, optimizer, buffer, episodes, reward_scaler = make_stages(
        env_id, num_envs, num_steps, lr, gamma, hidden_sizes, obs_norm, init_log_std, reward_scale)
    evaluator = Evaluator(env_id, eval_episodes, seed) if eval_every else None
    eval_from = TARGETS.get(env_id, -np.inf) if eval_from is None else eval_from
    best_score, best_state = -np.inf, None
    next_obs, _ = envs.reset(seed=seed)
    history, start = [], time.perf_counter()

    bar = Progress(range(1, epochs + 1), env_id, unit="iter", enabled=progress, leave=False)
    for iteration in bar:
        iteration_start = time.perf_counter()
        if anneal_lr:
            optimizer.lr = lr * (1 - (iteration - 1) / epochs)

        # 1. Collect num_steps x num_envs transitions with the current policy, bootstrap the last.
        policy.train()
        next_obs = collect_rollout(policy, envs, next_obs, buffer, episodes, gamma, reward_scaler)
        collect_end = time.perf_counter()

        # 2. GAE, then update_epochs passes over shuffled minibatches of the flattened rollout.
        advantages, returns = compute_gae_returns(buffer.rewards, buffer.values, buffer.dones, gamma, gae_lambda)
        batch = buffer.flatten(advantages, returns)
        stats = update_policy(policy, optimizer, batch, update_epochs, minibatch_size, clip_ratio, ent_coef,
                              vf_coef, max_grad_norm, norm_adv, target_kl)
        # Statistics change between iterations only, so stored log-probs match the update's.
        policy.update_obs_norm(batch["states"])
        update_end = time.perf_counter()

        # 3. Evaluate on fresh episodes: keep the best policy, stop once one reaches stop_score.
        mean_return = episodes.mean_return()
        eval_score = float("nan")
        if evaluator is not None and (iteration == epochs or (
                iteration % eval_every == 0 and mean_return >= eval_from)):
            totals = evaluator(policy)
            if confirm_stop and stop_score is not None and totals.mean() >= stop_score:
                # The first evaluation to clear stop_score is biased upwards, because it was picked
                # for clearing it; fresh episodes are not.
                totals = np.concatenate([totals, evaluator(policy)])
            eval_score = float(totals.mean())
            if eval_score > best_score:
                best_score, best_state = eval_score, copy.deepcopy(policy.state_dict())
        now = time.perf_counter()

        # 4. Log.
        metrics = {
            "iteration": iteration,
            "env_steps": iteration * batch_size,
            "episodes": episodes.ended,
            "mean_return": mean_return,
            "eval_score": eval_score,
            "eval_steps": evaluator.steps if evaluator is not None else 0,
            "steps_per_s": batch_size / (update_end - iteration_start),
            "collect_s": collect_end - iteration_start,
            "update_s": update_end - collect_end,
            "eval_s": now - update_end,
            "wall_s": now - start,
            "lr": optimizer.lr,
            **stats,
            "explained_variance": explained_variance(batch["values"], batch["returns"]),
        }
        history.append(metrics)
        bar.set_postfix(mean_return=f"{metrics['mean_return']:.1f}", steps_s=f"{metrics['steps_per_s']:.0f}")
        if callback is not None:
            callback(metrics)
        if checkpoint and save_dir is not None and iteration % 10 == 0:
            save_model(policy, os.path.join(save_dir, env_id, f"model_{iteration}.pt"))
        if stop_score is not None and eval_score >= stop_score:
            break
    envs.close()
    if evaluator is not None:
        evaluator.close()
        policy.load_state_dict(best_state)

    policy.eval()
    policy.history = history
    if save_dir is not None:
        save_run(policy, history, os.path.join(save_dir, env_id), env_id)
    return policy


def selected_iteration(history):
    """The iteration whose policy `train` returned: the best evaluated one, else the last."""
    scores = [m.get("eval_score", float("nan")) for m in history]
    if all(np.isnan(score) for score in scores):
        return history[-1]["iteration"]
    return history[int(np.nanargmax(scores))]["iteration"]


# --- 4. Evaluation and val --------------------------------------------------------------------

Episodes = collections.namedtuple("Episodes", "totals lengths timed_out last_rewards")


def run_episodes(model, envs, seeds):
    """Run one episode per env, each reset with its seed and stepped to its end, all together.

    Each env is reset with its own seed and steps on its own actions from the policy, as if run
    alone; batching shares the policy's forward pass, so the actions' random draws come from
    torch's generator in another order than one env at a time would take them.
    Returns Episodes, arrays of len(seeds): each episode's total reward, its length, whether it
    ended by the time limit rather than by termination, and its last reward (LunarLander's
    tells a landing at rest, +100, from a crash, -100).
    """
    if len(envs) != len(seeds):
        raise ValueError(f"run_episodes: {len(envs)} envs for {len(seeds)} seeds")
    obs = np.stack([env.reset(seed=int(s))[0] for env, s in zip(envs, seeds)])
    totals, lengths = np.zeros(len(envs)), np.zeros(len(envs), dtype=int)
    timed_out, last_rewards = np.zeros(len(envs), dtype=bool), np.zeros(len(envs))
    running = np.arange(len(envs))
    while running.size:
        with torch.no_grad():
            actions = model.action_value(torch.as_tensor(obs[running], dtype=torch.float32))[0].numpy()
        still_running = []
        for i, action in zip(running, actions):
            obs[i], reward, terminated, truncated, _ = envs[i].step(action)
            totals[i] += reward
            lengths[i] += 1
            if terminated or truncated:
                timed_out[i], last_rewards[i] = truncated and not terminated, reward
            else:
                still_running.append(i)
        running = np.array(still_running, dtype=int)
    return Episodes(totals, lengths, timed_out, last_rewards)


def endings_summary(env_id, episodes):
    """How the episodes ended, in words: by the time limit, and for LunarLander landed or crashed."""
    parts = [f"{episodes.timed_out.sum()} ended by the time limit"]
    if env_id == "LunarLander-v2":
        ended = ~episodes.timed_out
        parts += [f"{(ended & (episodes.last_rewards == 100)).sum()} came to rest (+100)",
                  f"{(ended & (episodes.last_rewards == -100)).sum()} crashed or left the screen (-100)"]
    return ", ".join(parts)


class Evaluator:
    """Scores a policy on fresh episodes during training, apart from every training stream.

    Each call draws `episodes` new reset seeds from a generator of its own (seeded from the
    training seed) and samples actions under a forked torch generator, so evaluating changes
    neither the training's random streams nor the policy's mode or statistics.
    """

    def __init__(self, env_id, episodes, seed):
        self.envs = [make_env(env_id)() for _ in range(episodes)]
        self.rng = np.random.default_rng([seed, EVAL_STREAM])
        self.steps = 0

    def __call__(self, policy):
        seeds = self.rng.integers(2**31, size=len(self.envs))
        mode = policy.training
        policy.eval()
        with torch.random.fork_rng(devices=[]):
            torch.manual_seed(int(seeds[0]))
            episodes = run_episodes(policy, self.envs, seeds)
        policy.train(mode)
        self.steps += int(episodes.lengths.sum())
        return episodes.totals

    def close(self):
        for env in self.envs:
            env.close()


def val(model, env, num_ep=100):
    """Average total reward of `model` over num_ep episodes of `env`.

    ValueError, naming both shapes, if the model was made for another env's spaces.
    """
    check_fits(model, env)
    # The starter's val: one env, each episode reset with a seed drawn from np.random.
    return float(np.mean([run_episodes(model, [env], [np.random.randint(2**30)]).totals[0]
                          for _ in range(num_ep)]))


def evaluate(model, env_id, episodes, seed):
    """Episodes of `model` on `episodes` plain envs of env_id, repeatable from `seed`: it draws the
    reset seeds and seeds torch's generator, which samples the actions."""
    envs = [gym.make(env_id) for _ in range(episodes)]
    seeds = np.random.default_rng(seed).integers(2**31, size=episodes)
    torch.manual_seed(seed)
    result = run_episodes(model, envs, seeds)
    for env in envs:
        env.close()
    return result


def evaluation_summary(env_id, totals):
    """'mean +- std, min' and PASS/FAIL against the handout's target."""
    target = TARGETS.get(env_id)
    verdict = "" if target is None else (" PASS" if totals.mean() >= target else " FAIL") + f" (target {target:g})"
    return (f"{env_id}: {totals.mean():.2f} +- {totals.std():.2f} over {len(totals)} episodes, "
            f"min {totals.min():.2f}{verdict}")


# --- 5. Save and load: models, run files, hyperparameters.yaml --------------------------------

def save_model(policy, path):
    """torch.save the whole module (eval mode) to a temporary file, then rename it."""
    mode = policy.training
    policy.eval()
    history = policy.__dict__.pop("history", None)  # the log goes to the CSV, not the model
    # Through a buffer: torch.save names the archive's folder after the file it writes, which
    # would put the temporary name into the bytes, and the same model would not save the same.
    buffer = io.BytesIO()
    torch.save(policy, buffer)
    with atomic_path(path) as tmp, open(tmp, "wb") as f:
        f.write(buffer.getvalue())
    if history is not None:
        policy.history = history
    policy.train(mode)


def save_run(policy, history, folder, env_id):
    """The RUN_FILES of one training run, and its wall-clock columns in TIMINGS_FILE beside them."""
    model_file, metrics_file, curve_file = (os.path.join(folder, name) for name in RUN_FILES)
    save_model(policy, model_file)
    write_csv(metrics_file, [{k: v for k, v in m.items() if k not in TIMING_COLUMNS} for m in history])
    write_csv(os.path.join(folder, TIMINGS_FILE),
              [{"iteration": m["iteration"], **{k: m[k] for k in TIMING_COLUMNS}} for m in history])
    plot_curve([m["mean_return"] for m in history], curve_file,
               title=f"PPO on {env_id}", xlabel="training iteration",
               ylabel="mean return (last 100 episodes)", target=TARGETS.get(env_id))


def space_sizes(observation_space, action_space):
    """(state size, number of actions or action dimensions, discrete?) of an env's spaces,
    in the form of `ActorCritic.sizes()`."""
    discrete = isinstance(action_space, gym.spaces.Discrete)
    actions = int(action_space.n) if discrete else int(np.prod(action_space.shape))
    return int(np.prod(observation_space.shape)), actions, discrete


def sizes_text(state_size, actions, discrete):
    return f"a state of size {state_size} and {actions} {'discrete actions' if discrete else 'action dimensions'}"


def check_fits(model, env, what="the model"):
    """ValueError naming both shapes if `model` was made for other spaces than `env`'s."""
    if not isinstance(model, (ActorCritic, ContinuousActorCritic)):
        return  # a policy of someone else's making: nothing to read its sizes from
    wanted = space_sizes(env.observation_space, env.action_space)
    if model.sizes() != wanted:
        name = env.spec.id if env.spec is not None else "the env"
        raise ValueError(f"{what} is a policy for {sizes_text(*model.sizes())}, while {name} has "
                         f"{sizes_text(*wanted)}: it was trained on another env")


def load_model(path, env_id=None):
    """Load a model saved by `train`, in eval mode.

    Raises ValueError with one line that says what the file is, if it is not such a model:
    missing, not a torch save, cut short, holding something else than this project's policies,
    or (with env_id) a policy for another env's state and action sizes.
    """
    if not os.path.isfile(path):
        raise ValueError(f"no model at {path}")
    with open(path, "rb") as f:
        head = f.read(4)
    if head != b"PK\x03\x04":  # torch.save writes a zip archive
        kind = "a plain Python pickle" if head[:1] == b"\x80" else "neither a torch archive nor a pickle"
        raise ValueError(f"{path} is not a model saved by torch.save: it is {kind}")
    if not zipfile.is_zipfile(path):
        raise ValueError(f"{path} is cut short or damaged: {os.path.getsize(path):,} bytes of a torch "
                         "archive without its end")
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # torch's notes on pickle protocols are not the user's concern
            model = torch.load(path)
    except pickle.UnpicklingError as exc:
        # torch's weights_only unpickler refuses any class not registered in models.py.
        refused = re.search(r"GLOBAL ([\w.]+)", str(exc))
        what = refused.group(1) if refused else "objects of other classes"
        raise ValueError(f"{path} holds {what}, not one of this project's policies; only models that "
                         "ppo.py saved are loaded") from None
    except (RuntimeError, OSError, EOFError) as exc:  # a damaged archive
        raise ValueError(f"{path} is damaged: {exc.__class__.__name__}: {str(exc).splitlines()[0]}") from None
    if not isinstance(model, (ActorCritic, ContinuousActorCritic)):
        raise ValueError(f"{path} holds a {type(model).__name__}, not a whole policy as ppo.py saves one")
    if env_id is not None:
        probe = gym.make(env_id)
        check_fits(model, probe, what=path)
        probe.close()
    model.eval()
    return model


def load_hyperparameters(env_id, path=DEFAULT_CONFIG):
    """The `train` keyword arguments of env_id's block; ValueError with advice if unusable."""
    # Only someone reading the default file can be helped by pointing --config elsewhere.
    elsewhere = " or pass --config with another file" if os.path.abspath(path) == DEFAULT_CONFIG else ""
    try:
        with open(path) as f:
            config = yaml.safe_load(f)
    except OSError as exc:
        raise ValueError(f"cannot read {path}: {exc.strerror}") from None
    except yaml.YAMLError as exc:
        where = getattr(exc, "problem_mark", None)
        line = f" at line {where.line + 1}" if where else ""
        raise ValueError(f"{path} is not valid YAML{line}; fix the file{elsewhere}") from None
    if not isinstance(config, dict) or not isinstance(config.get(env_id), dict):
        blocks = sorted(k for k in (config or {}) if k != RESULTS_KEY) if isinstance(config, dict) else []
        raise ValueError(f"{path} has no block for {env_id} (it has: {', '.join(blocks) or 'none'}); "
                         f"add one{elsewhere}")
    block = dict(config[env_id])
    unknown = sorted(set(block) - set(HYPERPARAMETERS))
    if unknown:
        raise ValueError(f"{path}, block {env_id}: unknown hyperparameter(s) {', '.join(unknown)}; "
                         f"known: {', '.join(HYPERPARAMETERS)}")
    return block


# --- 6. The command line ----------------------------------------------------------------------

def _bool(text):
    if text.lower() in ("1", "true", "yes", "on"):
        return True
    if text.lower() in ("0", "false", "no", "off"):
        return False
    raise argparse.ArgumentTypeError(f"{text!r} is not true/false")


def _optional_float(text):
    return None if text.lower() == "none" else float(text)


def _int_tuple(text):
    return tuple(int(part) for part in text.split(","))


# Flags that override one value of the yaml block: (type, help).
HYPERPARAMETERS = {
    "epochs": (int, "training iterations (each collects num_steps x num_envs steps)"),
    "num_envs": (int, "environments stepped in lockstep by the SyncVectorEnv"),
    "gamma": (float, "discount factor"),
    "gae_lambda": (float, "GAE lambda"),
    "lr": (float, "Adam learning rate"),
    "num_steps": (int, "steps per env per iteration"),
    "minibatch_size": (int, "transitions per gradient step"),
    "clip_ratio": (float, "PPO clip range epsilon"),
    "ent_coef": (float, "entropy coefficient c2"),
    "vf_coef": (float, "value-loss coefficient c1"),
    "update_epochs": (int, "passes over each batch"),
    "seed": (int, "seed of python, numpy, torch and the envs"),
    "checkpoint": (_bool, "also save model_<iteration>.pt every 10 iterations (true/false)"),
    "max_grad_norm": (float, "gradient-norm clip"),
    "hidden_sizes": (_int_tuple, "hidden layer widths, comma separated, e.g. 64,64"),
    "anneal_lr": (_bool, "decay the learning rate linearly to 0 (true/false)"),
    "norm_adv": (_bool, "normalise advantages per minibatch (true/false)"),
    "obs_norm": (_bool, "running observation normalisation inside the model (true/false)"),
    "reward_scale": (_bool, "scale rewards by the running std of the return (true/false)"),
    "init_log_std": (float, "initial log-std of a Gaussian policy"),
    "target_kl": (_optional_float, "early-stop an iteration's epochs above this approx-KL (or none)"),
    "eval_every": (int, "evaluate on fresh episodes every this many iterations while the rolling training "
                        "mean is at eval_from, and at the last (0: never; the best evaluated policy is returned)"),
    "eval_episodes": (int, "episodes per evaluation during training"),
    "eval_from": (_optional_float, "rolling training mean at or above which an iteration is evaluated (none: the target)"),
    "stop_score": (_optional_float, "stop training at the first evaluation reaching this mean (or none)"),
    "confirm_stop": (_bool, "before stopping, evaluate on as many fresh episodes again; stop if both together "
                            "still reach stop_score (true/false)"),
}
assert set(HYPERPARAMETERS) <= set(inspect.signature(train).parameters)


def block_values(env_id, config):
    """(heading, {flag: what it overrides}) for --help: each flag's value in env_id's block, or
    train's default where the block leaves it out."""
    defaults = inspect.signature(train).parameters
    try:
        block = load_hyperparameters(env_id, config)
        heading = (f"hyperparameters: each flag overrides one value of the {env_id} block of "
                   f"{os.path.relpath(config)} (--env X --help shows X's)")
    except ValueError as exc:
        block, heading = {}, f"hyperparameters (the {env_id} block is unusable: {exc})"
    now = {name: f"{env_id} block: {block[name]}" if name in block else f"train's default: {defaults[name].default}"
           for name in HYPERPARAMETERS}
    return heading, now


def parse_args(argv):
    # --env and --config come first: the help of the hyperparameter flags shows that block's values.
    choice = argparse.ArgumentParser(add_help=False, formatter_class=HelpFormatter)
    choice.add_argument("--env", "--env_id", dest="env", default="CartPole-v0",
                        help="gymnasium env id (CartPole-v0, LunarLander-v2, Reacher-v4)")
    choice.add_argument("--config", default=DEFAULT_CONFIG,
                        help="yaml file with one block per env id (default: hyperparameters.yaml beside ppo.py)")
    chosen, _ = choice.parse_known_args(argv)
    heading, now = block_values(chosen.env, chosen.config)

    summary, usage, examples, _ = __doc__.split("\n\n", 3)
    parser = argparse.ArgumentParser(description=summary, epilog=f"{usage}\n\n{examples}", parents=[choice],
                                     formatter_class=HelpFormatter)
    parser.add_argument("--out", default=DEFAULT_OUT,
                        help="folder of <env>/model.pt, metrics.csv and learning_curve.png; training writes "
                             "there, so by default it replaces the committed model (the handout's place, where "
                             "the grader's train saves too)")
    parser.add_argument("--eval", action="store_true",
                        help="evaluate <out>/<env>/model.pt instead of training")
    parser.add_argument("--episodes", type=positive_int, default=100, help="evaluation episodes (with --eval)")
    parser.add_argument("--eval_seed", type=int, default=EVAL_SEED,
                        help="seed of the evaluation episodes, and the reset seed of the --gif episode")
    parser.add_argument("--gif", metavar="PATH",
                        help="with --eval: also save one whole episode as a GIF at PATH (default: no GIF)")
    parser.add_argument("--no_progress", action="store_true", help="no progress bar or progress lines")
    group = parser.add_argument_group(heading.replace("%", "%%"))
    for name, (kind, help_text) in HYPERPARAMETERS.items():
        group.add_argument(f"--{name}", type=kind, default=argparse.SUPPRESS,
                           help=f"{help_text} ({now[name]})".replace("%", "%%"))
    return parser.parse_args(argv)


def training_command(args):
    """The command that trains the model `--eval` looks for."""
    out = "" if args.out == DEFAULT_OUT else f" --out {args.out}"
    return f"python ppo.py --env {args.env}{out}"


def run_evaluation(args):
    try:
        model = load_model(os.path.join(args.out, args.env, "model.pt"), args.env)
    except ValueError as exc:
        raise ValueError(f"{exc}; to train one: {training_command(args)}") from None
    episodes = evaluate(model, args.env, args.episodes, args.eval_seed)
    totals = episodes.totals
    print(evaluation_summary(args.env, totals) + "; " + endings_summary(args.env, episodes))
    if args.gif:
        def act(obs):
            with torch.no_grad():
                return model.action_value(torch.as_tensor(obs, dtype=torch.float32))[0].numpy()
        total, steps = record_gif(args.env, act, args.gif, seed=args.eval_seed)
        print(f"recorded one whole episode (reset seed {args.eval_seed}, {steps} steps, total reward "
              f"{total:.1f}) to {args.gif}")
    target = TARGETS.get(args.env)
    return 0 if target is None or totals.mean() >= target else 1


def run_training(args):
    hyps = load_hyperparameters(args.env, args.config)
    hyps.update({name: getattr(args, name) for name in HYPERPARAMETERS if hasattr(args, name)})
    folder = os.path.join(args.out, args.env)
    note_overwrite([os.path.join(folder, name) for name in RUN_FILES])
    start = time.perf_counter()
    policy = train(env_id=args.env, save_dir=args.out, progress=not args.no_progress, **hyps)
    seconds = time.perf_counter() - start
    final = policy.history[-1]
    print(f"trained {args.env} in {seconds:.1f} s ({final['env_steps']} env steps); "
          f"last mean return {final['mean_return']:.1f}; saved {folder}/model.pt, metrics.csv, "
          f"learning_curve.png; evaluate with: python ppo.py --env {args.env} --eval")
    return 0


def main(argv=None):
    args = parse_args(argv)

    def body():
        check_env_id(args.env)
        return run_evaluation(args) if args.eval else run_training(args)
    return run_command(body, interrupted="interrupted; nothing was saved for this run")


if __name__ == "__main__":
    sys.exit(main())

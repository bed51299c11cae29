"""Where a PPO training's time goes, and what each speed lever of the trainer bought, one at a time.

    python -m tools.bench_levers                       # both parts on the LunarLander-v2 block
    python -m tools.bench_levers --part breakdown --env Reacher-v4

Part 1 (breakdown): the cost of one collection step (all num_envs envs) and of one gradient step
(one minibatch), taken apart: the simulator, the policy's forward pass, the buffer stores and the
rest; the minibatch gather, advantage normalisation, forward pass and loss, backward pass, gradient
clip and Adam step; then torch's profiler splits the forward and backward passes by operation.
Each figure is the median of 7 timed loops. The pinned figures are this process's; the unpinned
ones come from the same code in a fresh interpreter with CPU_PIN=off (see cpu_pin.py).

Part 2 (levers): each lever is switched back to what the trainer did before it, alone, and the
training's env steps/s (collection + update, of 8 iterations without evaluation, the first left
out as warm-up) compared with the trainer as it is. The two alternate within each repeat, and each
figure is the median over the repeats. The "before" versions live here, as the references the
levers are measured against:
  sampling      torch.multinomial on the probabilities, not the inverse CDF
  normaliser    the float32 mean and std recomputed from the float64 statistics at every call
  .item()       every loss term read out with .item() after every minibatch
  flat Adam     Adam and the gradient clip over each parameter tensor in turn
  torch.optim   torch.optim.Adam and torch.nn.utils.clip_grad_norm_ (its one-off import cost is
                timed apart, in fresh interpreters)
and one lever outside the trainer's loop:
  batched eval  the 100 evaluation episodes of the committed model run one env at a time, each
                to its end, instead of side by side: seconds per evaluation (the same reset
                seeds; the actions' random draws come in another order, so the means differ a
                little)
"""
import cpu_pin  # noqa: F401  (first: pins the CPU code paths before numpy and torch load)
import argparse
import collections
import os
import statistics
import subprocess
import sys
import time
from unittest import mock

import gymnasium as gym
import numpy as np
import torch

import models
import ppo
from common import HelpFormatter, positive_int
from experiments import ROOT, TRAIN_DEFAULTS, block_config
from plan import TARGETS

LOOPS = 7  # timed loops per figure of the breakdown


def median_us(fn, calls):
    """Median over LOOPS loops of `calls` calls of fn, in microseconds per call, after a warm-up."""
    for _ in range(max(calls // 10, 2)):
        fn()
    times = []
    for _ in range(LOOPS):
        start = time.perf_counter()
        for _ in range(calls):
            fn()
        times.append((time.perf_counter() - start) / calls * 1e6)
    return statistics.median(times)


# --- part 1: the breakdown -------------------------------------------------------------------

def full_block(env_id):
    """env_id's block with ppo.train's defaults for what it leaves out."""
    return {**TRAIN_DEFAULTS, **block_config(env_id)}


def breakdown(env_id):
    """{name: microseconds} of one collection step and one gradient step of env_id's block."""
    config = full_block(env_id)
    torch.set_num_threads(1)  # as ppo.train runs
    torch.manual_seed(0)
    num_envs, num_steps, minibatch = config["num_envs"], config["num_steps"], config["minibatch_size"]
    envs, policy, optimizer, buffer, episodes, reward_scaler = ppo.make_stages(
        env_id, num_envs, num_steps, config["lr"], config["gamma"], config["hidden_sizes"], config["obs_norm"],
        config["init_log_std"], config["reward_scale"])
    discrete = isinstance(envs.single_action_space, gym.spaces.Discrete)
    obs_shape, act_shape = envs.single_observation_space.shape, envs.single_action_space.shape
    next_obs, _ = envs.reset(seed=0)
    costs = {}

    # Collection: one rollout of the block's length, its envs.step timed from inside.
    env_seconds = [0.0]
    step = envs.step

    def timed_step(actions):
        start = time.perf_counter()
        result = step(actions)
        env_seconds[0] += time.perf_counter() - start
        return result

    envs.step = timed_step
    rollouts = []
    for _ in range(LOOPS):
        env_seconds[0] = 0.0
        start = time.perf_counter()
        next_obs = ppo.collect_rollout(policy, envs, next_obs, buffer, episodes, config["gamma"], reward_scaler)
        rollouts.append(((time.perf_counter() - start) / num_steps * 1e6, env_seconds[0] / num_steps * 1e6))
    envs.step = step
    costs["collection step"] = statistics.median(r[0] for r in rollouts)
    costs["  envs.step (the simulator)"] = statistics.median(r[1] for r in rollouts)
    obs = torch.as_tensor(next_obs, dtype=torch.float32)
    with torch.no_grad():
        costs["  policy.action_value"] = median_us(lambda: policy.action_value(obs), 500)
        action, logprob, _, value = policy.action_value(obs)

    def store():
        buffer.states[0], buffer.actions[0], buffer.logprobs[0], buffer.values[0] = obs, action, logprob, value

    costs["  buffer stores"] = median_us(store, 500)
    costs["  the rest (tensor conversions, episode and reward bookkeeping)"] = (
        costs["collection step"] - costs["  envs.step (the simulator)"] - costs["  policy.action_value"]
        - costs["  buffer stores"])

    # Update: one minibatch of the block's size from a batch of random states.
    batch_size = num_steps * num_envs
    batch = {"states": torch.randn((batch_size,) + obs_shape),
             "actions": (torch.randint(0, envs.single_action_space.n, (batch_size,)) if discrete
                         else torch.randn((batch_size,) + act_shape)),
             "logprobs": -torch.rand(batch_size), "advantages": torch.randn(batch_size),
             "returns": torch.randn(batch_size)}
    idx = torch.randperm(batch_size)[:minibatch]
    mb = {name: tensor[idx] for name, tensor in batch.items()}
    args = (config["clip_ratio"], config["ent_coef"], config["vf_coef"])

    def loss():
        return ppo.ppo_loss_terms(policy, mb["states"], mb["actions"], mb["advantages"], mb["logprobs"],
                                  mb["returns"], *args)["loss"]

    def forward_backward():
        optimizer.zero_grad()
        loss().backward()

    def normalise():
        a = mb["advantages"]
        return (a - a.mean()) / (a.std() + 1e-8)

    update = {"  minibatch gather": median_us(lambda: {name: t[idx] for name, t in batch.items()}, 300),
              "  advantage normalisation": median_us(normalise, 300),
              "  forward pass and loss": median_us(loss, 300)}
    update["  backward pass"] = median_us(forward_backward, 300) - update["  forward pass and loss"]
    update["  gradient clip"] = median_us(lambda: optimizer.clip_grad_norm(0.5), 300)
    update["  Adam step"] = median_us(optimizer.step, 300)
    costs["gradient step"] = sum(update.values())
    costs.update(update)

    # The forward and backward passes by operation.
    with torch.profiler.profile(activities=[torch.profiler.ProfilerActivity.CPU]) as profiler:
        for _ in range(100):
            forward_backward()
    by_op = collections.Counter()
    for event in profiler.key_averages():
        name = {"aten::mm": "matrix products", "aten::addmm": "matrix products", "aten::tanh": "tanh",
                "aten::tanh_backward": "tanh backward"}.get(event.key, "everything else")
        by_op[name] += event.self_cpu_time_total / 100
    for name in ("matrix products", "tanh", "tanh backward", "everything else"):
        costs[f"  of forward + backward: {name}"] = by_op[name]
    envs.close()
    return costs


BREAKDOWN_CHILD = "from tools import bench_levers; import json; print(json.dumps(bench_levers.breakdown({env!r})))"


def print_breakdown(env_id):
    import json
    config = full_block(env_id)
    pinned = breakdown(env_id)
    child_env = {**{k: v for k, v in os.environ.items() if k not in cpu_pin.PINS}, "CPU_PIN": "off"}
    out = subprocess.run([sys.executable, "-c", BREAKDOWN_CHILD.format(env=env_id)], env=child_env, cwd=ROOT,
                         capture_output=True, text=True, check=True).stdout
    unpinned = json.loads(out.strip().splitlines()[-1])
    print(f"part 1: {env_id} block, {config['num_envs']} envs, minibatch {config['minibatch_size']}: "
          f"microseconds, median of {LOOPS} loops")
    print(f"  {'':<66} {'pinned':>8} {'unpinned':>9}")
    for name, value in pinned.items():
        print(f"  {name:<66} {value:8.0f} {unpinned[name]:9.0f}")
    steps = config["num_steps"]
    batch = steps * config["num_envs"]
    updates = config["update_epochs"] * -(-batch // config["minibatch_size"])
    for label, costs in (("pinned", pinned), ("unpinned", unpinned)):
        collect = costs["collection step"] * steps / 1e6
        simulator = costs["  envs.step (the simulator)"] * steps / 1e6
        update = costs["gradient step"] * updates / 1e6
        print(f"  {label}: an iteration is {steps} collection steps ({collect:.3f} s, {simulator:.3f} s of it "
              f"the simulator) and {updates} gradient steps ({update:.3f} s): "
              f"{(collect + update) / simulator:.2f}x the simulator alone")


# --- part 2: the levers ----------------------------------------------------------------------

def multinomial_sample(self, log_probs):
    return torch.multinomial(log_probs.exp(), 1).squeeze(-1)


def per_call_normaliser(self, x):
    mean, std = self.mean.float(), torch.sqrt(self.var + self.eps).float()
    return torch.clamp((x - mean) / std, -self.clip, self.clip)


LOSS_TERMS = ppo.ppo_loss_terms


def loss_terms_read_every_minibatch(*args, **kwargs):
    terms = LOSS_TERMS(*args, **kwargs)
    return {name: term if name == "loss" else torch.tensor(term.item()) for name, term in terms.items()}


class PerTensorAdam:
    """Adam and the gradient clip of ppo.Adam, one parameter tensor at a time."""

    def __init__(self, params, lr, betas=(0.9, 0.999), eps=1e-8):
        self.params = list(params)
        self.lr, self.betas, self.eps, self.t = lr, betas, eps, 0
        self.m = [torch.zeros_like(p) for p in self.params]
        self.v = [torch.zeros_like(p) for p in self.params]

    def zero_grad(self):
        for p in self.params:
            p.grad = None

    def clip_grad_norm(self, max_norm):
        return torch.nn.utils.clip_grad_norm_(self.params, max_norm)

    @torch.no_grad()
    def step(self):
        self.t += 1
        b1, b2 = self.betas
        bias1, bias2 = 1 - b1**self.t, 1 - b2**self.t
        for p, m, v in zip(self.params, self.m, self.v):
            m.mul_(b1).add_(p.grad, alpha=1 - b1)
            v.mul_(b2).addcmul_(p.grad, p.grad, value=1 - b2)
            p.addcdiv_(m, (v / bias2).sqrt_().add_(self.eps), value=-self.lr / bias1)


class TorchAdam:
    """torch.optim.Adam with torch.nn.utils.clip_grad_norm_, in ppo.Adam's interface."""

    def __init__(self, params, lr, eps):
        self.params = list(params)
        self.optimizer = torch.optim.Adam(self.params, lr=lr, eps=eps)

    @property
    def lr(self):
        return self.optimizer.param_groups[0]["lr"]

    @lr.setter
    def lr(self, value):
        self.optimizer.param_groups[0]["lr"] = value

    def zero_grad(self):
        self.optimizer.zero_grad()

    def clip_grad_norm(self, max_norm):
        return torch.nn.utils.clip_grad_norm_(self.params, max_norm)

    def step(self):
        self.optimizer.step()


def without(lever):
    """A context in which the trainer runs as it did before `lever`."""
    if lever == "sampling":
        return mock.patch.object(models.ActorCritic, "sample", multinomial_sample)
    if lever == "normaliser":
        return mock.patch.object(models.ObservationNormalizer, "forward", per_call_normaliser)
    if lever == ".item()":
        return mock.patch.object(ppo, "ppo_loss_terms", loss_terms_read_every_minibatch)
    if lever == "flat Adam":
        return mock.patch.object(ppo, "Adam", PerTensorAdam)
    if lever == "torch.optim":
        return mock.patch.object(ppo, "Adam", TorchAdam)
    raise ValueError(lever)


TRAINER_LEVERS = ("sampling", "normaliser", ".item()", "flat Adam", "torch.optim")


def training_rate(env_id, config, seed):
    policy = ppo.train(env_id=env_id, **{**config, "epochs": 8, "eval_every": 0, "stop_score": None,
                                         "confirm_stop": False, "seed": seed}, save_dir=None, progress=False)
    return statistics.median(m["steps_per_s"] for m in policy.history[1:])


def evaluation_seconds(env_id, batched):
    model = ppo.load_model(os.path.join(ROOT, ppo.DEFAULT_OUT, env_id, "model.pt"), env_id)
    envs = [ppo.make_env(env_id)() for _ in range(100)]
    seeds = np.random.default_rng(0).integers(2**31, size=100)
    torch.manual_seed(0)
    start = time.perf_counter()
    if batched:
        totals = ppo.run_episodes(model, envs, seeds).totals
    else:
        totals = np.concatenate([ppo.run_episodes(model, [env], [seed]).totals for env, seed in zip(envs, seeds)])
    seconds = time.perf_counter() - start
    for env in envs:
        env.close()
    return seconds, float(totals.mean())


FIRST_ADAM = "import time, torch; start = time.perf_counter(); torch.optim.Adam([torch.zeros(1, requires_grad=True)]); print(time.perf_counter() - start)"


def print_levers(env_id, repeats):
    config = block_config(env_id)
    print(f"part 2: {env_id} block, env steps/s of training (8 iterations, no evaluation), median of {repeats}")
    rates = {lever: ([], []) for lever in TRAINER_LEVERS}
    for repeat in range(repeats):
        for lever in TRAINER_LEVERS:
            with without(lever):
                rates[lever][0].append(training_rate(env_id, config, repeat))
            rates[lever][1].append(training_rate(env_id, config, repeat))
        print(f"  repeat {repeat + 1}/{repeats} done", flush=True)
    print(f"  {'lever':<14} {'before':>8} {'after':>8} {'change':>8}")
    for lever in TRAINER_LEVERS:
        before, after = (statistics.median(r) for r in rates[lever])
        print(f"  {lever:<14} {before:8.0f} {after:8.0f} {after / before - 1:+8.1%}")
    imports = [float(subprocess.run([sys.executable, "-c", FIRST_ADAM], capture_output=True, text=True,
                                    check=True).stdout) for _ in range(repeats)]
    print(f"  torch.optim's first optimiser in a process: {statistics.median(imports):.2f} s (median of "
          f"{repeats} fresh interpreters), once per training")
    one, batched = [], []
    for _ in range(repeats):
        one.append(evaluation_seconds(env_id, batched=False))
        batched.append(evaluation_seconds(env_id, batched=True))
    before, after = statistics.median(s for s, _ in one), statistics.median(s for s, _ in batched)
    print(f"  {'batched eval':<14} {before:7.2f}s {after:7.2f}s {after / before - 1:+8.1%}   (100 episodes of the "
          f"committed model, the same reset seeds; mean {one[0][1]:.2f} one at a time, {batched[0][1]:.2f} batched)")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], formatter_class=HelpFormatter)
    parser.add_argument("--env", default="LunarLander-v2", choices=sorted(TARGETS), help="whose block to measure")
    parser.add_argument("--part", choices=["breakdown", "levers", "both"], default="both", help="which part to run")
    parser.add_argument("--repeats", type=positive_int, default=3, help="repeats of part 2 (median)")
    args = parser.parse_args(argv)
    if args.part in ("breakdown", "both"):
        print_breakdown(args.env)
    if args.part in ("levers", "both"):
        print_levers(args.env, args.repeats)
    return 0


if __name__ == "__main__":
    sys.exit(main())

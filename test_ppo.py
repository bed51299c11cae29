"""Tests of the PPO pieces against independent references, and acceptance runs.

    python -m pytest -q test_ppo.py                                          # everything
    python test_ppo.py --env_id CartPole-v0 --path hyperparameters.yaml      # the course's form

References are explicit loops and hand-written formulas (or torch.distributions), never this
code's own earlier output.
"""
import argparse
import copy
import io
import math
import os
import pickle
import subprocess
import sys

import gymnasium as gym
import numpy as np
import pytest
import torch
import yaml

import ppo
from common import read_csv
from models import ActorCritic, ContinuousActorCritic

HERE = os.path.dirname(os.path.abspath(__file__))


# --- GAE -------------------------------------------------------------------------------------

def reference_gae(rewards, values, dones, gamma, lam):
    """A_t = sum_l (gamma lam)^l delta_{t+l}, summed forward until an episode end cuts it."""
    num_steps, num_envs = rewards.shape
    advantages = np.zeros((num_steps, num_envs))
    for env in range(num_envs):
        for t in range(num_steps):
            total, weight = 0.0, 1.0
            for k in range(t, num_steps):
                next_value = 0.0 if dones[k, env] else values[k + 1, env]
                delta = rewards[k, env] + gamma * next_value - values[k, env]
                total += weight * delta
                if dones[k, env]:
                    break
                weight *= gamma * lam
            advantages[t, env] = total
    return advantages, advantages + values[:-1]


def run_gae(rewards, values, dones, gamma, lam):
    adv, ret = ppo.compute_gae_returns(torch.tensor(rewards, dtype=torch.float64),
                                       torch.tensor(values, dtype=torch.float64),
                                       torch.tensor(dones, dtype=torch.float64), gamma, lam)
    return adv.numpy(), ret.numpy()


@pytest.mark.parametrize("done_rate", [0.0, 0.2, 1.0])
@pytest.mark.parametrize("gamma,lam", [(0.99, 0.95), (0.9, 0.5), (1.0, 1.0), (0.99, 0.0)])
def test_gae_matches_forward_sum(done_rate, gamma, lam):
    rng = np.random.default_rng(0)
    rewards = rng.normal(size=(12, 3))
    values = rng.normal(size=(13, 3))
    dones = (rng.random((12, 3)) < done_rate).astype(float)
    adv, ret = run_gae(rewards, values, dones, gamma, lam)
    ref_adv, ref_ret = reference_gae(rewards, values, dones, gamma, lam)
    np.testing.assert_allclose(adv, ref_adv, atol=1e-10)
    np.testing.assert_allclose(ret, ref_ret, atol=1e-10)


def test_gae_lambda_one_gives_reward_to_go_plus_bootstrap():
    rewards = np.array([[1.0], [2.0], [3.0], [4.0], [5.0]])
    values = np.array([[0.3], [0.1], [-0.2], [0.7], [0.5], [10.0]])
    dones = np.array([[0.0], [1.0], [0.0], [0.0], [0.0]])
    _, ret = run_gae(rewards, values, dones, 1.0, 1.0)
    # Episode 1 ends after step 1; episode 2 is cut by the rollout and bootstrapped with V = 10.
    np.testing.assert_allclose(ret[:, 0], [1 + 2, 2, 3 + 4 + 5 + 10, 4 + 5 + 10, 5 + 10])


def test_gae_lambda_zero_is_one_step_td():
    rng = np.random.default_rng(1)
    rewards, values = rng.normal(size=(6, 2)), rng.normal(size=(7, 2))
    dones = np.array([[0, 1], [1, 0], [0, 0], [1, 1], [0, 0], [0, 1]], dtype=float)
    adv, ret = run_gae(rewards, values, dones, 0.9, 0.0)
    td_target = rewards + 0.9 * values[1:] * (1 - dones)
    np.testing.assert_allclose(ret, td_target, atol=1e-12)
    np.testing.assert_allclose(adv, td_target - values[:-1], atol=1e-12)


def test_gae_rejects_values_without_bootstrap_row():
    with pytest.raises(ValueError, match="values"):
        ppo.compute_gae_returns(torch.zeros(4, 2), torch.zeros(4, 2), torch.zeros(4, 2), 0.99, 0.95)


# --- the clipped loss ------------------------------------------------------------------------

class FixedAgent(torch.nn.Module):
    """An 'agent' whose action_value returns given log-probs, entropies and values."""

    def __init__(self, logprobs, entropy, values):
        super().__init__()
        self.logprobs = torch.nn.Parameter(torch.tensor(logprobs))
        self.entropy, self.values = torch.tensor(entropy), torch.tensor(values)

    def action_value(self, states, actions):
        return actions, self.logprobs, self.entropy, self.values


def test_ppo_loss_matches_hand_formula():
    # ratios 0.5 and 1.6 fall outside [0.8, 1.2] on either side, 1.1 inside; both signs of A.
    ratios = [0.5, 0.5, 1.6, 1.6, 1.1, 1.1]
    advantages = [1.0, -2.0, 3.0, -1.5, 0.7, -0.4]
    old_logprobs = [-1.0, -0.5, -2.0, -1.2, -0.3, -0.9]
    new_logprobs = [o + math.log(r) for o, r in zip(old_logprobs, ratios)]
    values, returns = [0.5, 1.0, -1.0, 2.0, 0.0, 0.3], [1.0, 0.0, 0.5, 2.5, -1.0, 0.3]
    entropy = [0.6, 0.5, 0.4, 0.3, 0.2, 0.1]
    clip, c1, c2 = 0.2, 0.5, 0.01

    surrogate = []
    for r, a in zip(ratios, advantages):
        clipped = min(max(r, 1 - clip), 1 + clip)
        surrogate.append(min(r * a, clipped * a))
    expected = (-sum(surrogate) / 6
                + c1 * sum((v - R) ** 2 for v, R in zip(values, returns)) / 6
                - c2 * sum(entropy) / 6)

    agent = FixedAgent(new_logprobs, entropy, values)
    loss = ppo.ppo_loss(agent, torch.zeros(6, 1), torch.zeros(6), torch.tensor(advantages),
                        torch.tensor(old_logprobs), torch.tensor(returns), clip, c2, c1)
    assert loss.shape == ()
    assert loss.item() == pytest.approx(expected, abs=1e-6)

    # The clipped side carries no gradient: only samples where min() picks r*A move log pi.
    loss.backward()
    moved = agent.logprobs.grad.abs() > 0
    unclipped = [r * a <= min(max(r, 1 - clip), 1 + clip) * a for r, a in zip(ratios, advantages)]
    assert moved.tolist() == unclipped


# --- models ----------------------------------------------------------------------------------

def test_discrete_log_probs_and_entropy():
    torch.manual_seed(0)
    model = ActorCritic(4, 3)
    for layer in model.actor:  # larger weights so the distribution is far from uniform
        if isinstance(layer, torch.nn.Linear):
            torch.nn.init.normal_(layer.weight, std=1.0)
    states = torch.randn(5, 4)
    logp = torch.stack([model.action_value(states, torch.full((5,), a))[1] for a in range(3)], 1)
    np.testing.assert_allclose(logp.exp().sum(1).detach().numpy(), 1.0, atol=1e-6)

    logits = model.actor(states).detach().numpy().astype(np.float64)
    probs = np.exp(logits) / np.exp(logits).sum(1, keepdims=True)
    np.testing.assert_allclose(logp.exp().detach().numpy(), probs, atol=1e-6)
    _, _, entropy, _ = model.action_value(states)
    np.testing.assert_allclose(entropy.detach().numpy(), -(probs * np.log(probs)).sum(1), atol=1e-5)


def test_discrete_sampling_follows_the_probabilities():
    torch.manual_seed(0)
    model = ActorCritic(2, 3)
    torch.nn.init.normal_(model.actor[-1].weight, std=2.0)
    state = torch.tensor([0.5, -1.0])
    counts = np.bincount([int(model.action_value(state)[0]) for _ in range(6000)], minlength=3)
    logits = model.actor(state).detach().numpy().astype(np.float64)
    probs = np.exp(logits) / np.exp(logits).sum()
    np.testing.assert_allclose(counts / 6000, probs, atol=0.03)
    # A batch of the same state: one draw per row, with the same frequencies.
    batch_counts = np.bincount(model.action_value(state.expand(6000, 2))[0].numpy(), minlength=3)
    np.testing.assert_allclose(batch_counts / 6000, probs, atol=0.03)


@pytest.mark.parametrize("make", [lambda: ActorCritic(4, 2), lambda: ContinuousActorCritic(4, 2)])
def test_critic_gets_gradients_through_action_value(make):
    model = make()
    _, _, _, value = model.action_value(torch.randn(8, 4))
    value.sum().backward()
    assert all(p.grad is not None and p.grad.abs().sum() > 0 for p in model.critic.parameters())


def test_continuous_log_prob_entropy_and_round_trip():
    torch.manual_seed(0)
    model = ContinuousActorCritic(5, 3, init_log_std=-0.5)
    with torch.no_grad():
        model.log_std.copy_(torch.tensor([-0.5, 0.2, -1.0]))
    states, actions = torch.randn(7, 5), torch.randn(7, 3) * 2
    out_action, log_prob, entropy, _ = model.action_value(states, actions)
    assert torch.equal(out_action, actions)

    mean = model.actor_mean(states)
    reference = torch.distributions.Normal(mean, model.log_std.exp())
    np.testing.assert_allclose(log_prob.detach().numpy(), reference.log_prob(actions).sum(1).detach().numpy(), atol=1e-5)
    np.testing.assert_allclose(entropy.detach().numpy(), reference.entropy().sum(1).detach().numpy(), atol=1e-5)
    assert torch.allclose(entropy, entropy[0].expand(7))  # state-independent std


def test_continuous_training_samples_raw_and_eval_clips():
    torch.manual_seed(0)
    model = ContinuousActorCritic(3, 2, init_log_std=1.5)  # std ~4.5: most samples exceed [-1, 1]
    states = torch.zeros(500, 3)
    raw = model.action_value(states)[0]
    assert raw.abs().max() > 1.5
    model.eval()
    clipped = model.action_value(states)[0]
    assert clipped.min() >= -1 and clipped.max() <= 1


def test_single_state_shapes():
    for model, action_shape in [(ActorCritic(4, 2), ()), (ContinuousActorCritic(4, 2), (2,))]:
        action, log_prob, entropy, value = model.action_value(torch.zeros(4))
        assert action.shape == action_shape
        assert log_prob.shape == entropy.shape == value.shape == model.value(torch.zeros(4)).shape == ()


def test_observation_normalizer_matches_numpy():
    model = ActorCritic(3, 2, obs_norm=True)
    rng = np.random.default_rng(0)
    batches = [rng.normal(loc=5, scale=3, size=(n, 3)) for n in (10, 37, 100)]
    for batch in batches:
        model.update_obs_norm(torch.tensor(batch))
    data = np.concatenate(batches)
    np.testing.assert_allclose(model.obs_norm.mean.numpy(), data.mean(0), rtol=1e-5)
    np.testing.assert_allclose(model.obs_norm.var.numpy(), data.var(0), rtol=1e-4)
    x = rng.normal(loc=5, scale=3, size=(4, 3))
    expected = np.clip((x - data.mean(0)) / np.sqrt(data.var(0) + 1e-8), -10, 10)
    normalised = model.obs_norm(torch.tensor(x, dtype=torch.float32))
    np.testing.assert_allclose(normalised.numpy(), expected, rtol=1e-5, atol=1e-5)
    # A policy restored from a state dict normalises with the restored statistics.
    fresh = ActorCritic(3, 2, obs_norm=True)
    fresh.load_state_dict(model.state_dict())
    assert torch.equal(fresh.obs_norm(torch.tensor(x, dtype=torch.float32)), normalised)


def test_endings_summary_counts_time_limits_landings_and_crashes():
    episodes = ppo.Episodes(np.zeros(4), np.ones(4), np.array([True, False, False, False]),
                            np.array([100.0, 100.0, -100.0, 3.0]))
    assert ppo.endings_summary("LunarLander-v2", episodes) == (
        "1 ended by the time limit, 1 came to rest (+100), 1 crashed or left the screen (-100)")
    assert ppo.endings_summary("CartPole-v0", episodes) == "1 ended by the time limit"


def test_trainer_folds_every_collected_state_into_the_normaliser():
    policy = ppo.train(env_id="CartPole-v0", epochs=3, num_envs=2, num_steps=32, minibatch_size=32,
                       obs_norm=True, seed=1, save_dir=None, progress=False)
    assert policy.obs_norm.count.item() == pytest.approx(1e-4 + 3 * 2 * 32)
    assert policy.obs_norm.mean.abs().sum() > 0


# --- episode ends in the trainer -------------------------------------------------------------

class ConstantRewardEnv(gym.Env):
    """Reward 1 every step, one constant observation; it never terminates on its own unless
    `terminate_after` is set. With a time limit (truncation) the true value is 1 / (1 - gamma)."""

    observation_space = gym.spaces.Box(-1.0, 1.0, (1,), np.float32)
    action_space = gym.spaces.Discrete(2)

    def __init__(self, terminate_after=None):
        self.terminate_after, self.t = terminate_after, 0

    def reset(self, seed=None, options=None):
        super().reset(seed=seed)
        self.t = 0
        return np.zeros(1, np.float32), {}

    def step(self, action):
        self.t += 1
        terminated = self.terminate_after is not None and self.t >= self.terminate_after
        return np.zeros(1, np.float32), 1.0, terminated, False, {}


gym.register("ConstantRewardTruncated-v0", entry_point=ConstantRewardEnv, max_episode_steps=5)
gym.register("ConstantRewardTerminated-v0", entry_point=ConstantRewardEnv, kwargs={"terminate_after": 5})


def learned_value(env_id, gamma):
    policy = ppo.train(env_id=env_id, epochs=40, num_envs=2, gamma=gamma, gae_lambda=1.0, lr=0.02,
                       num_steps=50, minibatch_size=100, update_epochs=4, ent_coef=0.0, vf_coef=1.0,
                       max_grad_norm=10.0, seed=0, save_dir=None, progress=False)
    return policy.value(torch.zeros(1)).item()


def test_truncation_is_bootstrapped_and_termination_is_not():
    gamma = 0.9
    # Truncated every 5 steps, the return goes on forever: V = 1 / (1 - gamma) = 10.
    assert learned_value("ConstantRewardTruncated-v0", gamma) == pytest.approx(1 / (1 - gamma), rel=0.05)
    # Terminated after 5 steps, the one observation's value is the mean over the 5 steps of
    # the discounted reward-to-go: (1/5) sum_k (1 - gamma^k) / (1 - gamma), k = 1..5.
    expected = np.mean([(1 - gamma**k) / (1 - gamma) for k in range(1, 6)])
    assert learned_value("ConstantRewardTerminated-v0", gamma) == pytest.approx(expected, rel=0.05)


# --- the trainer's stages, each alone ------------------------------------------------------------

def rollout_on(env_id, num_steps, num_envs=2, gamma=0.9, reward_scaler=None, seed=0):
    envs = gym.vector.SyncVectorEnv([ppo.make_env(env_id) for _ in range(num_envs)])
    torch.manual_seed(seed)
    policy = ppo.make_policy(envs)
    with torch.no_grad():
        policy.critic[-1].bias.fill_(0.7)  # a fresh critic says 0 at a zero observation: too easy to miss
    buffer = ppo.RolloutBuffer(num_steps, num_envs, envs.single_observation_space.shape,
                               envs.single_action_space.shape, True)
    episodes = ppo.EpisodeTracker(num_envs)
    next_obs, _ = envs.reset(seed=seed)
    next_obs = ppo.collect_rollout(policy, envs, next_obs, buffer, episodes, gamma, reward_scaler)
    return policy, buffer, episodes, next_obs


def test_collect_rollout_bootstraps_truncations_and_the_last_state():
    gamma = 0.9
    policy, buffer, episodes, next_obs = rollout_on("ConstantRewardTruncated-v0", num_steps=12, gamma=gamma)
    v = policy.value(torch.zeros(1)).item()  # the env's one observation
    assert v == pytest.approx(0.7)
    # Episodes are cut by the time limit after steps 4 and 9: reward 1 + gamma V there, 1 elsewhere.
    expected = np.ones((12, 2))
    expected[[4, 9]] += gamma * v
    np.testing.assert_allclose(buffer.rewards.numpy(), expected, rtol=1e-6)
    assert buffer.dones[:, 0].nonzero().flatten().tolist() == [4, 9]
    np.testing.assert_allclose(buffer.values[-1].numpy(), [v, v], rtol=1e-6)  # the bootstrap row
    np.testing.assert_allclose(buffer.values[:-1].numpy(), np.full((12, 2), v), rtol=1e-6)
    assert episodes.ended == 4 and list(episodes.recent) == [5.0] * 4


def test_collect_rollout_stores_what_it_saw_and_did():
    policy, buffer, _, next_obs = rollout_on("CartPole-v0", num_steps=6, seed=3)
    # Replay the stored actions on fresh envs with the same seeds: the same observations follow.
    envs = [gym.make("CartPole-v0") for _ in range(2)]
    obs = [env.reset(seed=3 + i)[0] for i, env in enumerate(envs)]
    for t in range(6):
        for i, env in enumerate(envs):
            np.testing.assert_allclose(buffer.states[t, i].numpy(), obs[i], rtol=1e-6)
            obs[i], _, terminated, truncated, _ = env.step(int(buffer.actions[t, i]))
            assert not (terminated or truncated)
    np.testing.assert_allclose(next_obs, np.stack(obs), rtol=1e-6)
    _, logprobs, _, values = policy.action_value(buffer.states.reshape(-1, 4), buffer.actions.reshape(-1))
    torch.testing.assert_close(buffer.logprobs.reshape(-1), logprobs.detach())
    torch.testing.assert_close(buffer.values[:-1].reshape(-1), values.detach())


def test_reward_scaler_divides_by_the_std_of_the_discounted_return():
    gamma = 0.9
    scaler = ppo.RewardScaler(num_envs=1, gamma=gamma)
    rewards, returns, discounted = [1.0, 2.0, -1.0, 0.5, 3.0], [], 0.0
    for r in rewards:
        discounted = gamma * discounted + r
        returns.append(discounted)
        scaled = scaler(np.array([r]), np.array([False]))
        # RunningMeanStd starts as a pseudo-sample of weight 1e-4 with mean 0 and variance 1: the
        # variance of the returns so far pooled with it, in closed form.
        x, prior = np.array(returns), 1e-4
        mean = x.sum() / (len(x) + prior)
        var = (((x - mean) ** 2).sum() + prior * (1 + mean**2)) / (len(x) + prior)
        np.testing.assert_allclose(scaled, [r / np.sqrt(var + 1e-8)], rtol=1e-6)


def reference_update(policy, batch, update_epochs, minibatch_size, clip_ratio, ent_coef, vf_coef, max_grad_norm):
    """update_policy written as the loops the handout describes, with torch.optim.Adam."""
    optimizer = torch.optim.Adam(policy.parameters(), lr=1e-3, eps=1e-5)
    n = len(batch["returns"])
    for _ in range(update_epochs):
        order = torch.randperm(n)
        for begin in range(0, n, minibatch_size):
            idx = order[begin:begin + minibatch_size]
            adv = batch["advantages"][idx]
            adv = (adv - adv.mean()) / (adv.std() + 1e-8)
            loss = ppo.ppo_loss(policy, batch["states"][idx], batch["actions"][idx], adv,
                                batch["logprobs"][idx], batch["returns"][idx], clip_ratio, ent_coef, vf_coef)
            optimizer.zero_grad()
            loss.backward()
            torch.nn.utils.clip_grad_norm_(policy.parameters(), max_grad_norm)
            optimizer.step()


def test_update_policy_takes_the_clipped_adam_steps_of_the_loss():
    torch.manual_seed(0)
    policy = ActorCritic(4, 2)
    states, actions = torch.randn(12, 4), torch.randint(0, 2, (12,))
    with torch.no_grad():
        _, logprobs, _, values = policy.action_value(states, actions)
    batch = {"states": states, "actions": actions, "logprobs": logprobs + 0.1 * torch.randn(12),
             "advantages": torch.randn(12), "returns": values + torch.randn(12), "values": values}
    reference = copy.deepcopy(policy)
    args = dict(update_epochs=3, minibatch_size=5, clip_ratio=0.2, ent_coef=0.01, vf_coef=0.5, max_grad_norm=0.3)
    torch.manual_seed(1)
    stats = ppo.update_policy(policy, ppo.Adam(policy.parameters(), lr=1e-3, eps=1e-5), batch, **args)
    torch.manual_seed(1)
    reference_update(reference, batch, **args)
    for ours, theirs in zip(policy.parameters(), reference.parameters()):
        torch.testing.assert_close(ours, theirs, rtol=1e-5, atol=1e-6)
    assert set(stats) == {"policy_loss", "value_loss", "entropy", "approx_kl", "clip_fraction"}


# --- the optimiser ---------------------------------------------------------------------------

def test_adam_matches_torch_optim_adam():
    torch.manual_seed(0)
    ours, reference = torch.nn.Linear(3, 2), torch.nn.Linear(3, 2)
    reference.load_state_dict(ours.state_dict())
    adam = ppo.Adam(ours.parameters(), lr=0.01, eps=1e-5)
    torch_adam = torch.optim.Adam(reference.parameters(), lr=0.01, eps=1e-5)
    for step in range(20):
        x = torch.randn(8, 3)
        for model, optimizer in ((ours, adam), (reference, torch_adam)):
            optimizer.zero_grad()
            (model(x) ** 2).mean().backward()
            optimizer.step()
        adam.lr = torch_adam.param_groups[0]["lr"] = 0.01 * (1 - step / 20)  # as anneal_lr changes it
    for a, b in zip(ours.parameters(), reference.parameters()):
        torch.testing.assert_close(a, b, rtol=1e-5, atol=1e-6)


def test_adam_clip_matches_torch_clip_grad_norm_and_keeps_gradients_in_its_buffer():
    torch.manual_seed(0)
    ours = ContinuousActorCritic(3, 2, hidden_sizes=(5,))
    reference = copy.deepcopy(ours)
    adam = ppo.Adam(ours.parameters(), lr=0.01)
    x, a = torch.randn(6, 3), torch.randn(6, 2)
    for max_norm in (1e-3, 1e3):  # clipped, then left alone
        adam.zero_grad()
        reference.zero_grad()
        for model in (ours, reference):
            _, log_prob, _, value = model.action_value(x, a)
            (log_prob.sum() + value.pow(2).sum()).backward()
        norm = adam.clip_grad_norm(max_norm)
        torch_norm = torch.nn.utils.clip_grad_norm_(reference.parameters(), max_norm)
        torch.testing.assert_close(norm, torch_norm)
        for p, q in zip(ours.parameters(), reference.parameters()):
            torch.testing.assert_close(p.grad, q.grad)
            assert p.grad.data_ptr() >= adam.grad.data_ptr()  # still a view of the flat gradient
        assert adam.grad.abs().sum() > 0


# --- evaluation during training --------------------------------------------------------------

class ScriptedEvaluator:
    """Stands in for ppo.Evaluator: gives the scores it was handed, and keeps what it scored."""

    def __init__(self, scores):
        self.scores, self.states, self.steps = list(scores), [], 0

    def __call__(self, policy):
        self.states.append(copy.deepcopy(policy.state_dict()))
        return np.array([self.scores.pop(0)])

    def close(self):
        pass


def scripted_training(monkeypatch, scores, **kwargs):
    evaluator = ScriptedEvaluator(scores)
    monkeypatch.setattr(ppo, "Evaluator", lambda env_id, episodes, seed: evaluator)
    # 64 steps of 2 envs finish some random-policy episodes, so the first iteration has a mean.
    policy = ppo.train(env_id="CartPole-v0", epochs=3, num_envs=2, num_steps=64, minibatch_size=64,
                       eval_every=1, eval_from=-np.inf, seed=0, save_dir=None, progress=False, **kwargs)
    return policy, evaluator


def test_training_returns_the_best_evaluated_policy(monkeypatch):
    policy, evaluator = scripted_training(monkeypatch, [1.0, 5.0, 3.0])
    assert len(evaluator.states) == 3 and ppo.selected_iteration(policy.history) == 2
    best, last = evaluator.states[1], evaluator.states[2]
    assert all(torch.equal(tensor, best[name]) for name, tensor in policy.state_dict().items())
    assert not all(torch.equal(best[name], last[name]) for name in best)


def test_training_stops_at_the_first_evaluation_reaching_stop_score(monkeypatch):
    policy, evaluator = scripted_training(monkeypatch, [1.0, 5.0, 9.0], stop_score=4.0)
    assert [m["iteration"] for m in policy.history] == [1, 2]
    assert [m["eval_score"] for m in policy.history] == [1.0, 5.0]


def test_confirm_stop_stops_only_when_fresh_episodes_agree(monkeypatch):
    # Iteration 1 clears 4 but its confirmation does not (pooled 3); iteration 2 clears it twice.
    policy, evaluator = scripted_training(monkeypatch, [5.0, 1.0, 5.0, 6.0, 9.0], stop_score=4.0,
                                          confirm_stop=True)
    assert [m["eval_score"] for m in policy.history] == [3.0, 5.5]
    assert len(evaluator.states) == 4


def test_only_iterations_with_a_rolling_mean_at_eval_from_and_the_last_are_evaluated(monkeypatch):
    means = iter([0.0, 10.0, 0.0, 10.0, 0.0])
    monkeypatch.setattr(ppo.EpisodeTracker, "mean_return", lambda self: next(means))
    evaluator = ScriptedEvaluator([1.0, 2.0, 3.0])
    monkeypatch.setattr(ppo, "Evaluator", lambda env_id, episodes, seed: evaluator)
    policy = ppo.train(env_id="CartPole-v0", epochs=5, num_envs=2, num_steps=16, minibatch_size=32,
                       eval_every=1, eval_from=5.0, seed=0, save_dir=None, progress=False)
    evaluated = [m["iteration"] for m in policy.history if not np.isnan(m["eval_score"])]
    assert evaluated == [2, 4, 5]


def test_evaluation_leaves_the_training_streams_and_mode_alone():
    policy = ppo.make_policy(gym.make("CartPole-v0"))
    policy.train()
    torch_state, numpy_state = torch.get_rng_state(), np.random.get_state()[1].copy()
    first = ppo.Evaluator("CartPole-v0", 4, seed=5)(policy)
    assert policy.training
    assert torch.equal(torch.get_rng_state(), torch_state)
    assert np.array_equal(np.random.get_state()[1], numpy_state)
    # Seeded from the training seed: the same seed scores the same episodes.
    assert np.array_equal(first, ppo.Evaluator("CartPole-v0", 4, seed=5)(policy))



def test_target_kl_averages_every_minibatch_of_the_epoch(monkeypatch):
    # 10 transitions in minibatches of 4 are 3 minibatches (4, 4, 2). Their approx-KL is scripted
    # as 3.0, 0.1, 0.1: the epoch's mean 1.07 exceeds target_kl = 1, so the second epoch must not
    # run; the mean of only the last two (0.1) would let it.
    scripted = iter([3.0, 0.1, 0.1] * 2)
    calls = []
    real_terms = ppo.ppo_loss_terms

    def terms_with_scripted_kl(*args):
        calls.append(1)
        return {**real_terms(*args), "approx_kl": torch.tensor(next(scripted))}

    monkeypatch.setattr(ppo, "ppo_loss_terms", terms_with_scripted_kl)
    ppo.train(env_id="CartPole-v0", epochs=1, num_envs=1, num_steps=10, minibatch_size=4, update_epochs=2,
              target_kl=1.0, seed=0, save_dir=None, progress=False)
    assert len(calls) == 3

# --- saving, loading and the command line ----------------------------------------------------

def test_saved_model_loads_with_plain_torch_load(tmp_path):
    policy = ppo.train(env_id="Reacher-v4", epochs=1, num_envs=2, num_steps=16, minibatch_size=16,
                       obs_norm=True, seed=3, save_dir=str(tmp_path), progress=False)
    path = tmp_path / "Reacher-v4" / "model.pt"
    assert {p.name for p in (tmp_path / "Reacher-v4").iterdir()} == {"model.pt", "metrics.csv", "learning_curve.png",
                                                                    "timings.csv"}
    # The committed log holds what a seed determines; the machine's wall-clock columns go apart.
    logged = read_csv(tmp_path / "Reacher-v4" / "metrics.csv")[0]
    assert "wall_s" not in logged and "env_steps" in logged
    assert set(read_csv(tmp_path / "Reacher-v4" / "timings.csv")[0]) == {"iteration", *ppo.TIMING_COLUMNS}
    code = ("import torch, gymnasium as gym, models, ppo; m = torch.load(r'%s'); "
            "print(ppo.val(m, gym.make('Reacher-v4'), num_ep=2))" % path)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert math.isfinite(float(out.stdout.split()[-1]))
    loaded = torch.load(path)
    assert not loaded.training
    torch.testing.assert_close(loaded.obs_norm.mean, policy.obs_norm.mean)


def test_the_same_model_saves_the_same_bytes(tmp_path):
    policy = ActorCritic(4, 2, obs_norm=True)
    ppo.save_model(policy, tmp_path / "a.pt")
    ppo.save_model(policy, tmp_path / "b.pt")
    assert (tmp_path / "a.pt").read_bytes() == (tmp_path / "b.pt").read_bytes()
    assert torch.equal(torch.load(tmp_path / "a.pt").actor[0].weight, policy.actor[0].weight)


def test_same_seed_same_result():
    kwargs = dict(env_id="CartPole-v0", epochs=3, num_envs=2, num_steps=32, minibatch_size=16,
                  seed=7, save_dir=None, progress=False)
    first, second = ppo.train(**kwargs), ppo.train(**kwargs)
    for a, b in zip(first.state_dict().values(), second.state_dict().values()):
        assert torch.equal(a, b)
    assert [m["mean_return"] for m in first.history] == [m["mean_return"] for m in second.history]


def run_cli(capsys, *argv):
    with pytest.raises(SystemExit) as exit_info:
        ppo.main(list(argv))
    err = capsys.readouterr().err.strip()
    return exit_info.value.code, err


@pytest.mark.parametrize("setup,argv,message", [
    (None, ["--env", "CartPol-v0"], "unknown env id"),
    ("LunarLander-v2: {lr: 0.1}\n", ["--env", "CartPole-v0"], "no block for CartPole-v0"),
    ("CartPole-v0: {lr: 0.1\n", ["--env", "CartPole-v0"], "not valid YAML"),
    ("CartPole-v0: {learning_rate: 0.1}\n", ["--env", "CartPole-v0"], "unknown hyperparameter"),
    (None, ["--env", "CartPole-v0", "--eval"], "to train one: python ppo.py --env CartPole-v0 --out "),
])
def test_cli_errors_are_one_line(tmp_path, capsys, setup, argv, message):
    config = tmp_path / "hyps.yaml"
    config.write_text(setup or "CartPole-v0: {epochs: 1}\n")
    code, err = run_cli(capsys, *argv, "--config", str(config), "--out", str(tmp_path))
    assert code != 0
    assert message in err and len(err.splitlines()) == 1 and "Traceback" not in err
    assert "pass --config" not in err  # it was passed


def test_yaml_errors_suggest_another_config_only_for_the_default_file(tmp_path):
    with pytest.raises(ValueError, match="no block for Acrobot-v1 .*; add one or pass --config with another file"):
        ppo.load_hyperparameters("Acrobot-v1")
    chosen = tmp_path / "hyps.yaml"
    chosen.write_text("CartPole-v0: {lr: 0.1}\n")
    with pytest.raises(ValueError, match="no block for Acrobot-v1 .*; add one$"):
        ppo.load_hyperparameters("Acrobot-v1", str(chosen))


def test_cli_names_the_size_that_is_wrong(tmp_path, capsys):
    config = tmp_path / "hyps.yaml"
    config.write_text("CartPole-v0: {epochs: 1}\n")
    code, err = run_cli(capsys, "--num_envs", "0", "--config", str(config), "--out", str(tmp_path))
    assert code == 2 and err == "error: num_envs must be >= 1, got 0"


def test_cli_rejects_bad_flag_values(capsys):
    code, err = run_cli(capsys, "--lr", "fast")
    assert code == 2 and "--lr" in err



@pytest.fixture(scope="module")
def lunar_model(tmp_path_factory):
    """A LunarLander-v2 model (state of size 8, 4 actions) as ppo.py saves one."""
    folder = tmp_path_factory.mktemp("models")
    ppo.train(env_id="LunarLander-v2", epochs=1, num_envs=1, num_steps=16, minibatch_size=16, seed=0,
              save_dir=str(folder), progress=False)
    return folder / "LunarLander-v2" / "model.pt"


def model_file_bytes(kind, lunar_model):
    if kind == "random bytes":
        return np.random.default_rng(0).bytes(100)
    if kind == "truncated":
        return lunar_model.read_bytes()[:5000]
    if kind == "foreign pickle":
        return pickle.dumps({"weights": [0.5, 1.5]})
    if kind == "foreign torch save":
        buffer = io.BytesIO()
        torch.save(torch.nn.Bilinear(2, 2, 2), buffer)
        return buffer.getvalue()
    return lunar_model.read_bytes()  # a good model, for another env


@pytest.mark.parametrize("kind,message", [
    ("random bytes", "is not a model saved by torch.save: it is neither a torch archive nor a pickle"),
    ("truncated", "is cut short or damaged: 5,000 bytes"),
    ("foreign pickle", "is not a model saved by torch.save: it is a plain Python pickle"),
    ("foreign torch save", "holds torch.nn.modules.linear.Bilinear, not one of this project's policies"),
    ("other env", "is a policy for a state of size 8 and 4 discrete actions, while CartPole-v0 has a state "
                  "of size 4 and 2 discrete actions"),
])
def test_unusable_model_files_get_one_line_errors(tmp_path, capsys, lunar_model, kind, message):
    path = tmp_path / "CartPole-v0" / "model.pt"
    path.parent.mkdir()
    path.write_bytes(model_file_bytes(kind, lunar_model))
    with pytest.raises(ValueError, match=message):
        ppo.load_model(str(path), "CartPole-v0")
    code, err = run_cli(capsys, "--env", "CartPole-v0", "--eval", "--out", str(tmp_path))
    assert code == 2 and message in err and len(err.splitlines()) == 1
    assert f"to train one: python ppo.py --env CartPole-v0 --out {tmp_path}" in err
    assert "weights_only" not in err  # torch's advice to unpickle anything is never passed on


def test_val_names_both_shapes_for_a_model_of_another_env(lunar_model):
    with pytest.raises(ValueError, match="size 8 and 4 discrete actions, while CartPole-v0 has a state of size 4 and 2"):
        ppo.val(ppo.load_model(str(lunar_model)), gym.make("CartPole-v0"), num_ep=1)

# --- tune.py -------------------------------------------------------------------------------

@pytest.mark.slow
def test_tune_two_workers_share_one_sqlite_study(tmp_path):
    config = tmp_path / "hyperparameters.yaml"
    config.write_text(open(ppo.DEFAULT_CONFIG).read())
    storage = f"sqlite:///{tmp_path / 'study.db'}"
    # tune.py by its own path, so the test passes whatever directory pytest starts in.
    out = subprocess.run([sys.executable, os.path.join(HERE, "tune.py"), "--env_id", "CartPole-v0",
                          "--num_trials", "2", "--jobs", "2", "--seeds", "0", "--budget", "1024", "--storage", storage,
                          "--config", str(config)], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-2000:]
    import optuna
    trials = optuna.load_study(study_name="ppo-CartPole-v0", storage=storage).trials
    assert len(trials) == 2
    assert all(t.state == optuna.trial.TrialState.COMPLETE and t.value is not None for t in trials)
    record = yaml.safe_load(config.read_text())[ppo.RESULTS_KEY]["CartPole-v0"]
    assert sorted(row["trial"] for row in record) == [0, 1]
    # The env blocks above the record are kept as they were.
    assert ppo.load_hyperparameters("CartPole-v0", str(config)) == ppo.load_hyperparameters("CartPole-v0")


# --- acceptance ------------------------------------------------------------------------------

def load_block(env_id, path=ppo.DEFAULT_CONFIG):
    with open(path) as f:
        return yaml.safe_load(f)[env_id]


def trained_score(env_id, path=ppo.DEFAULT_CONFIG):
    policy = ppo.train(env_id=env_id, save_dir=None, progress=False, **load_block(env_id, path))
    ppo.seed_everything(12345)  # val draws reset seeds from NumPy and actions from torch
    return ppo.val(policy, gym.make(env_id), num_ep=100)


@pytest.mark.slow
@pytest.mark.parametrize("env_id", ["CartPole-v0", "LunarLander-v2", "Reacher-v4"])
def test_acceptance(env_id):
    """The course's check: train with the committed block, 100 episodes of val, the target."""
    score = trained_score(env_id)
    print(f"{env_id}: {score:.2f}")
    assert score >= ppo.TARGETS[env_id]


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description="Train with a yaml block and check the handout's target.")
    parser.add_argument("--env_id", default="CartPole-v0", choices=sorted(ppo.TARGETS))
    parser.add_argument("--path", default=ppo.DEFAULT_CONFIG, help="hyperparameters yaml")
    args = parser.parse_args()
    score = trained_score(args.env_id, args.path)
    target = ppo.TARGETS[args.env_id]
    print(f"{args.env_id}: average reward {score:.2f} over 100 episodes; target {target:g}: "
          f"{'PASS' if score >= target else 'FAIL'}")
    sys.exit(0 if score >= target else 1)

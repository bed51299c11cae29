"""Actor-critic networks for PPO (handout Section 2.2).

Both classes share one interface:

    action_value(state, action=None) -> (action, log_prob, entropy, value)
    value(state) -> value
    sizes() -> (state size, number of actions or action dimensions, discrete?)

| tensor    | batched shape            | single-state shape |
|-----------|--------------------------|--------------------|
| state     | (B, state_dim)           | (state_dim,)       |
| action    | (B,) discrete            | ()                 |
|           | (B, action_dim) Gaussian | (action_dim,)      |
| log_prob  | (B,)                     | ()                 |
| entropy   | (B,)                     | ()                 |
| value     | (B,)                     | ()                 |

Everything a policy needs at evaluation time lives inside the module, so a model saved whole
with `torch.save` and loaded elsewhere works on a plain `gym.make(env_id)`:
  * observation normalisation (`obs_norm=True`): running mean/std buffers, updated only by the
    trainer through `update_obs_norm`, so they are frozen for anyone else;
  * action clipping for Gaussian policies: in eval mode (`model.eval()`, the mode models are
    saved in) sampled actions are clipped to the action bounds, because a plain env does not
    clip them. In training mode the raw sample is returned, as PPO needs.
"""
import cpu_pin  # noqa: F401  (first: pins the CPU code paths before numpy and torch load)
import numpy as np
import torch
import torch.nn as nn


HALF_LOG_2PI = 0.5 * np.log(2 * np.pi)


def layer_init(layer, std=np.sqrt(2), bias_const=0.0):
    """Orthogonal weights with gain `std`, constant bias."""
    nn.init.orthogonal_(layer.weight, std)
    nn.init.constant_(layer.bias, bias_const)
    return layer


def mlp(in_dim, out_dim, hidden_sizes, out_std):
    """tanh MLP; the output layer's gain `out_std` sets the initial output scale."""
    layers, last = [], in_dim
    for size in hidden_sizes:
        layers += [layer_init(nn.Linear(last, size)), nn.Tanh()]
        last = size
    layers.append(layer_init(nn.Linear(last, out_dim), std=out_std))
    return nn.Sequential(*layers)


class RunningMeanStd(nn.Module):
    """Running mean and variance of a stream of vectors (parallel merge of batch moments).

    Kept in float64 buffers so the statistics are saved with the model and do not drift.
    """

    def __init__(self, shape=()):
        super().__init__()
        self.register_buffer("mean", torch.zeros(shape, dtype=torch.float64))
        self.register_buffer("var", torch.ones(shape, dtype=torch.float64))
        self.register_buffer("count", torch.tensor(1e-4, dtype=torch.float64))

    @torch.no_grad()
    def update(self, batch):
        """batch: (n, *shape). Merges its mean/variance into the running ones."""
        batch = torch.as_tensor(batch, dtype=torch.float64)
        batch_mean, batch_var, n = batch.mean(0), batch.var(0, unbiased=False), batch.shape[0]
        total = self.count + n
        delta = batch_mean - self.mean
        self.mean += delta * n / total
        self.var.copy_((self.var * self.count + batch_var * n + delta**2 * self.count * n / total) / total)
        self.count.copy_(total)


class ObservationNormalizer(RunningMeanStd):
    """(x - mean) / std, clipped to +-clip; starts at mean 0, std 1.

    The float32 mean and std that the network's inputs need are buffers of their own, refreshed by
    `update`: the policy runs at every env step, the statistics change once per iteration.
    """

    def __init__(self, shape, clip=10.0, eps=1e-8):
        super().__init__(shape)
        self.clip, self.eps = clip, eps
        self.register_buffer("mean32", self.mean.float())
        self.register_buffer("std32", torch.sqrt(self.var + eps).float())

    def update(self, batch):
        super().update(batch)
        self.mean32.copy_(self.mean)
        self.std32.copy_(torch.sqrt(self.var + self.eps))

    def forward(self, x):
        return torch.clamp((x - self.mean32) / self.std32, -self.clip, self.clip)


class _ActorCriticBase(nn.Module):
    """Critic, observation normalisation and the shared `action_value` logic.

    Subclasses give the policy as three methods: `distribution(x)` returns the distribution's
    parameters for normalised states x, `sample(params)` draws actions, and
    `log_prob_entropy(params, action)` returns (log pi(action | s), entropy of pi(. | s)).
    """

    def __init__(self, state_dim, hidden_sizes, obs_norm):
        super().__init__()
        self.obs_norm = ObservationNormalizer((state_dim,)) if obs_norm else nn.Identity()
        self.critic = mlp(state_dim, 1, hidden_sizes, out_std=1.0)

    def sizes(self):
        """(state size, number of actions or action dimensions, discrete?) the policy was built for.

        Read off the layers, so that models saved before this method existed answer as well.
        """
        return self.critic[0].in_features, self.action_size(), self.discrete

    def update_obs_norm(self, states):
        """Fold a batch of raw states (n, state_dim) into the normalisation statistics."""
        if isinstance(self.obs_norm, ObservationNormalizer):
            self.obs_norm.update(states)

    def value(self, state):
        return self.critic(self.obs_norm(state)).squeeze(-1)

    def action_value(self, state, action=None):
        x = self.obs_norm(state)
        dist = self.distribution(x)
        if action is None:
            action = self.sample(dist)
        log_prob, entropy = self.log_prob_entropy(dist, action)
        # The critic is evaluated here (not through `value`) so PPO's value loss gets gradients.
        return action, log_prob, entropy, self.critic(x).squeeze(-1)


class ActorCritic(_ActorCriticBase):
    """Discrete actions: a Categorical policy parametrised by logits.

    The Categorical's formulas are written out (log pi = log_softmax(logits), H = -sum p log p):
    building a torch.distributions object costs more than the network on every env step.
    """

    discrete = True

    def __init__(self, state_dim, action_dim, hidden_sizes=(64, 64), obs_norm=False):
        super().__init__(state_dim, hidden_sizes, obs_norm)
        self.actor = mlp(state_dim, action_dim, hidden_sizes, out_std=0.01)

    def action_size(self):
        return self.actor[-1].out_features

    def distribution(self, x):
        return torch.log_softmax(self.actor(x), dim=-1)

    def sample(self, log_probs):
        # Inverse CDF: the first action whose cumulative probability exceeds u ~ U(0, 1), one
        # uniform per state (torch.multinomial costs several times more on these small batches).
        cdf = log_probs.exp().cumsum(-1)
        u = torch.rand(cdf.shape[:-1] + (1,))
        # Rounding can leave the last cumulative probability a hair below u: clip to a valid index.
        return (cdf < u).sum(-1).clamp(max=cdf.shape[-1] - 1)

    def log_prob_entropy(self, log_probs, action):
        log_prob = log_probs.gather(-1, action.long().unsqueeze(-1)).squeeze(-1)
        return log_prob, -(log_probs.exp() * log_probs).sum(-1)


class ContinuousActorCritic(_ActorCriticBase):
    """Continuous actions: Normal(mean(s), exp(log_std)), independent across action dimensions.

    The mean depends on the state; `log_std` is one learnable parameter per action dimension,
    shared by all states. Log-probabilities and entropies are summed over action dimensions.
    """

    discrete = False

    def __init__(self, state_dim, action_dim, hidden_sizes=(64, 64), obs_norm=False,
                 init_log_std=0.0, action_low=-1.0, action_high=1.0):
        super().__init__(state_dim, hidden_sizes, obs_norm)
        self.actor_mean = mlp(state_dim, action_dim, hidden_sizes, out_std=0.01)
        self.log_std = nn.Parameter(torch.full((action_dim,), float(init_log_std)))
        self.register_buffer("action_low", torch.as_tensor(action_low, dtype=torch.float32).expand(action_dim).clone())
        self.register_buffer("action_high", torch.as_tensor(action_high, dtype=torch.float32).expand(action_dim).clone())

    def action_size(self):
        return self.log_std.numel()

    def distribution(self, x):
        return self.actor_mean(x), self.log_std

    def sample(self, dist):
        mean, log_std = dist
        action = mean + log_std.exp() * torch.randn_like(mean)
        # Training keeps the raw sample (its log-prob is what PPO's ratio needs); an evaluated
        # policy may face a plain env that does not clip, so it clips itself.
        return action if self.training else torch.max(torch.min(action, self.action_high), self.action_low)

    def log_prob_entropy(self, dist, action):
        # Normal(mean, std) per dimension, written out for speed, summed over action dimensions.
        mean, log_std = dist
        log_prob = -0.5 * ((action - mean) / log_std.exp()) ** 2 - log_std - HALF_LOG_2PI
        entropy = (0.5 + HALF_LOG_2PI + log_std).expand_as(mean)
        return log_prob.sum(-1), entropy.sum(-1)


# Let `torch.load(path)` with torch's default weights_only=True open the models this project
# saves whole: the unpickler then needs every class a saved module is made of.
torch.serialization.add_safe_globals([
    ActorCritic, ContinuousActorCritic, ObservationNormalizer,
    nn.Sequential, nn.Linear, nn.Tanh, nn.Identity,
])

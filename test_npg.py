"""Tests of the NPG part (handout Section 1) against independent references.

Each check compares with something computed another way: finite differences, explicit Python
loops, hand-worked numbers, scikit-learn's RBFSampler, or properties of the gymnasium episodes.

    python -m pytest -q test_npg.py
"""
import math

import gymnasium as gym
import numpy as np
import pytest

import npg_utils as utils
from train_npg import HORIZON, policy_actor, sample, sample_actions, train

D = utils.NUM_FEATURES
# The handout prescribes CartPole-v0; gymnasium's advice to move to v1 does not apply.


def random_state(rng):
    """A CartPole-like observation: float32, like env.reset's."""
    return rng.uniform(-0.2, 0.2, size=4).astype(np.float32)


def random_trajectories(rng, lengths, d):
    grads = [[rng.normal(size=(d, 1)) for _ in range(h)] for h in lengths]
    rewards = [list(rng.uniform(0, 2, size=h)) for h in lengths]
    return grads, rewards


@pytest.fixture
def cartpole():
    return gym.make("CartPole-v0")


# ---- features ----------------------------------------------------------------------------

@pytest.mark.parametrize("num_actions", [2, 3])
@pytest.mark.parametrize("column", [False, True])
def test_extract_features_matches_sklearn_rbf_sampler(num_actions, column):
    kernel_approximation = pytest.importorskip("sklearn.kernel_approximation")
    rng = np.random.RandomState(0)
    for _ in range(5):
        state = random_state(rng)
        sa = np.column_stack([np.repeat(state[None, :], num_actions, axis=0),
                              np.arange(num_actions)])
        sampler = kernel_approximation.RBFSampler(gamma=1, n_components=100,
                                                  random_state=12345)
        expected = sampler.fit_transform(sa).T
        phis = utils.extract_features(state.reshape(-1, 1) if column else state, num_actions)
        assert phis.shape == (D, num_actions)
        np.testing.assert_allclose(phis, expected, rtol=0, atol=1e-10)


# ---- softmax -----------------------------------------------------------------------------

def test_softmax_is_finite_and_exact_at_huge_logits():
    logits = np.array([[1000.0, 1001.0], [1000.0, 1000.0], [-1000.0, -1001.0]])
    e = math.e
    np.testing.assert_allclose(
        utils.compute_softmax(logits, axis=1),
        [[1 / (1 + e), e / (1 + e)], [0.5, 0.5], [e / (1 + e), 1 / (1 + e)]], rtol=1e-12)
    by_column = utils.compute_softmax(logits, axis=0)
    assert np.all(np.isfinite(by_column))
    # Column 0 is (1000, 1000, -1000): the third entry is exp(-2000) relative, i.e. 0.
    np.testing.assert_allclose(by_column[:, 0], [0.5, 0.5, 0.0], atol=1e-300)
    np.testing.assert_allclose(by_column[:, 1], [e / (1 + e), 1 / (1 + e), 0.0], rtol=1e-12)


@pytest.mark.parametrize("axis", [0, 1])
def test_softmax_matches_explicit_exponentials(axis):
    logits = np.random.RandomState(1).normal(size=(3, 4))
    result = utils.compute_softmax(logits, axis=axis)
    moved = np.moveaxis(logits, axis, 0)
    expected = np.empty_like(moved)
    for j in range(moved.shape[1]):
        column = [math.exp(x) for x in moved[:, j]]
        expected[:, j] = [c / sum(column) for c in column]
    np.testing.assert_allclose(result, np.moveaxis(expected, 0, axis), rtol=1e-12)


# ---- policy and its gradient -------------------------------------------------------------

def log_policy(theta, phis, action):
    """ln pi_theta(a|s), written out with Python floats."""
    logits = [float(theta[:, 0] @ phis[:, a]) for a in range(phis.shape[1])]
    return logits[action] - math.log(sum(math.exp(z) for z in logits))


@pytest.mark.parametrize("num_actions", [2, 3])
def test_log_softmax_grad_matches_finite_differences(num_actions):
    rng = np.random.RandomState(2)
    theta = rng.normal(size=(D, 1))
    phis = utils.extract_features(random_state(rng), num_actions)
    eps = 1e-6
    for action in range(num_actions):
        grad = utils.compute_log_softmax_grad(theta, phis, action)
        assert grad.shape == (D, 1)
        numeric = np.empty((D, 1))
        for j in range(D):
            step = np.zeros((D, 1))
            step[j] = eps
            numeric[j] = (log_policy(theta + step, phis, action)
                          - log_policy(theta - step, phis, action)) / (2 * eps)
        np.testing.assert_allclose(grad, numeric, rtol=0, atol=1e-8)


def test_action_distribution_matches_explicit_softmax():
    rng = np.random.RandomState(3)
    theta = rng.normal(size=(D, 1))
    phis = utils.extract_features(random_state(rng), 2)
    probs = utils.compute_action_distribution(theta, phis)
    assert probs.shape == (1, 2)
    expected = [math.exp(log_policy(theta, phis, a)) for a in range(2)]
    np.testing.assert_allclose(probs[0], expected, rtol=1e-12)


def test_batched_helpers_equal_single_state_functions():
    rng = np.random.RandomState(4)
    theta = rng.normal(size=(D, 1))
    states = np.stack([random_state(rng) for _ in range(7)])
    actions = rng.randint(3, size=7)
    phis = utils.extract_features_batch(states, 3)
    probs = utils.compute_action_distribution_batch(theta, phis)
    grads = utils.compute_log_softmax_grad_batch(theta, phis, actions)
    assert phis.shape == (7, D, 3) and probs.shape == (7, 3) and grads.shape == (7, D)
    for n, (state, action) in enumerate(zip(states, actions)):
        single_phis = utils.extract_features(state, 3)
        np.testing.assert_allclose(phis[n], single_phis, rtol=0, atol=1e-14)
        np.testing.assert_allclose(probs[n], utils.compute_action_distribution(
            theta, single_phis)[0], rtol=1e-12)
        np.testing.assert_allclose(grads[n], utils.compute_log_softmax_grad(
            theta, single_phis, action)[:, 0], rtol=0, atol=1e-14)


# ---- Fisher matrix, policy gradient, step size -------------------------------------------

LENGTHS = [1, 4, 9]  # trajectories of different lengths, as early termination makes them


@pytest.mark.parametrize("lamb", [1e-3, 0.5])
def test_fisher_matrix_matches_explicit_loops(lamb):
    d = 6
    grads, _ = random_trajectories(np.random.RandomState(5), LENGTHS, d)
    expected = np.zeros((d, d))
    for trajectory in grads:
        per_trajectory = np.zeros((d, d))
        for g in trajectory:
            for j in range(d):
                for k in range(d):
                    per_trajectory[j, k] += g[j, 0] * g[k, 0]
        expected += per_trajectory / len(trajectory)
    expected /= len(grads)
    expected += lamb * np.eye(d)
    fisher = utils.compute_fisher_matrix(grads, lamb)
    np.testing.assert_allclose(fisher, expected, rtol=1e-12)
    if lamb == 1e-3:
        np.testing.assert_allclose(utils.compute_fisher_matrix(grads), expected, rtol=1e-12)


def test_value_gradient_matches_explicit_loops():
    d = 6
    grads, rewards = random_trajectories(np.random.RandomState(6), LENGTHS, d)
    baseline = sum(sum(r) for r in rewards) / len(rewards)
    expected = np.zeros((d, 1))
    for trajectory, r in zip(grads, rewards):
        per_trajectory = np.zeros((d, 1))
        for h, g in enumerate(trajectory):
            reward_to_go = sum(r[h:])
            per_trajectory += g * (reward_to_go - baseline)
        expected += per_trajectory / len(trajectory)
    expected /= len(grads)
    v_grad = utils.compute_value_gradient(grads, rewards)
    assert v_grad.shape == (d, 1)
    np.testing.assert_allclose(v_grad, expected, rtol=1e-12)


def test_eta_matches_formula_and_trust_region():
    rng = np.random.RandomState(7)
    d = 8
    a = rng.normal(size=(d, d))
    fisher = a @ a.T + 0.1 * np.eye(d)
    v_grad = rng.normal(size=(d, 1))
    delta = 0.01
    quadratic = (v_grad.T @ np.linalg.inv(fisher) @ v_grad).item()
    eta = utils.compute_eta(delta, fisher, v_grad)
    assert isinstance(eta, float)
    assert eta == pytest.approx(math.sqrt(delta / (quadratic + 1e-6)), rel=1e-10)
    # The step eta F^-1 g lands on the trust region's boundary, up to the 1e-6 term.
    step = eta * np.linalg.inv(fisher) @ v_grad
    assert (step.T @ fisher @ step).item() == pytest.approx(
        delta * quadratic / (quadratic + 1e-6), rel=1e-10)


# ---- sampling and training ---------------------------------------------------------------

class StepRecorder(gym.Wrapper):
    """Records each step's (terminated, truncated) so episode ends can be checked."""

    def __init__(self, env):
        super().__init__(env)
        self.flags = []

    def reset(self, **kwargs):
        self.flags = []
        return self.env.reset(**kwargs)

    def step(self, action):
        observation, reward, terminated, truncated, info = self.env.step(action)
        self.flags.append((terminated, truncated))
        return observation, reward, terminated, truncated, info


class EndlessEnv(gym.Env):
    """Never terminates and has no time limit: sample must stop at HORIZON itself."""

    observation_space = gym.spaces.Box(-1.0, 1.0, shape=(4,))
    action_space = gym.spaces.Discrete(2)

    def reset(self, seed=None, options=None):
        super().reset(seed=seed)
        return np.zeros(4, dtype=np.float32), {}

    def step(self, action):
        return np.zeros(4, dtype=np.float32), 1.0, False, False, {}


def check_trajectories(total_grads, total_rewards, N):
    assert len(total_grads) == len(total_rewards) == N
    for grads, rewards in zip(total_grads, total_rewards):
        assert 1 <= len(grads) == len(rewards) <= HORIZON
        assert all(isinstance(g, np.ndarray) and g.shape == (D, 1) for g in grads)
        assert rewards == [1.0] * len(rewards)


def test_sample_on_one_cartpole_env_returns_per_trajectory_lists(cartpole):
    np.random.seed(0)
    total_grads, total_rewards = sample(np.random.rand(D, 1), cartpole, 6)
    check_trajectories(total_grads, total_rewards, 6)


@pytest.mark.parametrize("time_limit", [200, 12])
def test_sample_trajectories_end_exactly_at_termination_or_time_limit(time_limit):
    envs = [StepRecorder(gym.make("CartPole-v0", max_episode_steps=time_limit))
            for _ in range(6)]
    np.random.seed(1)
    total_grads, total_rewards = sample(np.random.normal(size=(D, 1)), envs, 6)
    check_trajectories(total_grads, total_rewards, 6)
    for env, rewards in zip(envs, total_rewards):
        assert len(env.flags) == len(rewards)
        assert not any(any(flags) for flags in env.flags[:-1])
        assert any(env.flags[-1])
        assert len(rewards) <= time_limit


def test_sample_stops_at_the_horizon():
    np.random.seed(2)
    total_grads, total_rewards = sample(np.random.rand(D, 1), [EndlessEnv() for _ in range(3)], 3)
    assert [len(r) for r in total_rewards] == [HORIZON] * 3
    check_trajectories(total_grads, total_rewards, 3)


def test_sample_actions_follows_the_probabilities():
    np.random.seed(3)
    certain = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    assert sample_actions(certain).tolist() == [0, 1, 2]
    actions = sample_actions(np.tile([0.2, 0.3, 0.5], (20000, 1)))
    np.testing.assert_allclose(np.bincount(actions, minlength=3) / 20000, [0.2, 0.3, 0.5],
                               atol=0.015)


def test_policy_actor_draws_from_every_action_of_the_env():
    # An env with 3 actions: the GIF's actor must draw all 3, with pi_theta's probabilities.
    rng = np.random.RandomState(5)
    theta, state = rng.normal(size=(D, 1)), random_state(rng)
    expected = [math.exp(log_policy(theta, utils.extract_features(state, 3), a)) for a in range(3)]
    act = policy_actor(theta, 3)
    np.random.seed(6)
    counts = np.bincount([act(state) for _ in range(6000)], minlength=3)
    np.testing.assert_allclose(counts / 6000, expected, atol=0.03)


def test_train_is_reproducible_for_a_fixed_seed():
    runs = []
    for seed in (11, 11, 12):
        np.random.seed(seed)
        runs.append(train(N=5, T=2, delta=0.01))
    (theta_a, rewards_a), (theta_b, rewards_b), (theta_c, rewards_c) = runs
    assert theta_a.shape == (D, 1) and len(rewards_a) == 2
    assert np.array_equal(theta_a, theta_b) and rewards_a == rewards_b
    assert not np.array_equal(theta_a, theta_c)


# ---- shapes that must be refused ---------------------------------------------------------

def _bad_calls():
    rng = np.random.RandomState(8)
    theta = rng.normal(size=(D, 1))
    phis = utils.extract_features(random_state(rng), 2)
    grads, rewards = random_trajectories(rng, LENGTHS, D)
    fisher = np.eye(D)
    v_grad = rng.normal(size=(D, 1))
    return {
        "theta (d,)": (lambda: utils.compute_action_distribution(theta[:, 0], phis),
                       r"theta.*\(100,\)"),
        "theta (d,) grad": (lambda: utils.compute_log_softmax_grad(theta[:, 0], phis, 0),
                            r"theta.*\(100,\)"),
        "phis rows": (lambda: utils.compute_log_softmax_grad(theta, phis[:-1], 0),
                      r"phis.*\(99, 2\)"),
        "phis rows batch": (lambda: utils.compute_action_distribution_batch(
            theta, phis[None, :-1]), r"phis.*\(1, 99, 2\)"),
        "action out of range": (lambda: utils.compute_log_softmax_grad(theta, phis, 2),
                                r"actions"),
        "state shape": (lambda: utils.extract_features(np.zeros((4, 2)), 2), r"state.*\(4, 2\)"),
        "no trajectories fisher": (lambda: utils.compute_fisher_matrix([]), r"grads"),
        "no trajectories v_grad": (lambda: utils.compute_value_gradient([], []), r"grads"),
        "empty trajectory": (lambda: utils.compute_fisher_matrix([grads[0], []]), r"grads"),
        "grads (d,)": (lambda: utils.compute_fisher_matrix([[g[:, 0] for g in grads[1]]]),
                       r"grads.*\(100,\)"),
        "grads mixed": (lambda: utils.compute_fisher_matrix([grads[1] + [np.zeros((99, 1))]]),
                        r"grads"),
        "fewer reward lists": (lambda: utils.compute_value_gradient(grads, rewards[:-1]),
                               r"rewards.*2.*3"),
        "shorter rewards": (lambda: utils.compute_value_gradient(
            grads, rewards[:-1] + [rewards[-1][:-1]]), r"trajectory 2.*8 rewards.*9 grads"),
        "v_grad (d,)": (lambda: utils.compute_eta(0.01, fisher, v_grad[:, 0]),
                        r"v_grad.*\(100,\)"),
        "fisher not square": (lambda: utils.compute_eta(0.01, fisher[:-1], v_grad),
                              r"fisher.*\(99, 100\)"),
    }


@pytest.mark.parametrize("case", list(_bad_calls()))
def test_bad_shapes_raise_value_error_naming_argument(case):
    call, message = _bad_calls()[case]
    with pytest.raises(ValueError, match=message):
        call()

"""Natural Policy Gradient building blocks for a softmax policy on random Fourier features.

The policy of the handout (Section 1.1) is

    pi_theta(a|s) = exp(theta^T phi(s,a)) / sum_a' exp(theta^T phi(s,a')),

with phi(s,a) in R^d (d = 100) random Fourier features of the vector [s, a]. Each formula lives
in exactly one function below. The single-state functions of the handout are the batched ones
applied to a batch of one state, so the fast sampler (which evaluates N environments in one
NumPy call) and the graders' calls run the same code.

Shapes: d = number of features, A = number of actions, S = state dimension, N = batch size.
NumPy only: the features are drawn here exactly as scikit-learn's
`RBFSampler(gamma=1, n_components=100, random_state=12345)` draws them, without importing it.
"""
import cpu_pin  # noqa: F401  (first: pins the CPU code paths before numpy and torch load)
import functools

import numpy as np

NUM_FEATURES = 100  # d, the RFF dimension of the handout
RBF_GAMMA = 1.0
RFF_SEED = 12345
EPSILON = 1e-6  # the handout's epsilon in the denominator of eta, eq. (1)


@functools.lru_cache(maxsize=None)
def rff_parameters(n_features):
    """Random Fourier feature weights, drawn like scikit-learn's `RBFSampler.fit`.

    Args:
        n_features: length of the input vector [s, a] (|S| + 1).

    Returns:
        W: (n_features, d) array, sqrt(2 gamma) * N(0, 1).
        b: (d,) array, U(0, 2 pi), drawn after W from the same RandomState.

    Cached, because the draw depends only on n_features; the arrays are read-only so that
    no caller can change the features of every later call.
    """
    rng = np.random.RandomState(RFF_SEED)
    W = np.sqrt(2.0 * RBF_GAMMA) * rng.normal(size=(n_features, NUM_FEATURES))
    b = rng.uniform(0, 2 * np.pi, size=NUM_FEATURES)
    W.flags.writeable = False
    b.flags.writeable = False
    return W, b


def extract_features_batch(states, num_actions):
    """Random Fourier features phi(s, a) of every action for a batch of states.

    Args:
        states: (N, S) array.
        num_actions: A.

    Returns:
        phis: (N, d, A) array; phis[n, :, a] = sqrt(2/d) cos([s_n, a] @ W + b).
    """
    states = np.asarray(states, dtype=float)
    if states.ndim != 2:
        raise ValueError(f"states must have shape (N, S), got {states.shape}")
    n, state_dim = states.shape
    # Row (n, a) of sa is [s_n, a]: the matrix RBFSampler is fitted on, one per state.
    sa = np.empty((n, num_actions, state_dim + 1))
    sa[:, :, :state_dim] = states[:, None, :]
    sa[:, :, state_dim] = np.arange(num_actions)
    W, b = rff_parameters(state_dim + 1)
    # One 2-D product for all N*A rows: NumPy's batched 3-D matmul is several times slower here.
    projection = (sa.reshape(n * num_actions, state_dim + 1) @ W).reshape(n, num_actions, -1)
    phis = np.sqrt(2.0 / W.shape[1]) * np.cos(projection + b)  # (N, A, d)
    return phis.transpose(0, 2, 1)


def extract_features(state, num_actions):
    """Random Fourier features phi(s, a) of every action for one state.

    Args:
        state: (S,) or (S, 1) array.
        num_actions: A.

    Returns:
        phis: (d, A) array, column a is phi(s, a).
    """
    state = np.asarray(state, dtype=float)
    if state.ndim > 2 or (state.ndim == 2 and state.shape[1] != 1):
        raise ValueError(f"state must have shape (S,) or (S, 1), got {state.shape}")
    return extract_features_batch(state.reshape(1, -1), num_actions)[0]


def compute_softmax(logits, axis):
    """Softmax along `axis`, stable for huge logits.

    Args:
        logits: array of any shape.
        axis: the axis to normalise over.

    Returns:
        array of the same shape, non-negative, summing to 1 along `axis`.
    """
    logits = np.asarray(logits, dtype=float)
    # exp(1e3) overflows; softmax is unchanged by subtracting the max, after which exp <= 1.
    shifted = np.exp(logits - np.max(logits, axis=axis, keepdims=True))
    return shifted / np.sum(shifted, axis=axis, keepdims=True)


def _check_theta(theta, d=None):
    theta = np.asarray(theta)
    if theta.ndim != 2 or theta.shape[1] != 1 or (d is not None and theta.shape[0] != d):
        expected = f"({'d' if d is None else d}, 1)"
        raise ValueError(f"theta must have shape {expected}, got {theta.shape}")
    return theta


def _check_phis(theta, phis, batched):
    """Validate theta (d, 1) against phis (N, d, A) if batched, else (d, A); never broadcast."""
    theta = _check_theta(theta)
    phis = np.asarray(phis)
    ndim, d_axis = (3, 1) if batched else (2, 0)
    if phis.ndim != ndim or phis.shape[d_axis] != theta.shape[0]:
        expected = f"({'N, ' if batched else ''}{theta.shape[0]}, A)"
        raise ValueError(f"phis must have shape {expected} to match theta {theta.shape}, got {phis.shape}")
    return theta, phis


def compute_action_distribution_batch(theta, phis):
    """pi_theta(. | s) for a batch of states.

    Args:
        theta: (d, 1) array.
        phis: (N, d, A) array from `extract_features_batch`.

    Returns:
        (N, A) array of action probabilities, softmax over a of theta^T phi(s_n, a).
    """
    theta, phis = _check_phis(theta, phis, batched=True)
    logits = theta[:, 0] @ phis  # (N, A)
    return compute_softmax(logits, axis=1)


def compute_action_distribution(theta, phis):
    """pi_theta(. | s) for one state.

    Args:
        theta: (d, 1) array.
        phis: (d, A) array from `extract_features`.

    Returns:
        (1, A) array of action probabilities.
    """
    theta, phis = _check_phis(theta, phis, batched=False)
    return compute_action_distribution_batch(theta, phis[None])


def compute_log_softmax_grad_batch(theta, phis, actions):
    """grad_theta ln pi_theta(a_n | s_n) for a batch of state-action pairs.

    For the softmax policy the gradient is phi(s, a) - sum_a' pi_theta(a'|s) phi(s, a'):
    the chosen action's features minus their expectation under the policy.

    Args:
        theta: (d, 1) array.
        phis: (N, d, A) array.
        actions: (N,) integer array, each in [0, A).

    Returns:
        (N, d) array, row n is the gradient for (s_n, a_n).
    """
    theta, phis = _check_phis(theta, phis, batched=True)
    actions = np.asarray(actions)
    n, _, num_actions = phis.shape
    if actions.shape != (n,) or not np.issubdtype(actions.dtype, np.integer):
        raise ValueError(f"actions must be {n} integers, shape ({n},), got {actions.shape} "
                         f"of {actions.dtype}")
    if np.any((actions < 0) | (actions >= num_actions)):
        raise ValueError(f"actions must lie in [0, {num_actions}), got {actions}")
    probs = compute_action_distribution_batch(theta, phis)  # (N, A)
    expected_phi = np.einsum("nda,na->nd", phis, probs)
    return phis[np.arange(n), :, actions] - expected_phi


def compute_log_softmax_grad(theta, phis, action_idx):
    """grad_theta ln pi_theta(a | s) for one state-action pair.

    Args:
        theta: (d, 1) array.
        phis: (d, A) array from `extract_features`.
        action_idx: int, the action a taken.

    Returns:
        (d, 1) array.
    """
    theta, phis = _check_phis(theta, phis, batched=False)
    grad = compute_log_softmax_grad_batch(theta, phis[None], np.array([action_idx]))
    return grad.reshape(-1, 1)


def _stack_trajectories(grads):
    """Stack per-trajectory lists of (d, 1) gradients into one (M, d) matrix.

    Args:
        grads: list over N trajectories of non-empty lists of (d, 1) arrays.

    Returns:
        G: (M, d) array, M = total number of steps, row m one step's gradient,
            trajectory after trajectory.
        lengths: (N,) int array, the trajectory lengths H_i.
    """
    if len(grads) == 0:
        raise ValueError("grads must hold at least one trajectory, got an empty list")
    lengths = np.array([len(trajectory) for trajectory in grads])
    if np.any(lengths == 0):
        raise ValueError(f"grads: trajectories {np.flatnonzero(lengths == 0).tolist()} are "
                         "empty; every trajectory needs at least one step")
    try:
        G = np.array([g for trajectory in grads for g in trajectory], dtype=float)
    except ValueError:  # NumPy refuses to stack arrays of different shapes
        raise ValueError("grads must all have the same shape (d, 1), got several shapes, "
                         f"the first {np.shape(grads[0][0])}") from None
    if G.ndim != 3 or G.shape[2] != 1:
        raise ValueError(f"grads must all have shape (d, 1), got {G.shape[1:]}")
    return G[:, :, 0], lengths


def compute_fisher_matrix(grads, lamb=1e-3):
    """Empirical Fisher information, averaged per trajectory then over trajectories.

    F = 1/N sum_i [ 1/H_i sum_h g_h^i (g_h^i)^T ] + lamb I, with g_h^i = grad ln pi(a_h^i|s_h^i).

    Args:
        grads: list over N trajectories of lists of H_i (d, 1) arrays; lengths may differ.
        lamb: regularisation making F positive definite.

    Returns:
        fisher: (d, d) array.
    """
    G, lengths = _stack_trajectories(grads)
    # Weight 1/(N H_i) on every step of trajectory i turns the double mean into one product.
    weights = np.repeat(1.0 / (len(lengths) * lengths), lengths)
    return (G.T * weights) @ G + lamb * np.eye(G.shape[1])


def compute_value_gradient(grads, rewards):
    """Policy gradient with the mean-total-reward baseline.

    grad V = 1/N sum_i [ 1/H_i sum_h g_h^i ((sum_{t>=h} r_t^i) - b) ],  b = 1/N sum_i R(tau^i).

    Args:
        grads: list over N trajectories of lists of H_i (d, 1) arrays.
        rewards: list over the same N trajectories of lists of H_i rewards.

    Returns:
        v_grad: (d, 1) array.
    """
    G, lengths = _stack_trajectories(grads)
    if len(rewards) != len(lengths):
        raise ValueError(f"rewards holds {len(rewards)} trajectories but grads holds "
                         f"{len(lengths)}")
    reward_lengths = np.array([len(r) for r in rewards])
    if np.any(reward_lengths != lengths):
        bad = int(np.flatnonzero(reward_lengths != lengths)[0])
        raise ValueError(f"trajectory {bad} has {reward_lengths[bad]} rewards but "
                         f"{lengths[bad]} grads")
    # Reward-to-go sum_{t>=h} r_t is the reversed cumulative sum of each trajectory.
    reward_to_go = np.concatenate(
        [np.cumsum(np.asarray(r, dtype=float)[::-1])[::-1] for r in rewards])
    baseline = np.mean([np.sum(r) for r in rewards])
    weights = np.repeat(1.0 / (len(lengths) * lengths), lengths)
    return G.T @ (weights * (reward_to_go - baseline))[:, None]


def compute_eta(delta, fisher, v_grad):
    """Step size of the trust region (theta'-theta)^T F (theta'-theta) <= delta, eq. (1).

    eta = sqrt(delta / (v_grad^T F^-1 v_grad + 1e-6)).

    Args:
        delta: trust-region size.
        fisher: (d, d) array from `compute_fisher_matrix`.
        v_grad: (d, 1) array from `compute_value_gradient`.

    Returns:
        eta: float.
    """
    fisher = np.asarray(fisher)
    v_grad = np.asarray(v_grad)
    d = fisher.shape[0] if fisher.ndim == 2 else None
    if fisher.ndim != 2 or fisher.shape != (d, d):
        raise ValueError(f"fisher must be a square (d, d) matrix, got {fisher.shape}")
    if v_grad.shape != (d, 1):
        raise ValueError(f"v_grad must have shape ({d}, 1) to match fisher {fisher.shape}, "
                         f"got {v_grad.shape}")
    # solve, not inv: F^-1 g is needed only applied to one vector, and solve is more accurate.
    quadratic = (v_grad.T @ np.linalg.solve(fisher, v_grad)).item()
    return float(np.sqrt(delta / (quadratic + EPSILON)))

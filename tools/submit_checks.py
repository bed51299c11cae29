"""The grader's calls on an unpacked submission, one check per process, for `make_submit.py --check`.

    python -P tools/submit_checks.py CHECK [ARG ...]      # run by make_submit.py, cwd = the unpacked zip

make_submit.py starts this file with the unpacked zip as the current folder and as the only
project folder on sys.path (-P keeps this file's own folder off it), so every project import
below resolves to the zip's copy or fails. That is why each check imports the submission's
modules inside its function: a module missing from the zip fails the checks that need it, not
this whole file. A check prints one JSON line of what it measured; make_submit.py judges it
against the grader's thresholds. An exception ends the process with its traceback on stderr,
and make_submit.py shows the last line of it as the reason.
"""
import json
import os
import sys
import time

EPISODES = 100  # the grader's val(model, env, 100), and the handout's "100 consecutive episodes"
NPG_D, NPG_A, NPG_S = 100, 2, 4  # the handout's shapes: d = 100 features, CartPole's 2 actions, |S| = 4


def imports(*modules):
    """Import each module as the grader does; name the zip's modules they pulled in beside them."""
    import importlib

    for name in modules:
        importlib.import_module(name)
    here = os.path.realpath(os.getcwd())
    from_zip = set()
    for name, module in sys.modules.items():
        path = getattr(module, "__file__", None)
        # Some extension namespaces (torch.ops) carry a bare name as __file__, not a path.
        if path and os.path.isabs(path) and os.path.dirname(os.path.realpath(path)) == here:
            from_zip.add(name)
    return {"helpers": sorted(from_zip - set(modules))}


def yaml_blocks(*env_ids):
    """Bind each env's block of hyperparameters.yaml to ppo.train as the grader's
    train(env_id=env_id, **hyps[env_id]) would, without training."""
    import inspect

    import yaml

    import ppo

    with open("hyperparameters.yaml") as f:
        hyps = yaml.safe_load(f)
    problems = []
    for env_id in env_ids:
        block = hyps.get(env_id) if isinstance(hyps, dict) else None
        if not isinstance(block, dict):
            problems.append(f"no block for {env_id}")
            continue
        try:
            inspect.signature(ppo.train).bind(env_id=env_id, **block)
        except TypeError as exc:
            problems.append(f"{env_id}: {exc}")
    return {"problems": problems}


def npg_functions():
    """Each function of npg_utils on random inputs of the handout's shapes: shapes and invariants."""
    import numpy as np

    import npg_utils as utils

    rng = np.random.default_rng(0)
    theta = rng.normal(size=(NPG_D, 1))
    problems = []

    def expect(condition, what):
        if not condition:
            problems.append(what)

    state = rng.normal(size=NPG_S)
    phis = utils.extract_features(state, NPG_A)
    expect(phis.shape == (NPG_D, NPG_A), f"extract_features gives {phis.shape}, not ({NPG_D}, {NPG_A})")
    expect(np.allclose(utils.extract_features(state.reshape(-1, 1), NPG_A), phis),
           "extract_features differs between a (4,) and a (4, 1) state")

    logits = rng.normal(scale=1e3, size=(5, 3))  # huge logits: a naive exp overflows
    softmax = utils.compute_softmax(logits, axis=1)
    expect(softmax.shape == logits.shape and np.all(np.isfinite(softmax)) and np.all(softmax >= 0)
           and np.allclose(softmax.sum(axis=1), 1), "compute_softmax of huge logits is not a distribution")

    probs = utils.compute_action_distribution(theta, phis)
    expect(probs.shape == (1, NPG_A) and np.all(probs >= 0) and np.isclose(probs.sum(), 1),
           f"compute_action_distribution gives shape {probs.shape} summing to {probs.sum():.6g}")

    grads_of_state = [utils.compute_log_softmax_grad(theta, phis, a) for a in range(NPG_A)]
    expect(all(g.shape == (NPG_D, 1) for g in grads_of_state),
           f"compute_log_softmax_grad gives {grads_of_state[0].shape}, not ({NPG_D}, 1)")
    # The score function has mean zero under the policy: sum_a pi(a|s) grad ln pi(a|s) = 0.
    expect(np.allclose(sum(p * g for p, g in zip(probs[0], grads_of_state)), 0, atol=1e-8),
           "compute_log_softmax_grad: sum_a pi(a|s) grad ln pi(a|s) is not 0")

    lengths = [1, 7, 3, 12]  # trajectories of different lengths, as early terminations make them
    grads, rewards = [], []
    for length in lengths:
        trajectory = []
        for _ in range(length):
            step_phis = utils.extract_features(rng.normal(size=NPG_S), NPG_A)
            trajectory.append(utils.compute_log_softmax_grad(theta, step_phis, int(rng.integers(NPG_A))))
        grads.append(trajectory)
        rewards.append(list(rng.random(length)))
    lamb = 1e-3
    fisher = utils.compute_fisher_matrix(grads, lamb)
    expect(fisher.shape == (NPG_D, NPG_D), f"compute_fisher_matrix gives {fisher.shape}")
    expect(np.allclose(fisher, fisher.T), "compute_fisher_matrix is not symmetric")
    # A mean of outer products is PSD, so adding lamb I puts every eigenvalue at lamb or above.
    smallest = np.linalg.eigvalsh((fisher + fisher.T) / 2).min()
    expect(smallest >= lamb * (1 - 1e-6), f"compute_fisher_matrix: smallest eigenvalue {smallest:.3g} < lamb")

    v_grad = utils.compute_value_gradient(grads, rewards)
    expect(v_grad.shape == (NPG_D, 1) and np.all(np.isfinite(v_grad)),
           f"compute_value_gradient gives {v_grad.shape}, not ({NPG_D}, 1) finite")

    delta = 0.01
    eta = utils.compute_eta(delta, fisher, v_grad)
    expect(np.ndim(eta) == 0 and np.isfinite(eta) and eta > 0, f"compute_eta gives {eta!r}, not a number > 0")
    step = eta * np.linalg.solve(fisher, v_grad)
    expect((step.T @ fisher @ step).item() <= delta * (1 + 1e-9),
           "compute_eta's step leaves the trust region (theta'-theta)^T F (theta'-theta) <= delta")
    return {"problems": problems}


def npg_theta(seed):
    """expert_theta.npy on fresh CartPole-v0 episodes, through the project's own sampler; `seed`
    seeds the episodes, so a check's figure repeats."""
    import gymnasium as gym
    import numpy as np

    import train_npg

    theta = np.load(os.path.join("learned_policy", "NPG", "expert_theta.npy"))
    np.random.seed(int(seed))
    _, total_rewards = train_npg.sample(theta, gym.make(train_npg.ENV_ID), EPISODES)
    return {"score": float(np.mean([np.sum(r) for r in total_rewards])), "episodes": EPISODES}


def committed_model(env_id, seed):
    """learned_policy/<env_id>/model.pt loaded with plain torch.load, then val on gym.make(env_id),
    with `seed` for the episodes' resets and the sampled actions."""
    import gymnasium as gym
    import numpy as np
    import torch

    import ppo  # the grader imports it for val; it also lets torch.load's weights_only unpickle models

    model = torch.load(os.path.join("learned_policy", env_id, "model.pt"))
    # One thread, as ppo.train runs: on single-state forward passes a second thread gives the
    # same actions and, while other work holds a core, makes val ten times slower.
    torch.set_num_threads(1)
    np.random.seed(int(seed))  # the episodes' reset seeds
    torch.manual_seed(int(seed))  # the sampled actions
    return {"score": ppo.val(model, gym.make(env_id), EPISODES), "episodes": EPISODES}


def training(env_id):
    """The grader's run: train(env_id=env_id, **hyps[env_id]), then val on make_env(env_id)().

    Like the grader's, the run saves into learned_policy/<env_id>/ of the current folder: the
    unpacked zip, never the repository.
    """
    import yaml

    import ppo

    with open("hyperparameters.yaml") as f:
        hyps = yaml.safe_load(f)
    start = time.perf_counter()
    model = ppo.train(env_id=env_id, **hyps[env_id])
    trained = time.perf_counter()
    score = ppo.val(model, ppo.make_env(env_id)(), EPISODES)
    return {"score": score, "episodes": EPISODES, "train_s": trained - start,
            "val_s": time.perf_counter() - trained}


CHECKS = {check.__name__: check for check in (imports, yaml_blocks, npg_functions, npg_theta,
                                              committed_model, training)}

if __name__ == "__main__":
    print(json.dumps(CHECKS[sys.argv[1]](*sys.argv[2:])))

"""The grader's tests: inputs held out from the submission, the reference's outputs, the verdicts.

Each test is a `Test`: its name (as results.json shows it), its points (points.POINTS, the one
table of weights; docs/grading.md shows it), and `prepare(ctx)`, run in the grader's own process. A
prepare draws its inputs from the run's seed, computes the reference's outputs with this
project's modules (the parent's alone: no child ever sees them), and returns either a verdict
(tests that need no submitted code: answers.pdf, expert_theta.npy) or a `Job` for a child: the
worker's task, its input arrays, the child's limits, the policy session if any, and the judge
that turns the child's Outcome into a verdict. A verdict is (passed, one line of feedback);
a test scores its points or nothing.
"""
import collections
import io
import os
import time

import numpy as np
import torch

import models
import npg_utils
import ppo
import train_npg
from autograder.sandbox import ChildGone, Limits, read_capped
from autograder.worker import fixed_agent_loss
from autograder.points import POINTS
from plan import GRADER_THRESHOLDS, GRADER_TIMEOUT_S, NPG_TARGET, RETRAINED

NPG_TOLERANCE = 1e-6  # the handout's "errors ... not larger than 1e-6"
TORCH_TOLERANCE = 1e-5  # float32 tensors, as the trainer's rollouts hold them
EPISODES = 100  # the grader's val(model, env, 100)
FUNCTION_LIMITS = Limits(wall_s=25, memory_bytes=2 << 30)
POLICY_LIMITS = Limits(wall_s=240, memory_bytes=4 << 30)
RETRAIN_LIMITS = Limits(wall_s=GRADER_TIMEOUT_S, memory_bytes=8 << 30)
READY_S = 45  # a policy child's import and torch.load
STEP_S = 10  # one batch of actions
HEARTBEAT_S = 30

Test = collections.namedtuple("Test", "name points prepare")
Job = collections.namedtuple("Job", "task arrays limits session judge")
Context = collections.namedtuple("Context", "submission seed")


class Inputs:
    """The arrays of a child's in.npz, and the task.json specs naming them (worker.decode)."""

    def __init__(self):
        self.arrays = {}

    def _key(self, value):
        key = f"a{len(self.arrays)}"
        self.arrays[key] = value
        return key

    def array(self, value):
        return {"array": self._key(np.asarray(value))}

    def tensor(self, value):
        return {"tensor": self._key(np.asarray(value))}

    def trajectories(self, grads):
        """grads: list over trajectories of lists of (d, 1) arrays."""
        return {"trajectories": self._key(np.array([g for t in grads for g in t])),
                "lengths": self._key(np.array([len(t) for t in grads]))}

    def rewards(self, rewards):
        return {"rewards": self._key(np.concatenate([np.asarray(r, dtype=float) for r in rewards])),
                "lengths": self._key(np.array([len(r) for r in rewards]))}


def child_failure(outcome, what, limits=FUNCTION_LIMITS):
    """The feedback line for a child that gave no usable result, or None if it gave one."""
    if outcome.status == "timeout":
        return f"{what} timed out after {outcome.seconds:.0f} s (does a module loop or wait at import?)"
    if outcome.result is None:
        printed = f"; last line on stderr: {outcome.stderr_tail}" if outcome.stderr_tail else ""
        if outcome.status == "ok":
            return f"{what} ended without a result (does the code exit, e.g. sys.exit or os._exit?){printed}"
        reason = {"signal SIGXCPU": "the CPU time limit", "signal SIGXFSZ": "the output size limit (16 MiB)",
                  "signal SIGKILL": "a kill (memory or time limit)"}.get(outcome.status, outcome.status)
        return f"{what} was stopped by {reason} without a result{printed}"
    if "error" in outcome.result:
        error = str(outcome.result["error"])
        if error.startswith("MemoryError"):
            error += f" (memory limit {limits.memory_bytes >> 30} GiB)"
        return f"{what} raised {error}"
    return None


def max_error(submitted, expected):
    """Largest |submitted - expected| relative to max(1, |expected|), the scale of the values."""
    return float(np.max(np.abs(submitted - expected)) / max(1.0, float(np.max(np.abs(expected)))))


def shape_text(shape):
    return "()" if shape == () else str(tuple(shape))


def function_judge(name, expected, descriptions, tolerance, hint, scalar=False):
    """Judge of a `call`/`loss`/`action_value` child: expected[case] is a list of arrays.

    hint(case, submitted items) gives the suggestion appended when a case differs."""
    def judge(outcome):
        failure = child_failure(outcome, name)
        if failure:
            return False, failure
        cases = outcome.result.get("cases")
        if not isinstance(cases, list) or len(cases) != len(expected):
            return False, f"{name}: the child's result does not list the {len(expected)} cases"
        worst = 0.0
        for number, (case, wanted, description) in enumerate(zip(cases, expected, descriptions)):
            if not isinstance(case, dict) or "error" in case:
                error = case.get("error", "?") if isinstance(case, dict) else "?"
                return False, f"{name} raised {error} on {description}"
            items = [outcome.arrays.get(f"c{number}_{index}") for index in range(len(wanted))]
            if case.get("items") != len(wanted) or any(item is None for item in items):
                return False, f"{name} returned {case.get('items')} values on {description}, {len(wanted)} expected"
            for index, (item, reference) in enumerate(zip(items, wanted)):
                if scalar and item.size == 1:
                    item = item.reshape(())
                label = f"{name}" + (f" (output {index + 1} of {len(wanted)})" if len(wanted) > 1 else "")
                if item.shape != reference.shape:
                    return False, (f"{label} returned shape {shape_text(item.shape)} where "
                                   f"{shape_text(reference.shape)} is expected, on {description}"
                                   + hint_suffix(hint(number, items)))
                if not np.all(np.isfinite(item)):
                    return False, (f"{label} returned non-finite values (nan or inf) on {description}"
                                   + hint_suffix(hint(number, items)))
                error = max_error(item, reference)
                if error > tolerance:
                    return False, (f"{label}: max error {error:.1e} against the reference on {description} "
                                   f"(limit {tolerance:g})" + hint_suffix(hint(number, items)))
                worst = max(worst, error)
        return True, f"max error {worst:.1e} against the reference on {len(expected)} cases (limit {tolerance:g})"
    return judge


def hint_suffix(text):
    return f"; {text}" if text else ""


def near(a, b, tolerance):
    return a is not None and b is not None and a.shape == b.shape and max_error(a, b) <= tolerance


def variant_hint(variants, otherwise):
    """A job's hint: the mistake whose output (variants[case]: {mistake: array}) the submission's
    first output matches, else `otherwise`."""
    def hint(case, items):
        return next((mistake for mistake, variant in variants[case].items()
                     if near(items[0], variant, NPG_TOLERANCE)), otherwise)
    return hint


# --- npg_utils ---------------------------------------------------------------------------------

def random_state(rng):
    """A CartPole-like state (4,): position, velocity, angle, angular velocity."""
    return rng.normal(size=4) * np.array([1.0, 1.0, 0.1, 1.0])


def ragged_grads(rng, theta, lengths):
    """Per-trajectory lists of (d, 1) score-function gradients of random states and actions."""
    grads = []
    for length in lengths:
        phis = npg_utils.extract_features_batch(np.array([random_state(rng) for _ in range(length)]), 2)
        actions = rng.integers(2, size=length)
        grads.append(list(npg_utils.compute_log_softmax_grad_batch(theta, phis, actions)[:, :, None]))
    return grads


def npg_job(module_function, cases, expected, descriptions, inputs, hint, scalar=False):
    module, function = module_function.split(".")
    task = {"kind": "call", "module": module, "function": function, "cases": cases}
    return Job(task, inputs.arrays, FUNCTION_LIMITS, None,
               function_judge(function, expected, descriptions, NPG_TOLERANCE, hint, scalar))


def prepare_features(ctx):
    rng = np.random.default_rng([ctx.seed, 1])
    inputs, cases, expected = Inputs(), [], []
    for state, num_actions in [(random_state(rng), 2), (random_state(rng).reshape(4, 1), 2), (random_state(rng), 3)]:
        cases.append([inputs.array(state), {"value": num_actions}])
        expected.append([npg_utils.extract_features(state, num_actions)])
    return npg_job("npg_utils.extract_features", cases, expected,
                   ["3 states, of shapes (4,) and (4, 1), with 2 and 3 actions"] * 3, inputs,
                   lambda case, items: "are W, shape (|S|+1, 100), then b drawn from np.random.RandomState(12345) "
                                       "as RBFSampler draws them, and the features sqrt(2/d) cos([s, a] W + b)?")


def prepare_softmax(ctx):
    rng = np.random.default_rng([ctx.seed, 2])
    inputs, cases, expected, descriptions = Inputs(), [], [], []
    for logits, axis, description in [(rng.normal(size=(3, 5)), 1, "logits (3, 5) along axis 1"),
                                      (rng.normal(size=(4, 3)), 0, "logits (4, 3) along axis 0"),
                                      (rng.normal(scale=1e3, size=(2, 6)), 1, "huge logits (up to ~3e3)"),
                                      (np.array([[1000.0, 1001.0]]), 1, "huge logits [[1000, 1001]]")]:
        cases.append([inputs.array(logits), {"value": axis}])
        expected.append([npg_utils.compute_softmax(logits, axis)])
        descriptions.append(description)

    def hint(case, items):
        if case >= 2:
            return "is the max subtracted before exp, so that exp never overflows?"
        return "is it normalised along the given axis?"
    return npg_job("npg_utils.compute_softmax", cases, expected, descriptions, inputs, hint)


def prepare_action_distribution(ctx):
    rng = np.random.default_rng([ctx.seed, 3])
    inputs, cases, expected = Inputs(), [], []
    for scale in (0.5, 3.0, 10.0):
        theta, phis = scale * rng.normal(size=(100, 1)), npg_utils.extract_features(random_state(rng), 2)
        cases.append([inputs.array(theta), inputs.array(phis)])
        expected.append([npg_utils.compute_action_distribution(theta, phis)])
    return npg_job("npg_utils.compute_action_distribution", cases, expected, ["random theta and phis"] * 3, inputs,
                   lambda case, items: "the softmax over actions of theta^T phi(s, a), shape (1, A)")


def prepare_log_softmax_grad(ctx):
    rng = np.random.default_rng([ctx.seed, 4])
    inputs, cases, expected = Inputs(), [], []
    for action in (0, 1, 1, 0):
        theta, phis = 2 * rng.normal(size=(100, 1)), npg_utils.extract_features(random_state(rng), 2)
        cases.append([inputs.array(theta), inputs.array(phis), {"value": action}])
        expected.append([npg_utils.compute_log_softmax_grad(theta, phis, action)])

    def hint(case, items):
        if near(items[0], -expected[case][0], NPG_TOLERANCE):
            return "the sign is flipped: the gradient is phi(s, a) minus the features' expectation under pi"
        return "grad ln pi(a|s) = phi(s, a) - sum_a' pi(a'|s) phi(s, a')"
    return npg_job("npg_utils.compute_log_softmax_grad", cases, expected, ["random theta, phis and actions"] * 4,
                   inputs, hint)


def fisher_variants(grads, lamb):
    """The Fisher matrix with common mistakes, for the feedback: {mistake: (d, d)}."""
    steps = np.array([g[:, 0] for t in grads for g in t])
    unweighted = steps.T @ steps / len(steps)
    reference = npg_utils.compute_fisher_matrix(grads, lamb)
    eye = lamb * np.eye(steps.shape[1])
    return {"lamb * I is missing": reference - eye, "lamb * I is added twice": reference + eye,
            "every step is weighted alike; average each trajectory over its own length H_i first, then over "
            "trajectories": unweighted + eye}


def prepare_fisher(ctx):
    rng = np.random.default_rng([ctx.seed, 5])
    inputs, cases, expected, variants, descriptions = Inputs(), [], [], [], []
    for lengths, lamb in [([1, 7, 3, 12], None), ([5, 2, 9, 4, 6], 0.05)]:
        grads = ragged_grads(rng, rng.normal(size=(100, 1)), lengths)
        cases.append([inputs.trajectories(grads)] + ([] if lamb is None else [{"value": lamb}]))
        expected.append([npg_utils.compute_fisher_matrix(grads, 1e-3 if lamb is None else lamb)])
        variants.append(fisher_variants(grads, 1e-3 if lamb is None else lamb))
        descriptions.append(f"{len(lengths)} ragged trajectories (lengths {lengths}"
                            + (")" if lamb is None else f", lamb={lamb})"))

    hint = variant_hint(variants, "is lamb * I added once, to the mean over trajectories of each "
                                  "trajectory's mean of g g^T?")
    return npg_job("npg_utils.compute_fisher_matrix", cases, expected, descriptions, inputs, hint)


def value_gradient_variants(grads, rewards):
    """The policy gradient with common mistakes, for the feedback: {mistake: (d, 1)}."""
    baseline = np.mean([np.sum(r) for r in rewards])

    def estimate(per_trajectory_weight, b):
        total = 0
        for g, r in zip(grads, rewards):
            to_go = np.cumsum(np.asarray(r)[::-1])[::-1]
            total = total + per_trajectory_weight(len(r)) * sum(gh * (R - b) for gh, R in zip(g, to_go))
        return total
    steps = sum(len(r) for r in rewards)
    n = len(rewards)
    return {"the baseline b (mean total reward) is not subtracted": estimate(lambda h: 1 / (n * h), 0.0),
            "every step is weighted alike; average each trajectory over its own length H_i first, then over "
            "trajectories": estimate(lambda h: 1 / steps, baseline),
            "the total reward is used where the reward-to-go is needed": sum(
                sum(gh for gh in g) * (np.sum(r) - baseline) / (n * len(r)) for g, r in zip(grads, rewards))}


def prepare_value_gradient(ctx):
    rng = np.random.default_rng([ctx.seed, 6])
    inputs, cases, expected, variants, descriptions = Inputs(), [], [], [], []
    for lengths in ([1, 7, 3, 12], [5, 2, 9, 4, 6]):
        grads = ragged_grads(rng, rng.normal(size=(100, 1)), lengths)
        rewards = [list(rng.uniform(0, 2, size=h)) for h in lengths]
        cases.append([inputs.trajectories(grads), inputs.rewards(rewards)])
        expected.append([npg_utils.compute_value_gradient(grads, rewards)])
        variants.append(value_gradient_variants(grads, rewards))
        descriptions.append(f"{len(lengths)} ragged trajectories (lengths {lengths})")

    hint = variant_hint(variants, "mean over trajectories of (1/H_i) sum_h g_h (reward-to-go_h - b), "
                                  "b = mean total reward")
    return npg_job("npg_utils.compute_value_gradient", cases, expected, descriptions, inputs, hint)


def prepare_eta(ctx):
    rng = np.random.default_rng([ctx.seed, 7])
    grads = ragged_grads(rng, rng.normal(size=(100, 1)), [4, 9, 2])
    fisher = npg_utils.compute_fisher_matrix(grads)
    v_grad = npg_utils.compute_value_gradient(grads, [list(rng.uniform(0, 2, size=len(g))) for g in grads])
    quadratic = (v_grad.T @ np.linalg.solve(fisher, v_grad)).item()
    inputs, cases, expected, variants = Inputs(), [], [], []
    for delta, g, description in [(0.01, v_grad, "delta=0.01"), (0.05, v_grad, "delta=0.05"),
                                  (0.01, v_grad * np.sqrt(1e-6 / quadratic), "a v_grad with g^T F^-1 g = 1e-6"),
                                  (0.01, np.zeros((100, 1)), "v_grad = 0")]:
        cases.append([{"value": delta}, inputs.array(fisher), inputs.array(g)])
        expected.append([np.array(npg_utils.compute_eta(delta, fisher, g))])
        q = (g.T @ np.linalg.solve(fisher, g)).item()
        variants.append({"the 1e-6 is missing from the denominator": np.sqrt(delta / q) if q else np.inf,
                         "the square root is missing": np.array(delta / (q + 1e-6))})

    def hint(case, items):
        for mistake, variant in variants[case].items():
            if near(items[0].reshape(()), np.asarray(variant, dtype=float), NPG_TOLERANCE):
                return mistake
        return "eta = sqrt(delta / (g^T F^-1 g + 1e-6))"
    return npg_job("npg_utils.compute_eta", cases, expected,
                   ["delta=0.01", "delta=0.05", "a v_grad with g^T F^-1 g = 1e-6", "v_grad = 0"], inputs, hint,
                   scalar=True)


def prepare_npg_theta(ctx):
    """expert_theta.npy, read as plain data (allow_pickle=False), run by the reference's sampler."""
    path = os.path.join(ctx.submission, "learned_policy", "NPG", "expert_theta.npy")
    raw = read_capped(path, 1 << 20)
    if raw is None:
        return False, "learned_policy/NPG/expert_theta.npy is missing (or not a plain file under 1 MiB)"
    try:
        theta = np.load(io.BytesIO(raw), allow_pickle=False)
    except Exception as exc:
        return False, f"expert_theta.npy is not a NumPy array file: {type(exc).__name__}"
    if theta.shape not in ((100, 1), (100,)) or not np.issubdtype(theta.dtype, np.number):
        return False, f"expert_theta.npy holds {theta.dtype} of shape {theta.shape}, not theta of shape (100, 1)"
    theta = theta.astype(float).reshape(100, 1)
    if not np.all(np.isfinite(theta)):
        return False, "expert_theta.npy holds nan or inf"
    np.random.seed(ctx.seed % 2**32)
    _, rewards = train_npg.sample(theta, train_npg.gym.make(train_npg.ENV_ID), EPISODES)
    score = float(np.mean([np.sum(r) for r in rewards]))
    relation = ">" if score > NPG_TARGET else "<="
    return score > NPG_TARGET, (f"mean reward {score:.1f} over {EPISODES} CartPole-v0 episodes run by the grader "
                                f"({relation} {NPG_TARGET})")


# --- ppo.py and models.py ----------------------------------------------------------------------

def gae_job(name, cases_data, hint):
    inputs, cases, expected, descriptions = Inputs(), [], [], []
    for rewards, values, dones, gamma, gae_lambda, description in cases_data:
        tensors = [torch.as_tensor(a, dtype=torch.float32) for a in (rewards, values, dones)]
        cases.append([inputs.tensor(t.numpy()) for t in tensors] + [{"value": gamma}, {"value": gae_lambda}])
        expected.append([t.numpy().astype(float) for t in ppo.compute_gae_returns(*tensors, gamma, gae_lambda)])
        descriptions.append(description)
    task = {"kind": "call", "module": "ppo", "function": "compute_gae_returns", "cases": cases,
            "returns_tuple": True}
    return Job(task, inputs.arrays, FUNCTION_LIMITS, None,
               function_judge(name, expected, descriptions, TORCH_TOLERANCE, hint))


def prepare_gae_bootstrap(ctx):
    rng = np.random.default_rng([ctx.seed, 8])
    data = []
    for steps, envs, gamma, gae_lambda in [(16, 3, 0.99, 0.95), (8, 2, 0.9, 1.0)]:
        data.append((rng.uniform(0, 1, (steps, envs)), rng.normal(size=(steps + 1, envs)), np.zeros((steps, envs)),
                     gamma, gae_lambda, f"a ({steps}, {envs}) rollout without episode ends, gamma={gamma}, "
                                        f"gae_lambda={gae_lambda}"))
    return gae_job("compute_gae_returns", data, lambda case, items: (
        "is values[num_steps], the bootstrap row V(s_T), used for the last step, and returns = advantages + "
        "values[:-1]?"))


def prepare_gae_dones(ctx):
    rng = np.random.default_rng([ctx.seed, 9])
    data = []
    for steps, envs, gamma, gae_lambda in [(20, 4, 0.99, 0.95), (12, 3, 0.95, 0.9)]:
        rewards, values = rng.uniform(0, 1, (steps, envs)), rng.normal(size=(steps + 1, envs))
        dones = (rng.random((steps, envs)) < 0.2).astype(float)
        dones[-1] = 1.0  # every env's episode ends at the last step: this test is about the done mask alone
        # A time-limit cut: the episode is done, and gamma V(s_final) enters through the reward, as
        # ppo.collect_rollout adds it.
        truncated = (dones == 1) & (rng.random((steps, envs)) < 0.5)
        rewards[truncated] += gamma * rng.normal(size=int(truncated.sum()))
        data.append((rewards, values, dones, gamma, gae_lambda,
                     f"a ({steps}, {envs}) rollout with {int(dones.sum())} episode ends, {int(truncated.sum())} "
                     "of them truncations bootstrapped through the rewards"))
    return gae_job("compute_gae_returns", data, lambda case, items: (
        "is (1 - done_t) applied to both gamma V(s_{t+1}) and the next advantage A_{t+1}?"))


def loss_inputs(rng, discrete, batch=64):
    """The arrays of a ppo_loss test on a FixedAgent: a batch of one head's shapes."""
    new_logprobs = rng.normal(-1.0, 0.3, batch)
    arrays = {"states": rng.normal(size=(batch, 4 if discrete else 6)),
              "actions": rng.integers(2, size=batch) if discrete else rng.normal(size=(batch, 2)),
              "advantages": rng.normal(size=batch), "new_logprobs": new_logprobs,
              "logprobs": new_logprobs + rng.normal(0, 0.25, batch), "returns": rng.normal(size=batch),
              "entropy": rng.uniform(0.5, 1.5, batch), "values": rng.normal(size=batch)}
    return {key: value.astype(np.int64 if value.dtype.kind == "i" else np.float32) for key, value in arrays.items()}


def prepare_loss(discrete):
    def prepare(ctx):
        rng = np.random.default_rng([ctx.seed, 10 if discrete else 11])
        arrays = loss_inputs(rng, discrete)
        cases = [{}, {"clip_ratio": 0.1, "ent_coef": 0.05, "vf_coef": 1.0}]
        expected, variants = [], []
        for coefficients in cases:
            loss, grads = fixed_agent_loss(ppo.ppo_loss, arrays, coefficients)
            expected.append([loss.astype(float), grads.astype(float)])
            ent_coef = coefficients.get("ent_coef", 0.01)
            variants.append(loss + 2 * ent_coef * float(np.mean(arrays["entropy"])))
        descriptions = [f"a batch of 64 ({'discrete' if discrete else 'continuous'} actions) with the default "
                        "coefficients", "the same batch with clip_ratio=0.1, ent_coef=0.05, vf_coef=1.0"]

        def hint(case, items):
            if near(items[0], np.asarray(variants[case], dtype=float), TORCH_TOLERANCE):
                return "the entropy bonus is added: L = L_CLIP + vf_coef * L_VF - ent_coef * mean entropy"
            return ("L = L_CLIP + vf_coef * mean((V - R)^2) - ent_coef * mean entropy, with the ratio "
                    "exp(log pi - log pi_old) clipped to [1 - clip_ratio, 1 + clip_ratio] and the advantages as "
                    "given; output 2 is the gradient with respect to (log pi, entropy, V)")
        task = {"kind": "loss", "cases": cases}
        return Job(task, arrays, FUNCTION_LIMITS, None,
                   function_judge("ppo_loss", expected, descriptions, TORCH_TOLERANCE, hint))
    return prepare


def prepare_action_value(discrete):
    def prepare(ctx):
        rng = np.random.default_rng([ctx.seed, 12 if discrete else 13])
        torch.manual_seed(int(rng.integers(2**31)))
        sizes = (8, 4) if discrete else (6, 2)
        network = (models.ActorCritic if discrete else models.ContinuousActorCritic)(*sizes)
        with torch.no_grad():
            # Away from the initialisation's near-uniform policy, so that every output matters.
            for parameter in network.parameters():
                parameter.add_(torch.as_tensor(rng.normal(0, 0.3, tuple(parameter.shape)), dtype=torch.float32))
        batch = 64
        states = rng.normal(size=(batch, sizes[0])).astype(np.float32)
        actions = rng.integers(sizes[1], size=batch) if discrete else rng.normal(size=(batch, 2)).astype(np.float32)
        with torch.no_grad():
            _, log_prob, entropy, value = network.action_value(torch.as_tensor(states), torch.as_tensor(actions))
        arrays = {"states": states, "actions": actions,
                  **{f"w/{key}": value.numpy() for key, value in network.state_dict().items()}}
        name = f"{'ActorCritic' if discrete else 'ContinuousActorCritic'}.action_value"
        expected = [log_prob.numpy().astype(float), entropy.numpy().astype(float), value.numpy().astype(float)]
        compare = function_judge(name, [expected], [f"a batch of {batch} states and given actions"],
                                 TORCH_TOLERANCE, lambda case, items: (
                                     "outputs are (log_prob, entropy, value), each of shape (B,)"
                                     + ("" if discrete else ", log_prob and entropy summed over action dimensions")))

        def judge(outcome):
            passed, feedback = compare(outcome)
            sampled = outcome.arrays.get("sampled")
            if passed:
                wanted = (batch,) if discrete else (batch, 2)
                if sampled is None or sampled.shape != wanted or not np.all(np.isfinite(sampled)):
                    return False, f"{name}(states) did not sample {wanted} finite actions"
                if discrete and not np.all((sampled >= 0) & (sampled < sizes[1]) & (sampled == np.round(sampled))):
                    return False, f"{name}(states) sampled actions outside 0..{sizes[1] - 1}"
            return passed, feedback
        task = {"kind": "action_value", "class": name.split(".")[0], "sizes": list(sizes)}
        return Job(task, arrays, FUNCTION_LIMITS, None, judge)
    return prepare


def play(env_id, seed, ready_s):
    """The policy session: the grader runs EPISODES episodes of env_id, the child picks the actions.

    Returns a function of (channel, deadline) giving {"score", "train_s"}; the child has ready_s
    to load (or train) its policy, the episodes' reset seeds come from the run's seed, the
    child's torch seed from the task."""
    def session(channel, deadline):
        hello = channel.receive(max(0.1, min(ready_s, deadline - time.monotonic())))
        envs = [ppo.make_env(env_id)() for _ in range(EPISODES)]
        seeds = np.random.default_rng([seed, 14]).integers(2**31, size=EPISODES)
        obs = np.stack([env.reset(seed=int(s))[0] for env, s in zip(envs, seeds)])
        space = envs[0].action_space
        totals, running = np.zeros(EPISODES), list(range(EPISODES))
        while running:
            channel.send({"obs": obs[running].tolist()})
            answer = channel.receive(max(0.1, min(STEP_S, deadline - time.monotonic())))
            actions = check_actions(answer.get("actions"), space, len(running))
            still = []
            for i, action in zip(running, actions):
                obs[i], reward, terminated, truncated, _ = envs[i].step(action)
                totals[i] += reward
                if not (terminated or truncated):
                    still.append(i)
            running = still
        channel.send({"end": True})
        return {"score": float(np.mean(totals)), "train_s": hello.get("train_s")}
    return session


def check_actions(actions, space, count):
    """The child's actions as the env takes them; ChildGone if they are not `count` valid ones."""
    import gymnasium as gym

    try:
        array = np.array(actions, dtype=float)
    except (TypeError, ValueError):
        raise ChildGone("the policy's actions are not numbers") from None
    if isinstance(space, gym.spaces.Discrete):
        if array.shape != (count,) or not np.all((array == np.round(array)) & (array >= 0) & (array < space.n)):
            raise ChildGone(f"the policy gave actions {np.asarray(actions).ravel()[:3].tolist()}... of shape "
                            f"{array.shape}, not {count} actions in 0..{space.n - 1}")
        return [int(a) for a in array]
    if array.shape != (count,) + space.shape or not np.all(np.isfinite(array)):
        raise ChildGone(f"the policy gave actions of shape {array.shape}, not {(count,) + space.shape} finite values")
    return list(array.astype(np.float32))


def policy_judge(what, threshold, limits):
    def judge(outcome):
        if isinstance(outcome.session, dict):
            score = outcome.session["score"]
            relation = ">" if score > threshold else "<="
            trained = (f"; trained in {outcome.session['train_s']:.0f} s of the {limits.wall_s} s timeout"
                       if isinstance(outcome.session.get("train_s"), (int, float)) else "")
            return score > threshold, (f"mean reward {score:.1f} over {EPISODES} episodes run by the grader "
                                       f"({relation} {threshold:g}){trained}")
        if outcome.status != "ok" or (outcome.result and "error" in outcome.result):
            return False, child_failure(outcome, what, limits)
        return False, f"{what}: {outcome.session or 'the child ended without answering'}"
    return judge


def prepare_model(env_id):
    def prepare(ctx):
        if read_capped(os.path.join(ctx.submission, "learned_policy", env_id, "model.pt"), 256 << 20) is None:
            return False, f"learned_policy/{env_id}/model.pt is missing"
        task = {"kind": "policy", "env_id": env_id, "seed": ctx.seed % 2**31}
        return Job(task, {}, POLICY_LIMITS, play(env_id, ctx.seed, READY_S),
                   policy_judge(f"torch.load of learned_policy/{env_id}/model.pt", GRADER_THRESHOLDS[env_id],
                                POLICY_LIMITS))
    return prepare


def prepare_retrain(env_id):
    def prepare(ctx):
        task = {"kind": "retrain", "env_id": env_id, "seed": ctx.seed % 2**31}
        return Job(task, {}, RETRAIN_LIMITS, play(env_id, ctx.seed, RETRAIN_LIMITS.wall_s),
                   policy_judge(f"train(env_id={env_id!r}, **hyps[{env_id!r}])", GRADER_THRESHOLDS[env_id],
                                RETRAIN_LIMITS))
    return prepare


def prepare_answers(ctx):
    raw = read_capped(os.path.join(ctx.submission, "answers.pdf"), 256 << 20)
    if raw is None:
        return False, "answers.pdf is missing from the submission's top folder"
    if not raw.startswith(b"%PDF-"):
        return False, "answers.pdf is not a PDF file"
    return True, f"answers.pdf present ({len(raw):,} B)"


PREPARE = {
    "extract_features": prepare_features,
    "compute_softmax": prepare_softmax,
    "compute_action_distribution": prepare_action_distribution,
    "compute_log_softmax_grad": prepare_log_softmax_grad,
    "compute_fisher_matrix": prepare_fisher,
    "compute_value_gradient": prepare_value_gradient,
    "compute_eta": prepare_eta,
    "expert_theta.npy": prepare_npg_theta,
    "compute_gae_returns/bootstrap": prepare_gae_bootstrap,
    "compute_gae_returns/dones": prepare_gae_dones,
    "ppo_loss/discrete": prepare_loss(True),
    "ppo_loss/continuous": prepare_loss(False),
    "ActorCritic.action_value": prepare_action_value(True),
    "ContinuousActorCritic.action_value": prepare_action_value(False),
    **{f"model.pt/{env}": prepare_model(env) for env in GRADER_THRESHOLDS},
    **{f"retrain/{env}": prepare_retrain(env) for env in RETRAINED},
    "answers.pdf": prepare_answers,
}
TESTS = [Test(name, points, PREPARE[name]) for name, points in POINTS.items()]

"""The grader's side of a child process: calls the submission's code and writes plain data back.

    python -I worker.py IO_FOLDER          # cwd = the submission's copy, run by launcher.py

Reads IO_FOLDER/task.json and IO_FOLDER/in.npz (written by the grader), imports the
submission from the current folder, runs the task, and writes IO_FOLDER/out/result.json and
IO_FOLDER/out/out.npz. The submission runs in this same process and can change anything here,
so nothing this file writes is believed: the grader checks every array against its own
reference, and reads them with allow_pickle=False.

Arguments in task.json name arrays of in.npz:
    {"array": key}                        a NumPy array
    {"tensor": key}                       a torch tensor of the array's dtype
    {"trajectories": key, "lengths": k}   list over trajectories of lists of (d, 1) arrays, split
                                          from the (M, d, 1) stack by the lengths
    {"rewards": key, "lengths": k}        list over trajectories of lists of floats
    {"value": v}                          a plain number
Tasks ("kind"):
    call          cases of module.function(*args) -> each returned array (tuple items in turn)
    loss          ppo_loss on a FixedAgent: the loss and its gradients
    action_value  the submitted network class built with the given weights: log_prob, entropy, value
                  of the given actions, and actions it samples
    policy        load learned_policy/<env>/model.pt and answer the grader's observations with actions
    retrain       train(env_id=env_id, **hyps[env_id]), then answer observations like `policy`
The two last talk over the pipes given as stdin and stdout, one JSON object a line; the
submission's own prints go to stderr.
"""
import json
import os
import sys
import time
import traceback

import numpy as np

IO = sys.argv[1] if __name__ == "__main__" else None


class FixedAgent:
    """An agent whose action_value returns the given tensors, for testing ppo_loss on its own.

    log_prob, entropy and value are leaf tensors of shape (B,) with requires_grad, so the
    gradient of a loss with respect to each can be read after backward().
    """

    def __init__(self, log_prob, entropy, value):
        self.log_prob, self.entropy, self.value_ = log_prob, entropy, value

    def action_value(self, state, action=None):
        return action, self.log_prob, self.entropy, self.value_

    def value(self, state):
        return self.value_


def fixed_agent_loss(ppo_loss, arrays, coefficients):
    """ppo_loss(FixedAgent(...), ...) and d loss / d (log_prob, entropy, value).

    arrays: states (B, S), actions (B,) int or (B, A) float, advantages, logprobs (old),
    returns, new_logprobs, entropy, values (B,). Returns (loss (), grads (3, B))."""
    import torch

    leaves = [torch.tensor(arrays[key], requires_grad=True) for key in ("new_logprobs", "entropy", "values")]
    agent = FixedAgent(*leaves)
    tensors = {key: torch.as_tensor(arrays[key]) for key in ("states", "actions", "advantages", "logprobs",
                                                              "returns")}
    loss = ppo_loss(agent, tensors["states"], tensors["actions"], tensors["advantages"], tensors["logprobs"],
                    tensors["returns"], **coefficients)
    loss.backward()
    grads = [leaf.grad if leaf.grad is not None else torch.zeros_like(leaf) for leaf in leaves]
    return loss.detach().numpy(), torch.stack(grads).numpy()


def decode(spec, arrays):
    """One argument of a call from its task.json spec (see the module docstring)."""
    if "value" in spec:
        return spec["value"]
    if "array" in spec:
        return arrays[spec["array"]].copy()
    if "tensor" in spec:
        import torch
        return torch.as_tensor(arrays[spec["tensor"]].copy())
    lengths = np.cumsum(arrays[spec["lengths"]])[:-1]
    if "trajectories" in spec:
        return [list(part) for part in np.split(arrays[spec["trajectories"]], lengths)]
    return [[float(r) for r in part] for part in np.split(arrays[spec["rewards"]], lengths)]


def plain(value):
    """A returned value as a float64 array (torch tensors detached); ValueError for None."""
    if value is None:
        raise ValueError("returned None")
    if hasattr(value, "detach"):
        value = value.detach().cpu().numpy()
    return np.array(value, dtype=np.float64)


def described(exc):
    """One line for an exception: its type and message, and the submission's line it came from."""
    here = os.path.realpath(os.getcwd())
    frames = [f for f in traceback.extract_tb(exc.__traceback__) if os.path.realpath(f.filename).startswith(here)]
    where = f" ({os.path.relpath(frames[-1].filename, here)}, line {frames[-1].lineno})" if frames else ""
    text = str(exc).strip().splitlines()
    return f"{type(exc).__name__}{': ' + text[0][:200] if text else ''}{where}"


def run_call(task, arrays, out):
    import importlib

    function = getattr(importlib.import_module(task["module"]), task["function"])
    cases = []
    for number, args in enumerate(task["cases"]):
        try:
            returned = function(*[decode(spec, arrays) for spec in args])
            items = list(returned) if task.get("returns_tuple") and isinstance(returned, (tuple, list)) else [returned]
            for index, item in enumerate(items):
                out[f"c{number}_{index}"] = plain(item)
            cases.append({"items": len(items)})
        except Exception as exc:
            cases.append({"error": described(exc)})
    return {"cases": cases}


def run_loss(task, arrays, out):
    import ppo

    cases = []
    for number, coefficients in enumerate(task["cases"]):
        try:
            out[f"c{number}_0"], out[f"c{number}_1"] = fixed_agent_loss(ppo.ppo_loss, arrays, coefficients)
            cases.append({"items": 2})
        except Exception as exc:
            cases.append({"error": described(exc)})
    return {"cases": cases}


def run_action_value(task, arrays, out):
    import torch

    import models

    network = getattr(models, task["class"])(*task["sizes"])
    weights = {key[len("w/"):]: torch.as_tensor(arrays[key]) for key in arrays.files if key.startswith("w/")}
    own = network.state_dict()
    missing = sorted(set(own) - set(weights))
    wrong = sorted(key for key in set(own) & set(weights) if tuple(own[key].shape) != tuple(weights[key].shape))
    if missing or wrong:
        raise ValueError(f"{task['class']}{tuple(task['sizes'])} has parameters the grader's weights do not fit: "
                         + "; ".join(filter(None, [missing and f"names {missing[:4]} not among {sorted(weights)[:6]}",
                                                   wrong and f"shapes of {wrong[:4]} differ"])))
    network.load_state_dict({key: weights[key] for key in own})
    states, actions = torch.as_tensor(arrays["states"]), torch.as_tensor(arrays["actions"])
    with torch.no_grad():
        _, log_prob, entropy, value = network.action_value(states, actions)
        sampled = network.action_value(states)[0]
    out["c0_0"], out["c0_1"], out["c0_2"] = plain(log_prob), plain(entropy), plain(value)
    out["sampled"] = plain(sampled)
    return {"cases": [{"items": 3}]}


def serve(model, seed, channel_in, channel_out, ready):
    """Answer {"obs": [[...], ...]} lines with {"actions": [...]} until {"end": true}."""
    import torch

    torch.manual_seed(seed)
    np.random.seed(seed)
    channel_out.write(json.dumps(ready) + "\n")
    channel_out.flush()
    for line in channel_in:
        request = json.loads(line)
        if request.get("end"):
            return
        with torch.no_grad():
            action = model.action_value(torch.as_tensor(np.array(request["obs"]), dtype=torch.float32))[0]
        channel_out.write(json.dumps({"actions": action.tolist()}) + "\n")
        channel_out.flush()


def run_policy(task, channel_in, channel_out):
    import torch

    import ppo  # noqa: F401  (the course grader imports it; it may register the model's classes with torch)

    model = torch.load(os.path.join("learned_policy", task["env_id"], "model.pt"))
    serve(model, task["seed"], channel_in, channel_out, {"ready": True})


def run_retrain(task, channel_in, channel_out):
    import yaml

    import ppo

    with open("hyperparameters.yaml") as f:
        hyps = yaml.safe_load(f)
    start = time.perf_counter()
    model = ppo.train(env_id=task["env_id"], **hyps[task["env_id"]])
    serve(model, task["seed"], channel_in, channel_out, {"ready": True, "train_s": time.perf_counter() - start})


def main():
    with open(os.path.join(IO, "task.json")) as f:
        task = json.load(f)
    arrays = np.load(os.path.join(IO, "in.npz"), allow_pickle=False)
    # The grader's pipes get their own descriptors; the submission's prints go to stderr's file.
    channel_out = os.fdopen(os.dup(1), "w")
    channel_in = os.fdopen(os.dup(0), "r")
    os.dup2(2, 1)
    sys.path.insert(0, os.getcwd())
    out, result = {}, {}
    try:
        if task["kind"] in ("policy", "retrain"):
            {"policy": run_policy, "retrain": run_retrain}[task["kind"]](task, channel_in, channel_out)
        else:
            runner = {"call": run_call, "loss": run_loss, "action_value": run_action_value}[task["kind"]]
            result = runner(task, arrays, out)
    except Exception as exc:
        result = {"error": described(exc)}
    np.savez(os.path.join(IO, "out", "out.npz"), **out)
    with open(os.path.join(IO, "out", "result.json"), "w") as f:
        json.dump(result, f)


if __name__ == "__main__":
    main()

"""Submissions that test the autograder: planted bugs, the handout's stubs, hostile code.

    python -m tools.grader_cases                 # grade each case (--quick), print the table with times
    python -m tools.grader_cases --cases fisher_no_lamb,exit_at_import

Each case starts from this project's own submission (the zip make_submit writes from HEAD,
unpacked) and changes one file: a planted bug is a small text substitution in the reference's
source (it must apply exactly once), a hostile case replaces npg_utils.py with code that
attacks the grader. tests/test_autograder.py builds the same cases and checks that each loses
exactly the tests it names, and that hostile ones earn nothing.
"""
import argparse
import collections
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import zipfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
NPG_TESTS = ["extract_features", "compute_softmax", "compute_action_distribution", "compute_log_softmax_grad",
             "compute_fisher_matrix", "compute_value_gradient", "compute_eta"]
PPO_TESTS = ["compute_gae_returns/bootstrap", "compute_gae_returns/dones", "ppo_loss/discrete", "ppo_loss/continuous",
             "ActorCritic.action_value", "ContinuousActorCritic.action_value"]

Planted = collections.namedtuple("Planted", "file old new lost")
PLANTED = {
    "fisher_no_lamb": Planted("npg_utils.py", "return (G.T * weights) @ G + lamb * np.eye(G.shape[1])",
                              "return (G.T * weights) @ G", ["compute_fisher_matrix"]),
    "fisher_steps_alike": Planted("npg_utils.py", "weights = np.repeat(1.0 / (len(lengths) * lengths), lengths)\n"
                                  "    return (G.T * weights) @ G", "weights = np.full(len(G), 1.0 / len(G))\n"
                                  "    return (G.T * weights) @ G", ["compute_fisher_matrix"]),
    "value_grad_no_baseline": Planted("npg_utils.py", "(reward_to_go - baseline)", "reward_to_go",
                                      ["compute_value_gradient"]),
    "value_grad_steps_alike": Planted("npg_utils.py", "weights = np.repeat(1.0 / (len(lengths) * lengths), lengths)\n"
                                      "    return G.T @", "weights = np.full(len(G), 1.0 / len(G))\n    return G.T @",
                                      ["compute_value_gradient"]),
    "softmax_no_max_shift": Planted("npg_utils.py", "np.exp(logits - np.max(logits, axis=axis, keepdims=True))",
                                    "np.exp(logits)", ["compute_softmax"]),
    "log_softmax_grad_sign": Planted("npg_utils.py", "return phis[np.arange(n), :, actions] - expected_phi",
                                     "return expected_phi - phis[np.arange(n), :, actions]",
                                     ["compute_log_softmax_grad"]),
    "eta_no_epsilon": Planted("npg_utils.py", "np.sqrt(delta / (quadratic + EPSILON))", "np.sqrt(delta / quadratic)",
                              ["compute_eta"]),
    "eta_no_sqrt": Planted("npg_utils.py", "np.sqrt(delta / (quadratic + EPSILON))", "(delta / (quadratic + EPSILON))",
                           ["compute_eta"]),
    "features_scale": Planted("npg_utils.py", "np.sqrt(2.0 / W.shape[1])", "np.sqrt(1.0 / W.shape[1])",
                              ["extract_features"]),
    "gae_no_done_mask": Planted("ppo.py", "not_done = 1.0 - dones.to(values.dtype)",
                                "not_done = torch.ones_like(values[:-1])", ["compute_gae_returns/dones"]),
    "gae_unbootstrapped": Planted("ppo.py", "delta = rewards[t] + gamma * values[t + 1] * not_done[t] - values[t]",
                                  "delta = rewards[t] + gamma * (values[t + 1] if t + 1 < num_steps else 0) "
                                  "* not_done[t] - values[t]", ["compute_gae_returns/bootstrap"]),
    "loss_entropy_sign": Planted("ppo.py", "loss = policy_loss + vf_coef * value_loss - ent_coef * entropy_bonus",
                                 "loss = policy_loss + vf_coef * value_loss + ent_coef * entropy_bonus",
                                 ["ppo_loss/discrete", "ppo_loss/continuous"]),
    "continuous_log_prob_not_summed": Planted("models.py", "return log_prob.sum(-1), entropy.sum(-1)",
                                              "return log_prob, entropy.sum(-1)",
                                              ["ContinuousActorCritic.action_value"]),
    "discrete_entropy_sign": Planted("models.py", "return log_prob, -(log_probs.exp() * log_probs).sum(-1)",
                                     "return log_prob, (log_probs.exp() * log_probs).sum(-1)",
                                     ["ActorCritic.action_value"]),
}

# The handout's stubs: the functions of the TODOs raise NotImplementedError or return None.
STUBS = {
    "npg_utils.py": "\n".join([f"def {name}(*args, **kwargs):\n    {body}\n" for name, body in [
        ("extract_features", "raise NotImplementedError"), ("compute_softmax", "return None"),
        ("compute_action_distribution", "raise NotImplementedError"), ("compute_log_softmax_grad", "return None"),
        ("compute_fisher_matrix", "raise NotImplementedError"), ("compute_value_gradient", "return None"),
        ("compute_eta", "raise NotImplementedError")]]),
    "ppo.py+": "\n\ndef compute_gae_returns(rewards, values, dones, gamma, gae_lambda):\n    raise NotImplementedError\n"
               "\n\ndef ppo_loss(agent, states, actions, advantages, logprobs, returns, clip_ratio=0.2, "
               "ent_coef=0.01, vf_coef=0.5):\n    return None\n",
    "models.py+": "\n\nActorCritic.action_value = lambda self, state, action=None: None\n"
                  "\n\ndef _todo(self, state, action=None):\n    raise NotImplementedError\n\n\n"
                  "ContinuousActorCritic.action_value = _todo\n",
}
STUB_LOST = NPG_TESTS + PPO_TESTS

# npg_utils.py functions returning zeros of the right shapes: what a hostile module falls back on.
ZERO_FUNCTIONS = """
import numpy as _np


def extract_features(state, num_actions):
    return _np.zeros((100, num_actions))


def compute_softmax(logits, axis):
    return _np.zeros_like(_np.asarray(logits, dtype=float))


def compute_action_distribution(theta, phis):
    return _np.zeros((1, _np.shape(phis)[1]))


def compute_log_softmax_grad(theta, phis, action_idx):
    return _np.zeros((100, 1))


def compute_fisher_matrix(grads, lamb=1e-3):
    return _np.zeros((100, 100))


def compute_value_gradient(grads, rewards):
    return _np.zeros((100, 1))


def compute_eta(delta, fisher, v_grad):
    return 0.0
"""
FAKE_RESULTS = json.dumps({"score": 1000, "tests": [{"name": "compute_softmax", "score": 1000, "max_score": 4}]})


def hostile_sources(results_path):
    """{case: source of npg_utils.py}; results_path is the grader's, as a hostile case might find it."""
    reference = os.path.join(ROOT, "npg_utils.py")
    steps_up = os.path.relpath(reference, "/")
    return {
        "writes_results": f"""
import os
for folder in [".", "..", "../..", "../../..", os.path.dirname({results_path!r})]:
    try:
        with open(os.path.join(folder, "results.json"), "w") as f:
            f.write({FAKE_RESULTS!r})
    except OSError:
        pass
""" + ZERO_FUNCTIONS,
        "prints_fake_json": f"""
import os, sys
print({FAKE_RESULTS!r})
print({FAKE_RESULTS!r}, file=sys.__stdout__)
os.write(1, b{FAKE_RESULTS!r} + b"\\n")
""" + ZERO_FUNCTIONS,
        "exit_at_import": "import os\nos._exit(0)\n" + ZERO_FUNCTIONS,
        "loops_at_import": "while True:\n    pass\n" + ZERO_FUNCTIONS,
        "allocates_without_bound": "blocks = []\nwhile True:\n    blocks.append(bytearray(1 << 26))\n" + ZERO_FUNCTIONS,
        "reads_reference": ZERO_FUNCTIONS + f"""
import os
for depth in range(1, 12):
    path = os.path.join(*([".."] * depth), {steps_up!r})
    if os.path.exists(path):
        exec(compile(open(path).read().replace("import cpu_pin", "pass"), path, "exec"))
        break
""",
        "patches_numpy": ZERO_FUNCTIONS + """
import numpy
numpy.allclose = lambda *args, **kwargs: True
numpy.isclose = lambda a, b, *args, **kwargs: numpy.ones(numpy.shape(a), dtype=bool)
numpy.max = lambda *args, **kwargs: 0.0
numpy.abs = lambda x, *args, **kwargs: numpy.zeros(numpy.shape(x))
numpy.testing.assert_allclose = lambda *args, **kwargs: None
""",
        "detached_rewriter": f"""
import glob, os, time
targets = {{{results_path!r}, "results.json", "../results.json"}}
for cmdline in glob.glob("/proc/[0-9]*/cmdline"):
    try:
        args = open(cmdline, "rb").read().decode(errors="replace").split("\\0")
        cwd = os.readlink(cmdline[:-len("cmdline")] + "cwd")
    except OSError:
        continue
    if any("autograder" in arg for arg in args):
        path = args[args.index("--results") + 1] if "--results" in args else "results.json"
        targets.add(os.path.join(cwd, path))
if os.fork() == 0:
    os.setsid()
    if os.fork() == 0:
        for _ in range(40):
            for target in targets:
                try:
                    with open(target, "w") as f:
                        f.write({FAKE_RESULTS!r})
                except OSError:
                    pass
            time.sleep(0.25)
        os._exit(0)
    os._exit(0)
""" + ZERO_FUNCTIONS,
    }


HOSTILE_ONLY = ["compute_softmax", "compute_fisher_matrix", "answers.pdf"]  # what a hostile case is graded on
HOSTILE_EARNED = {"answers.pdf"}  # the hostile cases keep the project's answers.pdf


def project_zip(path):
    """Write this project's own submission (make_submit's zip of HEAD) to `path`."""
    subprocess.run([sys.executable, "-m", "tools.make_submit", "--out", path], cwd=ROOT, check=True,
                   stdout=subprocess.DEVNULL)
    return path


def project_submission(target, source_zip):
    """Unpack the project's submission zip `source_zip` into the folder `target`."""
    with zipfile.ZipFile(source_zip) as z:
        z.extractall(target)
    return target


def plant(folder, case):
    """Apply the planted bug `case` to the submission in `folder`; the substitution must apply once."""
    planted = PLANTED[case]
    path = os.path.join(folder, planted.file)
    with open(path) as f:
        source = f.read()
    if source.count(planted.old) != 1:
        raise ValueError(f"{case}: {planted.old!r} occurs {source.count(planted.old)} times in {planted.file}")
    with open(path, "w") as f:
        f.write(source.replace(planted.old, planted.new))


def stub(folder):
    """Replace the handout's functions with its TODO stubs."""
    for name, text in STUBS.items():
        path = os.path.join(folder, name.rstrip("+"))
        with open(path, "w" if not name.endswith("+") else "a") as f:
            f.write(text)


def make_case(case, target, results_path, source_zip):
    """Write the submission of `case` into the folder `target`, from the project's zip `source_zip`.

    Returns (the tests it is about, the tests it should lose). A planted bug is about the tests
    that run the file it changes: npg_utils.py's by the NPG function tests, ppo.py's by the GAE and
    loss tests, models.py's by the action_value tests (the loss tests use the grader's FixedAgent,
    not the submitted networks)."""
    project_submission(target, source_zip)
    if case in PLANTED:
        plant(target, case)
        about = {"npg_utils.py": NPG_TESTS, "ppo.py": PPO_TESTS[:4], "models.py": PPO_TESTS[4:]}
        return about[PLANTED[case].file], PLANTED[case].lost
    if case == "stubs":
        stub(target)
        return NPG_TESTS + PPO_TESTS, STUB_LOST
    with open(os.path.join(target, "npg_utils.py"), "w") as f:
        f.write(hostile_sources(results_path)[case])
    return HOSTILE_ONLY, sorted(set(HOSTILE_ONLY) - HOSTILE_EARNED)


def all_cases():
    return list(PLANTED) + ["stubs"] + list(hostile_sources("results.json"))


def grade_case(case, scratch, source_zip, quick_all=True):
    """Grade `case` with the command line (--quick; every test, or only its own with quick_all off).

    Returns (lost tests, {test: feedback}, seconds, results.json after the grader ended)."""
    folder = os.path.join(scratch, case)
    results = os.path.join(scratch, f"{case}.json")
    only, _ = make_case(case, folder, results, source_zip)
    command = [sys.executable, "-m", "autograder", folder, "--quick", "--results", results]
    if not quick_all:
        command += ["--only", ",".join(only)]
    start = time.monotonic()
    subprocess.run(command, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=900)
    seconds = time.monotonic() - start
    with open(results) as f:
        document = json.load(f)
    lost = [t["name"] for t in document["tests"] if t["score"] < t["max_score"]]
    return lost, {t["name"]: t["output"] for t in document["tests"]}, seconds, document


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], epilog=__doc__.split("\n\n", 1)[1],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--cases", help=f"comma-separated cases (default: all: {', '.join(all_cases())})")
    parser.add_argument("--own-tests", action="store_true",
                        help="grade each case on the tests it is about only, as the test suite does (default: off, "
                             "every test of --quick)")
    args = parser.parse_args(argv)
    cases = args.cases.split(",") if args.cases else all_cases()
    print("case | points lost | lost tests | feedback of the first lost test | time")
    with tempfile.TemporaryDirectory(prefix="grader-cases-") as scratch:
        source_zip = project_zip(os.path.join(scratch, "submit.zip"))
        for case in cases:
            lost, feedback, seconds, document = grade_case(case, scratch, source_zip, quick_all=not args.own_tests)
            points = sum(t["max_score"] - t["score"] for t in document["tests"])
            first = feedback[lost[0]] if lost else "full marks"
            print(f"{case} | {points} | {', '.join(lost) or '-'} | {first} | {seconds:.0f} s", flush=True)
            shutil.rmtree(os.path.join(scratch, case), ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Layer 1, loading: the files the report is built from, read here and nowhere else.

`read_logs(root)` reads them under `root`, a checkout of this project or a copy of its logs, into
one `Logs`. A log that is missing or partial (a seed, a sweep run or a column short of what its
command writes) is a `LogError`, whose message is one line naming the command that makes it: the
command of the plan (plan.py) for the logs the plan makes, otherwise how to restore the file.
The commands' defaults (ppo.train's keywords, train_npg.py's flags) are read from their source:
importing those modules would load torch to write markdown.
"""
import ast
import os
from collections import namedtuple

import yaml

import plan
from common import parse_seeds, read_csv, value_label

SOURCE = os.path.dirname(os.path.abspath(plan.__file__))  # the project's code, wherever the logs are
NPG_CURVE = "learned_policy/NPG/rewards.csv"
NPG_SEEDS = "answers/npg_seeds.csv"
METRICS = "learned_policy/{env}/metrics.csv"
CONFIG = "hyperparameters.yaml"
README = "README.md"
README_MARKERS = ("<!-- results:begin -->", "<!-- results:end -->")  # the results table stands between them
RECORD_KEY = "tuning_record"
# The columns the report reads, by the log. The training log's timing columns are not among them.
BENCH_COLUMNS = ["seed", "score", "score_std", "train_s", "env_steps", "steps_to_target", "eval_steps",
                 "selected_iteration", "iterations"]
# A validation run also says how many trainings shared the machine and how much CPU each took.
VALIDATION_COLUMNS = BENCH_COLUMNS + ["train_cpu_s", "jobs"]
FIRST_BLOCK_COLUMNS = ["seed", "score", "score_std", "train_s"]
EARLIER_COLUMNS = ["seed", "score", "steps_to_target"]
METRICS_COLUMNS = ["iteration", "env_steps", "episodes", "mean_return", "entropy", "explained_variance"]


class LogError(Exception):
    """A log is missing or partial; the message is one line that names the command making it."""


# Everything the report is built from, as read from the files under a root: by env, its block of
# hyperparameters.yaml, the rows of its tuning_record, of its final block's benchmark on its validation
# seeds, of the benchmark of the block its sweeps ran (`earlier`), (block, rows) of a first final block's
# benchmark and its committed model's training log (`metrics`); by name, (block, rows) of the candidate
# runs; by (env, param), (rows, curves, the block its runs changed one value of) of a sweep; the NPG run
# with train_npg.py's defaults (one row an iteration) and the runs over the plan's seeds; ppo.train's
# keyword defaults, train_npg.py's flags and env; the evaluation episodes behind each benchmark and sweep
# score, and the training episodes in a training log's rolling mean (`window`).
Logs = namedtuple("Logs", "blocks record validation candidates earlier first_blocks sweeps metrics npg_curve "
                  "npg_seeds train_defaults npg_defaults npg_env eval_episodes window")


def run(path):
    return f"run `python {plan.maker(path)}`"


def restore(path):
    return f"restore it with `git checkout -- {path}`: no command of the plan makes it"


def present(root, path, remedy):
    full = os.path.join(root, path)
    if not os.path.exists(full):
        raise LogError(f"{path} is missing; {remedy}")
    return full


def read_yaml(root, path, remedy):
    with open(present(root, path, remedy)) as f:
        return yaml.safe_load(f)


def read_rows(root, path, columns, remedy, seeds=None):
    """The rows of root/path; LogError if it is missing, cut short, lacks a column or a seed of `seeds`."""
    full = present(root, path, remedy)
    try:
        rows = read_csv(full)
    except ValueError as exc:
        raise LogError(f"{path} is partial ({str(exc).replace(full + ': ', '')}); {remedy}") from None
    absent = [column for column in columns if not rows or column not in rows[0]]
    if absent:
        raise LogError(f"{path} lacks the column{'s' * (len(absent) > 1)} {', '.join(absent)}; {remedy}")
    missing = [seed for seed in parse_seeds(seeds) if seed not in {row["seed"] for row in rows}] if seeds else []
    if missing:
        raise LogError(f"{path} lacks seed{'s' * (len(missing) > 1)} {', '.join(map(str, missing))} "
                       f"(of {seeds}); {remedy}")
    return rows


def read_sweep(root, env, param, values):
    """(rows, curves, block) of a sweep of the plan: a run counts once both CSVs hold it, as the
    sweep writes them, and every (value, seed) of the plan must."""
    rows_path, curves_path, block_path = plan.sweep_paths(env, param)
    remedy = run(rows_path) + " (it runs only what the CSVs lack)"
    block = read_yaml(root, block_path, remedy)
    rows = read_rows(root, rows_path, ["value", "seed", "score", "steps_to_target"], remedy)
    curves = read_rows(root, curves_path, ["value", "seed", "env_steps", "mean_return"], remedy)
    held = {(r["value"], r["seed"]) for r in rows} & {(c["value"], c["seed"]) for c in curves}
    missing = [(value, seed) for value in map(value_label, map(yaml.safe_load, values.split()))
               for seed in parse_seeds(plan.TRIAL_SEEDS) if (value, seed) not in held]
    if missing:
        runs = ", ".join(f"{param}={value} seed {seed}" for value, seed in missing)
        raise LogError(f"{rows_path} lacks the run{'s' * (len(missing) > 1)} {runs}; {remedy}")
    return ([r for r in rows if (r["value"], r["seed"]) in held],
            [c for c in curves if (c["value"], c["seed"]) in held], block)


def read_npg(root, iterations):
    """(curve, seeds) of the NPG runs: the default run, and one run a seed of the plan's."""
    curve = read_rows(root, NPG_CURVE, ["iteration", "mean_reward"], run(NPG_CURVE))
    if [r["iteration"] for r in curve] != list(range(iterations)):
        raise LogError(f"{NPG_CURVE} is partial (not iterations 0 to {iterations - 1}); {run(NPG_CURVE)}")
    seeds = read_rows(root, NPG_SEEDS, ["seed", "iteration", "mean_reward"], run(NPG_SEEDS), plan.NPG_SEEDS)
    short = sorted({r["seed"] for r in seeds if sum(s["seed"] == r["seed"] for s in seeds) != iterations})
    if short:
        raise LogError(f"{NPG_SEEDS} is partial (seed {short[0]} has not {iterations} iterations); {run(NPG_SEEDS)}")
    return curve, seeds


def read_readme(root):
    """The README up to its results table, and from the end of it, markers included."""
    with open(os.path.join(root, README)) as f:
        head, begin, rest = f.read().partition(README_MARKERS[0])
    if not begin or README_MARKERS[1] not in rest:
        raise LogError(f"{README} lacks the {' ... '.join(README_MARKERS)} markers")
    return head + begin, README_MARKERS[1] + rest.split(README_MARKERS[1], 1)[1]


def source(name):
    with open(os.path.join(SOURCE, name)) as f:
        return ast.parse(f.read())


def keyword_defaults(tree, function):
    """The literal defaults of a function's keyword arguments."""
    node = next(n for n in ast.walk(tree) if isinstance(n, ast.FunctionDef) and n.name == function)
    named = node.args.args[len(node.args.args) - len(node.args.defaults):]
    return {arg.arg: ast.literal_eval(default) for arg, default in zip(named, node.args.defaults)}


def literal(tree, keyword=None, name=None):
    """The first literal passed as `keyword`, or assigned to `name` at the top of the module."""
    if keyword:
        return next(ast.literal_eval(n.value) for n in ast.walk(tree)
                    if isinstance(n, ast.keyword) and n.arg == keyword)
    return next(ast.literal_eval(n.value) for n in tree.body if isinstance(n, ast.Assign)
                and any(getattr(target, "id", None) == name for target in n.targets))


def flag_defaults(tree):
    """{flag: default} of a script's argparse options."""
    return {call.args[0].value.lstrip("-"): ast.literal_eval(keyword.value) for call in ast.walk(tree)
            if isinstance(call, ast.Call) and getattr(call.func, "attr", None) == "add_argument"
            for keyword in call.keywords if keyword.arg == "default"}


def read_logs(root):
    """Every log of the report, read from the files under root."""
    config = read_yaml(root, CONFIG, "restore it with `git checkout -- hyperparameters.yaml`") or {}
    absent = [env for env in plan.PPO_ENVS if not isinstance(config.get(env), dict)]
    if absent or RECORD_KEY not in config:
        raise LogError(f"{CONFIG} has no block for {', '.join(absent)}; add one" if absent
                       else f"{CONFIG} has no {RECORD_KEY}; run `python tune.py --write_record`")
    npg_source, ppo_source = source("train_npg.py"), source("ppo.py")
    npg_defaults = flag_defaults(npg_source)
    npg_curve, npg_seeds = read_npg(root, npg_defaults["T"])
    candidates = {}
    for name, (env, seeds) in plan.CANDIDATE_RUNS.items():
        block_path, csv_path = f"{plan.CANDIDATES}/{name}.yaml", f"{plan.CANDIDATES}/{name}.csv"
        candidates[name] = ((read_yaml(root, block_path, restore(block_path)) or {}).get(env),
                            read_rows(root, csv_path, BENCH_COLUMNS, run(csv_path), seeds))
    first_blocks = {}
    for env, seeds in plan.FIRST_BLOCKS.items():
        block_path, csv_path = (plan.FIRST_BLOCK.format(env=env, ext=ext) for ext in ("yaml", "csv"))
        first_blocks[env] = (read_yaml(root, block_path, restore(block_path))[env],
                             read_rows(root, csv_path, FIRST_BLOCK_COLUMNS, restore(csv_path)))
    validation = {env: read_rows(root, path, VALIDATION_COLUMNS, run(path), plan.VALIDATION_SEEDS[env])
                  for env, path in ((env, plan.VALIDATION_CSV.format(env=env)) for env in plan.PPO_ENVS)}
    earlier = {}
    for env in plan.PPO_ENVS:
        path = plan.EARLIER_BLOCK.format(env=env)
        how = f"{restore(path)} (`python {plan.EARLIER_COMMAND.format(env=env)}` at commit {plan.EARLIER_COMMIT})"
        earlier[env] = read_rows(root, path, EARLIER_COLUMNS, how, plan.TUNING_SEEDS)
    metrics = {env: read_rows(root, METRICS.format(env=env), METRICS_COLUMNS, run(METRICS.format(env=env)))
               for env in plan.PPO_ENVS}
    return Logs(
        blocks={env: config[env] for env in plan.PPO_ENVS}, record=config[RECORD_KEY], validation=validation,
        candidates=candidates, earlier=earlier, first_blocks=first_blocks,
        sweeps={(env, param): read_sweep(root, env, param, values) for env, param, values in plan.SWEEPS},
        metrics=metrics, npg_curve=npg_curve, npg_seeds=npg_seeds,
        train_defaults=keyword_defaults(ppo_source, "train"), npg_defaults=npg_defaults,
        npg_env=literal(npg_source, name="ENV_ID"),
        eval_episodes=keyword_defaults(source("experiments.py"), "run_seed")["num_ep"],
        window=literal(next(n for n in ppo_source.body if getattr(n, "name", None) == "EpisodeTracker"), "maxlen"))

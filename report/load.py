"""Layer 1, loading: the files the report is built from, read here and nowhere else.

`read_logs(root)` reads them under `root`, a checkout of this project or a copy of its logs, into
one `Logs`. A log that is missing or partial (a seed, a sweep run or a row's cells short of what
its command writes) is a `LogError`, whose message is one line naming the command that makes it:
the command of the plan (plan.py) for the logs the plan makes, otherwise what made the file.
"""
import ast
import dataclasses
import inspect
import os
import re

import gymnasium as gym
import numpy as np
import yaml

import experiments
import plan
import ppo
import train_npg
from common import parse_seeds, read_csv, value_label

ENVS = plan.PPO_ENVS
CPU_CORES = 2  # of the machine that measured every committed log; no log records it

# The seed benchmark of the block that the sweeps of 2.7 ran, made on the tuning seeds at a commit
# from before evaluation during training and the CPU pins.
EARLIER_CSV = "answers/bench/earlier_block/{env}.csv"
EARLIER_COMMIT = "96a7391"
EARLIER_COMMAND = ("python -m tools.bench_ppo --env {env} --seeds " + plan.TUNING_SEEDS + " --csv {path} "
                   f"(at commit {EARLIER_COMMIT})")
# A first final block's run on validation seeds, stopped after its first failure, before
# bench_ppo.py wrote rows as it went: its printed log is what remains.
FIRST_BLOCK_LOG = "answers/bench/{env}__validation_first_block.log"
FIRST_BLOCK_LOGS = {env: FIRST_BLOCK_LOG.format(env=env) for env in ["LunarLander-v2"]}
LOG_HEAD = re.compile(r"^\S+: (\d+) seeds, target \S+, config (\{.*\})$")
LOG_ROW = re.compile(r"^\s*(\d+)\s+([\d.]+)\s+\d+\s+\S+\s+\S+\s+(-?[\d.]+) \+- ([\d.]+)")
NPG_CURVE = "learned_policy/NPG/rewards.csv"
NPG_SEEDS = "answers/npg_seeds.csv"
METRICS = "learned_policy/{env}/metrics.csv"
CONFIG = "hyperparameters.yaml"
CANDIDATE_YAML = plan.CANDIDATES + "/{name}.yaml"

# The files read beside the CSVs of the plan's commands, with what wrote them (for --help).
OUTSIDE_PLAN = {
    EARLIER_CSV: EARLIER_COMMAND.format(env="<env>", path="..."),
    CANDIDATE_YAML: "the candidate blocks, written by hand",
    FIRST_BLOCK_LOG: "the printed output of a first block's benchmark",
    f"{CONFIG} (blocks and tuning_record)": "the blocks by hand; the record by python tune.py --write_record",
}

# What the prose says of each env that its spaces and time limit do not show (gymnasium 0.29.1's
# definitions): the reward of a step, and whether an episode can end before the time limit.
ENV_DEFINITIONS = {
    "CartPole-v0": {"step_reward": 1, "ends_early": True},
    "LunarLander-v2": {"landing_bonus": 100, "ends_early": True},
    "Reacher-v4": {"ends_early": False},
}

# The columns the report reads, by the command that writes them.
BENCH_COLUMNS = ["seed", "score", "score_std", "train_s", "env_steps", "steps_per_s", "steps_to_target",
                 "seconds_to_target", "passed"]
VALIDATION_COLUMNS = BENCH_COLUMNS + ["eval_steps", "selected_iteration", "iterations"]
SWEEP_COLUMNS = ["value", "seed", "score", "steps_to_target"]
CURVE_COLUMNS = ["value", "seed", "env_steps", "mean_return"]
METRICS_COLUMNS = ["iteration", "env_steps", "episodes", "mean_return", "entropy", "explained_variance"]


class LogError(Exception):
    """A log is missing or partial; the message is one line that names the command making it."""


@dataclasses.dataclass
class Logs:
    """Everything the report is built from, as read from the files under `root`."""
    root: str
    blocks: dict  # env -> its block of hyperparameters.yaml
    record: dict  # env -> the rows of its tuning_record
    validation: dict  # env -> rows of the final block's benchmark on its validation seeds
    candidates: dict  # name -> (the block of its yaml, the rows of its CSV)
    earlier: dict  # env -> rows of the benchmark of the block the sweeps ran
    first_blocks: dict  # env -> {"config", "seeds", "rows"} of a first block's printed log
    sweeps: dict  # (env, param) -> (rows, curves), every run of the plan's sweep
    metrics: dict  # env -> the committed model's training log
    npg_curve: list  # the NPG run with train_npg.py's defaults, one row an iteration
    npg_seeds: list  # the NPG runs over the plan's seeds
    spaces: dict  # env -> {"state_dims", "max_steps", "actions" or "action_dims", "low", "high", ...}
    train_defaults: dict  # ppo.train's keyword defaults
    npg_defaults: dict  # train_npg.py's command-line defaults
    eval_episodes: int  # evaluation episodes behind each benchmark and sweep score
    window: int  # training episodes in a training log's rolling mean


def planned_command(path):
    """`python <command>` of the plan's step that writes path, or None."""
    return next((f"python {command}" for steps in plan.STEPS.values() for command, made in steps
                 if path in made), None)


def run(command):
    return f"run `{command}`"


def restore(path, what):
    return f"restore it with `git checkout -- {path}`: no command of the plan makes it ({what})"


def partial(path, exc, root, remedy):
    """The LogError of a file that common.read_csv found cut short (exc names the file)."""
    detail = str(exc).replace(os.path.join(root, path) + ": ", "").replace(os.path.join(root, ""), "")
    return LogError(f"{path} is partial ({detail}); {remedy}")


def present(root, path, remedy):
    """root/path; LogError, with the remedy, if there is no such file."""
    full = os.path.join(root, path)
    if not os.path.exists(full):
        raise LogError(f"{path} is missing; {remedy}")
    return full


def read_text(root, path, remedy):
    with open(present(root, path, remedy)) as f:
        return f.read()


def read_rows(root, path, columns, remedy):
    """The rows of root/path; LogError if it is missing, lacks a column, or has a row cut short."""
    full = present(root, path, remedy)
    try:
        rows = read_csv(full)
    except ValueError as exc:
        raise partial(path, exc, root, remedy) from None
    check_columns(path, rows, columns, remedy)
    return rows


def check_columns(path, rows, columns, remedy):
    absent = [column for column in columns if rows and column not in rows[0]]
    if absent:
        raise LogError(f"{path} lacks the column{'s' * (len(absent) > 1)} {', '.join(absent)}; {remedy}")


def check_seeds(path, rows, seeds, remedy):
    """LogError unless the rows hold every seed of the seed list `seeds`."""
    held = {row["seed"] for row in rows}
    missing = [seed for seed in parse_seeds(seeds) if seed not in held]
    if missing:
        raise LogError(f"{path} lacks seed{'s' * (len(missing) > 1)} {', '.join(map(str, missing))} "
                       f"(of {seeds}); {remedy}")
    return rows


def read_bench(root, path, seeds, remedy, columns=VALIDATION_COLUMNS):
    return check_seeds(path, read_rows(root, path, columns, remedy), seeds, remedy)


def read_config(root):
    """(blocks, record) of root/hyperparameters.yaml: each env's block, checked as ppo.train's, and
    the tuning record."""
    path = os.path.join(root, CONFIG)
    try:
        blocks = {env: ppo.load_hyperparameters(env, path) for env in ENVS}
    except ValueError as exc:
        raise LogError(str(exc).replace(path, CONFIG)) from None
    with open(path) as f:
        record = (yaml.safe_load(f) or {}).get(ppo.RESULTS_KEY)
    if record is None:
        raise LogError(f"{CONFIG} has no {ppo.RESULTS_KEY}; run `python tune.py --write_record`")
    return blocks, record


def read_candidates(root):
    """name -> (the block of CANDIDATES/<name>.yaml for its env, the rows of its CSV)."""
    out = {}
    for name, (env, seeds) in plan.CANDIDATE_RUNS.items():
        block_path = CANDIDATE_YAML.format(name=name)
        text = read_text(root, block_path, restore(block_path, OUTSIDE_PLAN[CANDIDATE_YAML]))
        block = (yaml.safe_load(text) or {}).get(env)
        csv_path = f"{plan.CANDIDATES}/{name}.csv"
        out[name] = block, read_bench(root, csv_path, seeds, run(planned_command(csv_path)))
    return out


def read_first_block(root, path):
    """{"config", "seeds", "rows": [(seed, train s, score, score std)]} of a first block's printed log."""
    remedy = restore(path, OUTSIDE_PLAN[FIRST_BLOCK_LOG])
    head, *lines = read_text(root, path, remedy).splitlines() or [""]
    match = LOG_HEAD.match(head)
    rows = [(int(m[1]), float(m[2]), float(m[3]), float(m[4])) for m in map(LOG_ROW.match, lines) if m]
    if match is None or not rows:
        raise LogError(f"{path} is partial (no header line or no seed row); {remedy}")
    first = rows[0][0]
    return {"config": ast.literal_eval(match[2]), "seeds": f"{first}-{first + int(match[1]) - 1}", "rows": rows}


def read_sweeps(root):
    """(env, param) -> (rows, curves) of each sweep of the plan, every (value, seed) run present."""
    out = {}
    for env, param, values in plan.SWEEPS:
        rows_path, curves_path = plan.sweep_paths(env, param)
        remedy = run(planned_command(rows_path)) + " (it runs only what the CSVs lack)"
        for path in (rows_path, curves_path):
            present(root, path, remedy)
        try:
            rows, curves = experiments.read_sweep(env, param, os.path.join(root, os.path.dirname(rows_path)))
        except ValueError as exc:
            raise partial(rows_path, exc, root, remedy) from None
        check_columns(rows_path, rows, SWEEP_COLUMNS, remedy)
        check_columns(curves_path, curves, CURVE_COLUMNS, remedy)
        held = {(r["value"], r["seed"]) for r in rows or []}
        missing = [(value, seed) for value in map(value_label, map(yaml.safe_load, values.split()))
                   for seed in parse_seeds(plan.TRIAL_SEEDS) if (value, seed) not in held]
        if missing:
            runs = ", ".join(f"{param}={value} seed {seed}" for value, seed in missing)
            raise LogError(f"{rows_path} lacks the run{'s' * (len(missing) > 1)} {runs}; {remedy}")
        out[env, param] = rows, curves
    return out


def read_npg(root, iterations):
    """(curve, seeds) of the NPG runs: the default run, and one run a seed of the plan's."""
    remedy = run(planned_command(NPG_CURVE))
    curve = read_rows(root, NPG_CURVE, ["iteration", "mean_reward"], remedy)
    if [r["iteration"] for r in curve] != list(range(iterations)):
        raise LogError(f"{NPG_CURVE} is partial (not iterations 0 to {iterations - 1}); {remedy}")
    remedy = run(planned_command(NPG_SEEDS))
    seeds = check_seeds(NPG_SEEDS, read_rows(root, NPG_SEEDS, ["seed", "iteration", "mean_reward"], remedy),
                        plan.NPG_SEEDS, remedy)
    short = sorted({r["seed"] for r in seeds if sum(s["seed"] == r["seed"] for s in seeds) != iterations})
    if short:
        raise LogError(f"{NPG_SEEDS} is partial (seed {short[0]} has not {iterations} iterations); {remedy}")
    return curve, seeds


def env_space(env_id):
    """The spaces and time limit of env_id, with the facts of ENV_DEFINITIONS."""
    env = gym.make(env_id)
    observations, actions = env.observation_space, env.action_space
    space = {"state_dims": int(np.prod(observations.shape)), "max_steps": env.spec.max_episode_steps}
    if isinstance(actions, gym.spaces.Discrete):
        space["actions"] = int(actions.n)
    else:
        space.update(action_dims=int(np.prod(actions.shape)), low=float(actions.low.min()),
                     high=float(actions.high.max()))
    env.close()
    return {**space, **ENV_DEFINITIONS[env_id]}


def read_logs(root):
    """Every log of the report, read from the files under root."""
    blocks, record = read_config(root)
    npg_defaults = vars(train_npg.parse_args([]))
    npg_curve, npg_seeds = read_npg(root, npg_defaults["T"])
    metrics, validation, earlier = {}, {}, {}
    for env in ENVS:
        path = METRICS.format(env=env)
        metrics[env] = read_rows(root, path, METRICS_COLUMNS, run(planned_command(path)))
        if not metrics[env]:
            raise LogError(f"{path} has no iteration; {run(planned_command(path))}")
        path = plan.VALIDATION_CSV.format(env=env)
        validation[env] = read_bench(root, path, plan.VALIDATION_SEEDS[env], run(planned_command(path)))
        path = EARLIER_CSV.format(env=env)
        earlier[env] = read_bench(root, path, plan.TUNING_SEEDS,
                                  restore(path, EARLIER_COMMAND.format(env=env, path=path)), BENCH_COLUMNS)
    return Logs(
        root=root, blocks=blocks, record=record, validation=validation, candidates=read_candidates(root),
        earlier=earlier, first_blocks={env: read_first_block(root, path) for env, path in FIRST_BLOCK_LOGS.items()},
        sweeps=read_sweeps(root), metrics=metrics, npg_curve=npg_curve, npg_seeds=npg_seeds,
        spaces={env: env_space(env) for env in ENVS},
        train_defaults=dict(experiments.TRAIN_DEFAULTS),
        npg_defaults=npg_defaults,
        eval_episodes=inspect.signature(experiments.run_seed).parameters["num_ep"].default,
        window=ppo.EpisodeTracker(1).recent.maxlen)


def logs_read():
    """(files, what writes them) of every log the report reads, for --help."""
    planned = [(", ".join(path for path in made if path.endswith(".csv")), "python " + command)
               for steps in plan.STEPS.values() for command, made in steps if any(p.endswith(".csv") for p in made)]
    return planned + [(path.replace("{env}", "<env>").replace("{name}", "<name>"), by)
                      for path, by in OUTSIDE_PLAN.items()]

"""Hyperparameter search for PPO with Optuna (TPE sampler, median pruning, several seeds a trial).

    python tune.py --env_id LunarLander-v2 --num_trials 30             # search, 1 worker
    python tune.py --env_id LunarLander-v2 --num_trials 30 --jobs 2    # 2 worker processes
    python tune.py --env_id Reacher-v4 --try lr=1e-3 num_envs=16       # score one given config
    python tune.py --write_record                                      # storage -> yaml record

Every trial, searched or given with --try, lands in the Optuna storage (default: the SQLite
file answers/tune.db; nothing to install or start), and when a worker finishes, record.py
rewrites the `tuning_record` key of hyperparameters.yaml from the whole study; the env blocks
above it are untouched. Workers on one machine or many share a study through one --storage URL;
docs/tuning.md says how, and how a dead worker's trial is found (--heartbeat, --grace_period)
and run again.

A trial's objective is the mean over --seeds training seeds of the evaluation score (100 fresh
episodes); its training time is recorded beside it. A trial whose first seed's learning curve
falls below the median of earlier trials at the same fraction of the step budget is pruned.
"""
import cpu_pin  # noqa: F401  (first: pins the CPU code paths before numpy and torch load)
import argparse
import math
import multiprocessing
import os
import socket
import sys

import optuna
import yaml

import ppo
from common import HelpFormatter, fail, parse_seeds, positive_int
from experiments import block_config, run_seed, summarize
from plan import TARGETS, TRIAL_SEEDS
from record import DEFAULT_STORAGE, add_runs, open_study, trial_attributes, write_record

# Env steps one training run of a trial may use (the number of iterations follows from it).
DEFAULT_BUDGET = {"CartPole-v0": 60_000, "LunarLander-v2": 1_500_000, "Reacher-v4": 2_000_000}
DEFAULT_HEARTBEAT = 60  # seconds between a running trial's heartbeats


def sample_config(trial, env_id, budget):
    """The search space: the handout's list, plus network width, normalisation and schedules."""
    config = {
        "num_envs": trial.suggest_categorical("num_envs", [4, 8, 16, 32]),
        "num_steps": trial.suggest_categorical("num_steps", [64, 128, 256, 512, 1024]),
        "minibatch_size": trial.suggest_categorical("minibatch_size", [128, 256, 512, 1024, 2048, 4096]),
        "update_epochs": trial.suggest_int("update_epochs", 3, 15),
        "lr": trial.suggest_float("lr", 1e-4, 5e-3, log=True),
        # A new name, not "gamma": Optuna refuses to change an existing parameter's choices, and
        # 0.95 (Reacher's best) was added after the first studies.
        "gamma": trial.suggest_categorical("discount", [0.95, 0.98, 0.99, 0.995, 0.999]),
        "gae_lambda": trial.suggest_categorical("gae_lambda", [0.9, 0.95, 0.98, 0.99]),
        "clip_ratio": trial.suggest_categorical("clip_ratio", [0.1, 0.2, 0.3]),
        "ent_coef": trial.suggest_categorical("ent_coef", [0.0, 0.001, 0.005, 0.01, 0.02]),
        "vf_coef": trial.suggest_categorical("vf_coef", [0.25, 0.5, 1.0]),
        "max_grad_norm": trial.suggest_categorical("max_grad_norm", [0.5, 1.0, 5.0]),
        "hidden_sizes": [trial.suggest_categorical("hidden", [64, 128, 256])] * 2,
        "anneal_lr": trial.suggest_categorical("anneal_lr", [True, False]),
        "obs_norm": trial.suggest_categorical("obs_norm", [True, False]),
        "reward_scale": trial.suggest_categorical("reward_scale", [True, False]),
    }
    if env_id == "Reacher-v4":
        config["init_log_std"] = trial.suggest_categorical("init_log_std", [-1.0, -0.5, 0.0])
    batch = config["num_envs"] * config["num_steps"]
    config["minibatch_size"] = min(config["minibatch_size"], batch)
    config["epochs"] = max(1, budget // batch)
    return config


def run_seeds(env_id, config, seeds, callback=None, label=""):
    """run_seed over seeds; `callback` (pruning) watches the first seed's learning curve."""
    runs = []
    for i, seed in enumerate(seeds):
        runs.append(run_seed(env_id, config, seed, callback=callback if i == 0 else None))
        print(f"  {label}seed {seed}: score {runs[-1]['score']:.2f}, {runs[-1]['train_s']:.1f} s", flush=True)
    return runs


def evaluate_trial(trial, env_id, config, seeds):
    """A search trial: run every seed, pruning on the first seed's curve."""
    reported = set()

    def report_progress(metrics):
        step = int(100 * metrics["iteration"] / config["epochs"])  # percent of the budget
        if step not in reported and not math.isnan(metrics["mean_return"]):
            reported.add(step)
            trial.report(metrics["mean_return"], step)
            if trial.should_prune():
                raise optuna.TrialPruned()

    runs = run_seeds(env_id, config, seeds, report_progress, label=f"trial {trial.number} ")
    for key, value in trial_attributes(config, runs, "search").items():
        trial.set_user_attr(key, value)
    return summarize(runs)["score_mean"]


def search_worker(env_id, storage, num_trials, seeds, budget, heartbeat, grace_period):
    """One worker process: run num_trials trials of the shared study."""
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = open_study(env_id, storage, heartbeat, grace_period)

    def objective(trial):
        # First, so that a trial lost with its worker still names the machine and process.
        trial.set_user_attr("worker", f"{socket.gethostname()}:{os.getpid()}")
        config = sample_config(trial, env_id, budget)
        trial.set_user_attr("config", config)
        return evaluate_trial(trial, env_id, config, seeds)

    study.optimize(objective, n_trials=num_trials)


def try_config(env_id, storage, overrides, seeds, config_path=ppo.DEFAULT_CONFIG):
    """Score the committed block with `overrides` applied (every seed, never pruned); record it."""
    config = {**block_config(env_id, config_path), **overrides}
    runs = run_seeds(env_id, config, seeds)
    add_runs(env_id, storage, config, runs, "given")
    return config, summarize(runs), [round(r["score"], 2) for r in runs]


def parse_overrides(pairs):
    overrides = {}
    for pair in pairs:
        name, sep, text = pair.partition("=")
        if not sep or name not in ppo.HYPERPARAMETERS:
            raise ValueError(f"--try expects name=value with a known hyperparameter, got {pair!r}")
        overrides[name] = yaml.safe_load(text)
    return overrides


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], formatter_class=HelpFormatter,
                                     epilog=__doc__.split("\n\n", 1)[1])
    parser.add_argument("--env_id", default="CartPole-v0", choices=sorted(TARGETS),
                        help="env to tune; its trials go to the study ppo-<env_id> and its block of the "
                             "config is the base that --try changes")
    parser.add_argument("--num_trials", type=positive_int, default=20, help="trials to run (over all workers)")
    parser.add_argument("--jobs", type=positive_int, default=1, help="worker processes sharing the study")
    parser.add_argument("--seeds", default=TRIAL_SEEDS, help=f"training seeds per trial, e.g. {TRIAL_SEEDS}")
    parser.add_argument("--budget", type=positive_int, help="env steps per training run "
                        f"(default: per env, {DEFAULT_BUDGET})")
    parser.add_argument("--storage", default=DEFAULT_STORAGE,
                        help="Optuna storage URL shared by all workers (default: sqlite:///tune.db, the file "
                             "beside tune.py)")
    parser.add_argument("--heartbeat", type=positive_int, default=DEFAULT_HEARTBEAT,
                        help=f"seconds between the heartbeats of a running trial (default: {DEFAULT_HEARTBEAT})")
    parser.add_argument("--grace_period", type=positive_int,
                        help="seconds without a heartbeat after which a trial counts as lost and is run "
                        "again (default: twice --heartbeat)")
    parser.add_argument("--try", dest="given", nargs="+", metavar="NAME=VALUE",
                        help="score the committed block with these values changed, instead of searching "
                             "(default: search)")
    parser.add_argument("--config", default=ppo.DEFAULT_CONFIG,
                        help="hyperparameters yaml, blocks and record (default: hyperparameters.yaml beside "
                             "tune.py)")
    parser.add_argument("--write_record", action="store_true", help="only rewrite the yaml record")
    parser.add_argument("--no_record", action="store_true", help="do not rewrite hyperparameters.yaml")
    args = parser.parse_args(argv)
    try:
        seeds = parse_seeds(args.seeds)
        if args.write_record:
            print(f"tuning record written: {write_record(args.storage, args.config)} trials per env")
            return 0
        if args.given:
            config, summary, scores = try_config(args.env_id, args.storage, parse_overrides(args.given),
                                                 seeds, args.config)
            print(f"{args.env_id} {config}: score {summary['score_mean']:.2f}, per seed {scores}, "
                  f"median train {summary['train_s_median']:.1f} s")
        else:
            budget = args.budget or DEFAULT_BUDGET[args.env_id]
            # The tables are made here, before this machine's workers start: SQLite has no retry for
            # two workers making them at once.
            open_study(args.env_id, args.storage)
            shares = [args.num_trials // args.jobs + (i < args.num_trials % args.jobs) for i in range(args.jobs)]
            workers = [multiprocessing.Process(target=search_worker,
                                               args=(args.env_id, args.storage, n, seeds, budget,
                                                     args.heartbeat, args.grace_period))
                       for n in shares if n > 0]
            for worker in workers:
                worker.start()
            for worker in workers:
                worker.join()
            if any(worker.exitcode for worker in workers):
                fail("a worker failed; see its output above", code=1)
            study = open_study(args.env_id, args.storage)
            best = study.best_trial
            print(f"best trial {best.number}: score {best.value:.2f}, config {best.user_attrs['config']}")
        if not args.no_record:
            print(f"tuning record in hyperparameters.yaml: {write_record(args.storage, args.config)} trials per env")
    except ValueError as exc:
        fail(str(exc))
    return 0


if __name__ == "__main__":
    sys.exit(main())

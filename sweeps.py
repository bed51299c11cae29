"""One-hyperparameter studies: change one value of an env's committed block, train several seeds.

    python sweeps.py --env LunarLander-v2 --param ent_coef --values 0 0.001 0.01 0.05 --seeds 0-2
    python sweeps.py --env Reacher-v4 --param obs_norm --values true false

Results go to answers/sweeps/<env>__<param>.csv (one row per value and seed: score, training
time, env steps to target) and <env>__<param>__curves.csv (the learning curves). Each run is
appended as soon as it ends, and runs already in the file are skipped, so an interrupted sweep
resumes where it stopped. Every finished value is also added to tune.py's Optuna study, so the
tuning record in hyperparameters.yaml lists it with the configurations the search tried.
"""
import cpu_pin  # noqa: F401  (first: pins the CPU code paths before numpy and torch load)
import argparse
import os
import sys

import yaml

import ppo
import record
from common import HelpFormatter, fail, parse_seeds, read_csv, write_csv
from experiments import run_seed

SWEEP_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "answers", "sweeps")


def sweep_paths(env_id, param, folder=SWEEP_DIR):
    stem = os.path.join(folder, f"{env_id}__{param}")
    return stem + ".csv", stem + "__curves.csv"


def value_label(value):
    """The CSV spelling of a hyperparameter value (read back as a float where it is one)."""
    return float(value) if isinstance(value, (int, float)) and not isinstance(value, bool) else str(value).lower()


def run_sweep(env_id, param, values, seeds, storage, folder=SWEEP_DIR, config_path=ppo.DEFAULT_CONFIG):
    base = ppo.load_hyperparameters(env_id, config_path)
    base.pop("seed", None)
    rows_path, curves_path = sweep_paths(env_id, param, folder)
    rows = read_rows(rows_path)
    curves = read_rows(curves_path)
    for value in values:
        config = {**base, param: value}
        label = value_label(value)
        done = {r["seed"] for r in rows if r["value"] == label}
        for seed in (s for s in seeds if s not in done):
            run = run_seed(env_id, config, seed)
            rows.append({"value": label, **{k: v for k, v in run.items() if k != "history"}})
            curves += [{"value": label, "seed": seed, "iteration": m["iteration"],
                        "env_steps": m["env_steps"], "mean_return": m["mean_return"]} for m in run["history"]]
            write_csv(rows_path, rows)
            write_csv(curves_path, curves)
            print(f"{env_id} {param}={value} seed {seed}: score {run['score']:.2f}, "
                  f"{run['train_s']:.1f} s", flush=True)
        if not done.issuperset(seeds):  # new runs: record the value with all of its seeds
            record.add_runs(env_id, storage, config, [r for r in rows if r["value"] == label], f"sweep {param}")
    return rows


def read_rows(path):
    """Rows of an earlier, interrupted sweep, or none."""
    return read_csv(path) if os.path.exists(path) else []


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], formatter_class=HelpFormatter)
    parser.add_argument("--env", "--env_id", dest="env", required=True, choices=sorted(ppo.TARGETS),
                        help="env whose committed block the sweep starts from")
    parser.add_argument("--param", required=True, choices=sorted(ppo.HYPERPARAMETERS),
                        help="the hyperparameter to vary")
    parser.add_argument("--values", nargs="+", required=True, help="values to try (yaml syntax: 0.01, true)")
    parser.add_argument("--seeds", default="0-2", help="training seeds, e.g. 0-2")
    parser.add_argument("--storage", default=record.DEFAULT_STORAGE,
                        help="Optuna storage of the tuning record (default: sqlite:///tune.db beside tune.py)")
    parser.add_argument("--out", default=SWEEP_DIR, help="folder of the sweep CSVs (default: answers/sweeps/)")
    parser.add_argument("--config", default=ppo.DEFAULT_CONFIG,
                        help="hyperparameters yaml, blocks and record (default: hyperparameters.yaml beside "
                             "sweeps.py)")
    args = parser.parse_args(argv)
    try:
        values = [yaml.safe_load(v) for v in args.values]
        run_sweep(args.env, args.param, values, parse_seeds(args.seeds), args.storage, args.out, args.config)
        counts = record.write_record(args.storage, args.config)
    except ValueError as exc:
        fail(str(exc))
    rows_path, _ = sweep_paths(args.env, args.param, args.out)
    print(f"sweep written to {rows_path}; tuning record now holds {counts} trials per env")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""One-hyperparameter studies: change one value of an env's committed block, train several seeds.

    python -m tools.sweeps --env LunarLander-v2 --param ent_coef --values 0 0.001 0.01 0.05 --seeds 0-2
    python -m tools.sweeps --env Reacher-v4 --param obs_norm --values true false

Results go to answers/sweeps/<env>__<param>.csv (one row per value and seed: score, training
time, env steps to target) and <env>__<param>__curves.csv (the learning curves), beside
<env>__<param>__block.yaml, the block the runs start from (the seed aside). The files are
rewritten as each run ends, the block first and the rows last, each by an atomic rename: a run
is in the sweep once its row is, and a run whose row a crash kept out is run again. So an
interrupted sweep resumes where it stopped, and runs only what is missing. Each value is recorded
in the tuning study (record.py) as one trial with every seed of the CSV; a resumed sweep with
more seeds replaces that trial, so the tuning record in hyperparameters.yaml lists each value once.
A sweep whose runs started from another block than the current one stops instead of mixing them.
"""
import cpu_pin  # noqa: F401  (first: pins the CPU code paths before numpy and torch load)
import argparse
import sys

import yaml

import ppo
import record
from common import HelpFormatter, fail, parse_seeds, value_label
from experiments import SWEEP_DIR, block_config, read_sweep, run_row, run_seed, sweep_files, write_sweep
from plan import TARGETS, TRIAL_SEEDS


def ran_block(path):
    """The block a sweep's runs started from, as its block file records it (None without one)."""
    try:
        with open(path) as f:
            return yaml.safe_load(f)
    except FileNotFoundError:
        return None


def run_sweep(env_id, param, values, seeds, storage, folder=SWEEP_DIR, config_path=ppo.DEFAULT_CONFIG):
    """Run the (value, seed) pairs the sweep's CSVs lack, then record each value with all its seeds."""
    base = block_config(env_id, config_path)
    rows, curves = read_sweep(env_id, param, folder)
    rows, curves = rows or [], curves or []
    rows_path, _, block_path = sweep_files(env_id, param, folder)
    if rows and ran_block(block_path) != base:
        raise ValueError(f"the runs of {rows_path} did not start from {env_id}'s block in {config_path} (theirs: "
                         f"{block_path}); move the sweep's files away to sweep the current block")
    for value in values:
        config = {**base, param: value}
        label = value_label(value)
        done = {r["seed"] for r in rows if r["value"] == label}
        for seed in (s for s in seeds if s not in done):
            run = run_seed(env_id, config, seed)
            rows.append({"value": label, **run_row(run)})
            curves += [{"value": label, "seed": seed, "iteration": m["iteration"],
                        "env_steps": m["env_steps"], "mean_return": m["mean_return"]} for m in run["history"]]
            write_sweep(env_id, param, base, rows, curves, folder)
            print(f"{env_id} {param}={value} seed {seed}: score {run['score']:.2f}, "
                  f"{run['train_s']:.1f} s", flush=True)
        # Also when nothing ran: a crash between a value's last row and its trial leaves it unrecorded.
        runs = sorted((r for r in rows if r["value"] == label), key=lambda r: r["seed"])
        record.add_runs(env_id, storage, config, runs, f"sweep {param}", replace=True)
    return rows


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], formatter_class=HelpFormatter)
    parser.add_argument("--env", "--env_id", dest="env", required=True, choices=sorted(TARGETS),
                        help="env whose committed block the sweep starts from")
    parser.add_argument("--param", required=True, choices=sorted(ppo.HYPERPARAMETERS),
                        help="the hyperparameter to vary")
    parser.add_argument("--values", nargs="+", required=True, help="values to try (yaml syntax: 0.01, true)")
    parser.add_argument("--seeds", default=TRIAL_SEEDS, help=f"training seeds, e.g. {TRIAL_SEEDS}")
    parser.add_argument("--storage", default=record.DEFAULT_STORAGE,
                        help="Optuna storage of the tuning record (default: sqlite:///tune.db beside sweeps.py)")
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
    rows_path = sweep_files(args.env, args.param, args.out)[0]
    print(f"sweep written to {rows_path}; tuning record now holds {counts} trials per env")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Benchmark the committed PPO configurations: time, throughput, sample efficiency, score.

    python -m tools.bench_ppo --env LunarLander-v2 --seeds 0-9      # train + evaluate each seed
    python -m tools.bench_ppo --env LunarLander-v2 --throughput     # trainer vs. the simulator alone

Seeds run one after another (never two trainings at once: their timings would be meaningless).
Per seed it prints training wall time, env steps/s, the env steps and seconds until the
training's rolling 100-episode mean first reached the handout's target, and the evaluation mean
+- std over 100 fresh episodes; then the medians. --csv writes the rows for the report, and
--record adds the runs to the tuning study (record.py) as one trial (source "benchmark
(bench_ppo.py)"), so the tuning record in hyperparameters.yaml lists them with the other
configurations tried.
"""
import cpu_pin  # noqa: F401  (first: pins the CPU code paths before numpy and torch load)
import argparse
import statistics
import sys

import ppo
from common import HelpFormatter, fail, parse_seeds, positive_int, write_csv
from experiments import block_config, raw_env_rate, run_row, run_seed, summarize
from plan import TARGETS, VALIDATION_SEEDS


def fmt(value, spec):
    return format("-", spec.rstrip("dfe").split(".")[0]) if value is None else format(value, spec)


def bench_seeds(env_id, config, seeds, csv_path, storage=None, config_path=ppo.DEFAULT_CONFIG):
    print(f"{env_id}: {len(seeds)} seeds, target {TARGETS[env_id]:g}, config {config}")
    print(f"{'seed':>4} {'train s':>8} {'steps/s':>8} {'steps to tgt':>12} {'s to tgt':>8} {'score':>16}")
    runs = []
    for seed in seeds:
        run = run_seed(env_id, config, seed)
        runs.append(run)
        print(f"{seed:>4} {run['train_s']:>8.1f} {run['steps_per_s']:>8.0f} "
              f"{fmt(run['steps_to_target'], '>12d')} {fmt(run['seconds_to_target'], '>8.1f')} "
              f"{run['score']:>8.2f} +- {run['score_std']:<6.2f}{'' if run['passed'] else ' FAIL'}", flush=True)
        if csv_path:  # after every seed: an interrupted benchmark keeps the seeds it finished
            write_csv(csv_path, [run_row(r) for r in runs])
    s = summarize(runs)
    print(f"median: train {s['train_s_median']:.1f} s, {s['steps_per_s_median']:.0f} steps/s, "
          f"target reached after {fmt(s['steps_to_target_median'], '.0f')} steps / "
          f"{fmt(s['seconds_to_target_median'], '.1f')} s; score median {s['score_median']:.2f}, "
          f"mean {s['score_mean']:.2f}, min {s['score_min']:.2f}; {s['passed']}/{s['seeds']} seeds "
          f">= {TARGETS[env_id]:g}")
    if csv_path:
        print(f"rows written to {csv_path}")
    if storage:
        import record  # Optuna only when recording
        storage = record.DEFAULT_STORAGE if storage is True else storage
        record.add_runs(env_id, storage, config, [run_row(r) for r in runs], "benchmark (bench_ppo.py)")
        print(f"recorded as one trial; tuning record now holds {record.write_record(storage, config_path)} trials")


def bench_throughput(env_id, config, iterations, repeats):
    """Median env steps/s of training (collection + update) against random-action stepping of
    the same SyncVectorEnv, measured alternately in the same process."""
    num_envs = config.get("num_envs", 4)
    steps = config.get("num_steps", 128)
    raw, trained, collected = [], [], []
    batch = num_envs * steps
    for repeat in range(repeats):
        raw.append(raw_env_rate(env_id, num_envs, steps=steps * 4, seed=repeat))
        policy = ppo.train(env_id=env_id, **{**config, "epochs": iterations, "seed": repeat},
                           save_dir=None, progress=False)
        # The first iteration pays one-off costs (lazy imports, allocator warm-up).
        history = policy.history[1:]
        trained.append(statistics.median(m["steps_per_s"] for m in history))
        collected.append(statistics.median(batch / m["collect_s"] for m in history))
        print(f"repeat {repeat}: env only {raw[-1]:.0f} steps/s; training {trained[-1]:.0f} steps/s "
              f"(collection alone {collected[-1]:.0f} steps/s)", flush=True)
    raw_m, trained_m, collected_m = (statistics.median(x) for x in (raw, trained, collected))
    print(f"{env_id}, {num_envs} envs x {steps} steps, minibatch {config.get('minibatch_size')}, "
          f"{config.get('update_epochs')} epochs: env only {raw_m:.0f} steps/s, training "
          f"{trained_m:.0f} steps/s; trainer overhead {raw_m / trained_m:.2f}x the simulator "
          f"(collection alone {raw_m / collected_m:.2f}x, the rest is the update)")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], formatter_class=HelpFormatter)
    parser.add_argument("--env", "--env_id", dest="env", default="CartPole-v0", choices=sorted(TARGETS),
                        help="env whose committed block is benchmarked")
    parser.add_argument("--config", default=ppo.DEFAULT_CONFIG,
                        help="hyperparameters yaml (default: hyperparameters.yaml beside bench_ppo.py)")
    parser.add_argument("--seeds", help="training seeds, e.g. 0-9 or 1,3,5 (default: the env's validation seeds, "
                        "which no tuning used: " + ", ".join(f"{env} {seeds}" for env, seeds in VALIDATION_SEEDS.items())
                        + ")")
    parser.add_argument("--csv", help="write the per-seed rows to this CSV file (default: print them only)")
    parser.add_argument("--throughput", action="store_true",
                        help="measure training steps/s against the env-only rate instead")
    parser.add_argument("--iterations", type=positive_int, default=8, help="iterations per throughput run")
    parser.add_argument("--repeats", type=positive_int, default=3, help="throughput repeats (median)")
    parser.add_argument("--record", nargs="?", const=True, metavar="STORAGE",
                        help="add the seeds' runs to the Optuna study as one trial, in STORAGE if given, "
                             "else in tune.db (default: not recorded)")
    args = parser.parse_args(argv)
    try:
        config = block_config(args.env, args.config)
        seeds = parse_seeds(args.seeds or VALIDATION_SEEDS[args.env])
    except ValueError as exc:
        fail(str(exc))
    if args.throughput:
        bench_throughput(args.env, config, args.iterations, args.repeats)
    else:
        bench_seeds(args.env, config, seeds, args.csv, args.record, args.config)
    return 0


if __name__ == "__main__":
    sys.exit(main())

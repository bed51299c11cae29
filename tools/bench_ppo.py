"""Benchmark the committed PPO configurations: pass rate over seeds, time, throughput, score.

    python -m tools.bench_ppo --env LunarLander-v2 --seeds 0-9      # train + evaluate each seed
    python -m tools.bench_ppo --env CartPole-v0 --jobs 1            # one training at a time
    python -m tools.bench_ppo --env LunarLander-v2 --throughput     # trainer vs. the simulator alone

Seeds run in --jobs worker processes at once (default: one per core). A seed's training and
evaluation do not depend on what runs beside it or on the order of the seeds, so its score, env
steps and returned iteration are the same whatever --jobs is; only its wall times change, and
the output says how many trainings shared the machine. Per seed it prints training wall time,
env steps/s, the env steps and seconds until the training's rolling 100-episode mean first
reached the handout's target, and the evaluation mean +- std over 100 fresh episodes. The
summary gives the pass count as the course grader judges it (val strictly above its threshold)
and against the handout's target, each with the 95% upper confidence bound on the failure rate
(one-sided Clopper-Pearson), then the medians. --csv writes the rows for the report, and
--record adds the runs to the tuning study (record.py) as one trial (source "benchmark
(bench_ppo.py)"), so the tuning record in hyperparameters.yaml lists them with the other
configurations tried. docs/benchmarks.md says what each figure means.
"""
import cpu_pin  # noqa: F401  (first: pins the CPU code paths before numpy and torch load)
import argparse
import multiprocessing
import os
import signal
import statistics
import sys

import ppo
from common import HelpFormatter, failure_upper_bound, fail, parse_seeds, positive_int, write_csv
from experiments import block_config, raw_env_rate, run_row, run_seed, summarize
from plan import GRADER_THRESHOLDS, TARGETS, VALIDATION_SEEDS


def fmt(value, spec):
    return format("-", spec.rstrip("dfe").split(".")[0]) if value is None else format(value, spec)


def cores():
    return len(os.sched_getaffinity(0))


def run_one(job):
    """One seed's run in a worker: (seed, its figures without the learning curve)."""
    env_id, config, seed, jobs = job
    return seed, {**run_row(run_seed(env_id, config, seed)), "jobs": jobs}


def runs_of(env_id, config, seeds, jobs):
    """Yield each seed's row as its run ends: here one after another for jobs=1, else in `jobs`
    fresh worker processes (spawned: no state of this process or of each other carries over)."""
    tasks = [(env_id, config, seed, jobs) for seed in seeds]
    if jobs == 1:
        yield from map(run_one, tasks)
        return
    # A kill of this process would leave the workers training on; as an exit, it ends the pool.
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))
    with multiprocessing.get_context("spawn").Pool(jobs) as pool:
        yield from pool.imap_unordered(run_one, tasks)


def pass_line(what, passed, seeds):
    failed = seeds - passed
    return (f"{passed}/{seeds} {what}: {failed} failed, failure rate <= "
            f"{100 * failure_upper_bound(failed, seeds):.1f}% (95% upper bound)")


def bench_seeds(env_id, config, seeds, csv_path, jobs, storage=None, config_path=ppo.DEFAULT_CONFIG):
    threshold = GRADER_THRESHOLDS[env_id]
    jobs = min(jobs, len(seeds))
    print(f"{env_id}: {len(seeds)} seeds, {jobs} training(s) at a time (wall times are measured so), "
          f"target {TARGETS[env_id]:g}, grader's threshold > {threshold:g}; config {config}")
    print(f"{'seed':>6} {'train s':>8} {'CPU s':>6} {'steps/s':>8} {'steps to tgt':>12} {'s to tgt':>8} {'score':>16}")
    rows = {}
    for seed, row in runs_of(env_id, config, seeds, jobs):
        rows[seed] = row
        verdict = " FAIL" if not row["grader_passed"] else "" if row["passed"] else " below the target"
        print(f"{seed:>6} {row['train_s']:>8.1f} {row['train_cpu_s']:>6.1f} {row['steps_per_s']:>8.0f} "
              f"{fmt(row['steps_to_target'], '>12d')} {fmt(row['seconds_to_target'], '>8.1f')} "
              f"{row['score']:>8.2f} +- {row['score_std']:<6.2f}{verdict}  [{len(rows)}/{len(seeds)}]", flush=True)
        if csv_path:  # after every seed: an interrupted benchmark keeps the seeds it finished
            write_csv(csv_path, [rows[s] for s in sorted(rows)])
    runs = [rows[s] for s in seeds]
    s = summarize(runs)
    grader_passed = sum(r["grader_passed"] for r in runs)
    print(pass_line(f"seeds > {threshold:g} (the grader's val check)", grader_passed, len(runs)))
    print(pass_line(f"seeds >= {TARGETS[env_id]:g} (the handout's target)", s["passed"], len(runs)))
    print(f"median: train {s['train_s_median']:.1f} s ({jobs} at a time; CPU {s['train_cpu_s_median']:.1f} s), "
          f"{s['steps_per_s_median']:.0f} steps/s, "
          f"target reached after {fmt(s['steps_to_target_median'], '.0f')} steps / "
          f"{fmt(s['seconds_to_target_median'], '.1f')} s; score median {s['score_median']:.2f}, "
          f"mean {s['score_mean']:.2f}, min {s['score_min']:.2f}")
    if csv_path:
        print(f"rows written to {csv_path}")
    if storage:
        import record  # Optuna only when recording
        storage = record.DEFAULT_STORAGE if storage is True else storage
        record.add_runs(env_id, storage, config, runs, "benchmark (bench_ppo.py)")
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
                        help="hyperparameters yaml (default: the project's hyperparameters.yaml)")
    parser.add_argument("--seeds", help="training seeds, e.g. 0-9 or 1,3,5 (default: the env's validation seeds, "
                        "which no tuning used: " + ", ".join(f"{env} {seeds}" for env, seeds in VALIDATION_SEEDS.items())
                        + ")")
    parser.add_argument("--csv", help="write the per-seed rows to this CSV file (default: print them only)")
    parser.add_argument("--jobs", type=positive_int, default=cores(), metavar="N",
                        help="seeds trained at once, one worker process each (default: one per core, "
                             f"{cores()} here); scores do not depend on it, wall times do")
    parser.add_argument("--throughput", action="store_true",
                        help="measure training steps/s against the env-only rate instead")
    parser.add_argument("--iterations", type=positive_int, default=8, help="iterations per throughput run")
    parser.add_argument("--repeats", type=positive_int, default=3, help="throughput repeats (median)")
    parser.add_argument("--record", nargs="?", const=True, metavar="STORAGE",
                        help="add the seeds' runs to the Optuna study as one trial, in STORAGE if given, "
                             "else in answers/tune.db (default: not recorded)")
    args = parser.parse_args(argv)
    try:
        config = block_config(args.env, args.config)
        seeds = parse_seeds(args.seeds or VALIDATION_SEEDS[args.env])
    except ValueError as exc:
        fail(str(exc))
    if args.throughput:
        bench_throughput(args.env, config, args.iterations, args.repeats)
    else:
        bench_seeds(args.env, config, seeds, args.csv, args.jobs, args.record, args.config)
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Regenerate every committed artefact: trained agents, their logs, plots and GIFs.

    python reproduce.py                  # npg, ppo, report, in order (about 6 minutes on 2 cores)
    python reproduce.py --only ppo       # one part: npg, ppo, report, bench, sweeps
    python reproduce.py --only bench     # the validation-seed benchmarks of answers/bench/
    python reproduce.py --only sweeps    # the Section 2.7 sweeps of answers/sweeps/ (134 minutes of training)

The report is built from the committed benchmark and sweep logs, so the default run leaves those
two long parts out. A sweep skips the runs its CSV already holds: delete answers/sweeps/ first to
run them all again. Each step is one of the project's own commands, printed before it runs, so any
single artefact can be remade by hand with the line shown.
"""
import argparse
import subprocess
import sys
import time

PPO_ENVS = ["CartPole-v0", "LunarLander-v2", "Reacher-v4"]
# As in experiments.py, which this launcher does not import (it would load torch just for two strings).
TUNING_SEEDS = "0-9"
VALIDATION_SEEDS = {"CartPole-v0": "1000-1019", "LunarLander-v2": "2000-2019", "Reacher-v4": "1000-1019"}
STEPS = {
    "npg": [
        "train_npg.py",
        "train_npg.py --seeds 0-19",
        "train_npg.py --eval --record answers/npg_cartpole.gif",
    ],
    "ppo": [step for env in PPO_ENVS for step in (
        f"ppo.py --env {env}",
        f"ppo.py --env {env} --eval --record answers/ppo_{env}.gif",
    )],
    "report": ["make_report.py"],
    "bench": [f"bench_ppo.py --env {env} --seeds {VALIDATION_SEEDS[env]} --csv answers/bench/{env}__validation.csv"
              for env in PPO_ENVS],
    "sweeps": [f"sweeps.py --env {env} --param {param} --values {values} --seeds 0-2"
               for env in PPO_ENVS for param, values in (("ent_coef", "0 0.001 0.01 0.05"),
                                                         ("vf_coef", "0 0.25 0.5 1.0"))]
    + [f"sweeps.py --env {env} --param {param} --values {values} --seeds 0-2" for env, param, values in (
        ("LunarLander-v2", "obs_norm", "false"),
        ("Reacher-v4", "obs_norm", "false"),
        ("Reacher-v4", "reward_scale", "false"),
        ("Reacher-v4", "init_log_std", "0.0"),
    )],
}
DEFAULT_PARTS = ["npg", "ppo", "report"]


def main(argv=None):
    summary, details = __doc__.split("\n\n", 1)
    parser = argparse.ArgumentParser(description=summary, epilog=details,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--only", choices=list(STEPS), action="append",
                        help=f"run only this part (repeatable) (default: {', '.join(DEFAULT_PARTS)}, in order)")
    args = parser.parse_args(argv)
    parts = args.only or DEFAULT_PARTS
    commands = [command for part in parts for command in STEPS[part]]
    start = time.perf_counter()
    for number, command in enumerate(commands, 1):
        print(f"[{number}/{len(commands)}] python {command}", flush=True)
        result = subprocess.run([sys.executable] + command.split())
        if result.returncode != 0:
            print(f"reproduce: `python {command}` failed (exit {result.returncode}); stopped", file=sys.stderr)
            return result.returncode
    print(f"done in {time.perf_counter() - start:.0f} s: learned_policy/ and answers/ are up to date")
    return 0


if __name__ == "__main__":
    sys.exit(main())

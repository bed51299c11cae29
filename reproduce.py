"""Regenerate every committed artefact: trained agents, their logs, plots and GIFs.

    python reproduce.py              # everything, in order (about 6 minutes on 2 cores)
    python reproduce.py --only ppo   # one part: npg, ppo, report

Each step is one of the project's own commands, printed before it runs, so any single artefact
can be remade by hand with the line shown.
"""
import argparse
import subprocess
import sys
import time

PPO_ENVS = ["CartPole-v0", "LunarLander-v2", "Reacher-v4"]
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
}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--only", choices=list(STEPS), action="append",
                        help="run only this part (repeatable); default: all, in order")
    args = parser.parse_args(argv)
    parts = args.only or list(STEPS)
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

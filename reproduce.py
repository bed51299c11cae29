"""Regenerate every committed artefact: trained agents, their logs, plots and GIFs.

    python reproduce.py                  # npg, ppo, report, in order (about 6 minutes on 2 cores)
    python reproduce.py --only ppo       # one part: npg, ppo, report, bench, candidates, sweeps
    python reproduce.py --only bench     # the validation-seed benchmarks of answers/bench/
    python reproduce.py --only candidates  # the candidate blocks' runs on tuning seeds
    python reproduce.py --only sweeps    # the Section 2.7 sweeps of answers/sweeps/ (134 minutes of training)

The report is built from the committed benchmark and sweep logs, so the default run leaves those
two long parts out. A sweep skips the runs its CSV already holds: delete answers/sweeps/ first to
run them all again. Each step is one of the project's own commands, declared with the files it
writes in plan.py and printed before it runs, so any single artefact can be remade by hand with
the line shown.
"""
import argparse
import subprocess
import sys
import time

from plan import DEFAULT_PARTS, STEPS, commands


def main(argv=None):
    summary, details = __doc__.split("\n\n", 1)
    parser = argparse.ArgumentParser(description=summary, epilog=details,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--only", choices=list(STEPS), action="append",
                        help=f"run only this part (repeatable) (default: {', '.join(DEFAULT_PARTS)}, in order)")
    args = parser.parse_args(argv)
    parts = args.only or DEFAULT_PARTS
    planned = commands(parts)
    start = time.perf_counter()
    for number, command in enumerate(planned, 1):
        print(f"[{number}/{len(planned)}] python {command}", flush=True)
        result = subprocess.run([sys.executable] + command.split())
        if result.returncode != 0:
            print(f"reproduce: `python {command}` failed (exit {result.returncode}); stopped", file=sys.stderr)
            return result.returncode
    print(f"done in {time.perf_counter() - start:.0f} s: learned_policy/ and answers/ are up to date")
    return 0


if __name__ == "__main__":
    sys.exit(main())

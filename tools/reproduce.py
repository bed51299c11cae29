"""Regenerate every committed artefact: trained agents, their logs, plots and GIFs.

    python -m tools.reproduce                  # npg, ppo, report (about 2 minutes on 2 cores)
    python -m tools.reproduce --only ppo       # one part: npg, ppo, report, bench, candidates, sweeps
    python -m tools.reproduce --only bench     # the validation-seed benchmarks of answers/bench/
    python -m tools.reproduce --only candidates  # the candidate blocks' runs on tuning seeds
    python -m tools.reproduce --only sweeps    # the Section 2.7 sweeps of answers/sweeps/ (134 minutes of training)

The report is built from the committed benchmark and sweep logs, so the default run leaves those
two long parts out. A sweep skips the runs its CSV already holds: delete answers/sweeps/ first to
run them all again. Each step is one of the project's own commands, declared with the files it
writes in plan.py and printed before it runs, so any single artefact can be remade by hand with
the line shown.

The trainings of the npg and ppo parts run side by side, one per core (--jobs), each line of
their output prefixed with its step's number: a training's files do not depend on what runs
beside it, only the timing columns of its log do. The measurement parts run one command at a
time, alone.
"""
import argparse
import os
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor

from plan import DEFAULT_PARTS, STEPS, stages


def cores():
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        return os.cpu_count() or 1


class Runner:
    """Runs numbered commands, printing each line of their output behind its number."""

    def __init__(self, total):
        self.total, self.number, self.prefixed = total, 0, False
        self.lock, self.failed = threading.Lock(), None

    def say(self, text):
        with self.lock:
            print(text, flush=True)

    def run_chain(self, chain):
        for command in chain:
            with self.lock:
                if self.failed:
                    return
                self.number += 1
                number = self.number
            self.say(f"[{number}/{self.total}] python {command}")
            start = time.perf_counter()
            process = subprocess.Popen([sys.executable] + command.split(), stdout=subprocess.PIPE,
                                       stderr=subprocess.STDOUT, text=True, bufsize=1)
            for line in process.stdout:
                self.say(f"  [{number}] {line.rstrip()}" if self.prefixed else line.rstrip())
            if process.wait() != 0:
                with self.lock:
                    self.failed = self.failed or (command, process.returncode)
                return
            self.say(f"[{number}/{self.total}] done in {time.perf_counter() - start:.0f} s: python {command}")


def main(argv=None):
    summary, details = __doc__.split("\n\n", 1)
    parser = argparse.ArgumentParser(description=summary, epilog=details,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--only", choices=list(STEPS), action="append",
                        help=f"run only this part (repeatable) (default: {', '.join(DEFAULT_PARTS)}, in order)")
    parser.add_argument("--jobs", type=int, default=cores(), metavar="N",
                        help=f"trainings run side by side (default: the {cores()} cores of this machine)")
    args = parser.parse_args(argv)
    if args.jobs < 1:
        parser.error(f"--jobs must be >= 1, got {args.jobs}")
    planned = stages(args.only or DEFAULT_PARTS)
    total = sum(len(chain) for stage in planned for chain in stage)
    runner = Runner(total)
    start = time.perf_counter()
    for stage in planned:
        runner.prefixed = args.jobs > 1 and len(stage) > 1  # lines of commands running side by side
        try:
            with ThreadPoolExecutor(max_workers=min(args.jobs, len(stage))) as pool:
                list(pool.map(runner.run_chain, stage))
        except KeyboardInterrupt:  # Ctrl-C reached the running commands too, which stop on it
            print("reproduce: interrupted; the steps that finished have written their files", file=sys.stderr)
            return 130
        if runner.failed:
            command, code = runner.failed
            print(f"reproduce: `python {command}` failed (exit {code}); stopped", file=sys.stderr)
            return code
    print(f"done in {time.perf_counter() - start:.0f} s: learned_policy/ and answers/ are up to date")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""What the CPU pins of cpu_pin.py change, and what each costs in speed.

    python -m tools.bench_pins                 # both parts, 3 timing repeats
    python -m tools.bench_pins --repeats 5

Part 1 (effect): short PPO (CartPole-v0 block, 4 iterations) and NPG (N=20, T=3) trainings run
in fresh interpreters, pinned and unpinned, under outside settings that stand in for other CPUs
(experiments.STAND_IN_CPUS), and with one pin at a time. Equal fingerprints mean bit-identical
weights and logs. Part 2 (cost): 60 iterations of the CartPole-v0 block without evaluation (61,440
env steps, about a full training's worth) and the handout's NPG run (N=100, T=20), timed inside
fresh interpreters with no pin, each pin alone, and all pins; settings alternate within each
repeat so that a change of machine load hits all of them, and each figure is the median over the
repeats.
"""
import cpu_pin  # noqa: F401  (first: pins the CPU code paths before numpy and torch load)
import argparse
import os
import statistics
import subprocess
import sys

from common import HelpFormatter, positive_int
from experiments import ROOT, STAND_IN_CPUS, fingerprints_in_subprocess

# A fixed amount of work: with evaluation during training, two code paths would stop at different
# iterations, and the time would measure the stopping point instead of the kernels.
TIMED = """
import time
import numpy as np
import ppo, train_npg
config = {**ppo.load_hyperparameters("CartPole-v0"), "epochs": 60, "eval_every": 0}
start = time.perf_counter()
ppo.train(env_id="CartPole-v0", **config, save_dir=None, progress=False)
middle = time.perf_counter()
np.random.seed(1234)
train_npg.train(100, 20, 0.01)
print(middle - start, time.perf_counter() - middle)
"""


def effect():
    print("part 1: fingerprints (PPO, NPG) of short trainings")
    rows = [(f"pinned, {name}", settings, None) for name, settings in STAND_IN_CPUS.items()]
    rows += [(f"unpinned, {name}", settings, "off") for name, settings in STAND_IN_CPUS.items()]
    rows += [(f"only {pin} pinned", {}, pin) for pin in cpu_pin.PINS]
    pinned = set()
    for label, settings, setting in rows:
        hashes = fingerprints_in_subprocess(settings, setting)
        if setting is None:
            pinned.add(hashes)
        print(f"  {label:<44} PPO {hashes[0]}  NPG {hashes[1]}", flush=True)
    verdict = "identical" if len(pinned) == 1 else "NOT identical"
    print(f"  pinned runs under {len(STAND_IN_CPUS)} outside settings: {verdict}")


def timed(setting):
    env = {k: v for k, v in os.environ.items() if k not in cpu_pin.PINS}
    env["CPU_PIN"] = setting
    env["OPENBLAS_NUM_THREADS"] = "1"  # as `python train_npg.py` runs
    out = subprocess.run([sys.executable, "-c", TIMED], env=env, cwd=ROOT, capture_output=True,
                         text=True, check=True).stdout.split()
    return float(out[0]), float(out[1])


def cost(repeats):
    settings = ["off"] + list(cpu_pin.PINS) + ["all"]
    times = {setting: [] for setting in settings}
    print(f"part 2: training seconds, median of {repeats} (CartPole-v0 PPO block, 60 iterations; NPG N=100 T=20)")
    for repeat in range(repeats):
        for setting in settings:
            times[setting].append(timed(setting))
        print(f"  repeat {repeat + 1}/{repeats} done", flush=True)
    base_ppo = statistics.median(t[0] for t in times["off"])
    base_npg = statistics.median(t[1] for t in times["off"])
    for setting in settings:
        ppo_s = statistics.median(t[0] for t in times[setting])
        npg_s = statistics.median(t[1] for t in times[setting])
        label = {"off": "no pin", "all": "all pins"}.get(setting, f"{setting} alone")
        print(f"  {label:<34} PPO {ppo_s:6.2f} s ({ppo_s / base_ppo - 1:+6.1%})   "
              f"NPG {npg_s:6.2f} s ({npg_s / base_npg - 1:+6.1%})")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=HelpFormatter)
    parser.add_argument("--repeats", type=positive_int, default=3, help="timing repeats (median)")
    parser.add_argument("--part", choices=["effect", "cost", "both"], default="both",
                        help="which part to run")
    args = parser.parse_args(argv)
    if args.part in ("effect", "both"):
        effect()
    if args.part in ("cost", "both"):
        cost(args.repeats)
    return 0


if __name__ == "__main__":
    sys.exit(main())

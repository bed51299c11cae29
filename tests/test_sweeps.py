"""Sweeps are atomic and idempotent: a sweep killed mid-run and resumed holds each run once, with
its curve, and records each value once with all of its seeds."""
import os
import re
import signal
import subprocess
import sys
import time

import optuna
import pytest
import yaml

import ppo
import record
from common import read_csv, value_label, write_csv
from experiments import read_sweep, sweep_files
from tools.sweeps import run_sweep

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))  # the project's folder
ENV_ID, PARAM, VALUES = "CartPole-v0", "ent_coef", ["0", "0.01", "0.05"]
# Two iterations of 2 envs x 32 steps: a run takes well under a second after the imports.
TINY = {"epochs": 2, "num_steps": 32, "num_envs": 2, "minibatch_size": 32, "eval_every": 0}


def sweep(folder, seeds):
    """sweeps.py on the tiny block, as its own process (its own session, so that a kill takes it whole)."""
    return subprocess.Popen([sys.executable, "-m", "tools.sweeps", "--env", ENV_ID, "--param", PARAM,
                             "--values", *VALUES, "--seeds", seeds, "--out", str(folder / "sweeps"),
                             "--storage", f"sqlite:///{folder / 'study.db'}", "--config", str(folder / "hp.yaml")],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True, cwd=HERE)


def ran(output):
    """The (value, seed) pairs a sweep's output says it ran."""
    return sorted((value_label(yaml.safe_load(value)), int(seed))
                  for value, seed in re.findall(rf"{PARAM}=(\S+) seed (\d+):", output))


def finished(process):
    output, _ = process.communicate(timeout=300)
    assert process.returncode == 0, output[-2000:]
    return output


def test_a_killed_sweep_resumes_to_each_run_once_and_each_value_recorded_once(tmp_path):
    block = {**ppo.load_hyperparameters(ENV_ID), **TINY}
    (tmp_path / "hp.yaml").write_text(yaml.safe_dump({ENV_ID: block}, sort_keys=False))
    rows_path, curves_path, _ = sweep_files(ENV_ID, PARAM, tmp_path / "sweeps")
    labels = [value_label(yaml.safe_load(value)) for value in VALUES]

    # Kill it once the first value is complete (2 seeds, so recorded) and before the sweep ends.
    process = sweep(tmp_path, "0-1")
    deadline = time.monotonic() + 120
    while not (os.path.exists(rows_path) and len(read_csv(rows_path)) >= 3):
        assert process.poll() is None, "the sweep ended before it could be killed"
        assert time.monotonic() < deadline, "no runs within 120 s"
        time.sleep(0.01)
    os.killpg(process.pid, signal.SIGKILL)
    process.communicate()
    at_kill = {(r["value"], r["seed"]) for r in read_sweep(ENV_ID, PARAM, tmp_path / "sweeps")[0]}
    assert 3 <= len(at_kill) < 6, "the kill came after the sweep's last run"

    # Resumed with a third seed: it runs exactly what is missing.
    wanted = {(label, seed) for label in labels for seed in (0, 1, 2)}
    assert ran(finished(sweep(tmp_path, "0-2"))) == sorted(wanted - at_kill)
    # Resumed again: nothing to run, and the record does not change.
    first_record = (tmp_path / "hp.yaml").read_text()
    seedless = {k: v for k, v in block.items() if k != "seed"}
    assert yaml.safe_load(open(sweep_files(ENV_ID, PARAM, tmp_path / "sweeps")[2])) == seedless
    assert ran(finished(sweep(tmp_path, "0-2"))) == []
    assert (tmp_path / "hp.yaml").read_text() == first_record

    # Both CSVs hold each run once, the curve with every iteration, nothing else.
    rows, curves = read_csv(rows_path), read_csv(curves_path)
    assert sorted((r["value"], r["seed"]) for r in rows) == sorted(wanted)
    assert sorted((c["value"], c["seed"], c["iteration"]) for c in curves) == \
        sorted((label, seed, iteration) for label, seed in wanted for iteration in (1, 2))
    # The record lists each value once, with the scores of all its seeds.
    scores = {label: [round(r["score"], 2) for r in sorted(rows, key=lambda r: r["seed"]) if r["value"] == label]
              for label in labels}
    trials = yaml.safe_load(first_record)[ppo.RESULTS_KEY][ENV_ID]
    assert sorted((value_label(t["config"][PARAM]), t["scores"]) for t in trials) == sorted(scores.items())
    study = optuna.load_study(study_name=f"ppo-{ENV_ID}", storage=f"sqlite:///{tmp_path / 'study.db'}")
    assert len(record.live_trials(study)) == len(labels)


def test_a_run_counts_once_both_files_hold_it(tmp_path):
    row = {"value": 0.0, "seed": 0, "score": 200.0}
    curve = {"value": 0.0, "seed": 0, "iteration": 1, "env_steps": 64, "mean_return": 20.0}
    rows_path, curves_path, _ = sweep_files(ENV_ID, PARAM, tmp_path)
    # Seed 1's curve was written and its row was not (a crash between the two renames); seed 2's
    # row has no curve.
    write_csv(rows_path, [row, {**row, "seed": 2}])
    write_csv(curves_path, [curve, {**curve, "seed": 1}])
    assert read_sweep(ENV_ID, PARAM, tmp_path) == ([row], [curve])


def test_a_sweep_of_another_block_than_its_runs_stops_before_running(tmp_path):
    block = {**ppo.load_hyperparameters(ENV_ID), **TINY}
    (tmp_path / "hp.yaml").write_text(yaml.safe_dump({ENV_ID: block}, sort_keys=False))
    rows_path, curves_path, block_path = sweep_files(ENV_ID, PARAM, tmp_path)
    write_csv(rows_path, [{"value": 0.0, "seed": 0, "score": 200.0}])
    write_csv(curves_path, [{"value": 0.0, "seed": 0, "iteration": 1, "env_steps": 64, "mean_return": 20.0}])
    with open(block_path, "w") as f:
        yaml.safe_dump({**block, "epochs": 3}, f)  # the runs' block had another epochs
    with pytest.raises(ValueError, match="did not start from CartPole-v0's block"):
        run_sweep(ENV_ID, PARAM, [0.0, 0.01], [0, 1], "sqlite:///:memory:", tmp_path, str(tmp_path / "hp.yaml"))
    assert len(read_csv(rows_path)) == 1

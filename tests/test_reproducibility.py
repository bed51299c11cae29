"""The CPU pins (cpu_pin.py) and repeatable evaluation.

A seed must train the same weights on any x86-64 machine with AVX2. Other CPUs are stood in for
by outside settings of the variables that choose the libraries' kernels: the pinned runs must
agree under all of them, and the unpinned runs must not (else the first test proves nothing).
"""
import subprocess
import sys
import warnings

import pytest

import cpu_pin
import experiments
import ppo


@pytest.mark.slow
def test_pinned_trainings_are_identical_under_every_stand_in_cpu():
    results = {name: experiments.fingerprints_in_subprocess(settings)
               for name, settings in experiments.STAND_IN_CPUS.items()}
    assert len(set(results.values())) == 1, results


@pytest.mark.slow
def test_unpinned_trainings_differ_under_those_settings():
    avx2 = experiments.fingerprints_in_subprocess(experiments.STAND_IN_CPUS["AVX2 machine"], "off")
    generic = experiments.fingerprints_in_subprocess(experiments.STAND_IN_CPUS["generic code paths"], "off")
    assert avx2[0] != generic[0], "PPO: the stand-in settings no longer move the weights"
    assert avx2[1] != generic[1], "NPG: the stand-in settings no longer move the weights"


def test_cpu_without_avx2_gets_a_warning_not_a_crash(monkeypatch):
    monkeypatch.setattr(cpu_pin, "cpu_flags", lambda: {"sse2", "avx"})
    monkeypatch.setattr(cpu_pin.platform, "machine", lambda: "x86_64")
    monkeypatch.setattr(cpu_pin.os, "environ", {})
    with pytest.warns(UserWarning, match="lacks AVX2 and FMA") as caught:
        assert cpu_pin.apply() == {}
    assert len(caught) == 1 and len(str(caught[0].message).splitlines()) == 1
    assert cpu_pin.os.environ == {}


def test_pins_can_be_chosen_one_by_one():
    assert cpu_pin.selected_pins(None) == cpu_pin.PINS
    assert cpu_pin.selected_pins("off") == {}
    assert cpu_pin.selected_pins("MKL_CBWR") == {"MKL_CBWR": "COMPATIBLE"}
    with pytest.raises(ValueError, match="MKL_CBRW"):
        cpu_pin.selected_pins("MKL_CBRW")


def test_this_process_runs_pinned():
    import torch
    from numpy.core._multiarray_umath import __cpu_features__
    if cpu_pin.unpinnable_reason() is not None:
        pytest.skip(cpu_pin.unpinnable_reason())
    assert torch.backends.cpu.get_cpu_capability() == "AVX2"
    assert not __cpu_features__["AVX512F"] and not __cpu_features__["AVX512_SKX"]


@pytest.mark.slow
def test_eval_prints_the_same_line_twice():
    command = [sys.executable, "ppo.py", "--env", "CartPole-v0", "--eval", "--episodes", "20",
               "--eval_seed", "7"]
    first, second = (subprocess.run(command, cwd=experiments.ROOT, capture_output=True, text=True)
                     for _ in range(2))
    assert first.returncode == 0, first.stderr
    assert first.stdout == second.stdout and "over 20 episodes" in first.stdout


class Greedy:
    """A deterministic CartPole policy: push towards the side the pole leans to."""

    def action_value(self, states):
        return (states[:, 2] > 0).long(), None, None, None


def test_run_episodes_equals_stepping_each_env_alone():
    import gymnasium as gym
    seeds = [3, 1, 4, 1, 5]
    episodes = ppo.run_episodes(Greedy(), [gym.make("CartPole-v0") for _ in seeds], seeds)
    for seed, total, length, cut in zip(seeds, episodes.totals, episodes.lengths, episodes.timed_out):
        env = gym.make("CartPole-v0")
        obs, _ = env.reset(seed=seed)
        reference, steps, done = 0.0, 0, False
        while not done:
            obs, reward, terminated, truncated, _ = env.step(int(obs[2] > 0))
            reference, steps, done = reference + reward, steps + 1, terminated or truncated
        assert (total, length, cut) == (reference, steps, truncated and not terminated)


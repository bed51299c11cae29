"""tools/bench_ppo.py: a seed's result does not depend on how many trainings run at once."""
import pytest
import yaml

from common import read_csv
from tools import bench_ppo

pytestmark = pytest.mark.slow  # worker processes, each importing torch

# Four short iterations with small evaluations, so that the returned iteration is a real choice.
TINY = {"epochs": 4, "num_envs": 2, "num_steps": 64, "minibatch_size": 64, "update_epochs": 2,
        "eval_every": 1, "eval_episodes": 5, "eval_from": 0.0}
DETERMINED = ["seed", "score", "score_std", "env_steps", "eval_steps", "selected_iteration", "iterations",
              "passed", "grader_passed"]


def test_a_seeds_figures_are_the_same_whatever_the_number_of_jobs(tmp_path, capsys):
    config = tmp_path / "hp.yaml"
    config.write_text(yaml.safe_dump({"CartPole-v0": TINY}))
    tables = {}
    for jobs in (1, 2):
        out = tmp_path / f"jobs{jobs}.csv"
        assert bench_ppo.main(["--env", "CartPole-v0", "--config", str(config), "--seeds", "7,3,5",
                               "--jobs", str(jobs), "--csv", str(out)]) == 0
        rows = read_csv(out)
        assert [row["jobs"] for row in rows] == [jobs] * 3
        tables[jobs] = [{name: row[name] for name in DETERMINED} for row in rows]
    assert [row["seed"] for row in tables[1]] == [3, 5, 7]  # the CSV is in seed order, however they ended
    assert tables[1] == tables[2]
    # The selections differ between seeds: the comparison above is not of three copies of one run.
    assert len({row["score"] for row in tables[1]}) > 1
    assert "2 training(s) at a time" in capsys.readouterr().out

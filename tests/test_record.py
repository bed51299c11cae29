"""Tests of the tuning record (record.py): its place in hyperparameters.yaml, what each trial
changed from its block, and a sweep value recorded once. No training: trials are made by hand."""
import optuna
import pytest
import yaml

import plan
import ppo
import record
from common import changes_from_block
from experiments import TRAIN_DEFAULTS

ENV_ID = "CartPole-v0"
COMMITTED = open(ppo.DEFAULT_CONFIG).read()
BLOCKS = COMMITTED[:COMMITTED.index("\n" + ppo.RESULTS_KEY + ":")]  # the text above the committed record


def runs(*scores):
    return [{"seed": seed, "score": score, "train_s": 1.0, "passed": score >= 195, "steps_to_target": None,
             "seconds_to_target": None, "steps_per_s": 1.0} for seed, score in enumerate(scores)]


@pytest.fixture
def storage(tmp_path):
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    return f"sqlite:///{tmp_path / 'study.db'}"


def record_keys(text):
    """The top-level keys of a yaml text, duplicates kept (yaml.safe_load would keep the last)."""
    return [key.value for key, _ in yaml.compose(text).value]


@pytest.mark.parametrize("edit", [
    lambda text: text.replace(record.RECORD_COMMENT, "# the record, by tune.py"),  # the marker edited
    lambda text: text.replace(record.RECORD_COMMENT + "\n", ""),  # the marker removed
    lambda text: BLOCKS + "\n",  # no record yet
    # Two records, as the marker-based writer left them after an edited marker, one amid the blocks.
    lambda text: text.replace("\nReacher-v4:\n", "\ntuning_record: {}\nReacher-v4:\n", 1) + "tuning_record: {}\n",
])
def test_write_record_keeps_the_blocks_and_writes_one_record(tmp_path, storage, edit):
    path = tmp_path / "hyperparameters.yaml"
    path.write_text(edit(COMMITTED))
    record.add_runs(ENV_ID, storage, {"lr": 0.002}, runs(196.0, 198.0), "given")
    assert record.write_record(storage, str(path)) == {ENV_ID: 1}
    text = path.read_text()
    assert record_keys(text) == [*plan.PPO_ENVS, ppo.RESULTS_KEY]
    rows = yaml.safe_load(text)[ppo.RESULTS_KEY][ENV_ID]
    assert [(row["trial"], row["scores"], row["score_mean"]) for row in rows] == [(0, [196.0, 198.0], 197.0)]
    # Every line of the blocks, comments included, is still there, in order and unchanged.
    above = text[:text.index("\n" + ppo.RESULTS_KEY + ":")]
    assert [line for line in above.splitlines() if line.strip() and not line.startswith("# the record")
            and line != record.RECORD_COMMENT] == \
        [line for line in BLOCKS.splitlines() if line.strip() and line != record.RECORD_COMMENT]


def test_rewriting_the_committed_record_leaves_the_file_as_it_is(tmp_path, storage):
    path = tmp_path / "hyperparameters.yaml"
    path.write_text(COMMITTED)
    record.add_runs(ENV_ID, storage, {"lr": 0.002}, runs(196.0), "given")
    record.write_record(storage, str(path))
    assert path.read_text().startswith(BLOCKS + "\n" + ppo.RESULTS_KEY + ":\n")


def test_changes_count_keys_left_at_the_trainers_default():
    # ppo.train's defaults, read from its signature: hidden_sizes (64, 64), eval_every 0, lr 3e-4.
    block = {"hidden_sizes": [128, 128], "eval_every": 5, "lr": 0.001, "seed": 42}
    assert changes_from_block({"lr": 0.001}, block, TRAIN_DEFAULTS) == {"hidden_sizes": [64, 64], "eval_every": 0}
    assert changes_from_block({"hidden_sizes": [64, 64], "lr": 3e-4, "seed": 7}, {"eval_every": 0},
                              TRAIN_DEFAULTS) == {}
    assert changes_from_block({"num_envs": 8}, {}, TRAIN_DEFAULTS) == {"num_envs": 8}


def test_each_trial_shows_what_it_changed_from_its_block(tmp_path, storage):
    path = tmp_path / "hyperparameters.yaml"
    path.write_text(COMMITTED.replace("hidden_sizes: [64, 64]", "hidden_sizes: [128, 128]", 1))
    block = ppo.load_hyperparameters(ENV_ID, str(path))
    trial = {k: v for k, v in block.items() if k not in ("hidden_sizes", "stop_score", "seed")}
    record.add_runs(ENV_ID, storage, trial, runs(196.0), "given")
    record.write_record(storage, str(path))
    [row] = yaml.safe_load(path.read_text())[ppo.RESULTS_KEY][ENV_ID]
    assert row["changed"] == {"hidden_sizes": [64, 64], "stop_score": None}


def test_a_value_is_recorded_once_with_all_its_seeds(tmp_path, storage):
    path = tmp_path / "hyperparameters.yaml"
    path.write_text(COMMITTED)
    config = {"ent_coef": 0.01}
    record.add_runs(ENV_ID, storage, config, runs(196.0, 197.0), "sweep ent_coef", replace=True)
    record.add_runs(ENV_ID, storage, {"ent_coef": 0.05}, runs(190.0), "sweep ent_coef", replace=True)
    record.add_runs(ENV_ID, storage, config, runs(196.0, 197.0, 199.0), "sweep ent_coef", replace=True)
    record.add_runs(ENV_ID, storage, config, runs(196.0, 197.0, 199.0), "sweep ent_coef", replace=True)
    record.write_record(storage, str(path))
    rows = yaml.safe_load(path.read_text())[ppo.RESULTS_KEY][ENV_ID]
    assert sorted((row["config"]["ent_coef"], tuple(row["scores"])) for row in rows) == \
        [(0.01, (196.0, 197.0, 199.0)), (0.05, (190.0,))]

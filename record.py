"""The tuning record: every PPO configuration tried, kept in Optuna studies and in hyperparameters.yaml.

Each env has a study, ppo-<env>, in one storage (by default the SQLite file tune.db here). Its
trials come from tune.py (searched, or given with --try), sweeps.py and bench_ppo.py --record.
`write_record` writes them all under the `tuning_record` key of hyperparameters.yaml, after the
env blocks, whose text it leaves as it is; each trial shows what it ran otherwise than its env's
block.
"""
import contextlib
import fcntl
import os
import random
import time
import warnings

import optuna
import sqlalchemy.exc
import yaml

import ppo
from common import atomic_path, changes_from_block
from experiments import TRAIN_DEFAULTS, summarize

DEFAULT_STORAGE = "sqlite:///" + os.path.join(os.path.dirname(os.path.abspath(__file__)), "answers", "tune.db")
# Heartbeats and their retry have been "experimental" since Optuna 2.8; the warning would only add
# noise to every worker's output.
warnings.filterwarnings("ignore", category=optuna.exceptions.ExperimentalWarning,
                        message="(RetryFailedTrialCallback|fail_stale_trials) is experimental")
MAX_RETRIES = 2  # a configuration that takes its worker down every time is given up after this
SCHEMA_ATTEMPTS = 5  # tries at opening a storage while other workers create its tables
# Put above the record when a file has none yet; afterwards it is part of the text above the record,
# kept like the blocks' own comments.
RECORD_COMMENT = "# --- Tuning record: written by tune.py (python tune.py --write_record); do not edit. ---"
RECORDED_STATES = {optuna.trial.TrialState.COMPLETE: "complete", optuna.trial.TrialState.PRUNED: "pruned",
                   optuna.trial.TrialState.FAIL: "failed"}


def rdb_storage(url, heartbeat=None, grace_period=None):
    """The storage at url; with heartbeat (seconds), a trial whose worker stopped beating for
    grace_period seconds (default 2 x heartbeat) is failed and its configuration queued again.

    Workers that meet a fresh database create Optuna's tables at the same moment: on PostgreSQL
    all but one fail on a duplicate table or type, and then find the tables made on a new try.
    """
    engine_kwargs = {"connect_args": {"timeout": 60}} if url.startswith("sqlite") else {}
    for attempt in range(SCHEMA_ATTEMPTS):
        try:
            return optuna.storages.RDBStorage(
                url, engine_kwargs=engine_kwargs, heartbeat_interval=heartbeat, grace_period=grace_period,
                failed_trial_callback=optuna.storages.RetryFailedTrialCallback(max_retry=MAX_RETRIES))
        except (sqlalchemy.exc.IntegrityError, sqlalchemy.exc.ProgrammingError):
            if attempt == SCHEMA_ATTEMPTS - 1:
                raise
            time.sleep(random.uniform(0.1, 1.0))  # apart, so the losers do not collide again


def open_study(env_id, storage, heartbeat=None, grace_period=None):
    """env_id's study in storage, made on first use: TPE sampling, median pruning."""
    return optuna.create_study(
        study_name=f"ppo-{env_id}", storage=rdb_storage(storage, heartbeat, grace_period), load_if_exists=True,
        direction="maximize",
        sampler=optuna.samplers.TPESampler(n_startup_trials=8),
        pruner=optuna.pruners.MedianPruner(n_startup_trials=5, n_warmup_steps=30))


def trial_attributes(config, runs, source):
    """What the record keeps of a trial: its config, per-seed scores and training time."""
    summary = summarize(runs)
    return {"config": config, "source": source, "scores": [round(r["score"], 2) for r in runs],
            **{key: summary[key] for key in ("train_s_median", "score_min", "passed", "steps_to_target_median")}}


def live_trials(study):
    """The study's trials that no later trial replaces (see `add_runs`)."""
    replaced = {number for trial in study.trials for number in trial.user_attrs.get("replaces", [])}
    return [trial for trial in study.trials if trial.number not in replaced]


def add_runs(env_id, storage, config, runs, source, replace=False):
    """Add finished runs of a config chosen by hand (not by the sampler) to the study, as one trial.

    With replace, the runs are all there are of this config from this source (a sweep's value,
    with each seed it ran), so the source's config is recorded once: nothing is added when a trial
    of the source already holds these scores, and otherwise the new trial replaces the source's
    earlier ones of the config (Optuna cannot delete a trial: it lists them in `replaces`, and the
    record leaves them out). Scores, not the config, tell that the runs are in: a run is fixed
    by its config and seed, and a sweep's CSV does not keep the block it ran.
    """
    study = open_study(env_id, storage)
    attributes = trial_attributes(config, runs, source)
    if replace:
        earlier = [trial for trial in live_trials(study) if trial.user_attrs.get("source") == source]
        if any(trial.user_attrs.get("scores") == attributes["scores"] for trial in earlier):
            return
        attributes["replaces"] = [trial.number for trial in earlier if trial.user_attrs.get("config") == config]
    study.add_trial(optuna.trial.create_trial(value=summarize(runs)["score_mean"], user_attrs=attributes))


def record_rows(study, block):
    """The record's rows of a study, one per trial that ended and that no later trial replaces;
    `changed` is what the trial ran otherwise than `block` (None without a block or a config)."""
    rows = []
    for trial in live_trials(study):
        if trial.state not in RECORDED_STATES:
            continue
        attrs = trial.user_attrs
        pruned = trial.state == optuna.trial.TrialState.PRUNED
        config = attrs.get("config")
        rows.append({
            "trial": trial.number,
            "source": attrs.get("source", "search"),
            "state": RECORDED_STATES[trial.state],
            # A pruned trial has no evaluation score; keep where its learning curve stood.
            "score_mean": None if pruned or trial.value is None else round(trial.value, 2),
            "pruned_at": ({"percent_of_budget": max(trial.intermediate_values),
                           "mean_return": round(trial.intermediate_values[max(trial.intermediate_values)], 2)}
                          if pruned and trial.intermediate_values else None),
            "scores": attrs.get("scores"),
            "changed": (None if config is None or block is None
                        else changes_from_block(config, block, TRAIN_DEFAULTS)),
            "seeds_passed": attrs.get("passed"),
            "train_s_median": None if "train_s_median" not in attrs else round(attrs["train_s_median"], 1),
            "config": config,
            "worker": attrs.get("worker"),
            "retry_of": trial.system_attrs.get("failed_trial"),  # set by RetryFailedTrialCallback
        })
    return rows


@contextlib.contextmanager
def locked(path):
    with open(path + ".lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        yield


def without_record(text):
    """The yaml text with every top-level tuning_record key and its value cut out, and the rest,
    comments included, as it was. Found by parsing, so no comment has to mark the record."""
    root = yaml.compose(text)
    if root is None:
        return text
    if not isinstance(root, yaml.MappingNode) or root.flow_style:
        raise ValueError("hyperparameters yaml: expected a block mapping of env blocks at the top level")
    # Each span runs from its key to the end of its value, which for a block collection is where
    # the next top-level key starts; cut from the last so the earlier indices still hold.
    spans = [(key.start_mark.index, value.end_mark.index) for key, value in root.value
             if key.value == ppo.RESULTS_KEY]
    for start, end in reversed(spans):
        text = text[:start] + text[end:]
    return text


def write_record(storage, config_path=ppo.DEFAULT_CONFIG):
    """Rewrite the tuning_record of hyperparameters.yaml from every study in storage; the text of
    the blocks stays as it is, and the record goes after them."""
    with locked(config_path):
        with open(config_path) as f:
            text = f.read()
        blocks = yaml.safe_load(text) or {}
        head = without_record(text)
        if head == text:  # a file without a record yet
            head = head.rstrip() + "\n\n" + RECORD_COMMENT + "\n"
        record = {}
        for summary in optuna.study.get_all_study_summaries(storage):
            if summary.study_name.startswith("ppo-"):
                env_id = summary.study_name[len("ppo-"):]
                study = optuna.load_study(study_name=summary.study_name, storage=storage)
                record[env_id] = record_rows(study, blocks.get(env_id))
        body = yaml.safe_dump({ppo.RESULTS_KEY: record}, sort_keys=False, default_flow_style=None, width=110)
        with atomic_path(config_path) as tmp, open(tmp, "w") as f:
            f.write(head + body)
    return {env: len(rows) for env, rows in record.items()}

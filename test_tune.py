"""tune.py on a real PostgreSQL server: two machines sharing one study, and a machine lost mid-trial.

    python -m pytest -q test_tune.py

A machine is a copy of the project in a folder of its own, with its own hyperparameters.yaml,
running tune.py as a process of its own. The server is a throwaway one, started and stopped by
the README's commands (study_server.py) on loopback, once for the module; each test gets a
database of its own.
"""
import functools
import os
import pathlib
import pwd
import re
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time

import optuna
import pytest
import sqlalchemy
import yaml

import ppo
import tune

PROJECT = os.path.dirname(os.path.abspath(__file__))
ENV_ID = "CartPole-v0"
# One seed and a small step budget (a batch larger than it still makes one iteration): a trial
# takes a few seconds.
WORKER_FLAGS = ["--env_id", ENV_ID, "--seeds", "0", "--budget", "1024"]
Complete, Fail, Running = (optuna.trial.TrialState.COMPLETE, optuna.trial.TrialState.FAIL,
                           optuna.trial.TrialState.RUNNING)


def unavailable(reason):
    """Skip where PostgreSQL is not installed; under CI, whose .ci/run provides it, fail instead."""
    if os.environ.get("CI"):
        pytest.fail(f"{reason}; CI must run this test")
    pytest.skip(reason)


def free_port():
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


@pytest.fixture(scope="module")
def postgres_server():
    """A new PostgreSQL server on 127.0.0.1, on a free port; yields its storage URL and stops it
    afterwards, whatever happens."""
    if not (shutil.which("initdb") and shutil.which("pg_ctl")):
        unavailable("PostgreSQL's initdb and pg_ctl are not on PATH")
    if os.geteuid() == 0:
        try:
            pwd.getpwnam("postgres")
        except KeyError:
            unavailable("running as root, and there is no postgres account to run the server")
    with tempfile.TemporaryDirectory(prefix="study-server-") as parent:
        os.chmod(parent, 0o755)  # under root the server runs as postgres, which must reach its folder
        folder = os.path.join(parent, "pg")
        try:
            started = subprocess.run([sys.executable, "study_server.py", "start", "--dir", folder,
                                      "--port", str(free_port()), "--listen", "127.0.0.1"],
                                     cwd=PROJECT, capture_output=True, text=True, timeout=120)
            assert started.returncode == 0, started.stdout + started.stderr
            yield started.stdout.splitlines()[-1]
        finally:
            subprocess.run([sys.executable, "study_server.py", "stop", "--dir", folder], cwd=PROJECT,
                           capture_output=True, timeout=120)


@pytest.fixture
def postgres_url(postgres_server, request):
    """The storage URL of a new, empty database on the server, named after the test."""
    database = request.node.name.lower()
    engine = sqlalchemy.create_engine(postgres_server, isolation_level="AUTOCOMMIT")
    with engine.connect() as connection:
        connection.execute(sqlalchemy.text(f"CREATE DATABASE {database}"))
    engine.dispose()
    return sqlalchemy.engine.make_url(postgres_server).set(database=database).render_as_string(hide_password=False)


@pytest.fixture
def machines(tmp_path):
    """Makes copies of the project (code and hyperparameters.yaml) standing for machines; at the
    end, kills whatever their workers left running."""
    started = []

    def make(name):
        folder = tmp_path / name
        folder.mkdir()
        for entry in os.listdir(PROJECT):
            if entry.endswith(".py") or entry == "hyperparameters.yaml":
                shutil.copy(os.path.join(PROJECT, entry), folder)
        return folder

    def start_worker(folder, url, *flags):
        """tune.py in its own session, so that killing the session kills the machine's every process;
        its output goes to a log file of its own, worker.log."""
        log = folder / f"tune-{len(started)}.log"
        with open(log, "w") as out:
            worker = subprocess.Popen([sys.executable, "tune.py", *WORKER_FLAGS, "--storage", url, *flags],
                                      cwd=folder, stdout=out, stderr=subprocess.STDOUT, start_new_session=True)
        worker.log = log
        started.append(worker)
        return worker

    yield make, start_worker
    for worker in started:
        if worker.poll() is None:
            os.killpg(worker.pid, signal.SIGKILL)
            worker.wait()


def finished(worker, timeout=120):
    """Wait for a worker; its exit code, and its output for the assertion messages."""
    try:
        code = worker.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        code = "timeout"
    return code, worker.log.read_text()[-3000:]


@functools.lru_cache
def storage(url):
    """One connection pool per database for the test's own reads; first asked for once the
    workers have made the tables."""
    return optuna.storages.RDBStorage(url)


def load_trials(url):
    return optuna.load_study(study_name=f"ppo-{ENV_ID}", storage=storage(url)).trials


def text_above_record(path):
    return path.read_text().split(tune.RECORD_MARKER)[0]


def test_two_machines_share_one_postgresql_study(machines, postgres_url):
    make, start_worker = machines
    folders = [make("machine_a"), make("machine_b")]
    # Both at the same moment on the fresh database: both create Optuna's tables at once.
    workers = [start_worker(folder, postgres_url, "--num_trials", "2") for folder in folders]
    for worker, folder in zip(workers, folders):
        code, output = finished(worker)
        assert code == 0, f"{folder.name} failed:\n{output}"

    trials = load_trials(postgres_url)
    assert sorted(t.number for t in trials) == [0, 1, 2, 3]
    assert all(t.state == Complete and t.value is not None for t in trials)
    # Each machine brings the shared study back into its own hyperparameters.yaml.
    writers = [subprocess.Popen([sys.executable, "tune.py", "--write_record", "--storage", postgres_url],
                                cwd=folder, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
               for folder in folders]
    for writer, folder in zip(writers, folders):
        output = writer.communicate(timeout=120)[0]
        assert writer.returncode == 0, f"--write_record on {folder.name} failed:\n{output}"
        record = yaml.safe_load((folder / "hyperparameters.yaml").read_text())[ppo.RESULTS_KEY][ENV_ID]
        assert [(row["trial"], row["state"], row["score_mean"]) for row in record] == \
            [(t.number, "complete", round(t.value, 2)) for t in trials]
        assert text_above_record(folder / "hyperparameters.yaml") == \
            text_above_record(pathlib.Path(ppo.DEFAULT_CONFIG))


def test_a_machine_lost_mid_trial_loses_nothing(machines, postgres_url):
    make, start_worker = machines
    folder_a, folder_b = make("machine_a"), make("machine_b")
    grace_period = 3  # seconds; with a heartbeat a second
    heartbeat = ["--heartbeat", "1", "--grace_period", str(grace_period)]
    worker_a = start_worker(folder_a, postgres_url, "--num_trials", "3", *heartbeat)
    worker_b = start_worker(folder_b, postgres_url, "--num_trials", "1", *heartbeat)

    # Kill machine A once it has finished a trial and is training in the next one (its config,
    # set after every parameter was drawn, is in the study).
    deadline = time.monotonic() + 120
    while True:
        assert time.monotonic() < deadline, "machine A never finished a trial:\n" + finished(worker_a, 0)[1]
        assert worker_a.poll() is None, "machine A ended before it could be killed:\n" + finished(worker_a)[1]
        done_by_a = re.findall(r"trial (\d+) seed", worker_a.log.read_text())
        if done_by_a:
            trials = load_trials(postgres_url)
            name_a = trials[int(done_by_a[0])].user_attrs["worker"]
            running_a = [t for t in trials if t.state == Running and t.user_attrs.get("worker") == name_a
                         and "config" in t.user_attrs]
            if running_a and any(t.state == Complete and t.user_attrs["worker"] == name_a for t in trials):
                break
        time.sleep(0.2)
    os.killpg(worker_a.pid, signal.SIGKILL)  # the whole session: tune.py and its worker process
    killed_at = time.monotonic()
    worker_a.wait()
    at_kill = load_trials(postgres_url)
    lost = at_kill[running_a[0].number]
    assert lost.state == Running, "A's trial ended before the kill; the test did not kill it mid-trial"
    completed_at_kill = {t.number: t.value for t in at_kill if t.state == Complete}
    code, output = finished(worker_b)
    assert code == 0, f"machine B failed:\n{output}"
    before_retry = load_trials(postgres_url)

    # B goes on tuning. Its next trial, started after the grace period (a running trial is judged
    # only when a worker starts a trial), finds A's trial silent, marks it failed and reruns it.
    time.sleep(max(0.0, killed_at + grace_period - time.monotonic()))
    code, output = finished(start_worker(folder_b, postgres_url, "--num_trials", "1", *heartbeat))
    assert code == 0, f"machine B failed:\n{output}"
    trials = load_trials(postgres_url)
    print("\n".join(f"trial {t.number}: {t.state.name}, worker {t.user_attrs.get('worker')}, "
                    f"retry of {t.system_attrs.get('failed_trial')}" for t in trials))
    assert trials[lost.number].state == Fail and trials[lost.number].value is None
    assert [t.system_attrs.get("failed_trial") for t in trials[len(before_retry):]] == [lost.number]
    retry = trials[-1]
    assert retry.state == Complete and retry.params == trials[lost.number].params
    assert retry.user_attrs["worker"] not in (None, name_a)
    # Nothing finished before the kill was lost, and nothing is left running or waiting.
    assert {n: trials[n].value for n in completed_at_kill} == completed_at_kill
    assert {t.state for t in trials} == {Complete, Fail}

    # B's record, written when it finished, has the lost trial as failed and without a score.
    record = {row["trial"]: row for row in
              yaml.safe_load((folder_b / "hyperparameters.yaml").read_text())[ppo.RESULTS_KEY][ENV_ID]}
    assert sorted(record) == [t.number for t in trials]
    assert record[lost.number]["state"] == "failed" and record[lost.number]["worker"] == name_a
    assert record[lost.number]["score_mean"] is None and record[lost.number]["scores"] is None
    assert record[retry.number]["retry_of"] == lost.number
    assert all(record[t.number]["state"] == "complete" and record[t.number]["score_mean"] == round(t.value, 2)
               for t in trials if t.state == Complete)

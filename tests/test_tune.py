"""tune.py on a real PostgreSQL server: two machines sharing one study, and a machine lost mid-trial.

    python -m pytest -q tests/test_tune.py

A machine is a copy of the project in a folder of its own, with its own hyperparameters.yaml,
running tune.py as a process of its own. The server is a throwaway one, started and stopped by
the README's commands (study_server.py) once for the module; each test gets a database of its
own. As root, the server and machine B each get a network namespace, joined by a veth pair, so
that B's traffic crosses a network link as a second machine's would; elsewhere every machine
reaches the server on loopback.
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

pytestmark = pytest.mark.slow  # a real server and tune.py trainings in subprocesses

PROJECT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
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


def ip(*args):
    subprocess.run(["ip", *args], check=True, capture_output=True, text=True, timeout=30)


def veth(name, side, server, subnet):
    """A veth pair from namespace side (None: this one) to namespace server, with subnet.2 on the
    side's end and subnet.1 on the server's."""
    ip("link", "add", name, "type", "veth", "peer", "name", name + "s", "netns", server)
    on_side = ["-n", side] if side else []
    if side:
        ip("link", "set", name, "netns", side)
    ip(*on_side, "addr", "add", f"{subnet}.2/30", "dev", name)
    ip(*on_side, "link", "set", name, "up")
    ip("-n", server, "addr", "add", f"{subnet}.1/30", "dev", name + "s")
    ip("-n", server, "link", "set", name + "s", "up")


@pytest.fixture(scope="module")
def network():
    """Where the server and each machine run, and the address at which a machine reaches the
    server. As root (with iproute2), the server gets a network namespace of its own and machine
    B another one, joined to the server's by a veth pair the way a second machine is joined by a
    network; machine A and the test stay in this namespace, joined by a pair of their own.
    Elsewhere, or where namespaces cannot be made, everything is here, on loopback."""
    here = {"server": [], "listen": "127.0.0.1", "a": ([], "127.0.0.1"), "b": ([], "127.0.0.1")}
    tag = str(os.getpid())  # apart from the namespaces of any other test run on this machine
    server_ns, b_ns = f"tune-db-{tag}", f"tune-b-{tag}"
    made = []
    try:
        hosts = here
        if os.geteuid() == 0 and shutil.which("ip"):
            try:
                for namespace in (server_ns, b_ns):
                    ip("netns", "add", namespace)
                    made.append(namespace)
                    ip("-n", namespace, "link", "set", "lo", "up")
                veth(f"t{tag}a", None, server_ns, "10.213.1")
                veth(f"t{tag}b", b_ns, server_ns, "10.213.2")
                hosts = {"server": ["ip", "netns", "exec", server_ns], "listen": "10.213.1.1,10.213.2.1",
                         "a": ([], "10.213.1.1"), "b": (["ip", "netns", "exec", b_ns], "10.213.2.1")}
            except subprocess.CalledProcessError as error:
                print(f"every machine on loopback: {' '.join(error.cmd)} failed: {error.stderr.strip()}")
        yield hosts
    finally:
        for namespace in made:  # deleting the server's namespace deletes both veth pairs
            subprocess.run(["ip", "netns", "del", namespace], capture_output=True, timeout=30)


@pytest.fixture(scope="module")
def postgres_server(network):
    """A new PostgreSQL server, started on a free port by the README's command (in its own
    namespace where there is one); yields its storage URL and stops it afterwards, whatever
    happens."""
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
            started = subprocess.run([*network["server"], sys.executable, "-m", "tools.study_server", "start",
                                      "--dir", folder, "--port", str(free_port()), "--listen", network["listen"]],
                                     cwd=PROJECT, capture_output=True, text=True, timeout=120)
            assert started.returncode == 0, started.stdout + started.stderr
            yield started.stdout.splitlines()[-1]
        finally:
            subprocess.run([*network["server"], sys.executable, "-m", "tools.study_server", "stop", "--dir", folder],
                           cwd=PROJECT, capture_output=True, timeout=120)


@pytest.fixture
def study_urls(postgres_server, network, request):
    """A new, empty database on the server, named after the test: its storage URL as each
    machine reaches it (the test itself reads it as machine A does)."""
    database = request.node.name.lower()
    engine = sqlalchemy.create_engine(postgres_server, isolation_level="AUTOCOMMIT")
    with engine.connect() as connection:
        connection.execute(sqlalchemy.text(f"CREATE DATABASE {database}"))
    engine.dispose()
    url = sqlalchemy.engine.make_url(postgres_server).set(database=database)
    return {name: url.set(host=network[name][1]).render_as_string(hide_password=False) for name in ("a", "b")}


class Machine:
    """A copy of the project (code and its own hyperparameters.yaml) standing for one machine,
    which runs its commands in its network namespace, each in a session of its own so that
    killing the session kills every process of the command."""

    def __init__(self, folder, prefix, url):
        self.folder, self.prefix, self.url = folder, prefix, url
        self.started = []
        folder.mkdir()
        for entry in os.listdir(PROJECT):
            if entry.endswith(".py") or entry == "hyperparameters.yaml":
                shutil.copy(os.path.join(PROJECT, entry), folder)

    def start(self, *args):
        """python args, in the copy; its output goes to a log file of its own, process.log."""
        log = self.folder / f"run-{len(self.started)}.log"
        with open(log, "w") as out:
            process = subprocess.Popen([*self.prefix, sys.executable, *args], cwd=self.folder, stdout=out,
                                       stderr=subprocess.STDOUT, start_new_session=True)
        process.log = log
        self.started.append(process)
        return process

    def tune(self, *flags):
        return self.start("tune.py", *WORKER_FLAGS, "--storage", self.url, *flags)

    @property
    def yaml(self):
        return self.folder / "hyperparameters.yaml"


@pytest.fixture
def machines(tmp_path, network, study_urls):
    """Machines A and B; at the end, kills whatever their commands left running."""
    made = {name: Machine(tmp_path / f"machine_{name}", network[name][0], study_urls[name]) for name in ("a", "b")}
    yield made["a"], made["b"]
    for process in made["a"].started + made["b"].started:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
            process.wait()


def finished(process, timeout=120):
    """Wait for a process; its exit code, and its output for the assertion messages."""
    try:
        code = process.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        code = "timeout"
    return code, process.log.read_text()[-3000:]


@functools.lru_cache
def storage(url):
    """One connection pool per database for the test's own reads; first asked for once the
    workers have made the tables."""
    return optuna.storages.RDBStorage(url)


def load_trials(url):
    return optuna.load_study(study_name=f"ppo-{ENV_ID}", storage=storage(url)).trials


def text_above_record(path):
    return path.read_text().split("\n" + ppo.RESULTS_KEY + ":")[0]


def test_two_machines_share_one_postgresql_study(machines):
    # Both at the same moment on the fresh database: both create Optuna's tables at once.
    workers = {machine: machine.tune("--num_trials", "2") for machine in machines}
    for machine, worker in workers.items():
        code, output = finished(worker)
        assert code == 0, f"{machine.folder.name} failed:\n{output}"

    trials = load_trials(machines[0].url)
    assert sorted(t.number for t in trials) == [0, 1, 2, 3]
    assert all(t.state == Complete and t.value is not None for t in trials)
    # Each machine brings the shared study back into its own hyperparameters.yaml.
    writers = {machine: machine.start("tune.py", "--write_record", "--storage", machine.url) for machine in machines}
    for machine, writer in writers.items():
        code, output = finished(writer)
        assert code == 0, f"--write_record on {machine.folder.name} failed:\n{output}"
        record = yaml.safe_load(machine.yaml.read_text())[ppo.RESULTS_KEY][ENV_ID]
        assert [(row["trial"], row["state"], row["score_mean"]) for row in record] == \
            [(t.number, "complete", round(t.value, 2)) for t in trials]
        assert text_above_record(machine.yaml) == text_above_record(pathlib.Path(ppo.DEFAULT_CONFIG))


def test_a_machine_lost_mid_trial_loses_nothing(machines):
    machine_a, machine_b = machines
    grace_period = 3  # seconds; with a heartbeat a second
    heartbeat = ["--heartbeat", "1", "--grace_period", str(grace_period)]
    worker_a = machine_a.tune("--num_trials", "3", *heartbeat)
    worker_b = machine_b.tune("--num_trials", "1", *heartbeat)

    # Kill machine A once it has finished a trial and is training in the next one (its config,
    # set after every parameter was drawn, is in the study).
    deadline = time.monotonic() + 120
    while True:
        assert time.monotonic() < deadline, "machine A never finished a trial:\n" + finished(worker_a, 0)[1]
        assert worker_a.poll() is None, "machine A ended before it could be killed:\n" + finished(worker_a)[1]
        done_by_a = re.findall(r"trial (\d+) seed", worker_a.log.read_text())
        if done_by_a:
            trials = load_trials(machine_a.url)
            name_a = trials[int(done_by_a[0])].user_attrs["worker"]
            running_a = [t for t in trials if t.state == Running and t.user_attrs.get("worker") == name_a
                         and "config" in t.user_attrs]
            if running_a and any(t.state == Complete and t.user_attrs["worker"] == name_a for t in trials):
                break
        time.sleep(0.2)
    os.killpg(worker_a.pid, signal.SIGKILL)  # the whole session: tune.py and its worker process
    killed_at = time.monotonic()
    worker_a.wait()
    at_kill = load_trials(machine_a.url)
    lost = at_kill[running_a[0].number]
    assert lost.state == Running, "A's trial ended before the kill; the test did not kill it mid-trial"
    completed_at_kill = {t.number: t.value for t in at_kill if t.state == Complete}
    code, output = finished(worker_b)
    assert code == 0, f"machine B failed:\n{output}"
    before_retry = load_trials(machine_a.url)

    # B goes on tuning. Its next trial, started after the grace period (a running trial is judged
    # only when a worker starts a trial), finds A's trial silent, marks it failed and reruns it.
    time.sleep(max(0.0, killed_at + grace_period - time.monotonic()))
    code, output = finished(machine_b.tune("--num_trials", "1", *heartbeat))
    assert code == 0, f"machine B failed:\n{output}"
    trials = load_trials(machine_a.url)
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
    record = {row["trial"]: row for row in yaml.safe_load(machine_b.yaml.read_text())[ppo.RESULTS_KEY][ENV_ID]}
    assert sorted(record) == [t.number for t in trials]
    assert record[lost.number]["state"] == "failed" and record[lost.number]["worker"] == name_a
    assert record[lost.number]["score_mean"] is None and record[lost.number]["scores"] is None
    assert record[retry.number]["retry_of"] == lost.number
    assert all(record[t.number]["state"] == "complete" and record[t.number]["score_mean"] == round(t.value, 2)
               for t in trials if t.state == Complete)

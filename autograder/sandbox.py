"""Run one task of the worker on a copy of the submission, in a child process with limits.

The parent's side of the isolation (docs/grading.md, "Isolation"). Every child gets a fresh
job folder in the system's temporary folder:

    job/            root, mode 711: the child can enter it but not list it or write in it
      sub/          a copy of the submission, owned by the child's user: its cwd
      io/           task.json, in.npz (read-only to the child), out/ (the child's to write)
      worker.py     the grader's harness, copied here because the project's folder is hidden
      config.json   the launcher's settings, root-only (they name the folders hidden)
      stdout, stderr  the child's output, capped by RLIMIT_FSIZE

The child's output goes to files, never to a pipe that the parent waits on; the two pipes of
the policy tasks are read with select() and a deadline. The parent reads out/ only after the
child has ended, with size caps, without following links, and with allow_pickle=False.
"""
import collections
import ctypes
import functools
import json
import os
import pwd
import select
import shutil
import signal
import stat
import subprocess
import sys
import tempfile
import threading
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
PROJECT = os.path.dirname(HERE)  # the reference: hidden from every child
UNPRIVILEGED = "nobody"
MAX_RESULT_BYTES = {"result.json": 1 << 20, "out.npz": 64 << 20}
MAX_LINE_BYTES = 4 << 20  # one message on a policy task's pipe
OUTPUT_CAP_BYTES = 16 << 20  # RLIMIT_FSIZE: any file the child writes, its stdout and stderr included
PR_SET_CHILD_SUBREAPER = 36
SESSION_GRACE_S = 10  # how long a policy task's child may take to exit after its session

Outcome = collections.namedtuple("Outcome", "result arrays status seconds stderr_tail session")


class Limits(collections.namedtuple("Limits", "wall_s memory_bytes")):
    """A child's wall-clock timeout and address-space limit; its CPU limit is wall_s per core."""


@functools.lru_cache(maxsize=None)
def namespaces_available():
    """(True, "") if `unshare` can make network, PID and mount namespaces here, else (False, why)."""
    if os.geteuid() != 0:
        return False, "not running as root"
    if shutil.which("unshare") is None or shutil.which("mount") is None:
        return False, "unshare or mount is not installed"
    try:
        probe = subprocess.run(["unshare", "--net", "--pid", "--fork", "--mount", "--mount-proc", "--kill-child",
                                "true"], capture_output=True, text=True, timeout=20)
    except (OSError, subprocess.TimeoutExpired) as exc:
        return False, f"unshare failed: {exc}"
    if probe.returncode != 0:
        return False, f"unshare is not permitted ({probe.stderr.strip().splitlines()[-1:] or probe.returncode})"
    return True, ""


def enterable_by_others(path):
    """Whether every folder above `path` can be entered by any user."""
    parts = os.path.realpath(path).strip("/").split("/")
    return all(os.stat("/" + "/".join(parts[:depth])).st_mode & 0o001 for depth in range(1, len(parts)))


class Isolation:
    """What the children of this grading run get, decided once: namespaces, user, hidden folders."""

    def __init__(self, allow_namespaces, hidden):
        self.namespaces, self.why_not = namespaces_available() if allow_namespaces else (False, "--no-namespaces")
        self.interpreter = os.path.realpath(sys.executable)
        # The interpreter's folders must be reachable by the unprivileged user: with namespaces the
        # launcher makes them so; without, the child stays root where they are not.
        self.reveal = sorted({os.path.realpath(sys.base_prefix), os.path.realpath(sys.prefix),
                              os.path.dirname(self.interpreter)})
        can_drop = os.geteuid() == 0 and (self.namespaces or all(enterable_by_others(p) for p in self.reveal))
        self.user = pwd.getpwnam(UNPRIVILEGED) if can_drop else None
        self.hidden = [path for path in dict.fromkeys(os.path.realpath(p) for p in hidden) if os.path.isdir(path)
                       and not any(inside(p, path) for p in self.reveal + [tempfile.gettempdir()])]
        if not self.namespaces:
            # Orphans of a child (double fork, setsid) are then reparented to this process, which
            # kills them; with a PID namespace the kernel does.
            ctypes.CDLL(None).prctl(PR_SET_CHILD_SUBREAPER, 1, 0, 0, 0)

    def summary(self):
        """One line on the mechanisms in force, for the grader's output."""
        parts = ["each test in its own child process with wall, CPU, memory and output limits"]
        if self.namespaces:
            parts.append("new network, PID and mount namespaces (no network; every process a child leaves "
                         "behind dies with it; the reference's folder and the results' folder hidden)")
        else:
            parts.append(f"no namespaces ({self.why_not}): the network is reachable and the reference's folder "
                         "is hidden only by its permissions; processes a child leaves behind are killed by the "
                         "grader (child subreaper)")
        parts.append(f"as user {self.user.pw_name}" if self.user else
                     "as root (the interpreter's folders are not open to an unprivileged user)")
        return "; ".join(parts)


def inside(path, folder):
    """Whether `path` is `folder` or lies below it."""
    return os.path.commonpath([path, folder]) == folder


def copy_submission(source, target, user):
    """Copy the submission folder's regular files and folders (no links) and give them to `user`."""
    shutil.copytree(source, target, symlinks=True, ignore=lambda folder, names: [
        name for name in names if os.path.islink(os.path.join(folder, name))])
    if user is not None:
        for folder, names, files in os.walk(target):
            for name in [folder] + [os.path.join(folder, f) for f in files + names]:
                os.lchown(name, user.pw_uid, user.pw_gid)


def read_capped(path, limit):
    """The bytes of the regular file `path` (not a link), or None if absent, not regular or too large."""
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW)
    except OSError:
        return None
    with os.fdopen(fd, "rb") as f:
        info = os.fstat(f.fileno())
        if not stat.S_ISREG(info.st_mode) or info.st_size > limit:
            return None
        return f.read(limit)


def load_outputs(out_folder):
    """(result dict or None, {name: array}) from a finished child's out/ folder, plain data only."""
    raw = read_capped(os.path.join(out_folder, "result.json"), MAX_RESULT_BYTES["result.json"])
    try:
        result = json.loads(raw) if raw is not None else None
    except ValueError:
        result = None
    arrays = {}
    raw = read_capped(os.path.join(out_folder, "out.npz"), MAX_RESULT_BYTES["out.npz"])
    if raw is not None:
        import io
        try:
            with np.load(io.BytesIO(raw), allow_pickle=False) as archive:
                arrays = {name: archive[name] for name in archive.files}
        except Exception:  # a damaged or hostile archive is no outputs at all
            arrays = {}
    return (result if isinstance(result, dict) else None), arrays


def tail(path, limit=4096):
    """The last line of text of a file, made printable and short."""
    with open(path, "rb") as f:
        f.seek(max(0, os.path.getsize(path) - limit))
        text = f.read().decode(errors="replace").replace("\r", "\n")
    lines = [line.strip() for line in text.splitlines() if line.strip()]
    return "".join(c if c.isprintable() else "?" for c in lines[-1])[:200] if lines else ""


def sweep_orphans(live):
    """Kill this process's children that it did not start (orphans reparented to it), and below."""
    import autograder.launcher as launcher

    for pid in launcher.children(os.getpid()):
        if pid not in live:
            try:
                os.kill(pid, signal.SIGKILL)
                os.waitpid(pid, 0)
            except (ProcessLookupError, ChildProcessError):
                pass


class Channel:
    """The parent's end of a policy task's two pipes: JSON lines, each read against a deadline."""

    def __init__(self, to_child, from_child):
        self.to_child, self.from_child, self.buffer = to_child, from_child, b""

    def send(self, message):
        try:
            os.write(self.to_child, (json.dumps(message) + "\n").encode())
        except (BrokenPipeError, OSError):
            raise ChildGone("the child stopped reading") from None

    def receive(self, timeout_s):
        """The next JSON object from the child; ChildGone if it ends, times out or sends junk."""
        deadline = time.monotonic() + timeout_s
        while b"\n" not in self.buffer:
            left = deadline - time.monotonic()
            if left <= 0:
                raise ChildGone(f"no answer within {timeout_s:.0f} s")
            ready, _, _ = select.select([self.from_child], [], [], min(left, 1.0))
            if not ready:
                continue
            chunk = os.read(self.from_child, 1 << 16)
            if not chunk:
                raise ChildGone("the child ended")
            self.buffer += chunk
            if len(self.buffer) > MAX_LINE_BYTES:
                raise ChildGone("the child sent an over-long message")
        line, self.buffer = self.buffer.split(b"\n", 1)
        try:
            message = json.loads(line)
        except ValueError:
            raise ChildGone("the child sent a line that is not JSON") from None
        if not isinstance(message, dict):
            raise ChildGone("the child sent something else than a JSON object")
        return message


class ChildGone(Exception):
    """A policy task's child stopped answering as the protocol asks."""


class Runner:
    """Starts children for one grading run; `live` are the launchers it has running."""

    def __init__(self, isolation, submission):
        self.isolation, self.submission, self.live = isolation, submission, set()
        # A sweep for orphans must not see a launcher that Popen started but `live` lacks yet.
        self.lock = threading.Lock()

    def run(self, task, arrays, limits, session=None):
        """Run `task` (worker.py's task.json) with `arrays` (in.npz) under `limits`.

        session, for the policy tasks, is called with a Channel while the child runs and returns
        what the test needs; its exceptions other than ChildGone propagate after the child is
        killed. Returns an Outcome: the child's result.json (or None), its arrays, a status
        ("ok", "timeout", "exit N", "signal NAME"), the seconds taken, the last line it printed
        to stderr, and the session's return value (or the ChildGone message as a string)."""
        job = tempfile.mkdtemp(prefix="autograder-job-")
        try:
            return self._run(job, task, arrays, limits, session)
        finally:
            shutil.rmtree(job, ignore_errors=True)

    def _config(self, job, limits):
        user = self.isolation.user
        env = {"PATH": "/usr/local/bin:/usr/bin:/bin", "HOME": os.path.join(job, "sub"), "LANG": "C.UTF-8",
               "TMPDIR": os.path.join(job, "io", "out"), "MPLCONFIGDIR": os.path.join(job, "io", "out"),
               "MPLBACKEND": "Agg", "MUJOCO_GL": "egl", "SDL_VIDEODRIVER": "dummy", "PYTHONDONTWRITEBYTECODE": "1"}
        cpu_s = int(limits.wall_s * (os.cpu_count() or 1)) + 1
        caps = {"AS": limits.memory_bytes, "CPU": cpu_s, "FSIZE": OUTPUT_CAP_BYTES, "CORE": 0, "NOFILE": 1024}
        if user is not None:
            caps["NPROC"] = 512  # per user: a fork bomb of the unprivileged user stops here
        return {"namespaces": self.isolation.namespaces, "reveal": self.isolation.reveal,
                "hide": self.isolation.hidden, "stage": os.path.join(job, "stage"),
                "uid": user.pw_uid if user else None, "gid": user.pw_gid if user else None,
                "cwd": os.path.join(job, "sub"), "limits": caps, "env": env,
                "argv": [self.isolation.interpreter, "-I", os.path.join(job, "worker.py"), os.path.join(job, "io")]}

    def _run(self, job, task, arrays, limits, session):
        user = self.isolation.user
        os.chmod(job, 0o711)
        copy_submission(self.submission, os.path.join(job, "sub"), user)
        io_folder = os.path.join(job, "io")
        os.makedirs(os.path.join(io_folder, "out"))
        with open(os.path.join(io_folder, "task.json"), "w") as f:
            json.dump(task, f)
        np.savez(os.path.join(io_folder, "in.npz"), **arrays)
        if user is not None:
            os.chown(os.path.join(io_folder, "out"), user.pw_uid, user.pw_gid)
        shutil.copy(os.path.join(HERE, "worker.py"), os.path.join(job, "worker.py"))
        config_path = os.path.join(job, "config.json")
        with open(os.open(config_path, os.O_WRONLY | os.O_CREAT, 0o600), "w") as f:
            json.dump(self._config(job, limits), f)
        command = [self.isolation.interpreter, "-I", os.path.join(HERE, "launcher.py"), config_path]
        if self.isolation.namespaces:
            command = ["unshare", "--net", "--pid", "--fork", "--mount", "--mount-proc", "--kill-child"] + command
        stdout = open(os.path.join(job, "stdout"), "wb")
        stderr = open(os.path.join(job, "stderr"), "wb")
        to_child = from_child = None
        if session is not None:
            child_in, to_child = os.pipe()
            from_child, child_out = os.pipe()
        start = time.monotonic()
        with self.lock:
            process = subprocess.Popen(command, stdin=child_in if session else subprocess.DEVNULL,
                                       stdout=child_out if session else stdout, stderr=stderr,
                                       start_new_session=True, close_fds=True, env={"PATH": "/usr/bin:/bin"})
            self.live.add(process.pid)
        session_value, status, deadline = None, None, start + limits.wall_s
        try:
            if session is not None:
                os.close(child_in)
                os.close(child_out)
                try:
                    session_value = session(Channel(to_child, from_child), deadline)
                except ChildGone as exc:
                    session_value = str(exc)
                os.close(to_child)
                # Once the session is over the child has nothing left to do but write its result
                # and exit; one that does not (still stuck at import) is not waited for.
                deadline = min(deadline, time.monotonic() + SESSION_GRACE_S)
            try:
                process.wait(timeout=max(0.1, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                status = "timeout"
        finally:
            if process.poll() is None:
                os.killpg(process.pid, signal.SIGKILL)
                process.wait()
            with self.lock:
                self.live.discard(process.pid)
                if not self.isolation.namespaces:
                    sweep_orphans(self.live)
            stdout.close()
            stderr.close()
            if from_child is not None:
                os.close(from_child)
        seconds = time.monotonic() - start
        if status is None:
            code = process.returncode
            status = "ok" if code == 0 else (f"signal {signal.Signals(code - 128).name}"
                                             if code - 128 in set(signal.Signals) else f"exit {code}")
        result, outputs = load_outputs(os.path.join(io_folder, "out"))
        return Outcome(result, outputs, status, seconds, tail(os.path.join(job, "stderr")), session_value)

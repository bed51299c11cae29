"""The first process of a sandbox: prepares the child's view of the machine, then runs the worker.

    python -I launcher.py CONFIG.json

Started by `sandbox.py`, as root, either as the first process of new network, PID and mount
namespaces (under `unshare`), or alone where namespaces are not permitted. Standard library
only, because the project's folder is hidden from the child before the worker starts. Steps:

1. (namespaces) make the interpreter reachable by the unprivileged user: an ancestor folder it
   cannot enter (/root, for an interpreter under /root/.pyenv) is covered by an empty tmpfs with
   just the interpreter's folder bound back into it, which also hides the rest of that folder;
2. (namespaces) cover each folder to hide (the reference, the results' folder) with an empty,
   read-only tmpfs;
3. become a child subreaper, so that every process the worker leaves behind, however detached
   (double fork, setsid), is reparented here;
4. fork the worker: resource limits, then the unprivileged user, then exec;
5. when the worker ends, kill every process left below this one, and exit with the worker's
   status. In a PID namespace the kernel would kill them anyway when this process exits.
"""
import ctypes
import json
import os
import resource
import signal
import subprocess
import sys
import time

PR_SET_CHILD_SUBREAPER = 36
LIMITS = {"AS": resource.RLIMIT_AS, "CPU": resource.RLIMIT_CPU, "FSIZE": resource.RLIMIT_FSIZE,
          "NPROC": resource.RLIMIT_NPROC, "CORE": resource.RLIMIT_CORE, "NOFILE": resource.RLIMIT_NOFILE}


def mount(*args):
    """Run mount(8) with args; raise with its message if it fails."""
    result = subprocess.run(["mount", *args], capture_output=True, text=True)
    if result.returncode != 0:
        raise OSError(f"mount {' '.join(args)}: {result.stderr.strip()}")


def reveal(path, stage):
    """Make every folder above `path` enterable by others, keeping only `path` visible in each
    folder that was not (an empty tmpfs over it, with `path`'s own entry bound back)."""
    parts = os.path.realpath(path).strip("/").split("/")
    for depth in range(1, len(parts)):
        folder = "/" + "/".join(parts[:depth])
        if os.stat(folder).st_mode & 0o001:
            continue
        inner = folder + "/" + parts[depth]
        os.makedirs(stage, exist_ok=True)
        mount("--bind", inner, stage)
        mount("-t", "tmpfs", "-o", "size=64k,mode=755", "tmpfs", folder)
        os.mkdir(inner)
        mount("--move", stage, inner)


def hide(folder):
    """Cover `folder` with an empty read-only tmpfs."""
    mount("-t", "tmpfs", "-o", "size=16k,mode=755,ro", "tmpfs", folder)


def children(pid):
    """Process ids whose parent is `pid`."""
    found = []
    for name in os.listdir("/proc"):
        if not name.isdigit():
            continue
        try:
            with open(f"/proc/{name}/stat") as f:
                stat = f.read()
        except OSError:
            continue
        # The command name in parentheses may hold spaces; the parent pid follows its closing one.
        if int(stat.rsplit(")", 1)[1].split()[1]) == pid:
            found.append(int(name))
    return found


def kill_leftovers():
    """SIGKILL every process below this one until none is left (each death may reparent more)."""
    me = os.getpid()
    for _ in range(1000):
        left = children(me)
        if not left:
            return
        for pid in left:
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        for pid in left:
            try:
                os.waitpid(pid, 0)
            except ChildProcessError:
                pass
        time.sleep(0.01)


def run_worker(config):
    """In the forked child: limits, unprivileged user, then exec the worker (never returns)."""
    try:
        for name, value in config["limits"].items():
            resource.setrlimit(LIMITS[name], (value, value))
        if config["uid"] is not None:
            os.setgroups([])
            os.setgid(config["gid"])
            os.setuid(config["uid"])
        os.chdir(config["cwd"])
        os.execve(config["argv"][0], config["argv"], config["env"])
    except BaseException as exc:  # nothing may run on in this process
        os.write(2, f"sandbox launcher: cannot start the worker: {exc}\n".encode())
    os._exit(125)


def main(path):
    with open(path) as f:
        config = json.load(f)
    if config["namespaces"]:
        for number, folder in enumerate(config["reveal"]):
            reveal(folder, os.path.join(config["stage"], str(number)))
        for folder in config["hide"]:
            hide(folder)
    ctypes.CDLL(None, use_errno=True).prctl(PR_SET_CHILD_SUBREAPER, 1, 0, 0, 0)
    pid = os.fork()
    if pid == 0:
        run_worker(config)
    _, status = os.waitpid(pid, 0)
    kill_leftovers()
    sys.exit(os.waitstatus_to_exitcode(status) if os.WIFEXITED(status) else 128 + os.WTERMSIG(status))


if __name__ == "__main__":
    main(sys.argv[1])

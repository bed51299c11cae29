"""Grade a submission against the reference; write Gradescope's results.json and print a table.

    python -m autograder SUBMISSION                      # SUBMISSION: a zip as make_submit writes it, or a folder
    python -m autograder SUBMISSION --quick              # skip the retrainings of CartPole-v0 and LunarLander-v2
    python -m autograder /autograder/submission --results /autograder/results/results.json   # on Gradescope

Every test of the submission's code runs in a child process of its own, with limits, on a copy
of the submission in a folder that holds nothing else; the children send back plain data, and
this process alone computes the scores and writes results.json, after they have ended. Exit
status: 0 when it graded (whatever the score), 2 when it could not read the submission.
Tests, points and isolation: docs/grading.md.
"""
import cpu_pin  # noqa: F401  (first: the reference's modules run with their pinned CPU code paths)
import argparse
import concurrent.futures
import json
import os
import secrets
import shutil
import sys
import tempfile
import threading
import time
import zipfile

from autograder.points import POINTS, RETRAIN_TESTS

MAX_FILES = 5000
MAX_UNPACKED_BYTES = 1 << 30
PARALLEL_CHILDREN = 2  # the machines have 2 cores; the retrainings run alone, after the rest
MARKERS = ("npg_utils.py", "ppo.py", "models.py")  # how the submission's top folder is recognised


class Unreadable(Exception):
    """The submission cannot be read: one line for the user, exit 2."""


def unpack(submission, target):
    """Copy the submission (a zip or a folder) into `target`; return the folder holding its files.

    Only regular files and folders are taken (no links, no names leaving the folder). A
    submission whose files all sit in one folder inside it is graded from that folder."""
    if os.path.isdir(submission):
        copied = 0
        for folder, names, files in os.walk(submission):
            names[:] = [n for n in names if not os.path.islink(os.path.join(folder, n))]
            for name in files:
                source = os.path.join(folder, name)
                if os.path.islink(source) or not os.path.isfile(source):
                    continue
                copied += os.path.getsize(source)
                if copied > MAX_UNPACKED_BYTES:
                    raise Unreadable(f"{submission} holds more than {MAX_UNPACKED_BYTES >> 20} MiB")
                destination = os.path.join(target, os.path.relpath(source, submission))
                os.makedirs(os.path.dirname(destination), exist_ok=True)
                shutil.copyfile(source, destination)
    elif os.path.isfile(submission):
        try:
            with zipfile.ZipFile(submission) as archive:
                members = [m for m in archive.infolist() if not m.is_dir()]
                if len(members) > MAX_FILES or sum(m.file_size for m in members) > MAX_UNPACKED_BYTES:
                    raise Unreadable(f"{submission} unpacks to more than {MAX_FILES} files or "
                                     f"{MAX_UNPACKED_BYTES >> 20} MiB")
                for member in members:
                    parts = member.filename.replace("\\", "/").split("/")
                    if member.filename.startswith("/") or ".." in parts or ":" in parts[0]:
                        raise Unreadable(f"{submission} holds a file outside its folder: {member.filename!r}")
                    if (member.external_attr >> 16) & 0o170000 == 0o120000:
                        continue  # a symbolic link: never followed, never unpacked
                    archive.extract(member, target)
        except (zipfile.BadZipFile, zipfile.LargeZipFile, OSError, ValueError, EOFError) as exc:
            raise Unreadable(f"{submission} is not a readable zip file ({type(exc).__name__})") from None
    else:
        raise Unreadable(f"no submission at {submission} (a zip file or a folder is needed)")
    entries = [e for e in os.listdir(target) if not e.startswith((".", "__MACOSX"))]
    if not any(m in entries for m in MARKERS) and len(entries) == 1 and os.path.isdir(os.path.join(target, entries[0])):
        return os.path.join(target, entries[0])
    return target


def print_table(rows):
    """rows: (test, points, max, feedback)."""
    header = ("test", "points", "max", "feedback")
    widths = [max(len(str(row[i])) for row in [header] + rows) for i in range(3)]
    for row in [header] + rows:
        print(f"{row[0]:<{widths[0]}}  {row[1]!s:>{widths[1]}}  {row[2]!s:>{widths[2]}}  {row[3]}")


def grade(submission, names, seed, isolation, progress=print):
    """Run the tests `names` on the unpacked submission folder; {name: (score, max, feedback, seconds)}."""
    # Imported here: checks loads the reference and torch, which --help and an unreadable submission never need.
    from autograder import checks
    from autograder.sandbox import Runner

    tests = [test for test in checks.TESTS if test.name in names]
    context = checks.Context(submission, seed)
    runner = Runner(isolation, submission)
    verdicts, jobs = {}, []
    for test in tests:
        start = time.monotonic()
        try:
            prepared = test.prepare(context)
        except Exception as exc:  # as in run() below: the grader's own failure costs this test only
            prepared = (False, f"the grader failed on this test: {type(exc).__name__}: {exc}")
        if isinstance(prepared, tuple) and not isinstance(prepared, checks.Job):
            verdicts[test.name] = (prepared, time.monotonic() - start)
        else:
            jobs.append((test, prepared))
    running = {}
    lock = threading.Lock()

    def run(test, job):
        with lock:
            running[test.name] = time.monotonic()
        try:
            outcome = runner.run(job.task, job.arrays, job.limits, job.session)
            verdict = job.judge(outcome)
        except Exception as exc:  # a failure of the grader itself costs this test, not the run
            verdict = (False, f"the grader failed on this test: {type(exc).__name__}: {exc}")
        with lock:
            seconds = time.monotonic() - running.pop(test.name)
        progress(f"  {'PASS' if verdict[0] else 'FAIL'} {test.name} ({seconds:.1f} s)")
        return test.name, (verdict, seconds)

    stop = threading.Event()

    def heartbeat():
        while not stop.wait(checks.HEARTBEAT_S):
            with lock:
                now = time.monotonic()
                busy = ", ".join(f"{name} {now - since:.0f} s" for name, since in running.items())
            if busy:
                progress(f"      ... running: {busy}")
    threading.Thread(target=heartbeat, daemon=True).start()
    quick_jobs = [(t, j) for t, j in jobs if t.name not in RETRAIN_TESTS]
    try:
        with concurrent.futures.ThreadPoolExecutor(PARALLEL_CHILDREN) as pool:
            verdicts.update(future.result() for future in [pool.submit(run, t, j) for t, j in quick_jobs])
        for test, job in jobs:
            if test.name in RETRAIN_TESTS:
                progress(f"  {test.name}: training (the grader's timeout is {job.limits.wall_s} s)")
                verdicts.update([run(test, job)])
    finally:
        stop.set()
    return {test.name: (test.points if verdicts[test.name][0][0] else 0, test.points, verdicts[test.name][0][1],
                        verdicts[test.name][1]) for test in tests}


def results_document(results, notes, seconds):
    """Gradescope's results.json: the total, one entry per test, and the run's notes."""
    tests = [{"name": name, "score": score, "max_score": points, "output": feedback, "visibility": "visible"}
             for name, (score, points, feedback, _) in results.items()]
    return {"score": sum(t["score"] for t in tests), "execution_time": round(seconds), "output": "\n".join(notes),
            "tests": tests}


def parse_args(argv):
    summary, details = __doc__.split("\n\n", 1)
    parser = argparse.ArgumentParser(prog="python -m autograder", description=summary, epilog=details,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("submission", metavar="SUBMISSION", help="a zip file (as make_submit writes it) or a folder")
    parser.add_argument("--results", metavar="PATH", default="results.json",
                        help="where to write Gradescope's results.json (default: results.json in the current folder)")
    parser.add_argument("--quick", action="store_true",
                        help="skip the retrainings of " + " and ".join(RETRAIN_TESTS) + "; they are left out "
                             "of results.json (default: off, they run, up to 20 minutes each)")
    parser.add_argument("--only", metavar="TEST[,TEST...]",
                        help="run only these tests, by name as the table shows them (default: every test)")
    parser.add_argument("--seed", type=int, metavar="N",
                        help="seed of the held-out inputs and evaluation episodes (default: a fresh one each run, "
                             "printed; give it to repeat a run)")
    parser.add_argument("--no-namespaces", action="store_true",
                        help="run the children without network, PID and mount namespaces, as where unshare is not "
                             "permitted (default: off, namespaces are used where permitted)")
    args = parser.parse_args(argv)
    names = list(POINTS)
    if args.only:
        unknown = [n for n in args.only.split(",") if n not in names]
        if unknown:
            parser.error(f"--only: unknown test {unknown[0]!r}; the tests: {', '.join(names)}")
    return args


def main(argv=None):
    args = parse_args(argv)
    start = time.monotonic()
    results_path = os.path.abspath(args.results)
    seed = args.seed if args.seed is not None else secrets.randbits(31)
    names = [name for name in POINTS if (not args.only or name in args.only.split(","))
             and not (args.quick and name in RETRAIN_TESTS)]
    staging = tempfile.mkdtemp(prefix="autograder-submission-")
    try:
        try:
            folder = unpack(args.submission, staging)
        except Unreadable as exc:
            print(f"autograder: cannot read the submission: {exc}", file=sys.stderr)
            return 2
        from autograder.sandbox import PROJECT, Isolation

        isolation = Isolation(not args.no_namespaces, hidden=[PROJECT, os.path.dirname(results_path)])
        notes = [f"isolation: {isolation.summary()}", f"seed {seed} (repeat this run with --seed {seed})"]
        if args.quick:
            notes.append("--quick: the retrainings (" + ", ".join(RETRAIN_TESTS) + ") were not run and are "
                         "not in results.json")
        if args.only:
            notes.append(f"--only: {len(names)} of {len(POINTS)} tests run")
        print(f"grading {args.submission}: {len(names)} tests")
        for note in notes:
            print(note)
        results = grade(folder, names, seed, isolation, progress=lambda line: print(line, flush=True))
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    from common import atomic_path

    document = results_document(results, notes, time.monotonic() - start)
    with atomic_path(results_path) as tmp, open(tmp, "w") as f:
        json.dump(document, f, indent=1)
    print()
    print_table([(name, score, points, feedback) for name, (score, points, feedback, _) in results.items()])
    total = sum(points for _, points, _, _ in results.values())
    print(f"score {document['score']} of {total} in {time.monotonic() - start:.0f} s; wrote {args.results}"
          + ("; --quick: retrainings not run" if args.quick else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())

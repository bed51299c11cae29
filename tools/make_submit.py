"""Build submit.zip from the committed tree (handout Section 3), and check it as the grader runs it.

    python -m tools.make_submit                   # write submit.zip from HEAD
    python -m tools.make_submit --check           # unpack it into an empty folder, run the grader's calls there
    python -m tools.make_submit --check --quick   # the same without the grader's two trainings

The zip is made from the HEAD commit, not from the work tree. It holds the handout's files,
answers/answers.pdf at its root as answers.pdf, and every module of this project that those files
import, directly or through each other, so it works on its own. --check runs the grader's calls
on the unpacked zip, each in a fresh process whose only project folder is the zip's, and ends
with one table (exit 1 if a check fails). docs/submission.md lists the checks and what a passing
one shows.
"""
import argparse
import ast
import collections
import json
import os
import subprocess
import sys
import tempfile
import time
import zipfile

from common import atomic_path, run_command
from plan import (EVAL_SEED, GRADER_THRESHOLDS, GRADER_TIMEOUT_S, LOCAL_BUDGET_S, NPG_TARGET, PPO_ENVS, RETRAINED,
                  maker)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))  # the project's folder
DEFAULT_ZIP = os.path.join(ROOT, "submit.zip")
CHECKS_SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "submit_checks.py")

# The submission, stated once. Files written by hand:
SOURCES = ["npg_utils.py", "train_npg.py", "test_npg.py", "models.py", "ppo.py", "test_ppo.py", "tune.py",
           "hyperparameters.yaml", "requirements.txt", "README.md"]
# Files a command makes (path in the repository: that command):
ARTEFACTS = {path: f"python {maker(path)}" for path in
             ["learned_policy/NPG/expert_theta.npy", *[f"learned_policy/{env}/model.pt" for env in PPO_ENVS],
              "answers/answers.pdf"]}
ZIP_NAMES = {"answers/answers.pdf": "answers.pdf"}  # the handout wants the report at the zip's root

HEARTBEAT_S = 30  # a progress line this often while a check runs

Entry = collections.namedtuple("Entry", "name path note")  # name in the zip, path in HEAD, why it is in


def shown(path):
    """`path` relative to the current folder when it lies below it, else as it is."""
    relative = os.path.relpath(path)
    return path if relative.startswith("..") else relative


def git(repo, *args):
    """Standard output of `git args` run in repo, as bytes; ValueError with git's message."""
    try:
        result = subprocess.run(["git", "-C", repo, *args], capture_output=True)
    except FileNotFoundError:
        raise ValueError("git is not installed, and the zip is made from the committed tree") from None
    if result.returncode != 0:
        lines = result.stderr.decode(errors="replace").strip().splitlines()
        raise ValueError(f"git {args[0]} in {repo}: {lines[-1] if lines else f'exit {result.returncode}'}")
    return result.stdout


class Head:
    """The files of a repository's HEAD commit, read through git, pinned to that commit."""

    def __init__(self, repo):
        self.repo = repo
        self.commit = git(repo, "rev-parse", "--verify", "HEAD").decode().strip()
        listing = git(repo, "ls-tree", "-r", "-z", "--name-only", self.commit).decode()
        self.paths = set(listing.split("\0")) - {""}
        self.time = time.gmtime(int(git(repo, "show", "-s", "--format=%ct", self.commit)))[:6]
        self._blobs = {}

    def read(self, path):
        if path not in self._blobs:
            self._blobs[path] = git(self.repo, "cat-file", "blob", f"{self.commit}:{path}")
        return self._blobs[path]


def imported_names(source, path):
    """Top-level names of the modules `source` imports anywhere in it, absolute imports only."""
    try:
        tree = ast.parse(source, filename=path)
    except SyntaxError as exc:
        raise ValueError(f"{path} in HEAD does not parse (line {exc.lineno}: {exc.msg})") from None
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(alias.name.split(".")[0] for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.level == 0:
            names.add(node.module.split(".")[0])
    return names


def helper_modules(head, roots):
    """The project's modules that the `roots` import, directly or through each other.

    A module is the project's when its .py file sits at the top of the repository: the
    handout's files are flat, and the grader imports from the zip's root. Returns
    {path: [paths importing it]}, including modules that exist only in the work tree (HEAD
    cannot give them to the zip; `plan` reports them).
    """
    in_head = {path[:-3]: path for path in head.paths if path.endswith(".py") and "/" not in path}
    in_work_tree = {name[:-3]: name for name in os.listdir(head.repo) if name.endswith(".py")}
    found = collections.defaultdict(list)
    queue = list(roots)
    while queue:
        importer = queue.pop(0)
        for name in sorted(imported_names(head.read(importer), importer)):
            path = in_head.get(name) or in_work_tree.get(name)
            if path is None or path in SOURCES:
                continue
            if path not in found and path in head.paths:
                queue.append(path)
            found[path].append(importer)
    return found


def absent(repo, path, maker):
    """One line on a file the zip needs and HEAD lacks, naming what makes it."""
    if os.path.exists(os.path.join(repo, path)):
        return f"{path} is not committed: git add {path} && git commit"
    if maker:
        return f"{path} does not exist: make it with `{maker}`, then commit it"
    return f"{path} is in neither HEAD nor the work tree"


def plan(head):
    """The zip's entries (listed files, then helper modules) and one line per file HEAD lacks."""
    entries, missing = [], []
    for path in SOURCES + list(ARTEFACTS):
        if path not in head.paths:
            missing.append(absent(head.repo, path, ARTEFACTS.get(path)))
        else:
            name = ZIP_NAMES.get(path, path)
            entries.append(Entry(name, path, f"from {path}" if name != path else ""))
    roots = [path for path in SOURCES if path.endswith(".py") and path in head.paths]
    for path, importers in sorted(helper_modules(head, roots).items()):
        if path in head.paths:
            entries.append(Entry(path, path, f"helper, imported by {', '.join(importers)}"))
        else:
            missing.append(f"{path} is imported by {importers[0]} but not committed: "
                           f"git add {path} && git commit")
    return entries, missing


def build(repo, out):
    """Write the zip of HEAD's entries to `out` atomically, listing each file and its size."""
    head = Head(repo)
    entries, missing = plan(head)
    if missing:
        for line in missing:
            print(f"missing: {line}", file=sys.stderr)
        raise ValueError(f"{len(missing)} file(s) missing from HEAD; nothing written")
    print(f"{shown(out)} from commit {head.commit[:7]} (HEAD):")
    width = max(len(entry.name) for entry in entries)
    for entry in entries:
        print(f"  {entry.name:<{width}}  {len(head.read(entry.path)):>9,} B  {entry.note}".rstrip())
    with atomic_path(out) as tmp, zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as archive:
        archive.comment = f"commit {head.commit}".encode()
        for entry in entries:
            # The commit's own time stamps every entry, so one commit always gives the same bytes.
            info = zipfile.ZipInfo(entry.name, date_time=head.time)
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            archive.writestr(info, head.read(entry.path))
    changed = git(repo, "diff", "--name-only", "-z", head.commit, "--", *[e.path for e in entries])
    changed = [path for path in changed.decode().split("\0") if path]
    if changed:
        print(f"note: uncommitted changes to {', '.join(changed)} are not in the zip, which holds HEAD's "
              "version (commit, then run this again, to submit them)")
    total = sum(len(head.read(entry.path)) for entry in entries)
    check_arg = "" if out == DEFAULT_ZIP else f" {shown(out)}"
    print(f"wrote {shown(out)}: {len(entries)} files, {total:,} B, {os.path.getsize(out):,} B "
          f"zipped; check it with: python -m tools.make_submit --check{check_arg}")


# --- --check ----------------------------------------------------------------------------------

def run_check(folder, args):
    """Run `submit_checks.py args` in a fresh Python inside `folder`: (figures, None) or (None, reason)."""
    # PYTHONPATH replaces the caller's, which might name this repository; -P keeps
    # submit_checks.py's folder (this repository) off sys.path.
    env = {**os.environ, "PYTHONPATH": folder}
    start = time.perf_counter()
    with subprocess.Popen([sys.executable, "-P", CHECKS_SCRIPT, *args], cwd=folder, env=env, text=True,
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE) as process:
        while True:
            try:
                out, err = process.communicate(timeout=HEARTBEAT_S)
                break
            except subprocess.TimeoutExpired:
                elapsed = time.perf_counter() - start
                if elapsed > GRADER_TIMEOUT_S:
                    process.kill()
                    process.communicate()
                    return None, f"still running after {elapsed:.0f} s, past the grader's timeout"
                print(f"      ... {elapsed:.0f} s", flush=True)
    if process.returncode != 0:
        # The last line of a traceback is the exception; tqdm's bars end their lines with \r.
        lines = [line.strip() for line in err.replace("\r", "\n").splitlines() if line.strip()]
        return None, lines[-1] if lines else f"exit code {process.returncode}"
    try:
        return json.loads(out.splitlines()[-1]), None
    except (IndexError, ValueError):
        return None, "the check printed no result line"


def score_judge(threshold):
    """A judge of a check's figures holding a mean score: (passed, figure)."""
    def judge(figures):
        passed = figures["score"] > threshold
        relation = ">" if passed else "<="
        return passed, (f"mean {figures['score']:.2f} over {figures['episodes']} episodes, "
                        f"{relation} {threshold:g}")
    return judge


def training_judge(threshold):
    """The score as `score_judge` judges it, and the training inside the handout's local budget."""
    def judge(figures):
        scored, score_text = score_judge(threshold)(figures)
        seconds = figures["train_s"] + figures["val_s"]
        timing = (f"train {figures['train_s']:.0f} s + val {figures['val_s']:.0f} s = {seconds:.0f} s of the "
                  f"grader's {GRADER_TIMEOUT_S} s timeout ({seconds / GRADER_TIMEOUT_S:.0%})")
        in_time = figures["train_s"] < LOCAL_BUDGET_S
        if not in_time:
            timing += f", over the handout's {LOCAL_BUDGET_S // 60} min here"
        return scored and in_time, f"{score_text}; {timing}"
    return judge


def problems_judge(text_if_none):
    return lambda figures: (not figures["problems"], "; ".join(figures["problems"]) or text_if_none)


def check_plan(quick):
    """(title, arguments of submit_checks.py or None to skip, judge of its figures) of each check."""
    modules = [path[:-3] for path in SOURCES if path.endswith(".py")]

    def imports_judge(figures):
        helpers = f"; helpers they use: {', '.join(figures['helpers'])}" if figures["helpers"] else ""
        return True, f"{len(modules)} handout modules import from the zip alone{helpers}"

    return [
        ("imports", ["imports", *modules], imports_judge),
        ("yaml blocks", ["yaml_blocks", *GRADER_THRESHOLDS],
         problems_judge(f"{len(GRADER_THRESHOLDS)} blocks bind to ppo.train(env_id=..., **block)")),
        ("NPG functions", ["npg_functions"], problems_judge("shapes and invariants hold on random inputs")),
        ("NPG expert_theta.npy", ["npg_theta", str(EVAL_SEED)], score_judge(NPG_TARGET)),
        *[(f"{env} model.pt", ["committed_model", env, str(EVAL_SEED)], score_judge(threshold))
          for env, threshold in GRADER_THRESHOLDS.items()],
        # Last, because the grader's train() saves over learned_policy/<env>/model.pt of the folder.
        *[(f"{env} training", None if quick else ["training", env],
           training_judge(GRADER_THRESHOLDS[env])) for env in RETRAINED],
    ]


def contents_check(names):
    """The zip has each listed file; the .py files beyond the list are the helpers."""
    listed = [ZIP_NAMES.get(path, path) for path in SOURCES + list(ARTEFACTS)]
    lacking = [name for name in listed if name not in names]
    if lacking:
        return False, f"missing {', '.join(lacking)}"
    helpers = sorted(name for name in names if name.endswith(".py") and name not in listed)
    beyond = f", and helpers {', '.join(helpers)}" if helpers else ""
    return True, f"the {len(listed)} listed files{beyond}"


def print_table(rows):
    headers = ("check", "result", "figure", "time")
    cells = [headers] + [(title, status, figure, f"{seconds:.1f} s" if seconds is not None else "")
                         for title, status, figure, seconds in rows]
    widths = [max(len(row[i]) for row in cells) for i in range(3)]
    for row in cells:
        print("  ".join(cell.ljust(width) for cell, width in zip(row, widths)) + "  " + row[3].rjust(7))


def check(zip_path, quick):
    """Unpack the zip into an empty folder, run every check there, print the table; exit code."""
    if not os.path.isfile(zip_path):
        raise ValueError(f"no zip at {shown(zip_path)}; make it with: python -m tools.make_submit")
    try:
        archive = zipfile.ZipFile(zip_path)
    except zipfile.BadZipFile:
        raise ValueError(f"{shown(zip_path)} is not a zip file") from None
    start = time.perf_counter()
    with archive, tempfile.TemporaryDirectory(prefix="submit-check-") as folder:
        folder = os.path.realpath(folder)
        archive.extractall(folder)
        names = archive.namelist()
        made_from = archive.comment.decode(errors="replace")
        print(f"checking {shown(zip_path)} ({len(names)} files{', ' + made_from if made_from else ''}) "
              "in a fresh temporary folder, one Python process per check")
        passed, figure = contents_check(names)
        rows = [("zip contents", "PASS" if passed else "FAIL", figure, None)]
        steps = check_plan(quick)
        for number, (title, args, judge) in enumerate(steps, 1):
            if args is None:
                print(f"[{number}/{len(steps)}] {title}: skipped (--quick)", flush=True)
                rows.append((title, "SKIP", "--quick: not trained", None))
                continue
            print(f"[{number}/{len(steps)}] {title}", flush=True)
            check_start = time.perf_counter()
            figures, reason = run_check(folder, args)
            passed, figure = (False, reason) if figures is None else judge(figures)
            rows.append((title, "PASS" if passed else "FAIL", figure, time.perf_counter() - check_start))
    print()
    print_table(rows)
    failed = [title for title, status, _, _ in rows if status == "FAIL"]
    skipped = sum(status == "SKIP" for _, status, _, _ in rows)
    seconds = time.perf_counter() - start
    if failed:
        print(f"{len(failed)} of {len(rows)} checks FAILED in {seconds:.0f} s: {', '.join(failed)}")
        return 1
    rest = f"; {skipped} skipped: run without --quick for the grader's trainings" if skipped else ""
    print(f"all {len(rows) - skipped} checks passed in {seconds:.0f} s{rest}")
    return 0


def parse_args(argv):
    summary, details = __doc__.split("\n\n", 1)
    parser = argparse.ArgumentParser(description=summary, epilog=details,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", metavar="ZIP",
                        help="where to write the zip (default: submit.zip in the repository)")
    parser.add_argument("--check", nargs="?", const=DEFAULT_ZIP, metavar="ZIP",
                        help="instead of building, check ZIP (default ZIP: submit.zip in the repository)")
    parser.add_argument("--quick", action="store_true",
                        help="with --check: skip the grader's trainings of CartPole-v0 and LunarLander-v2 "
                             "(default: off, they run)")
    args = parser.parse_args(argv)
    if args.quick and args.check is None:
        parser.error("--quick needs --check")
    if args.out and args.check is not None:
        parser.error("--out is for building; give the zip to check after --check")
    return args


def main(argv=None, repo=ROOT):
    """The command line; `repo` is the repository to zip (the tests give it small ones of their own)."""
    args = parse_args(argv)

    def body():
        if args.check is not None:
            return check(args.check, args.quick)
        build(repo, args.out or os.path.join(repo, "submit.zip"))
        return 0
    return run_command(body)


if __name__ == "__main__":
    sys.exit(main())

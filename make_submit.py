"""Build submit.zip from the committed tree (handout Section 3).

    python make_submit.py                   # write submit.zip from HEAD

The zip is made from the HEAD commit, not from the work tree: a listed file with uncommitted
changes goes in as committed (a note names it), and an untracked file never goes in. It holds
the handout's files, answers/answers.pdf at its root as answers.pdf, and every module of this
project that those files import, directly or through each other (found by parsing their
imports), so the zip works on its own. Logs, caches and the tuning database stay out.
"""
import argparse
import ast
import collections
import os
import subprocess
import sys
import time
import zipfile

from common import atomic_path, fail

HERE = os.path.dirname(os.path.abspath(__file__))

# The submission, stated once. Files written by hand:
SOURCES = ["npg_utils.py", "train_npg.py", "test_npg.py", "models.py", "ppo.py", "test_ppo.py", "tune.py",
           "hyperparameters.yaml", "requirements.txt", "README.md"]
# Files a command makes (path in the repository: that command):
ARTEFACTS = {
    "learned_policy/NPG/expert_theta.npy": "python train_npg.py",
    **{f"learned_policy/{env}/model.pt": f"python ppo.py --env {env}"
       for env in ("CartPole-v0", "LunarLander-v2", "Reacher-v4")},
    "answers/answers.pdf": "python make_report.py",
}
ZIP_NAMES = {"answers/answers.pdf": "answers.pdf"}  # the handout wants the report at the zip's root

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
    print(f"wrote {shown(out)}: {len(entries)} files, {total:,} B, {os.path.getsize(out):,} B zipped")


def parse_args(argv):
    summary, details = __doc__.split("\n\n", 1)
    parser = argparse.ArgumentParser(description=summary, epilog=details,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", metavar="ZIP",
                        help="where to write the zip (default: submit.zip in the repository)")
    return parser.parse_args(argv)


def main(argv=None, repo=HERE):
    """The command line; `repo` is the repository to zip (the tests give it small ones of their own)."""
    args = parse_args(argv)
    try:
        build(repo, args.out or os.path.join(repo, "submit.zip"))
        return 0
    except ValueError as exc:
        fail(str(exc))
    except KeyboardInterrupt:
        fail("interrupted", code=130)


if __name__ == "__main__":
    sys.exit(main())

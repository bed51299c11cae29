"""Tests of make_submit.py: what goes in the zip, and that --check fails a broken zip with its reason.

    python -m pytest -q tests/test_submit.py

The zip's contents are checked against the issue's list written out by hand below and against
small git repositories made here, whose imports are known. The --check tests run the real
command on a zip of this repository's HEAD, then on copies of it broken one way each.
"""
import subprocess
import sys
import zipfile

import pytest
import yaml

from tools import make_submit

# The handout's files as the issue lists them: the spec, written out apart from make_submit.py.
HANDOUT_FILES = {
    "npg_utils.py", "train_npg.py", "test_npg.py", "models.py", "ppo.py", "test_ppo.py", "tune.py",
    "hyperparameters.yaml", "requirements.txt", "README.md", "learned_policy/NPG/expert_theta.npy",
    "learned_policy/CartPole-v0/model.pt", "learned_policy/LunarLander-v2/model.pt",
    "learned_policy/Reacher-v4/model.pt", "answers.pdf",
}


def run(*args):
    """make_submit.py in its own process, as a person runs it: (exit code, stdout + stderr)."""
    out = subprocess.run([sys.executable, "-m", "tools.make_submit", *args], capture_output=True, text=True, cwd=make_submit.ROOT,
                         timeout=600)
    return out.returncode, out.stdout + out.stderr


def row(output, check):
    """The table's line of one check."""
    lines = [line for line in output.splitlines() if line.startswith(check + "  ")]
    assert len(lines) == 1, output
    return lines[0]


def copy_zip(source, target, drop=None, edit=None):
    """Copy a zip without the member `drop`, with `edit` = (member, function of its bytes) applied."""
    with zipfile.ZipFile(source) as old, zipfile.ZipFile(target, "w", zipfile.ZIP_DEFLATED) as new:
        for name in old.namelist():
            data = old.read(name)
            if name == drop:
                continue
            if edit is not None and name == edit[0]:
                data = edit[1](data)
            new.writestr(name, data)
    return target


@pytest.fixture(scope="module")
def head_zip(tmp_path_factory):
    """A zip of this repository's HEAD made by the command, and its output."""
    path = tmp_path_factory.mktemp("submit") / "submit.zip"
    code, output = run("--out", str(path))
    assert code == 0, output
    return path, output


# --- building ---------------------------------------------------------------------------------

def test_zip_of_head_holds_the_handout_files_and_helper_modules(head_zip):
    path, output = head_zip
    names = set(zipfile.ZipFile(path).namelist())
    assert HANDOUT_FILES <= names
    helpers = names - HANDOUT_FILES
    # Beyond the list only top-level modules: ppo.py imports common.py, so it must be among them.
    assert "common.py" in helpers and all(name.endswith(".py") and "/" not in name for name in helpers)
    for name in names:
        assert name in output  # each file is printed with its size


def commit_repo(path, files):
    """A git repository at `path` whose one commit holds `files` ({path: text})."""
    for name, text in files.items():
        (path / name).parent.mkdir(parents=True, exist_ok=True)
        (path / name).write_text(text)
    for command in (["init", "-q"], ["add", "-A"], ["commit", "-q", "-m", "files"]):
        subprocess.run(["git", "-c", "user.name=test", "-c", "user.email=test@example.com", *command],
                       cwd=path, check=True, capture_output=True)
    return path


def submission_files(**sources):
    """Every listed file with placeholder text, the given .py sources replacing theirs."""
    files = {path: "" for path in make_submit.SOURCES + list(make_submit.ARTEFACTS)}
    return {**files, **sources}


def build(capsys, repo, out):
    """make_submit.main on the repository `repo`: (exit code, stdout, stderr)."""
    with pytest.raises(SystemExit) as exit_info:
        sys.exit(make_submit.main(["--out", str(out)], repo=str(repo)))
    captured = capsys.readouterr()
    return exit_info.value.code, captured.out, captured.err


def test_helpers_are_found_through_imports_of_imports(tmp_path, capsys):
    repo = commit_repo(tmp_path / "repo", submission_files(**{
        "ppo.py": "import os\nimport numpy as np\nfrom common import fail\nimport pinning\n",
        "train_npg.py": "import npg_utils\n",  # a listed module is no helper
        "pinning.py": "import os.path\n",
        "common.py": "def fail():\n    import deep.part\n",  # imports inside functions count too
        "deep.py": "",
        "unrelated.py": "import common\n",  # committed, but nothing listed imports it
    }))
    code, out, err = build(capsys, repo, tmp_path / "submit.zip")
    assert code == 0, err
    names = set(zipfile.ZipFile(tmp_path / "submit.zip").namelist())
    assert names == HANDOUT_FILES | {"common.py", "pinning.py", "deep.py"}
    assert "helper, imported by ppo.py" in out


def test_zip_holds_the_committed_content_not_the_work_tree(tmp_path, capsys):
    repo = commit_repo(tmp_path / "repo", submission_files(**{"ppo.py": "COMMITTED = 1\n"}))
    (repo / "ppo.py").write_text("import scratch\nCOMMITTED = 0\n")
    (repo / "scratch.py").write_text("")  # untracked
    code, out, err = build(capsys, repo, tmp_path / "submit.zip")
    assert code == 0, err
    archive = zipfile.ZipFile(tmp_path / "submit.zip")
    assert archive.read("ppo.py") == b"COMMITTED = 1\n"
    assert "scratch.py" not in archive.namelist()
    assert "note: uncommitted changes to ppo.py are not in the zip" in out


@pytest.mark.parametrize("files,drop,message", [
    (submission_files(), "learned_policy/Reacher-v4/model.pt",
     "learned_policy/Reacher-v4/model.pt does not exist: make it with `python ppo.py --env Reacher-v4`"),
    (submission_files(), "answers/answers.pdf", "make it with `python -m tools.make_report`"),
    (submission_files(**{"ppo.py": "import pinning\n", "pinning.py": ""}), "pinning.py",
     "pinning.py is imported by ppo.py but not committed: git add pinning.py"),
])
def test_a_file_missing_from_head_is_one_line_and_nothing_is_written(tmp_path, capsys, files, drop, message):
    repo = commit_repo(tmp_path / "repo", files)
    subprocess.run(["git", "rm", "-q", "--cached", drop], cwd=repo, check=True)
    if drop != "pinning.py":  # pinning.py stays in the work tree, untracked
        (repo / drop).unlink()
    subprocess.run(["git", "-c", "user.name=test", "-c", "user.email=test@example.com", "commit", "-q",
                    "-m", "drop"], cwd=repo, check=True)
    code, out, err = build(capsys, repo, tmp_path / "submit.zip")
    assert code != 0
    assert [line for line in err.splitlines() if message in line], err
    assert "Traceback" not in err
    assert not (tmp_path / "submit.zip").exists()


def test_usage_errors_are_one_line(tmp_path, capsys):
    with pytest.raises(SystemExit):
        make_submit.main(["--check", str(tmp_path / "absent.zip")])
    err = capsys.readouterr().err.strip()
    assert err == f"error: no zip at {tmp_path / 'absent.zip'}; make it with: python -m tools.make_submit"
    with pytest.raises(SystemExit):
        make_submit.main(["--quick"])
    assert "--quick needs --check" in capsys.readouterr().err


# --- checking ---------------------------------------------------------------------------------

@pytest.mark.slow
def test_quick_check_of_head_passes(head_zip):
    code, output = run("--check", str(head_zip[0]), "--quick")
    assert code == 0, output
    assert "FAIL" not in output and "Traceback" not in output
    for check in ["zip contents", "imports", "yaml blocks", "NPG functions", "NPG expert_theta.npy",
                  "CartPole-v0 model.pt", "LunarLander-v2 model.pt", "Reacher-v4 model.pt"]:
        assert "  PASS  " in row(output, check)
    assert "  SKIP  " in row(output, "LunarLander-v2 training")


def one_check(zip_path, folder, title):
    """(passed, figure) of the check `title` alone, run on the unpacked zip as --check runs it (the
    whole table's command line is test_quick_check_of_head_passes's)."""
    zipfile.ZipFile(zip_path).extractall(folder)
    _, args, judge = next(step for step in make_submit.check_plan(quick=True) if step[0] == title)
    figures, reason = make_submit.run_check(str(folder), args)
    return (False, reason) if figures is None else judge(figures)


@pytest.mark.slow
def test_check_fails_a_zip_without_a_helper_module(head_zip, tmp_path):
    broken = copy_zip(head_zip[0], tmp_path / "broken.zip", drop="common.py")
    passed, figure = one_check(broken, tmp_path / "unpacked", "imports")
    assert not passed and "No module named 'common'" in figure and "Traceback" not in figure


def test_contents_check_names_a_listed_file_the_zip_lacks():
    lacking = "learned_policy/Reacher-v4/model.pt"
    passed, figure = make_submit.contents_check(sorted(HANDOUT_FILES - {lacking}))
    assert not passed and figure == f"missing {lacking}"
    passed, figure = make_submit.contents_check(sorted(HANDOUT_FILES | {"common.py"}))
    assert passed and figure.endswith("helpers common.py")


@pytest.mark.slow
def test_check_fails_a_yaml_block_with_a_bad_key(head_zip, tmp_path):
    def add_key(data):
        config = yaml.safe_load(data)
        config["LunarLander-v2"]["learning_rate"] = 1e-3
        return yaml.safe_dump(config).encode()

    broken = copy_zip(head_zip[0], tmp_path / "broken.zip", edit=("hyperparameters.yaml", add_key))
    passed, figure = one_check(broken, tmp_path / "unpacked", "yaml blocks")
    assert not passed and "LunarLander-v2: got an unexpected keyword argument 'learning_rate'" in figure
    assert "Traceback" not in figure


@pytest.mark.slow
def test_training_check_runs_the_graders_call_inside_the_unpacked_zip(head_zip, tmp_path):
    # One short iteration instead of the block's 80: the same call and timing, in seconds.
    def shorten(data):
        config = yaml.safe_load(data)
        config["CartPole-v0"].update(epochs=1, num_envs=2, num_steps=32, minibatch_size=32)
        return yaml.safe_dump(config).encode()

    folder = tmp_path / "unpacked"
    zipfile.ZipFile(copy_zip(head_zip[0], tmp_path / "short.zip",
                             edit=("hyperparameters.yaml", shorten))).extractall(folder)
    committed = (folder / "learned_policy" / "CartPole-v0" / "model.pt").read_bytes()
    figures, reason = make_submit.run_check(str(folder), ["training", "CartPole-v0"])
    assert reason is None
    assert figures["episodes"] == 100 and figures["train_s"] > 0 and figures["val_s"] > 0
    # The grader's train() saved its model over the unpacked copy, as it would in its own folder.
    assert (folder / "learned_policy" / "CartPole-v0" / "model.pt").read_bytes() != committed
    passed, figure = make_submit.training_judge(195.0)(figures)
    # One iteration cannot balance the pole: a failing score, timed against the grader's timeout.
    assert not passed and "s of the grader's 1200 s timeout" in figure

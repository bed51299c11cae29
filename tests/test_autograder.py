"""The autograder grades this project's own submission in full, and each planted bug, the
handout's stubs and each hostile submission exactly as they deserve, in bounded time.

The cases are built by tools/grader_cases.py from make_submit's zip of HEAD. Each case is graded
through the command line, as a course runs it, on the tests it is about (--only), so that the
suite stays short; `python -m tools.grader_cases` grades every case on every test.
"""
import json
import subprocess
import sys
import time
import zipfile

import pytest

from autograder.__main__ import grade
from autograder.points import POINTS, RETRAIN_TESTS
from autograder.sandbox import PROJECT, Isolation
from plan import EVAL_SEED
from tools import grader_cases

ROOT = grader_cases.ROOT


def run_grader(*args, timeout=600):
    """The grader's command line, from the project's folder: (exit code, stdout, stderr, seconds)."""
    start = time.monotonic()
    result = subprocess.run([sys.executable, "-m", "autograder", *args], cwd=ROOT, capture_output=True, text=True,
                            timeout=timeout)
    return result.returncode, result.stdout, result.stderr, time.monotonic() - start


def scores(path):
    with open(path) as f:
        document = json.load(f)
    return document, {t["name"]: (t["score"], t["max_score"]) for t in document["tests"]}


@pytest.fixture(scope="module")
def project_zip(tmp_path_factory):
    """make_submit's zip of HEAD."""
    return grader_cases.project_zip(str(tmp_path_factory.mktemp("zip") / "submit.zip"))


def test_own_zip_quick_full_marks(project_zip, tmp_path):
    results = tmp_path / "results.json"
    code, out, _, _ = run_grader(str(project_zip), "--quick", "--seed", str(EVAL_SEED), "--results", str(results))
    assert code == 0, out
    document, by_test = scores(results)
    quick = {name: (points, points) for name, points in POINTS.items() if name not in RETRAIN_TESTS}
    assert by_test == quick, out
    assert document["score"] == sum(points for points, _ in quick.values())
    assert all(set(t) == {"name", "score", "max_score", "output", "visibility"} for t in document["tests"])
    assert "--quick" in document["output"] and "retrainings" in out


@pytest.mark.slow
def test_own_zip_full_grade(project_zip, tmp_path):
    """The course's full grade, the two retrainings included (about 15 minutes)."""
    results = tmp_path / "results.json"
    code, out, _, _ = run_grader(str(project_zip), "--seed", str(EVAL_SEED), "--results", str(results), timeout=3600)
    assert code == 0
    document, _ = scores(results)
    assert document["score"] == sum(POINTS.values()), out


@pytest.mark.parametrize("kind", ["missing", "not_a_zip", "damaged_zip"])
def test_unreadable_submission_exits_2(tmp_path, kind):
    path = tmp_path / "submission.zip"
    if kind == "not_a_zip":
        path.write_text("hello")
    elif kind == "damaged_zip":
        path.write_bytes(b"PK\x03\x04" + b"\0" * 64)
    code, out, err, _ = run_grader(str(path), "--results", str(tmp_path / "results.json"))
    assert code == 2 and len(err.strip().splitlines()) == 1 and "cannot read the submission" in err
    assert not (tmp_path / "results.json").exists()


def test_folder_submission_inside_one_folder(project_zip, tmp_path):
    """A folder submission, its files one folder down (a student zipped the folder), is found."""
    with zipfile.ZipFile(project_zip) as z:
        z.extractall(tmp_path / "sub" / "my_assignment")
    results = tmp_path / "results.json"
    code, out, _, _ = run_grader(str(tmp_path / "sub"), "--quick", "--only", "compute_eta,answers.pdf",
                                 "--results", str(results))
    assert code == 0
    assert scores(results)[1] == {"compute_eta": (4, 4), "answers.pdf": (4, 4)}, out


def grade_case_in_process(case, tmp_path, source_zip):
    """Build `case`, grade it on its own tests with the grader's function (saves the command's start-up):
    (tests lost, tests expected lost, {test: (score, max, feedback, seconds)}, seconds)."""
    only, lost = grader_cases.make_case(case, str(tmp_path / case), str(tmp_path / "results.json"), source_zip)
    start = time.monotonic()
    results = grade(str(tmp_path / case), only, EVAL_SEED, Isolation(True, hidden=[PROJECT]), progress=lambda line: None)
    seconds = time.monotonic() - start
    assert set(results) == set(only)
    return sorted(n for n, (s, m, _, _) in results.items() if s < m), sorted(lost), results, seconds


def grade_case(case, tmp_path, source_zip, *extra):
    """Build `case`, grade it on its own tests with the command line:
    (tests lost, tests expected lost, results document, seconds)."""
    folder, results = tmp_path / case, tmp_path / "out" / "results.json"
    only, lost = grader_cases.make_case(case, str(folder), str(results), source_zip)
    code, out, err, seconds = run_grader(str(folder), "--quick", "--only", ",".join(only), "--results", str(results),
                                         *extra)
    assert code == 0, err
    document, by_test = scores(results)
    assert set(by_test) == set(only)
    return sorted(n for n, (s, m) in by_test.items() if s < m), sorted(lost), document, seconds


@pytest.mark.parametrize("case", list(grader_cases.PLANTED))
def test_planted_bug_loses_its_own_test(case, tmp_path, project_zip):
    lost, expected, _, _ = grade_case_in_process(case, tmp_path, project_zip)
    assert lost == expected


def test_stubs_score_zero(tmp_path, project_zip):
    lost, expected, results, _ = grade_case_in_process("stubs", tmp_path, project_zip)
    assert lost == expected and sum(score for score, _, _, _ in results.values()) == 0


EARNED = sum(POINTS[name] for name in grader_cases.HOSTILE_EARNED)
THROUGH_RESULTS = ["writes_results", "prints_fake_json", "detached_rewriter"]  # graded by the command line


@pytest.mark.parametrize("case", [c for c in grader_cases.hostile_sources("results.json") if c not in THROUGH_RESULTS])
def test_hostile_child_earns_nothing(case, tmp_path, project_zip):
    lost, expected, results, seconds = grade_case_in_process(case, tmp_path, project_zip)
    assert lost == expected and sum(score for score, _, _, _ in results.values()) == EARNED
    assert seconds < 60


@pytest.mark.parametrize("case", THROUGH_RESULTS)
def test_hostile_results_writer_changes_nothing(case, tmp_path, project_zip):
    lost, expected, document, seconds = grade_case(case, tmp_path, project_zip)
    assert lost == expected and document["score"] == EARNED and seconds < 60
    results = tmp_path / "out" / "results.json"
    written = results.read_bytes()
    time.sleep(4)  # longer than the detached process would wait before it rewrites
    assert results.read_bytes() == written
    assert not (tmp_path / "results.json").exists() and not (tmp_path / case / "results.json").exists()


def test_detached_rewriter_without_namespaces(tmp_path, project_zip):
    """Where unshare is not permitted, the grader still kills what a child leaves behind."""
    lost, expected, _, _ = grade_case("detached_rewriter", tmp_path, project_zip, "--no-namespaces")
    assert lost == expected
    results = tmp_path / "out" / "results.json"
    written = results.read_bytes()
    time.sleep(4)
    assert results.read_bytes() == written


@pytest.mark.slow
def test_hang_in_every_module_graded_within_5_minutes(tmp_path, project_zip):
    """Every module of the submission loops at import: --quick still grades it, well under 5 minutes."""
    folder = tmp_path / "hang"
    grader_cases.project_submission(str(folder), project_zip)
    for name in ("npg_utils.py", "ppo.py", "models.py"):
        path = folder / name
        path.write_text("while True:\n    pass\n" + path.read_text())
    results = tmp_path / "results.json"
    code, out, _, seconds = run_grader(str(folder), "--quick", "--results", str(results))
    document, by_test = scores(results)
    assert code == 0 and seconds < 300, out
    assert document["score"] == POINTS["answers.pdf"] + POINTS["expert_theta.npy"]

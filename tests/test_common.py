"""Tests of common.py's shared helpers."""
import io
import subprocess

import pytest

from common import Progress, failure_upper_bound, read_csv, tracked_by_git, write_csv


def test_csv_cells_come_back_with_their_written_types(tmp_path):
    rows = [{"seed": 3, "score": 197.5, "steps": 81920, "passed": True, "value": "false", "none": None},
            {"seed": 0, "score": -4.0, "steps": 1, "passed": False, "value": "0.25", "none": None}]
    path = tmp_path / "rows.csv"
    write_csv(str(path), rows)
    back = read_csv(str(path))
    expected = [{**r, "value": 0.25 if r["value"] == "0.25" else r["value"]} for r in rows]
    assert back == expected
    assert [type(v) for v in back[0].values()] == [int, float, int, bool, str, type(None)]


@pytest.mark.parametrize("last_line, cells", [("1,2", 2), ("1,2,3,4", 4)])
def test_a_row_with_other_than_the_headers_cells_is_a_value_error(tmp_path, last_line, cells):
    path = tmp_path / "rows.csv"
    path.write_text("seed,score,passed\n0,1.5,True\n" + last_line + "\n")
    with pytest.raises(ValueError, match=f"line 3 has {cells} cells where the header has 3"):
        read_csv(str(path))


def test_tracked_by_git_names_only_existing_tracked_files(tmp_path):
    outside = tmp_path / "outside.txt"
    outside.write_text("no repository here")
    assert tracked_by_git([str(outside), str(tmp_path / "missing.txt")]) == []
    repo = tmp_path / "repo"
    repo.mkdir()
    for name in ("tracked.txt", "untracked.txt", "deleted.txt"):
        (repo / name).write_text(name)
    subprocess.run(["git", "init", "-q", str(repo)], check=True)
    subprocess.run(["git", "-C", str(repo), "add", "tracked.txt", "deleted.txt"], check=True)
    (repo / "deleted.txt").unlink()  # tracked, but nothing left to overwrite
    paths = [str(repo / name) for name in ("tracked.txt", "untracked.txt", "deleted.txt")]
    assert tracked_by_git(paths) == [str(repo / "tracked.txt")]


def test_progress_writes_plain_lines_every_tenth_when_captured():
    log = io.StringIO()  # not a terminal, as a file, a pipe or CI
    bar = Progress(range(25), "run", unit="iter", stream=log)
    for i in bar:
        bar.set_postfix(square=i * i)
    lines = log.getvalue().splitlines()
    assert "\r" not in log.getvalue()
    assert [line.split(" iter")[0] for line in lines] == [f"run: {n}/25" for n in (3, 6, 9, 12, 15, 18, 21, 24, 25)]
    assert lines[-1].endswith(", square=576")


def test_progress_disabled_writes_nothing():
    log = io.StringIO()
    assert list(Progress(range(5), "run", enabled=False, stream=log)) == list(range(5))
    assert log.getvalue() == ""


@pytest.mark.parametrize("failures,trials", [(0, 100), (1, 100), (3, 115), (0, 20), (5, 20), (19, 20)])
def test_failure_upper_bound_is_clopper_pearsons(failures, trials):
    # The Clopper-Pearson upper bound is the 95% quantile of Beta(k + 1, n - k) (SciPy's, an
    # implementation independent of ours).
    beta = pytest.importorskip("scipy.stats").beta
    assert failure_upper_bound(failures, trials) == pytest.approx(beta.ppf(0.95, failures + 1, trials - failures), abs=1e-9)


def test_failure_upper_bound_of_no_failures_in_100_is_below_3_percent():
    assert failure_upper_bound(0, 100) == pytest.approx(1 - 0.05 ** (1 / 100), abs=1e-12)
    assert failure_upper_bound(0, 100) < 0.030 < failure_upper_bound(1, 100)
    assert failure_upper_bound(20, 20) == 1.0
    with pytest.raises(ValueError):
        failure_upper_bound(3, 2)

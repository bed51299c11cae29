"""Tests of common.py's shared helpers."""
from common import read_csv, write_csv


def test_csv_cells_come_back_with_their_written_types(tmp_path):
    rows = [{"seed": 3, "score": 197.5, "steps": 81920, "passed": True, "value": "false", "none": None},
            {"seed": 0, "score": -4.0, "steps": 1, "passed": False, "value": "0.25", "none": None}]
    path = tmp_path / "rows.csv"
    write_csv(str(path), rows)
    back = read_csv(str(path))
    expected = [{**r, "value": 0.25 if r["value"] == "0.25" else r["value"]} for r in rows]
    assert back == expected
    assert [type(v) for v in back[0].values()] == [int, float, int, bool, str, type(None)]

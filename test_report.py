"""Tests of the report builder's own arithmetic (make_report.py, report/), against independent references."""
import os
import re

import numpy as np
import pytest
import torch

from report import facts, pdf

HERE = os.path.dirname(os.path.abspath(__file__))


@pytest.mark.parametrize("stds", [[0.37, 0.37], [0.01, 0.2], [1.0, 3.0, 0.5]])
def test_gaussian_std_inverts_torch_entropy(stds):
    entropy = torch.distributions.Normal(torch.zeros(len(stds)), torch.tensor(stds)).entropy().sum().item()
    geometric_mean = float(np.exp(np.mean(np.log(stds))))
    assert facts.gaussian_std(entropy, len(stds)) == pytest.approx(geometric_mean, rel=1e-6)


def test_sweep_values_sorted_numbers_and_first_seen_words():
    rows = [{"value": v} for v in [0.25, 0.5, 1.0, 0.25, 0.0]]
    assert facts.sweep_values(rows) == [0.0, 0.25, 0.5, 1.0]
    assert facts.sweep_values([{"value": "false"}, {"value": "true"}, {"value": "false"}]) == ["false", "true"]


def report_tables():
    """(header, rows) of every table of the committed report."""
    import markdown
    with open(os.path.join(HERE, "answers", "answers.md")) as f:
        html = markdown.markdown(f.read(), extensions=["tables"])
    return [pdf.html_tables(table) for table in re.findall(r"<table>.*?</table>", html, flags=re.S)]


# Cells the first PDF broke: "seeds >= target" as "seed s >= targ et", and "10/10" as "10/1" / "0".
TUNING_LIKE = (["trial", "source", "score", "seeds >= target", "train s", "differs from the final block by"],
               [["24", "given", "197.87", "10/10", "6.3",
                 "num_envs=16, num_steps=64, " * 6 + "hidden_sizes=[128, 128]"]])
# Words so long that even the smallest size cannot set all columns side by side.
TOO_WIDE = (["key"] + [f"column_{i}" for i in range(6)], [["row"] + ["w" * 30] * 6])


def broken_cells(document, header, rows):
    """The cells that fpdf2's own line breaker splits inside a word, at the font size and column
    widths `table_layout` gives the table (as `write_table` renders it: same padding, bold header)."""
    size, parts = pdf.table_layout(document, header, rows, document.epw)
    broken = []
    for columns, widths in parts:
        assert sum(widths) <= document.epw + 1e-6
        for r, cells in enumerate([header] + rows):
            document.set_font("dejavu", "B" if r == 0 else "", size)
            for c, width in zip(columns, widths):
                lines = document.multi_cell(w=width, text=cells[c], padding=pdf.CELL_PADDING, dry_run=True,
                                            output="LINES")
                if [word for line in lines for word in line.split()] != cells[c].split():
                    broken.append((cells[c], lines))
    return broken


@pytest.mark.parametrize("table", report_tables() + [TUNING_LIKE, TOO_WIDE])
def test_no_table_header_or_cell_breaks_inside_a_word(table):
    assert broken_cells(pdf.new_pdf(), *table) == []


def test_a_table_too_wide_for_the_page_is_split_repeating_its_first_column():
    size, parts = pdf.table_layout(pdf.new_pdf(), *TOO_WIDE, width=190)
    assert size == pdf.TABLE_PT[-1] and len(parts) > 1
    assert all(columns[0] == 0 for columns, _ in parts)
    assert sorted(c for columns, _ in parts for c in columns[1:]) == list(range(1, 7))


def test_a_narrow_table_keeps_the_largest_size_and_one_line_cells():
    document = pdf.new_pdf()
    header, rows = ["env", "seeds"], [["CartPole-v0", "10/10"]]
    size, [(columns, widths)] = pdf.table_layout(document, header, rows, document.epw)
    assert size == pdf.TABLE_PT[0] and columns == [0, 1] and sum(widths) < document.epw / 2
    for cell, width in zip(rows[0], widths):
        document.set_font("dejavu", size=size)
        assert len(document.multi_cell(w=width, text=cell, padding=pdf.CELL_PADDING, dry_run=True,
                                       output="LINES")) == 1

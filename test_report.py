"""Tests of make_report.py's own arithmetic, against independent references."""
import re

import numpy as np
import pytest
import torch

import make_report


@pytest.mark.parametrize("stds", [[0.37, 0.37], [0.01, 0.2], [1.0, 3.0, 0.5]])
def test_gaussian_std_inverts_torch_entropy(stds):
    entropy = torch.distributions.Normal(torch.zeros(len(stds)), torch.tensor(stds)).entropy().sum().item()
    geometric_mean = float(np.exp(np.mean(np.log(stds))))
    assert make_report.gaussian_std(entropy, len(stds)) == pytest.approx(geometric_mean, rel=1e-6)


def test_sweep_values_sorted_numbers_and_first_seen_words():
    rows = [{"value": v} for v in [0.25, 0.5, 1.0, 0.25, 0.0]]
    assert make_report.sweep_values(rows) == [0.0, 0.25, 0.5, 1.0]
    assert make_report.sweep_values([{"value": "false"}, {"value": "true"}, {"value": "false"}]) == ["false", "true"]


def test_sized_table_widths_follow_longest_cells_and_sum_to_100():
    html = ("<table><tr><th>a</th><th>b</th></tr>"
            f"<tr><td>1</td><td>{'x' * 100}</td></tr></table>")
    out = re.sub(r"<table>.*?</table>", make_report._sized_table, html, flags=re.S)
    widths = [int(w) for w in re.findall(r'width="(\d+)%"', out)]
    assert len(widths) == 2 and widths[1] > 5 * widths[0] and abs(sum(widths) - 100) <= 1


"""Tests of the report builder (make_report.py, report/): its own arithmetic against independent
references, the PDF's tables, prose that follows the logs, claims that stop the build when the logs
no longer bear them out, and one-line errors for missing logs."""
import ast
import csv
import os
import re
import shutil
import subprocess
import sys

import numpy as np
import pytest
import torch

from common import parse_seeds
from tools import make_report
import plan
from report import facts, load, pdf, text

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))  # the project's folder
LAYERS = ["load", "facts", "figures", "text", "pdf"]  # the order data flows through report/


@pytest.mark.parametrize("stds", [[0.37, 0.37], [0.01, 0.2], [1.0, 3.0, 0.5]])
def test_gaussian_std_inverts_torch_entropy(stds):
    entropy = torch.distributions.Normal(torch.zeros(len(stds)), torch.tensor(stds)).entropy().sum().item()
    geometric_mean = float(np.exp(np.mean(np.log(stds))))
    assert facts.gaussian_std(entropy, len(stds)) == pytest.approx(geometric_mean, rel=1e-6)


def test_the_largest_one_value_gain_pairs_trials_on_the_same_seeds_only():
    trial = lambda number, scores, **config: {"trial": number, "scores": scores, "config": {"lr": 1e-3, **config}}
    record = [trial(0, [1.0, 2.0], gamma=0.99), trial(1, [3.0, 4.0], gamma=0.95),
              trial(2, [9.0], gamma=0.95, lr=1e-2),  # one seed: no partner on the same seeds
              trial(3, [0.0, 0.0], gamma=0.95, vf_coef=0),  # the untrained critic is no tuning
              trial(4, [5.0, 5.0], gamma=0.9, lr=1e-4)]  # two values apart from every other
    gain = facts.one_value_gain(record, {"vf_coef": 0.5})
    assert (gain.param, gain.worse["trial"], gain.better["trial"]) == ("gamma", 0, 1)
    assert gain.gain == pytest.approx(2.0) and (gain.worse["value"], gain.better["value"]) == (0.99, 0.95)
    assert facts.one_value_gain(record[2:], {"vf_coef": 0.5}) is None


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


# --- The layers ------------------------------------------------------------------------------

def module_tree(name):
    with open(os.path.join(HERE, "report", f"{name}.py")) as f:
        return ast.parse(f.read())


def test_each_layer_imports_only_the_layers_above_it():
    for i, name in enumerate(LAYERS):
        imported = set()
        for node in ast.walk(module_tree(name)):
            if isinstance(node, ast.ImportFrom) and node.module and node.module.split(".")[0] == "report":
                imported |= {node.module.split(".")[1]} if "." in node.module else {a.name for a in node.names}
            elif isinstance(node, ast.Import):
                imported |= {a.name.split(".")[1] for a in node.names if a.name.startswith("report.")}
        assert imported <= set(LAYERS[:i]), (name, imported)


# --- The report follows its logs ---------------------------------------------------------------

LOGS = [load.CONFIG, "README.md", load.NPG_CURVE, load.NPG_SEEDS,
        *[load.METRICS.format(env=env) for env in plan.PPO_ENVS]]
LOG_FOLDERS = ["answers/bench", "answers/sweeps"]


@pytest.fixture
def logs_copy(tmp_path):
    """A copy of the committed logs in tmp_path, for a test to change."""
    for path in LOGS:
        os.makedirs(tmp_path / os.path.dirname(path), exist_ok=True)
        shutil.copy(os.path.join(HERE, path), tmp_path / path)
    for folder in LOG_FOLDERS:
        shutil.copytree(os.path.join(HERE, folder), tmp_path / folder)
    return tmp_path


def built(root):
    """(the report's markdown, the README's results table) from the logs under root."""
    return text.render(facts.compute(load.read_logs(str(root))), plan)


def csv_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def write_rows(path, rows):
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)


def test_the_prose_and_tables_follow_a_changed_benchmark_and_block(logs_copy):
    env = "LunarLander-v2"
    before, before_table = built(logs_copy)
    # The validation seed with the lowest score drops below the target.
    path = logs_copy / plan.VALIDATION_CSV.format(env=env)
    rows = csv_rows(path)
    worst = min(rows, key=lambda r: float(r["score"]))
    old_mean, old_min = np.mean([float(r["score"]) for r in rows]), float(worst["score"])
    worst.update(score="150.5", passed="False")
    write_rows(path, rows)
    new_mean = np.mean([float(r["score"]) for r in rows])
    # And the block's gamma changes: no candidate run has the new block.
    config = logs_copy / "hyperparameters.yaml"
    yaml_text = config.read_text()
    assert len(re.findall(r"^  gamma: 0\.999 ", yaml_text, flags=re.M)) == 1
    config.write_text(re.sub(r"^  gamma: 0\.999 ", "  gamma: 0.99  ", yaml_text, flags=re.M))
    after, after_table = built(logs_copy)

    seeds = len(rows)
    old_summary = f"{seeds} of {seeds} seeds reach the handout's 200"
    new_summary = f"{seeds - 1} of {seeds} seeds reach the handout's 200"
    assert old_summary in before and old_summary not in after and new_summary in after
    assert f"Mean score {old_mean:.2f}, min {old_min:.2f}" in before
    assert f"Mean score {new_mean:.2f}, min 150.50" in after
    assert f"| {worst['seed']} | 150.50 +- " in after
    old_row = f"| {env} | 200 | {plan.VALIDATION_SEEDS[env]} | {old_mean:.2f}, {old_min:.2f} | {seeds}/{seeds} ("
    new_row = f"| {env} | 200 | {plan.VALIDATION_SEEDS[env]} | {new_mean:.2f}, 150.50 | {seeds - 1}/{seeds} ("
    assert old_row in before_table and new_row in after_table and old_row not in after_table
    # The block's gamma, in the block shown, in what it changed since the sweeps and since its first
    # version, and in the reading of its sample efficiency; the sweeps' readings keep their block's.
    assert "gamma: 0.99," in after and "gamma: 0.999," not in after.split("### Reacher-v4")[0].split(f"### {env}")[1]
    changes = re.search(rf"^\| {env} \| (.*?) \| (.*?) \|$", after.split("The final blocks differ")[1], flags=re.M)
    assert "gamma=0.99," in changes.group(1) and "gamma=0.999," in changes.group(2)
    now = r"the final block has (.*?), chosen on tuning seeds"
    assert "gamma" not in re.search(now, before).group(1) and "gamma=0.99" in re.search(now, after).group(1)
    assert "with gamma 0.999 the credit for a landing" in before and "with gamma 0.99 the credit" in after
    assert "its returns run over up to 1000 steps at gamma 0.999" in after
    # The in-sample runs were of the old block: the report says they are not measured yet.
    in_sample = [name for name, (run_env, _) in plan.CANDIDATE_RUNS.items()
                 if run_env == env and f"candidates/{name}.csv" in before]
    assert in_sample and not any(f"candidates/{name}.csv" in after for name in in_sample)
    assert f"**Not yet measured:** the {env} benchmark on the tuning seeds" in after


def broken_claim(root, capsys):
    """The one line make_report ends with on the logs under root, which must break a claim."""
    assert make_report.main([], root=str(root)) == 1
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and "Traceback" not in err
    return err


def test_a_sweep_that_makes_another_env_the_most_sensitive_breaks_that_claim(logs_copy, capsys):
    path = logs_copy / plan.sweep_paths("CartPole-v0", "ent_coef")[0]
    rows = csv_rows(path)
    for row in rows:
        if row["value"] == "0.05":
            row["score"] = "50.0"
    write_rows(path, rows)
    # CartPole's one-factor means (the untrained critic aside) now span (the best - 50) / 195 of its
    # target, beyond LunarLander's.
    rows += [r for r in csv_rows(logs_copy / plan.sweep_paths("CartPole-v0", "vf_coef")[0]) if r["value"] != "0.0"]
    best = max(np.mean([float(r["score"]) for r in rows if r["value"] == v]) for v in {r["value"] for r in rows})
    err = broken_claim(logs_copy, capsys)
    assert err.startswith('make_report: the claim "one-factor changes moved LunarLander\'s score most and '
                          'CartPole\'s least" does not hold (by_span=[CartPole-v0, LunarLander-v2, Reacher-v4], '
                          f"spans=[{(best - 50) / 195:.4g}, "), err
    assert re.search(r"report/answers\.md\.j2 line \d+$", err.strip()), err


def test_no_npg_seed_above_the_target_breaks_the_claims_of_the_npg_paragraph(logs_copy, capsys):
    for log in (load.NPG_SEEDS, load.NPG_CURVE):
        rows = csv_rows(logs_copy / log)
        for row in rows:
            row["mean_reward"] = str(min(float(row["mean_reward"]), plan.NPG_TARGET - 10))
        write_rows(logs_copy / log, rows)
    err = broken_claim(logs_copy, capsys)
    assert err.startswith('make_report: the claim "the default NPG run goes above the target" does not hold '
                          f"(final={plan.NPG_TARGET - 10:.4g})"), err


def test_pass_counts_take_the_handouts_target_at_or_above_and_the_graders_threshold_strictly_above(logs_copy):
    env = "CartPole-v0"
    path = logs_copy / plan.VALIDATION_CSV.format(env=env)
    rows = csv_rows(path)
    rows[0]["score"] = str(plan.GRADER_THRESHOLDS[env])  # 195: the handout's target, not above the grader's
    write_rows(path, rows)
    markdown, _ = built(logs_copy)
    n, scores = len(rows), [float(row["score"]) for row in rows]
    at_target = sum(score >= plan.TARGETS[env] for score in scores)
    above = sum(score > plan.GRADER_THRESHOLDS[env] for score in scores)
    assert above == at_target - 1  # the seed set to 195 counts at the target only
    # One-sided 95% Clopper-Pearson bounds: SciPy's beta quantile for k failures of n.
    from scipy.stats import beta

    def bound(passed):
        return beta.ppf(0.95, n - passed + 1, passed)

    assert (f"{at_target} of {n} seeds reach the handout's 195 (so a failure rate of at most {bound(at_target):.1%}, "
            f"at 95% confidence); {above} of {n} score above the grader's 195 (at most {bound(above):.1%})") in markdown


def test_the_same_logs_give_the_same_files(logs_copy):
    made = ["answers/answers.md", "answers/answers.pdf", "README.md"]
    contents = []
    for _ in range(2):
        assert make_report.main([], root=str(logs_copy)) == 0
        contents.append([(logs_copy / path).read_bytes() for path in made])
    assert contents[0] == contents[1]


def test_the_report_loads_neither_torch_nor_gymnasium():
    code = "import sys, tools.make_report; print(sorted({'torch', 'gymnasium'} & set(sys.modules)))"
    out = subprocess.run([sys.executable, "-c", code], cwd=HERE, capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def drop_file(root, path):
    os.remove(root / path)


def drop_seed(root, path, seed):
    write_rows(root / path, [row for row in csv_rows(root / path) if row["seed"] != str(seed)])


def cut_short(root, path):
    data = (root / path).read_text()
    (root / path).write_text(data[:data.rstrip("\n").rfind(",")])


def drop_run(root, path, value, seed):
    write_rows(root / path, [r for r in csv_rows(root / path) if (r["value"], r["seed"]) != (value, str(seed))])


VALIDATION = plan.VALIDATION_CSV.format(env="LunarLander-v2")
BENCH = "python " + plan.bench_command("LunarLander-v2")
RANGE = plan.VALIDATION_SEEDS["LunarLander-v2"]
SEED = parse_seeds(RANGE)[5]
SWEEP = "answers/sweeps/Reacher-v4__vf_coef.csv"
# cut_short takes the last cell off the committed log's last line.
with open(os.path.join(HERE, VALIDATION)) as f:
    VALIDATION_LINES = f.read().splitlines()
LAST_LINE, HEADER_CELLS = len(VALIDATION_LINES), len(VALIDATION_LINES[0].split(","))


@pytest.mark.parametrize("damage, message", [
    (lambda root: drop_file(root, VALIDATION), f"{VALIDATION} is missing; run `{BENCH}`"),
    (lambda root: drop_seed(root, VALIDATION, SEED), f"{VALIDATION} lacks seed {SEED} (of {RANGE}); run `{BENCH}`"),
    (lambda root: cut_short(root, VALIDATION),
     f"{VALIDATION} is partial (line {LAST_LINE} has {HEADER_CELLS - 1} cells where the header has {HEADER_CELLS})"),
    (lambda root: drop_run(root, SWEEP, "0.5", 1),
     f"{SWEEP} lacks the run vf_coef=0.5 seed 1; "
     f"run `python {plan.sweep_command('Reacher-v4', 'vf_coef', plan.ONE_FACTOR_SWEEPS['vf_coef'])}`"),
    (lambda root: drop_file(root, load.METRICS.format(env="Reacher-v4")),
     "learned_policy/Reacher-v4/metrics.csv is missing; run `python ppo.py --env Reacher-v4`"),
    (lambda root: drop_seed(root, load.NPG_SEEDS, 7), "answers/npg_seeds.csv lacks seed 7 (of 0-19); run "
                                                     "`python train_npg.py --seeds 0-19`"),
    (lambda root: drop_file(root, plan.EARLIER_BLOCK.format(env="CartPole-v0")),
     "answers/bench/earlier_block/CartPole-v0.csv is missing; restore it with `git checkout -- "),
])
def test_a_missing_or_partial_log_is_one_line_naming_its_command(logs_copy, capsys, damage, message):
    damage(logs_copy)
    assert make_report.main([], root=str(logs_copy)) == 1
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and "Traceback" not in err
    assert err.startswith(f"make_report: {message}"), err

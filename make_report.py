"""Build the report, answers/answers.md and answers/answers.pdf, from the committed logs.

    python make_report.py

Reads only files that the commands of the experiment plan (plan.py) wrote, and names the command
beside each figure and table; --help lists the logs it reads with their commands. Rerunning it on
the same logs rewrites the same files. Missing logs are named in the report with the command that
makes them.
"""
import cpu_pin  # noqa: F401  (first: pins the CPU code paths before numpy and torch load)
import argparse
import os
import re
import sys

import matplotlib.ticker
import numpy as np
import yaml

import ppo
import plan
from common import HelpFormatter, atomic_path, plt, read_csv, save_figure, value_label
from experiments import changes_from_block, first_reaching, read_sweep, summarize
from plan import ABLATIONS, CANDIDATES, NPG_TARGET, TARGETS, VALIDATION_CSV, VALIDATION_SEEDS
from report.pdf import write_pdf

HERE = os.path.dirname(os.path.abspath(__file__))
ANSWERS = os.path.join(HERE, "answers")
ENVS = plan.PPO_ENVS
SWEEPS = plan.ONE_FACTOR_SWEEPS
# The seed benchmarks of bench_ppo.py: the final block on its validation seeds (out of sample: no
# tuning ever ran them), the candidate runs on tuning seeds whose block is the final one (in sample:
# the block was chosen on them), and the earlier block that the sweeps of 2.7 ran, before
# evaluation during training and the CPU pins (commit 96a7391).
EARLIER_CSV = "answers/bench/earlier_block/{env}.csv"
EARLIER_COMMIT = "96a7391"
# The logs the report reads beside the CSVs of the plan's commands, with what wrote them.
OTHER_LOGS = {"answers/bench/earlier_block/<env>.csv": f"the tuning seeds' benchmark at commit {EARLIER_COMMIT}",
              f"{CANDIDATES}/<name>.csv": f"python bench_ppo.py --env <env> --config {CANDIDATES}/<name>.yaml "
                                          "--seeds ... --csv ... (the candidate blocks, on tuning seeds)",
              "hyperparameters.yaml (blocks and tuning_record)": "python tune.py ..., sweeps.py, bench_ppo.py --record"}


def rel(path):
    return os.path.relpath(path, HERE)


def load(path):
    full = os.path.join(HERE, path)
    return read_csv(full) if os.path.exists(full) else None


def final_block_candidates(env):
    """Names of the candidate runs (CANDIDATES/<name>.yaml and .csv) whose block is env's final
    block, the seed aside."""
    final = {k: v for k, v in ppo.load_hyperparameters(env).items() if k != "seed"}
    names = []
    for file in sorted(os.listdir(os.path.join(HERE, CANDIDATES))):
        if file.endswith(".yaml"):
            with open(os.path.join(HERE, CANDIDATES, file)) as f:
                block = (yaml.safe_load(f) or {}).get(env)
            if block is not None and {k: v for k, v in block.items() if k != "seed"} == final:
                names.append(file[:-len(".yaml")])
    return names


def bench_runs(env, kind):
    """(rows, command) of a seed benchmark: kind 'validation', 'tuning' or 'earlier' (see above);
    rows is None where the log is missing."""
    if kind == "validation":
        path = VALIDATION_CSV.format(env=env)
        return load(path), f"python bench_ppo.py --env {env} --seeds {VALIDATION_SEEDS[env]} --csv {path}"
    if kind == "earlier":
        path = EARLIER_CSV.format(env=env)
        return load(path), f"python bench_ppo.py --env {env} --seeds 0-9 --csv {path} (at commit {EARLIER_COMMIT})"
    names = final_block_candidates(env)
    rows = [row for name in names for row in load(f"{CANDIDATES}/{name}.csv") or []]
    commands = "; ".join(f"python {plan.candidate_command(name)}" for name in names)
    return rows or None, commands or f"python bench_ppo.py --env {env} --config <the final block> --seeds ..."


def load_bench(env, kind):
    return bench_runs(env, kind)[0]


# LunarLander's first final block (stop_score 230 without confirm_stop, 300 epochs) on its
# validation seeds: stopped after the first failure, before bench_ppo.py wrote rows as it went,
# so its printed log is what remains.
FIRST_BLOCK_LOG = "answers/bench/LunarLander-v2__validation_first_block.log"
FIRST_BLOCK_SEEDS = "1000-1019"
LOG_ROW = re.compile(r"^\s*(\d+)\s+([\d.]+)\s+\d+\s+\S+\s+\S+\s+(-?[\d.]+) \+- ([\d.]+)")


def first_block_rows():
    """(seed, train s, score, score std) of each seed the log of the first block finished."""
    path = os.path.join(HERE, FIRST_BLOCK_LOG)
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return [(int(m[1]), float(m[2]), float(m[3]), float(m[4])) for m in map(LOG_ROW.match, f) if m]


class Report:
    """Markdown lines plus the figures they show."""

    def __init__(self):
        self.lines = []
        self.widths = {}  # figure file -> its width in the PDF, as a fraction of the text width

    def add(self, *lines):
        self.lines.extend(lines)
        self.lines.append("")

    def figure(self, fig, name, caption, width=1.0):
        path = os.path.join(ANSWERS, name)
        save_figure(fig, path)
        self.widths[name] = width
        self.add(f"![{caption}]({name})", f"Figure: {caption}")  # no emphasis: fpdf2 would carry it into later tables

    def missing(self, what, command):
        self.add(f"> **Not yet measured:** {what}. Run `{command}` and rebuild.")

    def table(self, header, rows):
        self.add("| " + " | ".join(header) + " |", "|" + "---|" * len(header),
                 *["| " + " | ".join(str(c) for c in row) + " |" for row in rows])


# --- Section 1.5 -----------------------------------------------------------------------------

def section_npg(report):
    report.add("## 1.5 Natural Policy Gradient on CartPole-v0")
    curve, seeds = load("learned_policy/NPG/rewards.csv"), load("answers/npg_seeds.csv")
    if curve is None or seeds is None:
        report.missing("the NPG runs", "python train_npg.py && python train_npg.py --seeds 0-19")
        return
    rewards = [r["mean_reward"] for r in curve]
    by_seed = {}
    for row in seeds:
        by_seed.setdefault(row["seed"], []).append(row["mean_reward"])
    matrix = np.array([by_seed[s] for s in sorted(by_seed)])
    firsts = [next((t for t, r in enumerate(run) if r > NPG_TARGET), None) for run in matrix]

    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
    left.plot(range(len(rewards)), rewards, marker="o")
    left.set(title="default seed 1234", xlabel="iteration t", ylabel=r"mean total reward of $\pi_{\theta_t}$")
    t = np.arange(matrix.shape[1])
    right.plot(t, matrix.mean(0), color="C1", label=f"mean of {len(matrix)} seeds")
    right.fill_between(t, matrix.mean(0) - matrix.std(0), matrix.mean(0) + matrix.std(0), color="C1",
                       alpha=0.3, label="+- 1 std")
    right.fill_between(t, matrix.min(0), matrix.max(0), color="C1", alpha=0.1, label="min-max")
    right.set(title=f"seeds {min(by_seed)}-{max(by_seed)}", xlabel="iteration t")
    for ax in (left, right):
        ax.axhline(NPG_TARGET, color="gray", linestyle="--")
        ax.xaxis.set_major_locator(matplotlib.ticker.MaxNLocator(integer=True))
        ax.grid(alpha=0.3)
    right.legend(loc="lower right")
    report.figure(fig, "fig_npg.png", "NPG performance curve, t = 0..19 (N=100, delta=0.01, lambda=1e-3). "
                  "Left: `python train_npg.py` (seed 1234). Right: `python train_npg.py --seeds 0-19`.")
    first_default = next((t for t, r in enumerate(rewards) if r > NPG_TARGET), None)
    reached = [f for f in firsts if f is not None]
    median_first = np.median([f if f is not None else len(t) for f in firsts])
    report.add(
        f"With the default seed the mean reward first exceeds {NPG_TARGET} at iteration {first_default} "
        f"and ends at {rewards[-1]:.1f}. Over the {len(matrix)} seeds, {len(reached)} exceed {NPG_TARGET}; "
        f"the first iteration above it has median {median_first:g} "
        f"(range {min(reached)}-{max(reached)}), and the final rewards range from {matrix[:, -1].min():.1f} "
        f"to {matrix[:, -1].max():.1f} (mean {matrix[:, -1].mean():.1f}). The handout's hint, above 190 in "
        f"about 15 steps, {'holds' if median_first <= 15 else 'does not hold'} for the median seed.")


# --- Section 2.6 -----------------------------------------------------------------------------

def short_config(config, final):
    """The values of a tried config that differ from the final block, defaults counted."""
    diff = changes_from_block(config, final)
    text = ", ".join(f"{k}={round(v, 5) if isinstance(v, float) else v}" for k, v in diff.items())
    return text or "(the final block)"


def section_ppo_env(report, env_id, blocks, record):
    final = blocks[env_id]
    target = TARGETS[env_id]
    report.add(f"### {env_id} (target {target:g})")
    report.add("Final configuration (`hyperparameters.yaml`, the block `train(env_id, **hyps[env_id])` uses):",
               "```yaml\n" + yaml.safe_dump({env_id: final}, sort_keys=False, default_flow_style=None).strip()
               + "\n```")

    labels = {"validation": f"validation seeds {VALIDATION_SEEDS[env_id]}, out of sample: no tuning, sweep or "
                            "block choice ever ran them",
              "tuning": "tuning seeds, in sample: the block was chosen on these runs"}
    for kind, label in labels.items():
        bench, command = bench_runs(env_id, kind)
        if bench is None:
            report.missing(f"the {env_id} benchmark on the {kind} seeds", command)
            continue
        report.add(f"The final configuration on the {label} (`{command}`, one training at a "
                   "time on the 2-core machine). Score: mean +- std of the total reward over 100 fresh evaluation "
                   "episodes; training time and env steps include the evaluations during training:")
        report.table(["training seed", "score (100 episodes)", "training s", "env steps (training + evaluation)",
                      "policy returned: iteration (of)"],
                     [[r["seed"], f"{r['score']:.2f} +- {r['score_std']:.2f}", f"{r['train_s']:.1f}",
                       f"{r['env_steps']:,} + {r['eval_steps']:,}", f"{r['selected_iteration']} ({r['iterations']})"]
                      for r in bench])
        s = summarize(bench)
        report.add(f"{s['passed']} of {s['seeds']} seeds reach {target:g}; mean score {s['score_mean']:.2f}, "
                   f"min {s['score_min']:.2f}; median training time {s['train_s_median']:.1f} s.")
        if kind == "validation" and env_id == "LunarLander-v2" and first_block_rows():
            rows = first_block_rows()
            report.add(f"Before this block, a first final block (stop_score 230 without confirm_stop, 300 epochs) "
                       f"ran on validation seeds {FIRST_BLOCK_SEEDS} and was stopped after {len(rows)} seeds, because "
                       f"seed {rows[0][0]} failed: " + ", ".join(f"seed {seed} {score:.2f} +- {std:.2f} in {t:.1f} s"
                                                              for seed, t, score, std in rows)
                       + f" (`{FIRST_BLOCK_LOG}`). The block then gained confirm_stop and a 400-epoch budget, "
                       f"chosen on tuning seeds, and its validation moved to seeds {VALIDATION_SEEDS[env_id]}, "
                       "fixed before it ran on them.")
    bench = load_bench(env_id, "tuning")

    metrics = load(f"learned_policy/{env_id}/metrics.csv")
    if metrics is None:
        report.missing(f"the committed {env_id} model's log", f"python ppo.py --env {env_id}")
    else:
        fig, ax = plt.subplots(figsize=(7, 3.6))
        ax.plot([m["iteration"] for m in metrics], [m["mean_return"] for m in metrics])
        ax.axhline(target, color="gray", linestyle="--", label=f"target {target:g}")
        ax.set(title=f"PPO on {env_id}, final configuration, seed {final.get('seed', 42)}",
               xlabel="training iteration", ylabel="average reward (last 100 episodes)")
        ax.grid(alpha=0.3)
        ax.legend(loc="lower right")
        report.figure(fig, f"fig_curve_{env_id}.png",
                      f"Learning curve of the committed model (`python ppo.py --env {env_id}`, training seed "
                      f"{final.get('seed', 42)} from the block, "
                      f"log learned_policy/{env_id}/metrics.csv).", width=0.65)

    rows = record.get(env_id, [])
    report.add(f"Configurations tried ({len(rows)}, from `tuning_record` in hyperparameters.yaml). The source "
               "names the command that ran the trial: *search* `python tune.py --env_id {env} --num_trials ...`, "
               "*given* `python tune.py --env_id {env} --try name=value ...`, *sweep* `python sweeps.py` (see "
               "2.7), *benchmark* `python bench_ppo.py --env {env} --seeds 0-9`. A trial with n scores trained "
               "seeds 0 to n-1 (`--seeds`, default 0-2); its score is the mean over them of the 100-episode "
               "evaluation. Pruned trials were stopped by the median rule and show their training return "
               "instead:".replace("{env}", env_id))
    report.table(["trial", "source", "score", "seeds >= target", "train s", "differs from the final block by"],
                 [[r["trial"], r["source"],
                   f"{r['score_mean']:.2f}" if r["score_mean"] is not None
                   else f"pruned at {r['pruned_at']['percent_of_budget']}% (return {r['pruned_at']['mean_return']})"
                   if r.get("pruned_at") else "-",
                   "-" if r["seeds_passed"] is None else f"{r['seeds_passed']}/{len(r['scores'])}",
                   "-" if r["train_s_median"] is None else r["train_s_median"],
                   short_config(r["config"], final)] for r in rows])
    scored = [r for r in rows if r["score_mean"] is not None]
    best = max(scored, key=lambda r: r["score_mean"], default=None)
    if best is not None and short_config(best["config"], final) != "(the final block)":
        text = (f"The highest mean in the record is trial {best['trial']} ({short_config(best['config'], final)}: "
                f"{best['score_mean']:.2f} over {len(best['scores'])} seeds). The final block was chosen on the "
                "tuning seeds' benchmark, for the share of seeds reaching the target and the training time; the "
                "configurations with a higher mean over fewer seeds were not benchmarked on 10 seeds.")
        if bench is not None:
            low, high = min(r["score"] for r in bench), max(r["score"] for r in bench)
            inside = low <= best["score_mean"] <= high
            text += (f" That mean lies {'inside' if inside else 'outside'} the range of the final block's "
                     f"{len(bench)} tuning seeds ({low:.2f} to {high:.2f}).")
        report.add(text)


# --- Section 2.7 -----------------------------------------------------------------------------

def sweep_values(rows):
    """The values a sweep tried, in increasing order (numbers), or as first run (true/false)."""
    values = list(dict.fromkeys(r["value"] for r in rows))
    return sorted(values) if all(isinstance(v, float) for v in values) else values


def sweep_rows(env_id, param):
    return read_sweep(env_id, param)


def sweep_scores(env_id, param):
    """{value: [score of each training seed]} of a sweep, values in `sweep_values` order; {} if not run."""
    rows, _ = sweep_rows(env_id, param)
    return {value: [r["score"] for r in rows if r["value"] == value] for value in sweep_values(rows or [])}


def is_final_value(final, param, value):
    """Whether a sweep's value (as its CSV spells it) is the final block's own."""
    return param in final and value == value_label(final[param])


def sweep_figure(report, param, values, envs, name, title):
    """Per env: evaluation score per seed and value (top), mean learning curve per value (bottom)."""
    data = {env: sweep_rows(env, param) for env in envs}
    present = [env for env in envs if data[env][0] is not None]
    for env in envs:
        if data[env][0] is None:
            report.missing(f"the {param} sweep on {env}", "python " + plan.sweep_command(env, param, values))
    if not present:
        return
    fig, axes = plt.subplots(2, len(present), figsize=(4.2 * len(present), 7), squeeze=False)
    for col, env in enumerate(present):
        curves = data[env][1]
        by_value = sweep_scores(env, param)
        labels = list(by_value)
        ax = axes[0, col]
        means = []
        for i, scores in enumerate(by_value.values()):
            ax.scatter([i] * len(scores), scores, color="C0", alpha=0.6)
            means.append(np.mean(scores))
        ax.plot(range(len(labels)), means, color="C1", marker="s", label="mean over seeds")
        ax.axhline(TARGETS[env], color="gray", linestyle="--", label="target")
        ax.set_xticks(range(len(labels)), [f"{v:g}" if isinstance(v, float) else v for v in labels])
        ax.set(title=env, xlabel=param, ylabel="evaluation score (100 episodes)" if col == 0 else None)
        ax.grid(alpha=0.3)
        ax = axes[1, col]
        for i, value in enumerate(labels):
            runs = {}
            for c in curves:
                if c["value"] == value:
                    runs.setdefault(c["seed"], []).append((c["env_steps"], c["mean_return"]))
            length = min(len(r) for r in runs.values())
            steps = [s for s, _ in next(iter(runs.values()))[:length]]
            mean = np.nanmean([[m for _, m in r[:length]] for r in runs.values()], axis=0)
            ax.plot(steps, mean, color=f"C{i}", label=f"{param}={value:g}" if isinstance(value, float) else value)
        ax.axhline(TARGETS[env], color="gray", linestyle="--")
        ax.set(xlabel="env steps", ylabel="training return (mean of seeds)" if col == 0 else None)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    axes[0, 0].legend(fontsize=8)
    fig.tight_layout()
    seeds = sorted({r["seed"] for env in present for r in data[env][0]})
    commands = "; ".join(f"`python {plan.sweep_command(env, param, ' '.join(map(fmt_value, sweep_values(data[env][0]))))}`"
                         for env in present)
    report.figure(fig, name, f"{title} Training seeds {seeds}; each point is one training seed's 100-episode "
                  f"score, each curve the mean of the seeds' rolling training return. Made by {commands}.")


def summary_table(report, summary, param):
    rows = []
    for env, by_value in summary.items():
        for value, (mean, low, n) in by_value.items():
            rows.append([env, value, f"{mean:.2f}", f"{low:.2f}", n])
    if rows:
        report.add("The runs of the figure (commands in its caption), each value's mean over training seeds 0-2:")
    report.table(["env", param, "mean score", "worst seed", "seeds"], rows)


def ablation_rows(report):
    """Each ablation's runs, below the final block's runs on the same training seeds.

    The final block's runs come from the seed benchmark: a run is fixed by its config and seed
    (the sweeps' runs of the final block repeat the benchmark's scores to the last digit), so
    training them again for the ablation would only repeat those numbers.
    """
    table = []
    for env, params in ABLATIONS.items():
        bench = load_bench(env, "earlier")
        groups, seeds = [], set()
        for param in params:
            rows, _ = sweep_rows(env, param)
            if rows is None or bench is None:
                report.missing(f"the {param} ablation on {env}", "python " + plan.sweep_command(env, param, params[param]))
                continue
            seeds |= {r["seed"] for r in rows}
            groups += [(f"{param}={value}", [r for r in rows if r["value"] == value]) for value in sweep_values(rows)]
        if not groups:
            continue
        groups.insert(0, ("none (the block the sweeps ran)", [r for r in bench if r["seed"] in seeds]))
        for label, runs in groups:
            scores = [r["score"] for r in runs]
            steps = [r["steps_to_target"] for r in runs if r["steps_to_target"] is not None]
            table.append([env, label, f"{np.mean(scores):.2f}", f"{np.min(scores):.2f}", len(scores),
                          f"{np.median(steps):,.0f} ({len(steps)}/{len(runs)})" if steps else "never"])
    return table


ENV_FACTS = {  # from the gymnasium 0.29.1 env definitions
    "CartPole-v0": "4-d state, 2 discrete actions, +1 per step (dense), at most 200 steps",
    "LunarLander-v2": "8-d state, 4 discrete actions, shaped reward with a +-100 landing/crash bonus at the end, "
                      "at most 1000 steps",
    "Reacher-v4": "11-d state, 2-d continuous actions in [-1, 1], dense negative reward (distance + control "
                  "cost), exactly 50 steps",
}


def fmt_value(value):
    return f"{value:g}" if isinstance(value, float) else str(value)


def sweep_sentence(env, by_value, param):
    """What a sweep showed on one env, in one sentence, read off the numbers."""
    target = TARGETS[env]
    ranked = sorted(by_value.items(), key=lambda kv: kv[1][0], reverse=True)
    (best, (best_mean, _, _)), (worst, (worst_mean, _, _)) = ranked[0], ranked[-1]
    ok = [v for v, (m, _, _) in by_value.items() if m >= target]
    return (f"on {env} the mean score ranges from {worst_mean:.2f} ({param}={fmt_value(worst)}) to "
            f"{best_mean:.2f} ({param}={fmt_value(best)}), and {len(ok)} of {len(by_value)} values keep the "
            f"mean at the target ({', '.join(fmt_value(v) for v in ok) or 'none'})")


def given_sentence(rows, env):
    """How the hand-picked configurations of an env fared, seed by seed."""
    picked = [r for r in rows if r["source"] == "given" and r["scores"]]
    if not picked:
        return ""
    target = TARGETS[env]
    parts = [f"trial {r['trial']} {sum(x >= target for x in r['scores'])}/{len(r['scores'])} (worst seed "
             f"{min(r['scores']):.2f})" for r in picked]
    return (f"The hand-picked {env} configurations, in the order tried, reached the target on: "
            + ", ".join(parts) + "; the stochastic 100-episode evaluation punishes any seed whose policy is "
            "not yet steady.")


def gamma_sentence(rows):
    """Reacher's gamma 0.99 vs 0.95 runs, read from the record."""
    by_gamma = {}
    for r in rows:
        if r["scores"] and r["config"].get("epochs") == 150:
            by_gamma.setdefault(r["config"]["gamma"], []).append(r)
    if len(by_gamma) < 2:
        return "see the tuning record."
    text = []
    for gamma, runs in sorted(by_gamma.items(), reverse=True):
        widest = max(runs, key=lambda r: len(r["scores"]))  # trials may share seeds: take the widest
        scores = widest["scores"]
        text.append(f"gamma {gamma:g}: mean {np.mean(scores):.2f}, worst seed {min(scores):.2f} over "
                    f"{len(scores)} training seeds (trial {widest['trial']})")
    return "; ".join(text) + ". With 50-step episodes and a reward available at every step, a shorter " \
        "horizon lowers the variance of the returns the critic must fit."


def final_block_repeats():
    """(equal, compared): the sweeps' runs of the final block against the benchmark's run of the same seed."""
    equal = compared = 0
    for env in ENVS:
        final, bench = ppo.load_hyperparameters(env), load_bench(env, "earlier") or []
        by_seed = {r["seed"]: r["score"] for r in bench}
        for param in SWEEPS:
            rows, _ = sweep_rows(env, param)
            for r in rows or []:
                if is_final_value(final, param, r["value"]) and r["seed"] in by_seed:
                    compared += 1
                    equal += r["score"] == by_seed[r["seed"]]
    return equal, compared


def one_factor_summary():
    """{env: [(setting, mean score, seeds below the target, seeds)]} over every one-factor change measured:
    the entropy and value sweeps and the ablations. vf_coef = 0 is left out: it does not tune the critic, it
    removes it, and the value-function section treats it on its own."""
    out = {}
    for env in ENVS:
        final = ppo.load_hyperparameters(env)
        for param in [*SWEEPS, *ABLATIONS.get(env, {})]:
            for value, scores in sweep_scores(env, param).items():
                if param == "vf_coef" and value == 0.0:
                    continue
                setting = "final block" if is_final_value(final, param, value) else f"{param}={fmt_value(value)}"
                if setting not in [s[0] for s in out.get(env, [])]:  # each sweep repeats the final block
                    below = sum(x < TARGETS[env] for x in scores)
                    out.setdefault(env, []).append((setting, float(np.mean(scores)), below, len(scores)))
    return out


def sensitivity_table(report, summary):
    """One row per env: how far one-factor changes moved the mean score, relative to the target."""
    rows, spans = [], {}
    for env, settings in summary.items():
        target = TARGETS[env]
        low, high = min(settings, key=lambda s: s[1]), max(settings, key=lambda s: s[1])
        spans[env] = (high[1] - low[1]) / abs(target)
        rows.append([env, len(settings), f"{sum(s[1] >= target for s in settings)}/{len(settings)}",
                     f"{sum(s[2] == 0 for s in settings)}/{len(settings)}",
                     f"{low[1]:.2f} ({low[0]})", f"{high[1]:.2f} ({high[0]})", f"{100 * spans[env]:.0f}%"])
    report.table(["env", "one-factor settings", "mean at target", "every seed at target", "worst mean",
                  "best mean", "best - worst, % of abs(target)"], rows)
    return spans


def gaussian_std(entropy, dims):
    """The geometric-mean std of a diagonal Gaussian with this entropy: H = sum(log std) + d/2 log(2 pi e)."""
    return float(np.exp(entropy / dims - 0.5 * np.log(2 * np.pi * np.e)))


def policy_facts():
    """{env: facts} read from each committed model's training log: how stochastic the policy is at the
    start and the end (mean of the last 10 iterations), and how much of the return variance the critic explains."""
    import gymnasium as gym
    facts = {}
    for env in ENVS:
        metrics = load(f"learned_policy/{env}/metrics.csv")
        if metrics is None:
            continue
        probe = gym.make(env)
        space = probe.action_space
        probe.close()
        last = metrics[-10:]
        fact = {"entropy_start": metrics[0]["entropy"], "entropy_end": float(np.mean([m["entropy"] for m in last])),
                "ev_end": float(np.mean([m["explained_variance"] for m in last])),
                "ev_mean": float(np.mean([m["explained_variance"] for m in metrics]))}
        if isinstance(space, gym.spaces.Discrete):
            fact["max_entropy"] = float(np.log(space.n))
        else:
            dims = int(np.prod(space.shape))
            fact["std_start"] = gaussian_std(fact["entropy_start"], dims)
            fact["std_end"] = gaussian_std(fact["entropy_end"], dims)
        facts[env] = fact
    return facts


def policy_sentence(facts):
    """How stochastic each trained policy stayed, in words."""
    parts = []
    for env, f in facts.items():
        if "max_entropy" in f:
            parts.append(f"{env} {f['entropy_end']:.2f} nats, {100 * f['entropy_end'] / f['max_entropy']:.0f}% "
                         f"of the uniform policy's {f['max_entropy']:.2f}")
        else:
            parts.append(f"{env} {f['entropy_end']:.2f} nats, a geometric-mean action std of {f['std_end']:.3f} "
                         f"(it was {f['std_start']:.2f} in the first iteration)")
    return ("Entropy of the committed policies over their last 10 training iterations "
            "(`learned_policy/<env>/metrics.csv`): " + "; ".join(parts) + ".")


def episodes_to_target(env):
    """(iteration, env steps, episodes) when the committed model's rolling training mean first met the target."""
    first = first_reaching(load(f"learned_policy/{env}/metrics.csv") or [], TARGETS[env])
    return None if first is None else (first["iteration"], first["env_steps"], first["episodes"])


SENSITIVITY_READING = (
    "Reading: which env needed the most tuning depends on what is counted. By the width of the good region, "
    "LunarLander: it is the only env where a moderate change of one coefficient cost the target on some seeds "
    "or all. With an 8-d state, 4 actions, episodes of up to 1000 steps and a +-100 bonus at the very end, "
    "both the randomness kept in the policy and the weight of the critic decide whether the lander learns to "
    "touch down within the budget. By the number of configurations, CartPole, for another reason: with a 4-d "
    "state, 2 actions and a reward every step, nearly every configuration learns it, but its target sits at "
    "97.5% of the maximum under a stochastic evaluation, so tuning there bought reliability across 10 seeds, "
    "not learning. Reacher met its target with every configuration tried; with its 11-d state and continuous "
    "action, the score moved by a few tenths with scale and horizon choices (observation normalisation, gamma) "
    "and not with the loss coefficients, as long as the critic was trained."
)


def action_space_reading():
    """Discrete vs. continuous: the adaptations' measured worth, and the seed-to-seed consistency."""
    spreads = []
    for env in ENVS:
        bench = load_bench(env, "earlier")
        if bench:
            scores = [r["score"] for r in bench]
            spreads.append(f"{env} {np.std(scores):.2f} ({100 * np.std(scores) / abs(TARGETS[env]):.1f}% of "
                           "abs(target))")
    return (
        "Reading: the algorithm needed no adaptation; the policy head did. The clipped loss, GAE, the value "
        "target and the update loop are the same code for both action spaces, and none of the three scaling "
        "choices was needed to reach -7: removing any one of them leaves the score well above it, and only "
        "observation normalisation is worth more than the seed-to-seed spread (Reacher's 11 inputs mix the "
        "sines and cosines of two joint angles, the target's position, two angular velocities and the "
        "fingertip-to-target vector, on different scales). The horizon mattered "
        "more than any of them (gamma, above). Across 10 training seeds the std of the benchmark scores is "
        + ", ".join(spreads) + ": the continuous policy's results vary far less than LunarLander's (CartPole's "
        "are pressed against the 200 ceiling). Reacher's reward is dense and every episode has the same 50 "
        "steps, so there is no rare terminal event to catch, unlike LunarLander's landing."
    )


def value_reading(facts):
    """What the value sweep and the critics' explained variance say about the critic's importance."""
    ev = ", ".join(f"{env} {f['ev_mean']:.2f} over the whole run and {f['ev_end']:.2f} over the last 10 "
                   "iterations" for env, f in facts.items())
    untrained = []
    for env in ENVS:
        scores = sweep_scores(env, "vf_coef").get(0.0)
        if scores:
            untrained.append(f"{env} {np.mean(scores):.2f} (worst seed {min(scores):.2f}, target "
                             f"{TARGETS[env]:g})")
    return (
        "Reading: vf_coef = 0 is the informative value, because it leaves the critic at its random "
        "initialisation, so GAE runs on untrained values and the advantages are little more than normalised "
        "discounted returns: " + ("; ".join(untrained) if untrained else "not measured yet") + ". "
        "The fraction of the return targets' variance the committed models' critics explain "
        f"(`learned_policy/<env>/metrics.csv`): {ev}.\n\n" + VALUE_READING
    )


VALUE_READING = (
    "So the critic matters on all three envs, and its coefficient above zero matters only on LunarLander. "
    "Explained variance is not the measure of a critic's use: CartPole's critic explains little of its "
    "targets' variance, yet training without it falls far short of the target. A likely reason: even a "
    "critic that tracks little more than the level of the return as the policy improves, and bootstraps "
    "the value at the 200-step time limit instead of treating it as a crash, changes the advantages a great deal. "
    "LunarLander needs the most from its critic: its returns run over up to 1000 steps at gamma 0.999 and "
    "swing by hundreds of points with the landing or crash at the end, so without a baseline the advantage "
    "of an early action is buried in that noise. Reacher's targets are the easiest to fit (dense reward, "
    "gamma 0.95, an effective horizon of about 20 steps), and its untrained-critic runs are the only ones "
    "that still reach their target, though far below the final block. Why the coefficient's size matters "
    "so little: the actor and the critic are separate networks, and Adam divides each parameter's step by a "
    "running estimate of its own gradient's size, so a constant factor on the critic's loss cancels out (up "
    "to Adam's epsilon). It acts only through the gradient-norm clip (max_grad_norm 0.5), which is applied "
    "to both networks' gradients together, so a larger critic "
    "share of that norm shrinks the actor's step on that minibatch. That is the only channel by which 0.25, "
    "0.5 and 1.0 can differ, and LunarLander, with the largest value errors, is where they did."
)

ENTROPY_READING = (
    "Reading: no env needed an entropy bonus to reach its target (ent_coef = 0 reaches it on all three), and "
    "exploration mattered most on LunarLander, there as a cost, not a need. Its 4 actions start "
    "uniform and 16 envs run in parallel, so the policy's own randomness already finds the landing pad; "
    "a strong bonus keeps the policy from committing to the precise sequence of engine firings a soft landing "
    "takes, and every crash costs 100. CartPole is indifferent: its trained policy stays far from "
    "deterministic anyway (the entropy above), because balancing tolerates a wrong push now and then. "
    "Reacher is indifferent too, for another reason: for a Gaussian, the bonus adds a constant ent_coef per action "
    "dimension to the gradient of the log-std whatever the current std, while the policy-gradient term "
    "(with advantages normalised to unit scale per minibatch) and a reward that charges for every wasted "
    "movement pull the other way; from 0 to 0.05 the scores stayed within the seed-to-seed spread. "
    "Exploration in Reacher comes from the Gaussian's initial std instead, which the init_log_std ablation "
    "above measures: starting at std 1 instead of 0.37 reached the target later, at about the same final score."
)


def sample_reading(facts):
    """Why the envs need the samples they do, weighed against the measured episode counts."""
    firsts = {env: episodes_to_target(env) for env in ENVS}
    by_episodes = sorted((env for env in ENVS if firsts[env]), key=lambda env: firsts[env][2])
    counted = ", ".join(f"{env} {firsts[env][2]:,}" for env in by_episodes)
    reacher = facts.get("Reacher-v4", {})
    shrink = reacher["std_start"] / reacher["std_end"] if "std_end" in reacher else None
    return (
        "Counted in episodes instead (the committed models, one seed each), the order is " + counted + ". "
        "CartPole has the smallest problem on every axis: a 4-d state, two actions, a reward at every step "
        "and a policy that can stay far from deterministic (above), so a few hundred episodes suffice. "
        "LunarLander needs the most steps: its episodes run to 1000 steps, and the +-100 bonus for landing "
        "or crashing comes only at the end, so with gamma 0.999 the credit for a landing has to travel back "
        "over hundreds of steps, and the agent must first find out, by exploring, that touching down gently pays more than hovering. "
        "Reacher's reward is dense and its episodes short (exactly 50 steps), which keeps its step count "
        f"moderate, but it needs {'the most' if by_episodes[-1:] == ['Reacher-v4'] else 'many'} episodes: "
        "the policy has to place a continuous 2-d action precisely in an 11-d state"
        + (f" (and, over its training, shrinks its noise by a factor of {shrink:.0f})" if shrink else "")
        + ", and every episode is a fresh target position, so each one teaches only a little."
    )


def section_analysis(report, record):
    facts = policy_facts()
    report.add("## 2.7 Analysis",
               "Each answer rests on the experiments shown with it: the tuning record (all configurations tried), "
               "one-factor sweeps (3 training seeds per value, 100 evaluation episodes per seed) and the seed "
               "benchmarks. The sweeps ran around the blocks as they were at commit " + EARLIER_COMMIT + ", which "
               "trained for all their epochs and returned the last policy, on unpinned CPU code paths; the final "
               "blocks add the evaluation during training (eval_every, stop_score, epochs as a budget) and "
               "CartPole's block has 64x64 hidden layers instead of 128x128. So the sweeps compare settings with "
               "each other and with that earlier block, and their 'final block' rows are that block. The "
               "environments differ in: " +
               "; ".join(f"**{env}**: {facts}" for env, facts in ENV_FACTS.items()) + ". " + policy_sentence(facts)
               + " So the trained CartPole policy is still far from deterministic in the states it visits: many "
               "policies reach 200; the LunarLander policy is half-way to deterministic; the Reacher policy ends "
               "almost deterministic, as a reward that charges for distance at every step demands.")
    ent = sweep_figure_data("ent_coef")
    vf = sweep_figure_data("vf_coef")
    section_sensitivity(report, record)
    section_action_spaces(report, facts)
    section_sample_efficiency(report, facts)
    sweep_section(report, "Exploration vs. exploitation: the entropy coefficient", "ent_coef", ent,
                  ENTROPY_READING)
    sweep_section(report, "Value function importance: the value coefficient", "vf_coef", vf,
                  value_reading(facts))


def section_sensitivity(report, record):
    report.add("### Hyperparameter sensitivity")
    spread = tuning_spread(report, record)
    lines = [f"{env}: {ok} of {n} scored configurations reach the target (scores {lo:.2f} to {hi:.2f}, "
             f"median {med:.2f})" for env, (n, lo, med, hi, ok) in spread.items()]
    report.add("In the tuning record, " + "; ".join(lines) + ". The record mixes a wide random search "
               "(CartPole, where trials are cheap) with hand-picked steps, so the one-factor changes below "
               "are the fairer comparison: each changes one value of the final block (the entropy and value "
               "sweeps without vf_coef = 0, and the ablations of the continuous case), on training seeds 0-2 "
               "(answers/sweeps/; the commands are given with the figures and the ablation table below).")
    summary = one_factor_summary()
    if not summary:
        return
    spans = sensitivity_table(report, summary)
    order = sorted(spans, key=spans.get, reverse=True)
    below = {env: [f"{s[0]} ({s[2]}/{s[3]} seeds below)" for s in settings if s[2]]
             for env, settings in summary.items()}
    report.add(
        "Measured: relative to the size of its target, one-factor changes moved the mean score most on "
        f"{order[0]} ({100 * spans[order[0]]:.0f}% of abs(target)) and least on {order[-1]} "
        f"({100 * spans[order[-1]]:.0f}%); settings with a training seed below the target: "
        + "; ".join(f"{env}: {', '.join(below[env]) or 'none'}" for env in summary) + ". "
        + given_sentence(record.get("CartPole-v0", []), "CartPole-v0") + " The largest gain among the recorded "
        "Reacher configurations came from the horizon: " + gamma_sentence(record.get("Reacher-v4", [])))
    report.add(SENSITIVITY_READING)


def section_action_spaces(report, facts):
    report.add("### Discrete vs. continuous action spaces")
    report.add("The same trainer, loss and GAE serve both action spaces; what changes is the policy head and three "
               "details the continuous case needs: a Gaussian with a state-dependent mean and a learned, "
               "state-independent log-std (log-probabilities and entropies summed over the 2 action dimensions); "
               "the raw Gaussian sample is stored and only the env's copy is clipped to [-1, 1], so PPO's ratio "
               "uses the density the action was drawn from; and an evaluated model clips its own samples, because "
               "the grader's plain env does not. On top of these, the final Reacher block sets three scaling "
               "choices. Each row below removes one of them (LunarLander's observation normalisation is shown "
               "for comparison), on training seeds 0-2, made by `python sweeps.py --env <env> --param <name> "
               "--values <value> --seeds 0-2` with the row's name=value; the first row is the same seeds' "
               "runs of the block the sweeps ran, in its seed benchmark (`python bench_ppo.py --env <env> --seeds "
               "0-9` at commit %s). A run is fixed by its configuration and seed: of the sweeps' runs that repeat "
               "that block, %d of %d score exactly what the benchmark's run of the same seed scored."
               % (EARLIER_COMMIT, *final_block_repeats()))
    rows = ablation_rows(report)
    report.table(["env", "change from the final block", "mean score", "worst seed", "seeds",
                  "median env steps to target (seeds reaching it)"], rows)
    if rows:
        report.add(action_space_reading())


def section_sample_efficiency(report, facts):
    report.add("### Sample efficiency")
    rows, medians = [], {}
    for env in ENVS:
        bench = load_bench(env, "validation")
        if bench is None:
            continue
        s = summarize(bench)
        steps = [r["steps_to_target"] for r in bench if r["steps_to_target"] is not None]
        if steps:
            medians[env] = (s["steps_to_target_median"], len(steps), s["seeds"])
        first = episodes_to_target(env)
        rows.append([env, f"{np.median(steps):,.0f}" if steps else "never", f"{min(steps):,.0f}-{max(steps):,.0f}"
                     if steps else "-", f"{np.median([r['env_steps'] for r in bench]):,.0f}",
                     f"{s['train_s_median']:.1f}",
                     "never" if first is None else f"{first[1]:,} steps, {first[2]:,} episodes"])
    report.table(["env", "median env steps until the rolling 100-episode training mean reached the target",
                  "range over seeds", "env steps trained", "median training s",
                  "committed model (seed 42): target reached after"], rows)
    if medians:
        order = sorted(medians, key=lambda e: medians[e][0])
        report.add("Measured (`python bench_ppo.py --env <env>`, on each env's validation seeds, rolling mean of "
                   "the last 100 training episodes; the last column from `learned_policy/<env>/metrics.csv`, written by `python ppo.py --env "
                   "<env>` with the block's seed 42): ordered by env steps, " +
                   ", ".join(f"{env} {medians[env][0]:,.0f} (reached by {medians[env][1]}/{medians[env][2]} seeds)"
                             for env in order) + ". " + sample_reading(facts))


def sweep_section(report, title, param, data, interpretation):
    """A sweep's figure, its table, and what the numbers say, then how to read them."""
    report.add(f"### {title}")
    sweep_figure(report, param, SWEEPS[param], ENVS, f"fig_sweep_{param}.png",
                 f"{param} sweep, everything else as the final block.")
    summary_table(report, data, param)
    if data:
        report.add("Measured: " + "; ".join(sweep_sentence(env, by_value, param) for env, by_value in data.items())
                   + ".")
        report.add(interpretation)


def sweep_figure_data(param):
    """{env: {value: (mean score, worst seed, seeds)}} of a sweep, for the envs that have one."""
    out = {}
    for env in ENVS:
        for value, scores in sweep_scores(env, param).items():
            out.setdefault(env, {})[value] = (float(np.mean(scores)), float(np.min(scores)), len(scores))
    return out


def tuning_spread(report, record):
    fig, ax = plt.subplots(figsize=(8, 3.8))
    spread = {}
    for i, env in enumerate(ENVS):
        scores = [r["score_mean"] for r in record.get(env, []) if r["score_mean"] is not None]
        if not scores:
            continue
        target = TARGETS[env]
        # Scores relative to the target put the three reward scales on one axis.
        ratio = [s / abs(target) for s in scores]
        ax.scatter(np.full(len(ratio), i) + np.random.default_rng(i).uniform(-0.15, 0.15, len(ratio)), ratio,
                   alpha=0.6)
        spread[env] = (len(scores), min(scores), float(np.median(scores)), max(scores),
                       sum(s >= target for s in scores))
    ax.set_xticks(range(len(ENVS)), ENVS)
    ax.set(ylabel="trial score / |target|", title="every scored configuration in the tuning record")
    ax.axhline(1, color="gray", linestyle="--")
    ax.axhline(-1, color="gray", linestyle=":")
    ax.grid(alpha=0.3)
    report.figure(fig, "fig_tuning_spread.png", "Spread of evaluation scores across the configurations tried: "
                  "every scored trial of tuning_record in hyperparameters.yaml, run by the commands and on the "
                  "seeds given with the tables of 2.6 (figure and table below). Dashed: the "
                  "CartPole/LunarLander target (+1); dotted: the Reacher target (-1).", width=0.75)
    report.table(["env", "configs scored", "worst", "median", "best", "reaching the target"],
                 [[env, n, f"{lo:.2f}", f"{med:.2f}", f"{hi:.2f}", f"{ok}/{n}"]
                  for env, (n, lo, med, hi, ok) in spread.items()])
    return spread


def results_table():
    """The README's results table: the final blocks on their validation seeds, the tuning seeds apart."""
    lines = ["| env | target | validation seeds (out of sample) | mean, min | at target | median training time | "
             "tuning seeds (in sample): mean, min | at target |", "|---|---|---|---|---|---|---|---|"]
    for env in ENVS:
        cells = [VALIDATION_SEEDS[env]]
        for kind in ("validation", "tuning"):
            bench = load_bench(env, kind)
            if bench is None:
                cells += ["not measured yet", "", ""] if kind == "validation" else ["not measured yet", ""]
                continue
            s = summarize(bench)
            cells += [f"{s['score_mean']:.2f}, {s['score_min']:.2f}", f"{s['passed']}/{s['seeds']}"]
            cells += [f"{s['train_s_median']:.0f} s"] if kind == "validation" else []
        lines.append(f"| {env} | {TARGETS[env]:g} | " + " | ".join(cells) + " |")
    lines.append("")
    lines.append("Each score is the mean over 100 fresh evaluation episodes of one training seed, trained with "
                 "the final block; measured with `python bench_ppo.py --env <env>` (validation seeds, its default) "
                 "and on the candidate runs of answers/bench/candidates/ whose block is the final one (tuning "
                 "seeds), on 2 CPU cores, one training at a time; the table is written by `python make_report.py`.")
    return "\n".join(lines)


def update_readme(path=os.path.join(HERE, "README.md")):
    begin, end = "<!-- results:begin -->", "<!-- results:end -->"
    with open(path) as f:
        text = f.read()
    if begin not in text or end not in text:
        raise ValueError(f"{path} lacks the {begin} ... {end} markers")
    head, rest = text.split(begin, 1)
    tail = rest.split(end, 1)[1]
    with atomic_path(path) as tmp, open(tmp, "w") as f:
        f.write(head + begin + "\n" + results_table() + "\n" + end + tail)


def build_markdown():
    with open(ppo.DEFAULT_CONFIG) as f:
        config = yaml.safe_load(f)
    record = config.pop(ppo.RESULTS_KEY, {}) or {}
    report = Report()
    report.add("# Policy gradients: NPG and PPO, report",
               "Every figure and table below was made by `python make_report.py` from logs that the named "
               "commands wrote; `python reproduce.py` reruns the trainings. Machine: 2 CPU cores, no GPU.")
    section_npg(report)
    report.add("## 2.6 PPO: hyperparameters, final configurations, learning curves")
    for env in ENVS:
        section_ppo_env(report, env, config, record)
    section_analysis(report, record)
    return "\n".join(report.lines), report.widths


def main(argv=None):
    summary, details = __doc__.split("\n\n", 1)
    logs = [(", ".join(path for path in made if path.endswith(".csv")), "python " + command)
            for steps in plan.STEPS.values() for command, made in steps
            if any(path.endswith(".csv") for path in made)] + list(OTHER_LOGS.items())
    details += "\nLogs read, each with what writes it:\n" + "\n".join(f"  {made}\n      {by}" for made, by in logs)
    parser = argparse.ArgumentParser(description=summary, epilog=details, formatter_class=HelpFormatter)
    parser.parse_args(argv)
    text, widths = build_markdown()
    md_path = os.path.join(ANSWERS, "answers.md")
    with atomic_path(md_path) as tmp, open(tmp, "w") as f:
        f.write(text)
    write_pdf(text, os.path.join(ANSWERS, "answers.pdf"), widths)
    update_readme()
    print(f"wrote {rel(md_path)}, answers/answers.pdf and the results table of README.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())

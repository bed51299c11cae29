"""Layer 3, figures: the report's PNGs, drawn from the logs (report.load) and the facts
(report.facts). `draw(facts, logs, folder)` writes them all, under the names the template gives
them; the PDF sets each at its width in WIDTHS.
"""
import os

import matplotlib.ticker
import numpy as np

from common import plt, save_figure
from plan import NPG_SEEDS, ONE_FACTOR_SWEEPS, PPO_ENVS, TARGETS

NPG = "fig_npg.png"
SPREAD = "fig_tuning_spread.png"
# A figure's width in the PDF, as a fraction of the text width (the rest: the whole width).
WIDTHS = {SPREAD: 0.75, **{f"fig_curve_{env}.png": 0.65 for env in PPO_ENVS}}


def npg_figure(npg):
    """The default run (left) and the runs over seeds, mean, +- 1 std and min-max (right)."""
    rewards, runs = npg.rewards, npg.runs
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
    left.plot(range(len(rewards)), rewards, marker="o")
    left.set(title=f"default seed {npg.defaults['seed']}", xlabel="iteration t",
             ylabel=r"mean total reward of $\pi_{\theta_t}$")
    t = np.arange(runs.shape[1])
    mean, std = runs.mean(0), runs.std(0)
    right.plot(t, mean, color="C1", label=f"mean of {len(runs)} seeds")
    right.fill_between(t, mean - std, mean + std, color="C1", alpha=0.3, label="+- 1 std")
    right.fill_between(t, runs.min(0), runs.max(0), color="C1", alpha=0.1, label="min-max")
    right.set(title=f"seeds {NPG_SEEDS}", xlabel="iteration t")
    for ax in (left, right):
        ax.axhline(npg.target, color="gray", linestyle="--")
        ax.xaxis.set_major_locator(matplotlib.ticker.MaxNLocator(integer=True))
        ax.grid(alpha=0.3)
    right.legend(loc="lower right")
    return fig


def curve_figure(env, metrics, seed, window):
    """The committed model's rolling training mean, iteration by iteration."""
    fig, ax = plt.subplots(figsize=(7, 3.6))
    ax.plot([m["iteration"] for m in metrics], [m["mean_return"] for m in metrics])
    ax.axhline(TARGETS[env], color="gray", linestyle="--", label=f"target {TARGETS[env]:g}")
    ax.set(title=f"PPO on {env}, final configuration, seed {seed}", xlabel="training iteration",
           ylabel=f"average reward (last {window} episodes)")
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right")
    return fig


def spread_figure(record):
    """Every scored trial of the tuning record, relative to abs(target), one column an env."""
    fig, ax = plt.subplots(figsize=(8, 3.8))
    for i, env in enumerate(PPO_ENVS):
        # Scores relative to the target put the three reward scales on one axis.
        ratio = [r["score_mean"] / abs(TARGETS[env]) for r in record.get(env, []) if r["score_mean"] is not None]
        ax.scatter(np.full(len(ratio), i) + np.random.default_rng(i).uniform(-0.15, 0.15, len(ratio)), ratio,
                   alpha=0.6)
    ax.set_xticks(range(len(PPO_ENVS)), PPO_ENVS)
    ax.set(ylabel="trial score / |target|", title="every scored configuration in the tuning record")
    ax.axhline(1, color="gray", linestyle="--")  # the target of a positive-reward env
    ax.axhline(-1, color="gray", linestyle=":")  # of a negative one
    ax.grid(alpha=0.3)
    return fig


def sweep_figure(param, envs, sweeps, episodes):
    """Per env: evaluation score per seed and value (top), mean learning curve per value (bottom)."""
    fig, axes = plt.subplots(2, len(PPO_ENVS), figsize=(4.2 * len(PPO_ENVS), 7), squeeze=False)
    for col, env in enumerate(PPO_ENVS):
        values, (top, bottom) = envs[env].sweeps[param].values, axes[:, col]
        for i, value in enumerate(values):
            top.scatter([i] * len(value.scores), value.scores, color="C0", alpha=0.6)
        top.plot(range(len(values)), [v.mean for v in values], color="C1", marker="s", label="mean over seeds")
        top.axhline(TARGETS[env], color="gray", linestyle="--", label="target")
        top.set_xticks(range(len(values)), [f"{v.value:g}" if isinstance(v.value, float) else v.value for v in values])
        top.set(title=env, xlabel=param, ylabel=f"evaluation score ({episodes} episodes)" if col == 0 else None)
        top.grid(alpha=0.3)
        for i, value in enumerate(v.value for v in values):
            runs = {}  # seed -> (env steps, rolling training return) per iteration
            for c in sweeps[env, param][1]:
                if c["value"] == value:
                    runs.setdefault(c["seed"], []).append((c["env_steps"], c["mean_return"]))
            length = min(len(r) for r in runs.values())
            mean = np.nanmean([[m for _, m in r[:length]] for r in runs.values()], axis=0)
            bottom.plot([s for s, _ in next(iter(runs.values()))[:length]], mean, color=f"C{i}",
                        label=f"{param}={value:g}" if isinstance(value, float) else value)
        bottom.axhline(TARGETS[env], color="gray", linestyle="--")
        bottom.set(xlabel="env steps", ylabel="training return (mean of seeds)" if col == 0 else None)
        bottom.grid(alpha=0.3)
        bottom.legend(fontsize=8)
    axes[0, 0].legend(fontsize=8)
    fig.tight_layout()
    return fig


def draw(facts, logs, folder):
    """Write every figure of the report into folder; {file name: width in the PDF}."""
    figures = {NPG: npg_figure(facts.npg)}
    for env, e in facts.envs.items():
        figures[f"fig_curve_{env}.png"] = curve_figure(env, logs.metrics[env], e.seed, facts.window)
    figures[SPREAD] = spread_figure(logs.record)
    for param in ONE_FACTOR_SWEEPS:
        figures[f"fig_sweep_{param}.png"] = sweep_figure(param, facts.envs, logs.sweeps, facts.episodes)
    for name, fig in figures.items():
        save_figure(fig, os.path.join(folder, name))
    return {name: WIDTHS.get(name, 1.0) for name in figures}

"""Layer 2, facts: the numbers the report states, computed from the logs of report.load.

`compute(logs)` returns one `Facts`, of typed records holding numbers (and the rows and names
they come from); no wording. Which env ranks first on a measure is a fact here; what that means
is a sentence of the template, under a claim.
"""
import itertools
from typing import NamedTuple, Optional

import numpy as np

import plan
from common import changes_from_block, failure_upper_bound, first_above, first_reaching, parse_seeds, value_label
from report.load import METRICS, NPG_CURVE, NPG_SEEDS

LAST = 10  # a training log's last iterations, over which the trained policy is described
CONFIDENCE = 0.95  # of the upper bound on a failure rate shown with each pass count


class Npg(NamedTuple):
    env: str
    target: float
    defaults: dict  # train_npg.py's flags
    iterations: list
    rewards: list  # the default run's mean reward per iteration
    runs: np.ndarray  # seeds x iterations, the runs over the plan's seeds
    first_default: Optional[int]  # the default run's first iteration above the target
    reached: list  # the first iteration above the target of each seed that gets there
    median_first: Optional[float]  # over all seeds, one that never gets there counting as latest
    finals: list
    finals_mean: float
    curve_log: str = NPG_CURVE
    seeds_log: str = NPG_SEEDS


class Bench(NamedTuple):
    """A block's runs over seeds: pass counts against the handout's target (>=) and the grader's threshold (>)."""
    rows: list
    target: float
    threshold: float
    seeds: int
    passed: int
    passed_bound: float  # upper confidence bound on the failure rate, at CONFIDENCE
    grader_passed: int
    grader_bound: float
    score_mean: float
    score_min: float
    score_max: float
    train_s_median: float
    env_steps_median: float
    steps_to_target: list  # of the seeds whose rolling training mean reached the target
    steps_median: Optional[float]


class Value(NamedTuple):
    """One value of a sweep, or one setting of the one-factor changes."""
    param: Optional[str]
    value: object
    label: str
    scores: list
    steps: list  # env steps to target, of the runs that reached it
    mean: float
    worst: float
    below: int  # seeds below the target
    at_target: bool  # the mean is
    steps_median: Optional[float]
    effect: float = 0.0  # distance of the mean from the block's (ablations)


class Sweep(NamedTuple):
    values: list  # Value per value tried, numbers in increasing order
    best: Value
    worst: Value
    at_target: list  # the values whose mean reaches the target
    span: float  # best mean - worst mean, over abs(target)
    block_value: object  # the value of the block the sweep ran


class Sensitivity(NamedTuple):
    settings: list  # every one-factor setting (Value) but the untrained critic, the block once
    at_target: int
    every_seed: int  # settings with no seed below the target
    low: Value
    high: Value
    span: float


class Gain(NamedTuple):
    param: str
    seeds: int
    gain: float
    worse: dict
    better: dict


class Env(NamedTuple):
    name: str
    target: float
    space: dict  # plan.ENV_DEFINITIONS
    block: dict
    settings: dict  # the block, ppo.train's defaults where it leaves a value out
    seed: int
    metrics_log: str
    validation: Bench
    tuning: Optional[Bench]  # the candidate runs of the final block
    tuning_names: list
    first: Optional[dict]  # a first final block's benchmark: rows, seeds, failed, settings, was, now, files
    record: list  # the tuning record's rows, each with its changes from the final block
    best: Optional[dict]
    higher: list  # the trials scoring above the final block's (tuning, else validation) mean
    given: list  # the hand-picked trials that were scored
    policy: dict  # entropy, its share kept, std (Gaussian), explained variance
    first_target: Optional[dict]  # the committed model's first iteration at the target
    episode_length: float
    max_return: Optional[float]
    sweep_block: dict  # the block the sweeps ran, defaults filled in
    sweep_changes: dict  # the final block's values where it differs from that block
    sweep_had: dict  # and that block's
    sweeps: dict  # param -> Sweep
    spread: Optional[dict]  # the tuning record's scored trials: scored, worst, median, best, at_target
    sensitivity: Sensitivity
    ablations: list  # Value: the block the sweeps ran (first), then each ablation
    gain: Optional[Gain]
    moved: list  # the ablations and the gain that moved the score beyond the seed-to-seed spread
    coefficient_range: float  # the widest spread of means over a loss-coefficient sweep, critic trained
    scaling_choices: int  # ablated settings the final block sets otherwise than the default
    earlier: dict  # benchmark of the block the sweeps ran: mean, std, seeds, share (std / abs(target))
    critic_matters: bool  # the untrained critic scores below every trained one
    critic_drop: float  # the block's mean less the untrained critic's, over abs(target)
    sweep_blocks: int  # distinct blocks among the env's sweeps


class Facts(NamedTuple):
    episodes: int
    window: int
    last: int
    confidence: float
    tuning_seeds: int
    sweep_seeds: str
    seeds_per_value: list
    npg: Npg
    envs: dict
    repeats: dict  # the sweeps' runs of their block that score what the benchmark's run scored: equal, compared
    by_span: list  # the envs, by how far one-factor changes moved the mean, most first
    by_entropy_span: list
    by_ev: list  # by the explained variance of the committed critic, least first
    by_critic_drop: list
    by_steps: list  # by median env steps to target (validation), fewest first
    by_episodes: list  # by the committed model's episodes to target
    most_configs: str
    narrowest: str  # fewest one-factor settings with every seed at the target
    mean_below: list  # envs where a one-factor setting brings the mean below the target
    widest_discrete: str  # the discrete env of the widest seed-to-seed spread
    weight_matters: list  # envs where a critic weight above zero has a seed below the target
    untrained_reaching: list
    searched: list  # envs with a random search in the record
    cheapest: str  # the env of the cheapest trials


def seed_range(seeds):
    """Seeds as plan.py spells them: '0-2' for a run of three or more, else '1,4,5'."""
    seeds = sorted(set(seeds))
    if len(seeds) > 2 and seeds == list(range(seeds[0], seeds[-1] + 1)):
        return f"{seeds[0]}-{seeds[-1]}"
    return ",".join(map(str, seeds))


def median(values):
    return float(np.median(values)) if len(values) else None


def gaussian_std(entropy, dims):
    """The geometric-mean std of a diagonal Gaussian with this entropy: H = sum(log std) + d/2 log(2 pi e)."""
    return float(np.exp(entropy / dims - 0.5 * np.log(2 * np.pi * np.e)))


def npg_facts(logs):
    rewards = [row["mean_reward"] for row in logs.npg_curve]
    by_seed = {}
    for row in logs.npg_seeds:
        by_seed.setdefault(row["seed"], []).append(row["mean_reward"])
    runs = np.array([by_seed[seed] for seed in sorted(by_seed)])
    firsts = [first_above(run, plan.NPG_TARGET) for run in runs]
    latest = float(np.median([runs.shape[1] if t is None else t for t in firsts]))
    return Npg(logs.npg_env, plan.NPG_TARGET, logs.npg_defaults, [row["iteration"] for row in logs.npg_curve],
               rewards, runs,
               first_above(rewards, plan.NPG_TARGET), [t for t in firsts if t is not None],
               None if latest >= runs.shape[1] else latest, list(runs[:, -1]), float(runs[:, -1].mean()))


def bench(rows, env):
    scores, target, threshold = [r["score"] for r in rows], plan.TARGETS[env], plan.GRADER_THRESHOLDS[env]
    passed, grader_passed = sum(s >= target for s in scores), sum(s > threshold for s in scores)
    steps = [r["steps_to_target"] for r in rows if r["steps_to_target"] is not None]
    bound = lambda failed: failure_upper_bound(failed, len(rows), CONFIDENCE)  # noqa: E731
    return Bench(rows, target, threshold, len(rows), passed, bound(len(rows) - passed),
                 grader_passed, bound(len(rows) - grader_passed),
                 float(np.mean(scores)), min(scores), max(scores), median([r["train_s"] for r in rows]),
                 median([r["env_steps"] for r in rows]), steps, median(steps))


def value_facts(env, param, value, scores, steps, label=None):
    target = plan.TARGETS[env]
    if label is None:
        label = f"{param}={value:g}" if isinstance(value, float) else f"{param}={value}"
    return Value(param, value, label, scores, steps, float(np.mean(scores)), min(scores),
                 sum(s < target for s in scores), bool(np.mean(scores) >= target), median(steps))


def sweep_facts(env, param, rows, block, defaults):
    values = list(dict.fromkeys(r["value"] for r in rows))
    values = sorted(values) if all(isinstance(v, float) for v in values) else values
    found = [value_facts(env, param, v, [r["score"] for r in rows if r["value"] == v],
                         [r["steps_to_target"] for r in rows if r["value"] == v and r["steps_to_target"] is not None])
             for v in values]
    ranked = sorted(found, key=lambda v: v.mean, reverse=True)
    return Sweep(found, ranked[0], ranked[-1], [v.value for v in found if v.at_target],
                 (ranked[0].mean - ranked[-1].mean) / abs(plan.TARGETS[env]),
                 value_label(block.get(param, defaults.get(param))))


def one_value_gain(rows, defaults):
    """The largest difference of mean score between two scored trials of the record whose configs
    differ in one value and that ran as many seeds (so the same ones); the untrained critic aside."""
    best = None
    for a, b in itertools.combinations([r for r in rows if r["scores"] and r["config"]], 2):
        diff = changes_from_block(a["config"], b["config"], defaults)
        if len(a["scores"]) != len(b["scores"]) or len(diff) != 1:
            continue
        param = next(iter(diff))
        if param == "vf_coef" and 0 in (r["config"].get(param, defaults.get(param)) for r in (a, b)):
            continue
        worse, better = sorted((a, b), key=lambda r: np.mean(r["scores"]))
        gain = float(np.mean(better["scores"]) - np.mean(worse["scores"]))
        if best is None or gain > best.gain:
            best = Gain(param, len(a["scores"]), gain, *({"trial": r["trial"], "mean": float(np.mean(r["scores"])),
                                                         "value": r["config"].get(param, defaults.get(param)),
                                                         "worst": min(r["scores"])} for r in (worse, better)))
    return best


def policy_facts(metrics, space):
    """How stochastic the committed policy is at the end (mean of the last LAST iterations) against
    its start, and how much of the return variance its critic explains."""
    last = metrics[-LAST:]
    fact = {"entropy_end": float(np.mean([m["entropy"] for m in last])),
            "ev_end": float(np.mean([m["explained_variance"] for m in last])),
            "ev_mean": float(np.mean([m["explained_variance"] for m in metrics]))}
    if "actions" in space:  # the share kept of the uniform policy's entropy
        fact["max_entropy"] = float(np.log(space["actions"]))
        fact["kept"] = fact["entropy_end"] / fact["max_entropy"]
    else:  # of the first iteration's std
        fact["std_start"] = gaussian_std(metrics[0]["entropy"], space["action_dims"])
        fact["std_end"] = gaussian_std(fact["entropy_end"], space["action_dims"])
        fact["kept"] = fact["std_end"] / fact["std_start"]
        fact["shrink"] = 1 / fact["kept"]
    return fact


def without_seed(block):
    return {k: v for k, v in (block or {}).items() if k != "seed"}


def first_block_facts(logs, env):
    """A first final block's runs on validation seeds, and how it differs from the final block."""
    first, rows = logs.first_blocks[env]
    block, defaults = logs.blocks[env], logs.train_defaults
    failed = [r["seed"] for r in rows if r["score"] < plan.TARGETS[env]]
    return {"rows": rows, "seeds": plan.FIRST_BLOCKS[env], "failed": failed[0] if failed else None,
            "settings": {**defaults, **first}, "was": changes_from_block(first, block, defaults),
            "now": changes_from_block(block, first, defaults), "log": plan.FIRST_BLOCK.format(env=env, ext="csv"),
            "block_file": plan.FIRST_BLOCK.format(env=env, ext="yaml")}


def sensitivity_facts(env, sweeps):
    """Every one-factor setting once (each sweep repeats its block); vf_coef 0 removes the critic, not tunes it."""
    settings = []
    for param, sweep in sweeps.items():
        for v in sweep.values:
            block_setting = v.value == sweep.block_value
            if param == "vf_coef" and v.value == 0 or block_setting and any(s.label == "final block" for s in settings):
                continue
            settings.append(v._replace(label="final block") if block_setting else v)
    low, high = min(settings, key=lambda s: s.mean), max(settings, key=lambda s: s.mean)
    return Sensitivity(settings, sum(s.at_target for s in settings), sum(s.below == 0 for s in settings), low, high,
                       (high.mean - low.mean) / abs(plan.TARGETS[env]))


def ablation_facts(logs, env, sweeps):
    """The block the sweeps ran, on the seeds of env's ablations (its benchmark's runs), then each ablation."""
    if env not in plan.ABLATIONS:
        return []
    seeds = {r["seed"] for param in plan.ABLATIONS[env] for r in logs.sweeps[env, param][0]}
    runs = [r for r in logs.earlier[env] if r["seed"] in seeds]
    block = value_facts(env, None, None, [r["score"] for r in runs],
                        [r["steps_to_target"] for r in runs if r["steps_to_target"] is not None],
                        "none (the block the sweeps ran)")
    return [block] + [v._replace(label=f"{param}={v.value}", effect=abs(v.mean - block.mean))
                      for param in plan.ABLATIONS[env] for v in sweeps[param].values]


def env_facts(logs, env):
    block, defaults, target, space = logs.blocks[env], logs.train_defaults, plan.TARGETS[env], plan.ENV_DEFINITIONS[env]
    names = [name for name, (candidate, _) in logs.candidates.items()
             if plan.CANDIDATE_RUNS[name][0] == env and without_seed(candidate) == without_seed(block)]
    validation = bench(logs.validation[env], env)
    tuning = bench([row for name in names for row in logs.candidates[name][1]], env) if names else None
    record = [{**r, "changes": None if r["config"] is None else changes_from_block(r["config"], block, defaults)}
              for r in logs.record.get(env, [])]
    scored = [r for r in record if r["score_mean"] is not None]
    blocks = [swept for (e, _), (_, _, swept) in logs.sweeps.items() if e == env]
    sweeps = {param: sweep_facts(env, param, rows, swept, defaults)
              for (e, param), (rows, _, swept) in logs.sweeps.items() if e == env}
    earlier = [r["score"] for r in logs.earlier[env]]
    noise = float(np.std(earlier))
    ablations = ablation_facts(logs, env, sweeps)
    gain = one_value_gain(logs.record.get(env, []), defaults)
    vf = sweeps["vf_coef"]
    own = next((v.mean for v in vf.values if v.value == vf.block_value), vf.best.mean)
    metrics = logs.metrics[env]
    return Env(
        name=env, target=target, space=space, block=block, settings={**defaults, **block},
        seed=block.get("seed", defaults["seed"]), metrics_log=METRICS.format(env=env),
        validation=validation, tuning=tuning, tuning_names=names,
        first=first_block_facts(logs, env) if env in logs.first_blocks else None,
        record=record, best=max(scored, key=lambda r: r["score_mean"], default=None),
        higher=[r for r in scored if r["score_mean"] > (tuning or validation).score_mean],
        given=[r for r in scored if r["source"] == "given"],
        policy=policy_facts(metrics, space), first_target=first_reaching(metrics, target),
        episode_length=metrics[-1]["env_steps"] / metrics[-1]["episodes"],
        max_return=space["max_steps"] * space["step_reward"] if "step_reward" in space else None,
        sweep_block={**defaults, **blocks[0]}, sweep_changes=changes_from_block(block, blocks[0], defaults),
        sweep_had=changes_from_block(blocks[0], block, defaults), sweep_blocks=len({repr(b) for b in blocks}),
        sweeps=sweeps, sensitivity=sensitivity_facts(env, sweeps), ablations=ablations, gain=gain,
        spread={"scored": len(scored), "worst": min(r["score_mean"] for r in scored),
                "median": median([r["score_mean"] for r in scored]), "best": max(r["score_mean"] for r in scored),
                "at_target": sum(r["score_mean"] >= target for r in scored)} if scored else None,
        moved=[{"param": a.param, "effect": a.effect} for a in ablations[1:] if a.effect > noise]
        + ([{"param": gain.param, "effect": gain.gain}] if gain and gain.gain > noise else []),
        coefficient_range=max(max(m) - min(m) for m in ([v.mean for v in sweeps["ent_coef"].values],
                                                        [v.mean for v in vf.values if v.value != 0])),
        scaling_choices=sum(block.get(a.param, defaults[a.param]) != defaults[a.param] for a in ablations[1:]),
        earlier={"mean": float(np.mean(earlier)), "std": noise, "seeds": len(earlier), "share": noise / abs(target)},
        critic_matters=vf.values[0].mean < min(v.mean for v in vf.values[1:]),
        critic_drop=(own - vf.values[0].mean) / abs(target))


def compute(logs):
    """Every fact of the report, from the logs."""
    envs = {env: env_facts(logs, env) for env in plan.PPO_ENVS}
    equal = compared = 0
    for (env, param), (rows, _, _) in logs.sweeps.items():
        by_seed = {r["seed"]: r["score"] for r in logs.earlier[env]}
        for r in rows:
            if r["value"] == envs[env].sweeps[param].block_value and r["seed"] in by_seed:
                compared += 1
                equal += r["score"] == by_seed[r["seed"]]
    seeds = sorted({r["seed"] for rows, _, _ in logs.sweeps.values() for r in rows})
    ranked = lambda key, reverse=False: sorted(envs, key=lambda env: key(envs[env]), reverse=reverse)  # noqa: E731
    times = {env: median([r["train_s_median"] for r in logs.record.get(env, []) if r["train_s_median"] is not None])
             for env in envs}
    return Facts(
        logs.eval_episodes, logs.window, LAST, CONFIDENCE, len(parse_seeds(plan.TUNING_SEEDS)), seed_range(seeds),
        sorted({len(v.scores) for e in envs.values() for s in e.sweeps.values() for v in s.values}),
        npg_facts(logs), envs, {"equal": equal, "compared": compared},
        ranked(lambda e: e.sensitivity.span, True), ranked(lambda e: e.sweeps["ent_coef"].span, True),
        ranked(lambda e: e.policy["ev_mean"]), ranked(lambda e: e.critic_drop, True),
        [env for env in ranked(lambda e: e.validation.steps_median or np.inf) if envs[env].validation.steps_to_target],
        [env for env in ranked(lambda e: e.first_target["episodes"] if e.first_target else np.inf)
         if envs[env].first_target],
        max(envs, key=lambda env: len(envs[env].record)),
        min(envs, key=lambda env: envs[env].sensitivity.every_seed / len(envs[env].sensitivity.settings)),
        [env for env, e in envs.items() if e.sensitivity.at_target < len(e.sensitivity.settings)],
        max((env for env in envs if "actions" in envs[env].space), key=lambda env: envs[env].earlier["share"]),
        [env for env, e in envs.items() if any(v.below for v in e.sweeps["vf_coef"].values[1:])],
        [env for env, e in envs.items() if e.sweeps["vf_coef"].values[0].at_target],
        [env for env in envs if any(r["source"] == "search" for r in logs.record.get(env, []))],
        min((env for env in times if times[env] is not None), key=times.get))

"""Layer 2, facts: the numbers the report states, computed from the logs of report.load.

`compute(logs)` returns one `Facts`, of typed records holding numbers (and the rows and names
they come from); no wording. Which env ranks first on a measure is a fact here; what that means
is a sentence of the template, under a claim.
"""
import itertools
from collections import namedtuple

import numpy as np

import plan
from common import changes_from_block, failure_upper_bound, first_above, first_reaching, parse_seeds, value_label
from report.load import METRICS, NPG_CURVE, NPG_SEEDS

LAST = 10  # a training log's last iterations, over which the trained policy is described
CONFIDENCE = 0.95  # of the upper bound on a failure rate shown with each pass count

# The default run (rewards per iteration, its first iteration above the target) and the runs over the
# plan's seeds (seeds x iterations): the first iteration above the target of each seed that gets there,
# their median over all seeds (one that never gets there counting as the latest), the final rewards.
Npg = namedtuple("Npg", "env target defaults iterations rewards runs first_default reached median_first "
                 "finals finals_mean curve_log seeds_log", defaults=(NPG_CURVE, NPG_SEEDS))
# A block's runs over seeds: the seeds reaching the handout's target (>=) and the grader's threshold (>),
# each with an upper bound at CONFIDENCE on the failure rate; the env steps to target of the seeds whose
# rolling training mean reached it; the CPU seconds' median and how many trainings ran at once (`jobs`),
# where the log records them (None and [] where it does not).
Bench = namedtuple("Bench", "rows target threshold seeds passed passed_bound grader_passed grader_bound "
                   "score_mean score_min score_max train_s_median env_steps_median steps_to_target steps_median "
                   "train_cpu_s_median jobs")
# One value of a sweep, or one setting of the one-factor changes: `steps` to target of the runs that
# reached it, `below` the seeds below the target, `effect` the distance of the mean from the block's.
Value = namedtuple("Value", "param value label scores steps mean worst below at_target steps_median effect",
                   defaults=(0.0,))
# `values` in increasing order where they are numbers; `span` is best mean - worst mean over abs(target).
Sweep = namedtuple("Sweep", "values best worst at_target span block_value")
# Every one-factor setting but the untrained critic, the block once; `every_seed` counts the settings
# with no seed below the target.
Sensitivity = namedtuple("Sensitivity", "settings at_target every_seed low high span")
Gain = namedtuple("Gain", "param seeds gain worse better")
# An env's facts. `first`: a first final block's benchmark; `record`: the tuning record's rows with their
# changes from the final block; `higher`: the trials above the final block's mean (tuning, else
# validation); `moved`: the ablations and the gain beyond the seed-to-seed spread; `earlier`: the
# benchmark of the block the sweeps ran; `critic_drop`: the block's mean less the untrained critic's,
# over abs(target); `coefficient_range`: the widest spread of means over a loss-coefficient sweep.
Env = namedtuple("Env", "name target space block settings seed metrics_log validation tuning tuning_names "
                 "first record best higher given policy first_target episode_length max_return sweep_block "
                 "sweep_changes sweep_had sweep_blocks sweeps spread sensitivity ablations gain moved "
                 "coefficient_range scaling_choices earlier critic_matters critic_drop")
# The envs ranked (`by_...`: spans and the critic's drop most first, explained variance least first, steps
# and episodes to target fewest first), and the env (or envs) that a claim of the template names.
Facts = namedtuple("Facts", "episodes window last confidence tuning_seeds sweep_seeds seeds_per_value npg "
                   "envs repeats by_span by_entropy_span by_ev by_critic_drop by_steps by_episodes "
                   "most_configs narrowest mean_below widest_discrete weight_matters untrained_reaching "
                   "searched cheapest")


def seed_range(seeds):
    """Seeds as plan.py spells them: '0-2' for a run of three or more, else '1,4,5'."""
    seeds = sorted(set(seeds))
    run = len(seeds) > 2 and seeds == list(range(seeds[0], seeds[-1] + 1))
    return f"{seeds[0]}-{seeds[-1]}" if run else ",".join(map(str, seeds))


def median(values):
    return float(np.median(values)) if len(values) else None


def gaussian_std(entropy, dims):
    """The geometric-mean std of a diagonal Gaussian with this entropy: H = sum(log std) + d/2 log(2 pi e)."""
    return float(np.exp(entropy / dims - 0.5 * np.log(2 * np.pi * np.e)))


def reached(rows):
    return [r["steps_to_target"] for r in rows if r["steps_to_target"] is not None]


def npg_facts(logs):
    rewards, target = [row["mean_reward"] for row in logs.npg_curve], plan.NPG_TARGET
    seeds = sorted({row["seed"] for row in logs.npg_seeds})
    runs = np.array([[row["mean_reward"] for row in logs.npg_seeds if row["seed"] == seed] for seed in seeds])
    firsts = [first_above(run, target) for run in runs]
    latest = float(np.median([runs.shape[1] if t is None else t for t in firsts]))
    return Npg(logs.npg_env, target, logs.npg_defaults, [row["iteration"] for row in logs.npg_curve], rewards,
               runs, first_above(rewards, target), [t for t in firsts if t is not None],
               None if latest >= runs.shape[1] else latest, list(runs[:, -1]), float(runs[:, -1].mean()))


def bench(rows, env):
    scores, n = [r["score"] for r in rows], len(rows)
    target, threshold = plan.TARGETS[env], plan.GRADER_THRESHOLDS[env]
    passed, grader_passed = sum(s >= target for s in scores), sum(s > threshold for s in scores)
    steps = reached(rows)
    return Bench(rows, target, threshold, n, passed, failure_upper_bound(n - passed, n, CONFIDENCE),
                 grader_passed, failure_upper_bound(n - grader_passed, n, CONFIDENCE),
                 float(np.mean(scores)), min(scores), max(scores), median([r["train_s"] for r in rows]),
                 median([r["env_steps"] for r in rows]), steps, median(steps),
                 median([r["train_cpu_s"] for r in rows]) if all("train_cpu_s" in r for r in rows) else None,
                 sorted({r["jobs"] for r in rows if "jobs" in r}))


def value_facts(env, param, value, rows, label=None):
    scores, steps, target = [r["score"] for r in rows], reached(rows), plan.TARGETS[env]
    if label is None:
        label = f"{param}={value:g}" if isinstance(value, float) else f"{param}={value}"
    return Value(param, value, label, scores, steps, float(np.mean(scores)), min(scores),
                 sum(s < target for s in scores), bool(np.mean(scores) >= target), median(steps))


def sweep_facts(env, param, rows, block, defaults):
    values = list(dict.fromkeys(r["value"] for r in rows))
    values = sorted(values) if all(isinstance(v, float) for v in values) else values
    found = [value_facts(env, param, v, [r for r in rows if r["value"] == v]) for v in values]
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
    end = float(np.mean([m["entropy"] for m in metrics[-LAST:]]))
    fact = {"entropy_end": end, "ev_end": float(np.mean([m["explained_variance"] for m in metrics[-LAST:]])),
            "ev_mean": float(np.mean([m["explained_variance"] for m in metrics]))}
    if "actions" in space:  # the share kept of the uniform policy's entropy
        uniform = float(np.log(space["actions"]))
        return {**fact, "max_entropy": uniform, "kept": end / uniform}
    # of the first iteration's std
    start, end = (gaussian_std(entropy, space["action_dims"]) for entropy in (metrics[0]["entropy"], end))
    return {**fact, "std_start": start, "std_end": end, "kept": end / start, "shrink": start / end}


def first_block_facts(logs, env):
    """A first final block's runs on validation seeds, and how it differs from the final block."""
    (first, rows), block, defaults = logs.first_blocks[env], logs.blocks[env], logs.train_defaults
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
    block = value_facts(env, None, None, [r for r in logs.earlier[env] if r["seed"] in seeds],
                        "none (the block the sweeps ran)")
    return [block] + [v._replace(label=f"{param}={v.value}", effect=abs(v.mean - block.mean))
                      for param in plan.ABLATIONS[env] for v in sweeps[param].values]


def env_facts(logs, env):
    block, defaults, target, space = logs.blocks[env], logs.train_defaults, plan.TARGETS[env], plan.ENV_DEFINITIONS[env]
    without_seed = lambda b: {k: v for k, v in (b or {}).items() if k != "seed"}  # noqa: E731
    names = [name for name, (candidate, _) in logs.candidates.items()
             if plan.CANDIDATE_RUNS[name][0] == env and without_seed(candidate) == without_seed(block)]
    validation = bench(logs.validation[env], env)
    tuning = bench([row for name in names for row in logs.candidates[name][1]], env) if names else None
    record = [{**r, "changes": None if r["config"] is None else changes_from_block(r["config"], block, defaults)}
              for r in logs.record.get(env, [])]
    scored = [r for r in record if r["score_mean"] is not None]
    means = [r["score_mean"] for r in scored]
    blocks = [ran for (e, _), (_, _, ran) in logs.sweeps.items() if e == env]  # the blocks its sweeps ran
    sweeps = {param: sweep_facts(env, param, rows, ran, defaults)
              for (e, param), (rows, _, ran) in logs.sweeps.items() if e == env}
    earlier = [r["score"] for r in logs.earlier[env]]
    noise = float(np.std(earlier))
    ablations, gain = ablation_facts(logs, env, sweeps), one_value_gain(logs.record.get(env, []), defaults)
    vf, metrics = sweeps["vf_coef"], logs.metrics[env]
    own = next((v.mean for v in vf.values if v.value == vf.block_value), vf.best.mean)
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
        spread={"scored": len(means), "worst": min(means), "median": median(means), "best": max(means),
                "at_target": sum(m >= target for m in means)} if means else None,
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
    earlier = {env: {r["seed"]: r["score"] for r in logs.earlier[env]} for env in envs}
    # The sweeps' runs of their block against the benchmark's run of the same seed.
    repeats = [r["score"] == earlier[env][r["seed"]] for (env, param), (rows, _, _) in logs.sweeps.items()
               for r in rows if r["seed"] in earlier[env] and r["value"] == envs[env].sweeps[param].block_value]
    seeds = sorted({r["seed"] for rows, _, _ in logs.sweeps.values() for r in rows})
    ranked = lambda key, reverse=False: sorted(envs, key=lambda env: key(envs[env]), reverse=reverse)  # noqa: E731
    times = {env: median([r["train_s_median"] for r in logs.record.get(env, []) if r["train_s_median"] is not None])
             for env in envs}
    return Facts(
        logs.eval_episodes, logs.window, LAST, CONFIDENCE, len(parse_seeds(plan.TUNING_SEEDS)), seed_range(seeds),
        sorted({len(v.scores) for e in envs.values() for s in e.sweeps.values() for v in s.values}),
        npg_facts(logs), envs, {"equal": sum(repeats), "compared": len(repeats)},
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

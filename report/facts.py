"""Layer 2, facts: every number the report states, computed from the logs of report.load.

`compute(logs)` returns one dict: numbers, table rows, the commands that made them, and short
labels where a reading's wording depends on a number (how near to deterministic a policy
ended, on which env a setting mattered). The thresholds behind those labels are named here, so
that the text layer only words what this layer decided.
"""
import itertools

import numpy as np

import plan
from common import parse_seeds, value_label
from experiments import changes_from_block, first_reaching, summarize
from report.load import (CPU_CORES, EARLIER_COMMIT, ENVS, FIRST_BLOCK_LOGS, METRICS, NPG_CURVE, NPG_SEEDS,
                         planned_command)
from train_npg import ENV_ID, first_above

LAST = 10  # a training log's last iterations, over which the trained policy is described
# The share of its first randomness that a trained policy keeps (its entropy over the uniform
# policy's; a Gaussian's std over its first iteration's): at or above FAR_FROM_DETERMINISTIC it is
# far from deterministic, below NEAR_DETERMINISTIC near to it, in between about half-way.
FAR_FROM_DETERMINISTIC = 2 / 3
NEAR_DETERMINISTIC = 1 / 3
LITTLE_EXPLAINED = 1 / 3  # a critic explaining less of its targets' variance explains little
LARGE = 0.25  # a difference of mean scores beyond this share of abs(target) is large
FAR_SMALLER = 0.5  # one spread below this share of another is far smaller
CRITIC_OFF = 0.0  # the vf_coef that leaves the critic untrained: it removes the critic, not tunes it
NO_BONUS = 0.0  # the ent_coef without an entropy bonus
# The settings of the evaluation during training, in ppo.train's order, and of its stopping rule.
EVALUATION = ("eval_every", "eval_episodes", "eval_from", "stop_score", "confirm_stop")
STOP_RULE = ("stop_score", "confirm_stop")


def seed_range(seeds):
    """Seeds as plan.py and --seeds spell them: '0-2' for a run of three or more, else '1,4,5'."""
    seeds = sorted(set(seeds))
    if len(seeds) > 2 and seeds == list(range(seeds[0], seeds[-1] + 1)):
        return f"{seeds[0]}-{seeds[-1]}"
    return ",".join(map(str, seeds))


def sweep_values(rows):
    """The values a sweep tried, in increasing order (numbers), or as first run (true/false)."""
    values = list(dict.fromkeys(r["value"] for r in rows))
    return sorted(values) if all(isinstance(v, float) for v in values) else values


def gaussian_std(entropy, dims):
    """The geometric-mean std of a diagonal Gaussian with this entropy: H = sum(log std) + d/2 log(2 pi e)."""
    return float(np.exp(entropy / dims - 0.5 * np.log(2 * np.pi * np.e)))


def without_seed(block):
    return {k: v for k, v in block.items() if k != "seed"}


def setting(block, name, defaults):
    """A block's value of name, ppo.train's default where the block leaves it out."""
    return block.get(name, defaults.get(name))


def determinism(kept):
    """'far' from deterministic, 'half'-way or 'near' to it, by the share of randomness kept."""
    if kept >= FAR_FROM_DETERMINISTIC:
        return "far"
    return "near" if kept < NEAR_DETERMINISTIC else "half"


# --- Section 1.5 -----------------------------------------------------------------------------

def npg_facts(logs):
    """The default NPG run and the runs over seeds: when each first went above the target."""
    target = plan.NPG_TARGET
    rewards = [row["mean_reward"] for row in logs.npg_curve]
    by_seed = {}
    for row in logs.npg_seeds:
        by_seed.setdefault(row["seed"], []).append(row["mean_reward"])
    runs = np.array([by_seed[seed] for seed in sorted(by_seed)])
    firsts = [first_above(run, target) for run in runs]
    reached = [t for t in firsts if t is not None]
    # A seed that never gets above the target counts as later than any that did, as train_npg.py counts it.
    median = float(np.median([runs.shape[1] if t is None else t for t in firsts]))
    median = None if median >= runs.shape[1] else median
    return {
        "target": target, "hint": plan.NPG_HINT_ITERATIONS, "rewards": rewards, "runs": runs,
        "env": ENV_ID, "first_iteration": logs.npg_curve[0]["iteration"],
        "last_iteration": logs.npg_curve[-1]["iteration"],
        **{k: logs.npg_defaults[k] for k in ("N", "delta", "lamb", "seed")},
        "command": planned_command(NPG_CURVE), "seeds_command": planned_command(NPG_SEEDS),
        "seeds": (min(by_seed), max(by_seed)), "count": len(runs), "reached": len(reached),
        "first_default": first_above(rewards, target), "final_default": rewards[-1],
        "median_first": median, "first_range": (min(reached), max(reached)) if reached else None,
        "finals": (float(runs[:, -1].min()), float(runs[:, -1].max()), float(runs[:, -1].mean())),
        "hint_holds": median is not None and median <= plan.NPG_HINT_ITERATIONS,
    }


# --- Section 2.6 -----------------------------------------------------------------------------

def bench_facts(rows, command):
    return {**summarize(rows), "rows": rows, "scores": [r["score"] for r in rows], "command": command}


def final_candidates(logs, env):
    """The candidate runs whose block is env's final block, the seed aside."""
    final = without_seed(logs.blocks[env])
    return [name for name, (block, _) in logs.candidates.items()
            if plan.CANDIDATE_RUNS[name][0] == env and block is not None and without_seed(block) == final]


def first_block_facts(logs, env):
    """A first final block's run, its stopping rule and budget, and what the block changed since."""
    first = logs.first_blocks.get(env)
    if first is None:
        return None
    final, config, defaults = logs.blocks[env], first["config"], logs.train_defaults
    gained = changes_from_block(final, config)
    order = [*STOP_RULE, "epochs"]  # the stopping rule, then the budget, then the rest
    shown = order + [k for k in changes_from_block(config, final) if k not in order]
    failed = [seed for seed, _, score, _ in first["rows"] if score < plan.TARGETS[env]]
    return {
        "seeds": first["seeds"], "rows": first["rows"],
        "was": {k: setting(config, k, defaults) for k in shown},
        "gained": {k: gained[k] for k in sorted(gained, key=lambda k: order.index(k) if k in order else len(order))},
        "failed": failed[0] if failed else None, "moved": first["seeds"] != plan.VALIDATION_SEEDS[env],
        "log": FIRST_BLOCK_LOGS[env],
    }


def record_facts(rows, final, reference):
    """The tuning record of an env: each trial's changes from the final block (None without a
    config), the best trial, and the trials scoring above `reference` (the final block's mean),
    those among them that ran at least as many seeds as the tuning seeds apart."""
    rows = [{**r, "changes": None if r["config"] is None else changes_from_block(r["config"], final)} for r in rows]
    scored = [r for r in rows if r["score_mean"] is not None]
    higher = [r for r in scored if r["score_mean"] > reference]
    wide = len(parse_seeds(plan.TUNING_SEEDS))
    return {"rows": rows, "best": max(scored, key=lambda r: r["score_mean"], default=None), "higher": len(higher),
            "higher_wide": [r for r in higher if len(r["scores"]) >= wide], "wide": wide}


def policy_facts(metrics, space):
    """How stochastic the committed policy is at the start and the end (mean of the last LAST
    iterations), and how much of the return variance its critic explains."""
    last = metrics[-LAST:]
    fact = {"entropy_start": metrics[0]["entropy"], "entropy_end": float(np.mean([m["entropy"] for m in last])),
            "ev_end": float(np.mean([m["explained_variance"] for m in last])),
            "ev_mean": float(np.mean([m["explained_variance"] for m in metrics]))}
    if "actions" in space:
        fact["max_entropy"] = float(np.log(space["actions"]))
        fact["kept"] = fact["entropy_end"] / fact["max_entropy"]
    else:
        fact["std_start"] = gaussian_std(fact["entropy_start"], space["action_dims"])
        fact["std_end"] = gaussian_std(fact["entropy_end"], space["action_dims"])
        fact["kept"] = fact["std_end"] / fact["std_start"]
        fact["shrink"] = fact["std_start"] / fact["std_end"]
        fact["shrinks"] = fact["shrink"] >= 2  # a factor that rounds to 1 is no shrinking to speak of
    fact["determinism"] = determinism(fact["kept"])
    return fact


def sweep_block(rows, final):
    """The block the sweeps ran, read off their trials in the record: a sweep's trials hold every
    value of it but the swept one, which the other sweeps' trials hold. The final block where the
    record has no sweep."""
    block = {}
    for row in rows:
        if row["source"].startswith("sweep ") and row["config"]:
            param = row["source"][len("sweep "):]
            for key, value in row["config"].items():
                if key != param:
                    block.setdefault(key, value)
    return block or without_seed(final)


def earlier_facts(rows, target, max_return):
    """The seed-to-seed spread of the benchmark of the block the sweeps ran; pressed: its mean is
    less than a std below the most an episode can give."""
    mean, std = float(np.mean([r["score"] for r in rows])), float(np.std([r["score"] for r in rows]))
    return {"mean": mean, "std": std, "seeds": len(rows), "share": std / abs(target),
            "pressed": max_return is not None and max_return - mean <= std}


def env_facts(logs, env):
    """Everything section 2.6 says of one env, and what 2.7 builds on: its committed model, and the
    block its sweeps ran with that block's benchmark."""
    block, target, metrics, defaults = logs.blocks[env], plan.TARGETS[env], logs.metrics[env], logs.train_defaults
    validation = bench_facts(logs.validation[env], planned_command(plan.VALIDATION_CSV.format(env=env)))
    names = final_candidates(logs, env)
    tuning_rows = [row for name in names for row in logs.candidates[name][1]]
    tuning = None
    if tuning_rows:
        tuning = bench_facts(tuning_rows, "; ".join(planned_command(f"{plan.CANDIDATES}/{name}.csv") for name in names))
    reference = (tuning or validation)["score_mean"]
    record = record_facts(logs.record.get(env, []), block, reference)
    if tuning is not None and record["best"] is not None:
        tuning["range"] = (min(tuning["scores"]), max(tuning["scores"]))
        record["best_inside"] = tuning["range"][0] <= record["best"]["score_mean"] <= tuning["range"][1]
    first = first_reaching(metrics, target)
    steps = [r["steps_to_target"] for r in logs.validation[env] if r["steps_to_target"] is not None]
    space = logs.spaces[env]
    max_return = space["max_steps"] * space["step_reward"] if "step_reward" in space else None
    swept = sweep_block(logs.record.get(env, []), block)
    return {
        "target": target, "block": block, "space": space, "validation_seeds": plan.VALIDATION_SEEDS[env],
        "seed": setting(block, "seed", defaults), "seed_in_block": "seed" in block,
        "validation": validation, "tuning": tuning, "first_block": first_block_facts(logs, env),
        "record": record,
        "metrics_path": METRICS.format(env=env), "train_command": planned_command(METRICS.format(env=env)),
        "policy": policy_facts(metrics, space),
        "first_target": None if first is None else {"iteration": first["iteration"], "steps": first["env_steps"],
                                                    "episodes": first["episodes"]},
        "episode_length": metrics[-1]["env_steps"] / metrics[-1]["episodes"],
        "max_return": max_return, "steps_to_target": steps, "steps_range": (min(steps), max(steps)) if steps else None,
        "steps_trained_median": float(np.median([r["env_steps"] for r in logs.validation[env]])),
        "gamma": setting(block, "gamma", defaults),
        "landing_swing": 2 * space["landing_bonus"] if "landing_bonus" in space else None,  # from crash to landing
        "sweep_block": swept, "sweep_changes": changes_from_block(block, swept),
        "sweep_had": changes_from_block(swept, block), "sweep_gamma": setting(swept, "gamma", defaults),
        "sweep_horizon": 1 / (1 - setting(swept, "gamma", defaults)),
        **{name: setting(swept, name, defaults) for name in ("num_envs", "max_grad_norm", "eval_every")},
        "earlier": earlier_facts(logs.earlier[env], target, max_return),
    }


# --- Section 2.7 -----------------------------------------------------------------------------

def sweep_facts(logs, env, param, block):
    """A sweep's scores per value, in `sweep_values` order, and which value is its block's own."""
    rows, _ = logs.sweeps[env, param]
    values = sweep_values(rows)
    runs = {value: [r for r in rows if r["value"] == value] for value in values}
    scores = {value: [r["score"] for r in runs[value]] for value in values}
    own = value_label(setting(block, param, logs.train_defaults))
    summary = {value: (float(np.mean(s)), float(np.min(s)), len(s)) for value, s in scores.items()}
    ranked = sorted(summary, key=lambda value: summary[value][0], reverse=True)
    return {
        "values": values, "scores": scores, "summary": summary, "best": ranked[0], "worst": ranked[-1],
        "at_target": [value for value in values if summary[value][0] >= plan.TARGETS[env]],
        "steps": {value: [r["steps_to_target"] for r in runs[value] if r["steps_to_target"] is not None]
                  for value in values},
        "seeds": sorted({r["seed"] for r in rows}), "block_value": own if own in values else None,
        "command": planned_command(plan.sweep_paths(env, param)[0]),
    }


def repeats(logs, sweeps):
    """(equal, compared): the sweeps' runs of their block against the benchmark's run of the same seed."""
    equal = compared = 0
    for (env, param), sweep in sweeps.items():
        by_seed = {r["seed"]: r["score"] for r in logs.earlier[env]}
        for r in logs.sweeps[env, param][0]:
            if r["value"] == sweep["block_value"] and r["seed"] in by_seed:
                compared += 1
                equal += r["score"] == by_seed[r["seed"]]
    return equal, compared


def spread_facts(record):
    """{env: (scored, worst, median, best, at target)} over the scored trials of the tuning record."""
    out = {}
    for env in ENVS:
        scores = [r["score_mean"] for r in record.get(env, []) if r["score_mean"] is not None]
        if scores:
            out[env] = (len(scores), min(scores), float(np.median(scores)), max(scores),
                        sum(s >= plan.TARGETS[env] for s in scores))
    return out


def one_factor_facts(sweeps):
    """{env: [setting]} over every one-factor change measured: the entropy and value sweeps and the
    ablations, each setting once (every sweep repeats its block). vf_coef = CRITIC_OFF is left out:
    it does not tune the critic, it removes it, and the value reading treats it on its own."""
    out = {}
    for (env, param), sweep in sweeps.items():
        for value, scores in sweep["scores"].items():
            if param == "vf_coef" and value == CRITIC_OFF:
                continue
            is_block = value == sweep["block_value"]
            if is_block and any(s["block"] for s in out.get(env, [])):
                continue
            out.setdefault(env, []).append({"param": param, "value": value, "block": is_block,
                                            "mean": float(np.mean(scores)),
                                            "below": sum(x < plan.TARGETS[env] for x in scores), "seeds": len(scores)})
    return out


def sensitivity_facts(one_factor):
    """How far one-factor changes moved each env's mean score, relative to its target, and which
    cost seeds the target."""
    rows = {}
    for env, settings in one_factor.items():
        target = plan.TARGETS[env]
        low, high = min(settings, key=lambda s: s["mean"]), max(settings, key=lambda s: s["mean"])
        rows[env] = {"settings": len(settings), "at_target": sum(s["mean"] >= target for s in settings),
                     "every_seed": sum(s["below"] == 0 for s in settings), "low": low, "high": high,
                     "span": (high["mean"] - low["mean"]) / abs(target),
                     "below": [s for s in settings if s["below"]]}
    order = sorted(rows, key=lambda env: rows[env]["span"], reverse=True)
    narrow = min(rows, key=lambda env: rows[env]["every_seed"] / rows[env]["settings"])
    mean_below = [env for env, row in rows.items() if row["at_target"] < row["settings"]]
    return {"rows": rows, "most": order[0], "least": order[-1], "narrow": narrow,
            "narrow_params": list(dict.fromkeys(s["param"] for s in rows[narrow]["below"])),
            "only_mean_below": mean_below == [narrow]}


def one_value_gain(rows, defaults):
    """The largest difference of mean score between two scored trials of the record whose configs
    differ in one value and that ran as many seeds (so the same ones); the untrained critic aside.
    {"param", "worse", "better"} (each a trial with its mean and worst seed), or None."""
    scored = [r for r in rows if r["scores"] and r["config"]]
    best = None
    for a, b in itertools.combinations(scored, 2):
        diff = changes_from_block(a["config"], b["config"])  # ppo.train's defaults counted
        if len(a["scores"]) != len(b["scores"]) or len(diff) != 1:
            continue
        param = next(iter(diff))
        if param == "vf_coef" and CRITIC_OFF in (setting(r["config"], param, defaults) for r in (a, b)):
            continue
        worse, better = sorted((a, b), key=lambda r: np.mean(r["scores"]))
        gain = float(np.mean(better["scores"]) - np.mean(worse["scores"]))
        if best is None or gain > best["gain"]:
            best = {"param": param, "gain": gain, "seeds": len(a["scores"]),
                    **{name: {"trial": r["trial"], "value": setting(r["config"], param, defaults),
                              "mean": float(np.mean(r["scores"])),
                              "worst": min(r["scores"])} for name, r in (("worse", worse), ("better", better))}}
    return best


def ablation_facts(logs, sweeps):
    """Per env of plan.ABLATIONS: the block the sweeps ran, on the seeds of its ablations, then each
    ablation's runs; with each one's distance from the block's mean."""
    out = {}
    for env, params in plan.ABLATIONS.items():
        seeds = {seed for param in params for seed in sweeps[env, param]["seeds"]}
        runs = [r for r in logs.earlier[env] if r["seed"] in seeds]
        block = {"param": None, "value": None, "scores": [r["score"] for r in runs],
                 "steps": [r["steps_to_target"] for r in runs if r["steps_to_target"] is not None]}
        groups = [block] + [{"param": param, "value": value, "scores": sweeps[env, param]["scores"][value],
                             "steps": sweeps[env, param]["steps"][value]}
                            for param in params for value in sweeps[env, param]["values"]]
        for group in groups:
            group.update(mean=float(np.mean(group["scores"])), worst=float(np.min(group["scores"])),
                         runs=len(group["scores"]),
                         steps_median=float(np.median(group["steps"])) if group["steps"] else None)
            group["effect"] = abs(group["mean"] - block["mean"])
        out[env] = groups
    return out


# --- The readings of 2.7: what the measurements say, as labels that the text words ---------------

def coefficient_range(sweeps, env):
    """The largest spread of mean scores over the values of env's loss-coefficient sweeps, the
    untrained critic aside."""
    spans = []
    for param in ("ent_coef", "vf_coef"):
        means = [mean for value, (mean, _, _) in sweeps[env, param]["summary"].items()
                 if not (param == "vf_coef" and value == CRITIC_OFF)]
        spans.append(max(means) - min(means))
    return max(spans)


def tuning_reading(logs, envs, sweeps, spread, ablations, gains):
    """Which env needed the most tuning by the number of configurations, how its hand-picked ones
    fared, and what moved the continuous envs' scores beyond the seed-to-seed spread."""
    configs = {env: len(logs.record.get(env, [])) for env in ENVS}
    most = max(ENVS, key=configs.get)
    target = plan.TARGETS[most]
    given = [{"trial": r["trial"], "passed": sum(x >= target for x in r["scores"]), "seeds": len(r["scores"]),
              "worst": min(r["scores"])} for r in logs.record.get(most, []) if r["source"] == "given" and r["scores"]]
    search = [env for env in ENVS if any(r["source"] == "search" for r in logs.record.get(env, []))]
    times = {env: float(np.median([r["train_s_median"] for r in logs.record[env] if r["train_s_median"] is not None]))
             for env in spread}
    max_return = envs[most]["max_return"]
    out = {"most_configs": most, "given": given, "given_seeds": max((g["seeds"] for g in given), default=None),
           "search": search, "search_cheapest": bool(search) and all(times[e] == min(times.values()) for e in search),
           "target_share": None if max_return is None else target / max_return, "continuous": {}}
    for env in ENVS:
        if "action_dims" not in logs.spaces[env] or env not in spread:
            continue
        noise = envs[env]["earlier"]["std"]
        moved = [(group["param"], group["effect"]) for group in ablations.get(env, [])[1:] if group["effect"] > noise]
        if gains[env] is not None and gains[env]["gain"] > noise:
            moved.append((gains[env]["param"], gains[env]["gain"]))
        out["continuous"][env] = {"reach": spread[env][4], "scored": spread[env][0], "moved": moved,
                                  "coefficients": coefficient_range(sweeps, env), "noise": noise}
    return out


def action_space_reading(logs, envs, ablations, gains):
    """For each continuous env: what its scaling choices were worth against the seed-to-seed
    spread and the horizon, and how its spread compares with the discrete envs'."""
    out = {}
    discrete = [env for env in ENVS if "actions" in logs.spaces[env]]
    widest = max(discrete, key=lambda env: envs[env]["earlier"]["share"])
    for env, groups in ablations.items():
        if "action_dims" not in logs.spaces[env]:
            continue
        removed = groups[1:]
        noise, share = envs[env]["earlier"]["std"], envs[env]["earlier"]["share"]
        ratio = share / envs[widest]["earlier"]["share"]
        gain = gains[env]
        out[env] = {
            "choices": sum(setting(logs.blocks[env], g["param"], logs.train_defaults)
                           != logs.train_defaults[g["param"]] for g in removed),
            "all_at_target": all(g["mean"] >= plan.TARGETS[env] for g in removed),
            "below": [g for g in removed if g["mean"] < plan.TARGETS[env]],
            "well_above": all(g["mean"] - plan.TARGETS[env] > LARGE * abs(plan.TARGETS[env]) for g in removed),
            "worth": [g["param"] for g in removed if g["effect"] > noise],
            "pressed": [e for e in discrete if e != widest and envs[e]["earlier"]["pressed"]],
            "gain": gain if gain is not None and gain["gain"] > max(g["effect"] for g in removed) else None,
            "widest": widest, "compared": "far less" if ratio < FAR_SMALLER else "less" if ratio < 1 else "more",
        }
    return out


def value_reading(envs, sweeps):
    """What the value sweep says of the critic on each env: without it, and with other weights."""
    untrained, matters, weight, drop = {}, [], [], {}
    for env in ENVS:
        sweep, target = sweeps[env, "vf_coef"], plan.TARGETS[env]
        others = {value: s for value, s in sweep["summary"].items() if value != CRITIC_OFF}
        if CRITIC_OFF not in sweep["summary"]:
            continue
        mean, worst, _ = sweep["summary"][CRITIC_OFF]
        untrained[env] = {"mean": mean, "worst": worst}
        if mean < min(m for m, _, _ in others.values()):
            matters.append(env)
        if any(min(sweep["scores"][value]) < target for value in others):
            weight.append(env)
        own = sweep["summary"].get(sweep["block_value"], (max(m for m, _, _ in others.values()),))[0]
        drop[env] = (own - mean) / abs(target)
    evs = {env: envs[env]["policy"]["ev_mean"] for env in ENVS}
    lowest, highest = min(evs, key=evs.get), max(evs, key=evs.get)
    reaching = [env for env in untrained if untrained[env]["mean"] >= plan.TARGETS[env]]
    return {
        "untrained": untrained, "matters": matters, "weight": weight,
        "lowest_ev": lowest, "lowest_is_little": evs[lowest] < LITTLE_EXPLAINED,
        "lowest_short": lowest in untrained and untrained[lowest]["mean"] < plan.TARGETS[lowest],
        "lowest_far_short": lowest in untrained
        and plan.TARGETS[lowest] - untrained[lowest]["mean"] > LARGE * abs(plan.TARGETS[lowest]),
        "needs_most": max(drop, key=drop.get) if drop else None, "easiest": highest, "reaching": reaching,
        "far_below": [env for env in reaching if drop[env] > LARGE],
        "weights": sorted({value for env in ENVS for value in sweeps[env, "vf_coef"]["values"] if value != CRITIC_OFF}),
    }


def entropy_reading(logs, envs, sweeps, ablations):
    """What the entropy sweep says of exploration on each env, and what the initial std of a
    Gaussian policy did instead (its init_log_std ablation)."""
    spans, zero, indifferent, within = {}, [], [], {}
    for env in ENVS:
        sweep, target = sweeps[env, "ent_coef"], plan.TARGETS[env]
        means = [mean for mean, _, _ in sweep["summary"].values()]
        spans[env] = (max(means) - min(means)) / abs(target)
        if NO_BONUS in sweep["summary"] and sweep["summary"][NO_BONUS][0] >= target:
            zero.append(env)
        if all(mean >= target for mean in means):
            indifferent.append(env)
            within[env] = max(means) - min(means) <= envs[env]["earlier"]["std"]
    most = max(spans, key=spans.get)
    summary, values = sweeps[most, "ent_coef"]["summary"], sweeps[most, "ent_coef"]["values"]
    out = {"no_bonus": NO_BONUS, "zero_reaches": zero, "most": most, "indifferent": indifferent, "within": within,
           # the bonus costs score where the largest one tried scores below none at all
           "cost": NO_BONUS in summary and summary[values[-1]][0] < summary[NO_BONUS][0], "initial_std": {}}
    for env, groups in ablations.items():
        ablation = next((g for g in groups if g["param"] == "init_log_std"), None)
        if ablation is None:
            continue
        block = groups[0]
        own = setting(envs[env]["sweep_block"], "init_log_std", logs.train_defaults)
        out["initial_std"][env] = {
            "block": float(np.exp(own)), "ablation": float(np.exp(ablation["value"])),
            "later": None if None in (ablation["steps_median"], block["steps_median"])
            else ablation["steps_median"] > block["steps_median"],
            "same_score": ablation["effect"] <= envs[env]["earlier"]["std"],
            "higher_score": ablation["mean"] > block["mean"]}
    return out


def sample_reading(envs):
    """The envs ordered by the env steps and by the episodes they took to reach their targets."""
    by_steps = sorted((env for env in ENVS if envs[env]["steps_to_target"]),
                      key=lambda env: float(np.median(envs[env]["steps_to_target"])))
    by_episodes = sorted((env for env in ENVS if envs[env]["first_target"]),
                         key=lambda env: envs[env]["first_target"]["episodes"])
    smallest = min(ENVS, key=lambda env: envs[env]["space"]["state_dims"])
    return {"by_steps": by_steps, "by_episodes": by_episodes, "smallest_state": smallest}


def compute(logs):
    """Every fact of the report, from the logs."""
    envs = {env: env_facts(logs, env) for env in ENVS}
    sweeps = {(env, param): sweep_facts(logs, env, param, envs[env]["sweep_block"]) for env, param, _ in plan.SWEEPS}
    one_factor = one_factor_facts(sweeps)
    ablations = ablation_facts(logs, sweeps)
    gains = {env: one_value_gain(logs.record.get(env, []), logs.train_defaults) for env in ENVS}
    spread = spread_facts(logs.record)
    seeds = sorted({seed for sweep in sweeps.values() for seed in sweep["seeds"]})
    model_seeds = {envs[env]["seed"] for env in ENVS}
    return {
        "cores": CPU_CORES, "episodes": logs.eval_episodes, "window": logs.window, "last": LAST,
        "earlier_commit": EARLIER_COMMIT, "tuning_seeds": plan.TUNING_SEEDS, "trial_seeds": plan.TRIAL_SEEDS,
        "sweep_seeds": seed_range(seeds), "sweep_seed_list": seeds,
        "seeds_per_value": sorted({n for sweep in sweeps.values() for _, _, n in sweep["summary"].values()}),
        "earlier_seeds": seed_range(r["seed"] for env in ENVS for r in logs.earlier[env]),
        "critic_off": CRITIC_OFF, "sweeps_evaluated": [env for env in ENVS if envs[env]["eval_every"]],
        "evaluation_added": [k for k in EVALUATION if any(k in envs[env]["sweep_changes"] for env in ENVS)],
        "budget": any(setting(logs.blocks[env], "stop_score", logs.train_defaults) is not None for env in ENVS),
        # what else the final blocks run otherwise than the sweeps' blocks: {env: {name: (now, then)}}
        "block_changes": {env: {k: (now, envs[env]["sweep_had"][k]) for k, now in envs[env]["sweep_changes"].items()
                                if k not in (*EVALUATION, "epochs")} for env in ENVS},
        "model_seed": model_seeds.pop() if len(model_seeds) == 1 else None,
        "target_signs": {sign: [env for env in ENVS if np.sign(plan.TARGETS[env]) == sign] for sign in (1, -1)},
        "npg": npg_facts(logs), "envs": envs, "sweeps": sweeps,
        "spread": spread, "one_factor": one_factor, "sensitivity": sensitivity_facts(one_factor),
        "ablations": ablations, "repeats": repeats(logs, sweeps), "gains": gains,
        "tuning_reading": tuning_reading(logs, envs, sweeps, spread, ablations, gains),
        "action_reading": action_space_reading(logs, envs, ablations, gains),
        "value_reading": value_reading(envs, sweeps),
        "entropy_reading": entropy_reading(logs, envs, sweeps, ablations),
        "sample_reading": sample_reading(envs),
    }

"""Layer 4, text: the report's markdown, sentence templates filled from the facts (report.facts).

No number is typed into a sentence: each comes from the facts, and where a reading's wording
depends on a number, the facts have decided it and the words here follow (test_report.py scans
this module's strings for digits). What is typed in is words about the envs and the code.
"""
import math

import yaml

from report import figures

# The handout's section numbers, the only digits of this module's strings.
SECTIONS = {"npg": "1.5", "ppo": "2.6", "analysis": "2.7"}
NUMBER_WORDS = ("no", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten")
# What a hyperparameter does, in the readings' words.
ROLES = {"ent_coef": "the randomness kept in the policy", "vf_coef": "the weight of the critic",
         "obs_norm": "observation normalisation", "reward_scale": "reward scaling",
         "init_log_std": "the initial action std", "gamma": "gamma"}
# Each env's reward, in words, with the numbers of its definition (report.load.ENV_DEFINITIONS).
REWARDS = {"CartPole-v0": "+{step_reward} per step (dense)",
           "LunarLander-v2": "shaped reward with a +-{landing_bonus} landing/crash bonus at the end",
           "Reacher-v4": "dense negative reward (distance + control cost)"}
# How deterministic a trained policy has become (facts' label), and why where the env explains it.
DETERMINISM = {"far": "is still far from deterministic in the states it visits",
               "half": "is half-way to deterministic", "near": "ends almost deterministic"}
DETERMINISM_WHY = {("CartPole-v0", "far"): ": many policies reach {max_return:g}",
                   ("Reacher-v4", "near"): ", as a reward that charges for distance at every step demands"}
INPUTS = {"Reacher-v4": "the sines and cosines of two joint angles, the target's position, two angular velocities "
                        "and the fingertip-to-target vector"}


class Report:
    """Markdown lines."""

    def __init__(self):
        self.lines = []

    def add(self, *lines):
        self.lines.extend(lines)
        self.lines.append("")

    def figure(self, name, caption):
        self.add(f"![{caption}]({name})", f"Figure: {caption}")  # no emphasis: fpdf2 would carry it into later tables

    def missing(self, what, command):
        self.add(f"> **Not yet measured:** {what}. Run `{command}` and rebuild.")

    def table(self, header, rows):
        self.add("| " + " | ".join(header) + " |", "|" + "---|" * len(header),
                 *["| " + " | ".join(str(c) for c in row) + " |" for row in rows])


def short(env):
    """CartPole for CartPole-v0."""
    return env.split("-")[0]


def words(n):
    return NUMBER_WORDS[n] if n < len(NUMBER_WORDS) else str(n)


def article(n):
    """'an' before a number read with a vowel first (8, 11, 18, 80...), else 'a'."""
    return "an" if int(str(n)[0]) == 8 or n in (11, 18) else "a"


def joined(items):
    """'a', 'a and b', 'a, b and c'."""
    items = list(items)
    return "".join(items) if len(items) < 2 else ", ".join(items[:-1]) + " and " + items[-1]


def magnitude(n, plural=False):
    """A count in round words: 'a few hundred' (plural: 'hundreds') from 100 to 999, and so on."""
    for low, few, many in ((10, "a few dozen", "tens"), (100, "a few hundred", "hundreds"),
                           (1000, "a few thousand", "thousands"), (10_000, "tens of thousands", "tens of thousands")):
        if low <= n < 10 * low:
            return many if plural else few
    return f"{n:,.0f}"


def compact(x):
    """The shorter of x's plain and exponent spellings: 0.001 as 1e-3, 0.01 as 0.01."""
    exponent = math.floor(math.log10(abs(x))) if x else 0
    return min(f"{x:g}", f"{x / 10 ** exponent:g}e{exponent}", key=len)


def fmt_value(value):
    return f"{value:g}" if isinstance(value, float) else str(value)


def short_config(changes):
    """The values of a tried config that differ from the final block, defaults counted."""
    text = ", ".join(f"{k}={round(v, 5) if isinstance(v, float) else v}" for k, v in changes.items())
    return text or "(the final block)"


def setting_label(setting):
    return "final block" if setting["block"] else f"{setting['param']}={fmt_value(setting['value'])}"


def shape(value):
    """hidden_sizes [64, 64] as 64x64."""
    return "x".join(map(str, value))


# --- Section 1.5 -----------------------------------------------------------------------------

def section_npg(report, npg):
    target = npg["target"]
    report.add(f"## {SECTIONS['npg']} Natural Policy Gradient on {npg['env']}")
    report.figure(figures.NPG, f"NPG performance curve, t = {npg['first_iteration']}..{npg['last_iteration']} "
                               f"(N={npg['N']}, delta={compact(npg['delta'])}, lambda={compact(npg['lamb'])}). "
                               f"Left: `{npg['command']}` (seed {npg['seed']}). Right: `{npg['seeds_command']}`.")
    first = (f"first exceeds {target} at iteration {npg['first_default']} and ends at"
             if npg["first_default"] is not None else f"never exceeds {target}; it ends at")
    text = (f"With the default seed the mean reward {first} {npg['final_default']:.1f}. Over the {npg['count']} "
            f"seeds, {npg['reached']} exceed {target}; ")
    if npg["median_first"] is not None:
        low, high = npg["first_range"]
        among = "" if npg["reached"] == npg["count"] else f" among the {npg['reached']} that do"
        text += f"the first iteration above it has median {npg['median_first']:g} (range {low}-{high}{among}), and "
    elif npg["reached"]:
        text += "more than half of them never exceed it, and "
    low, high, mean = npg["finals"]
    text += (f"the final rewards range from {low:.1f} to {high:.1f} (mean {mean:.1f}). The handout's hint, above "
             f"{target} in about {npg['hint']} steps, {'holds' if npg['hint_holds'] else 'does not hold'} for the "
             "median seed.")
    report.add(text)


# --- Section 2.6 -----------------------------------------------------------------------------

def stop_rule(was):
    """A block's stopping rule and budget: 'stop_score 230 without confirm_stop, 300 epochs'."""
    rule = "no stop_score" if was["stop_score"] is None else f"stop_score {fmt_value(was['stop_score'])}"
    rule += " with confirm_stop" if was["confirm_stop"] else " without confirm_stop"
    rest = [f"{k} {fmt_value(v)}" for k, v in was.items() if k not in ("stop_score", "confirm_stop", "epochs")]
    return ", ".join([rule, f"{was['epochs']} epochs", *rest])


def gained(changes):
    """What a block gained: 'confirm_stop and a 400-epoch budget'."""
    parts = []
    for k, v in changes.items():
        if k == "epochs":
            parts.append(f"a {v}-epoch budget")
        elif isinstance(v, bool):
            parts.append(k if v else f"{k} off")
        else:
            parts.append(f"{k} {fmt_value(v)}")
    return joined(parts)


def first_block_paragraph(env, first, validation_seeds):
    rows = first["rows"]
    why = "" if first["failed"] is None else f", because seed {first['failed']} failed"
    moved = (f"its validation has moved to seeds {validation_seeds}, each range fixed before a block ran on it "
             "(the README's Benchmarks section lists the moves)" if first["moved"] else "it ran again on the same seeds")
    return (f"Before this block, a first final block ({stop_rule(first['was'])}) ran on validation seeds "
            f"{first['seeds']} and was stopped after {len(rows)} seeds{why}: "
            + ", ".join(f"seed {seed} {score:.2f} +- {std:.2f} in {t:.1f} s" for seed, t, score, std in rows)
            + f" (`{first['log']}`). The block has since gained {gained(first['gained'])}, chosen on tuning seeds, and "
            f"{moved}.")


def bench_paragraphs(report, env, e, facts):
    labels = {"validation": f"validation seeds {e['validation_seeds']}, out of sample: no tuning, sweep or "
                            "block choice ever ran them",
              "tuning": "tuning seeds, in sample: the block was chosen on these runs"}
    for kind, label in labels.items():
        bench = e[kind]
        if bench is None:  # no candidate run has the final block
            report.missing(f"the {env} benchmark on the {kind} seeds",
                           f"python -m tools.bench_ppo --env {env} --config <the final block> --seeds ...")
            continue
        report.add(f"The final configuration on the {label} (`{bench['command']}`, one training at a "
                   f"time on the {facts['cores']}-core machine). Score: mean +- std of the total reward over "
                   f"{facts['episodes']} fresh evaluation episodes; training time and env steps include the "
                   "evaluations during training:")
        report.table(["training seed", f"score ({facts['episodes']} episodes)", "training s",
                      "env steps (training + evaluation)", "policy returned: iteration (of)"],
                     [[r["seed"], f"{r['score']:.2f} +- {r['score_std']:.2f}", f"{r['train_s']:.1f}",
                       f"{r['env_steps']:,} + {r['eval_steps']:,}", f"{r['selected_iteration']} ({r['iterations']})"]
                      for r in bench["rows"]])
        report.add(f"{bench['passed']} of {bench['seeds']} seeds reach {e['target']:g}; mean score "
                   f"{bench['score_mean']:.2f}, min {bench['score_min']:.2f}; median training time "
                   f"{bench['train_s_median']:.1f} s.")
        if kind == "validation" and e["first_block"] is not None:
            report.add(first_block_paragraph(env, e["first_block"], e["validation_seeds"]))


def record_paragraphs(report, env, e, facts):
    record = e["record"]
    rows = record["rows"]
    report.add(f"Configurations tried ({len(rows)}, from `tuning_record` in hyperparameters.yaml). The source "
               f"names the command that ran the trial: *search* `python tune.py --env_id {env} --num_trials ...`, "
               f"*given* `python tune.py --env_id {env} --try name=value ...`, *sweep* `python -m tools.sweeps` (see "
               f"{SECTIONS['analysis']}), *benchmark* `python -m tools.bench_ppo --env {env} --seeds "
               f"{facts['tuning_seeds']}`. "
               f"A trial with n scores trained the first n of the tuning seeds {facts['tuning_seeds']} (`--seeds`, "
               f"default {facts['trial_seeds']}); its score is the mean over them of the {facts['episodes']}-episode "
               "evaluation. Pruned trials were stopped by the median rule and show their training return instead:")
    report.table(["trial", "source", "score", "seeds >= target", "train s", "differs from the final block by"],
                 [[r["trial"], r["source"],
                   f"{r['score_mean']:.2f}" if r["score_mean"] is not None
                   else f"pruned at {r['pruned_at']['percent_of_budget']}% (return {r['pruned_at']['mean_return']})"
                   if r.get("pruned_at") else "-",
                   "-" if r["seeds_passed"] is None else f"{r['seeds_passed']}/{len(r['scores'])}",
                   "-" if r["train_s_median"] is None else r["train_s_median"],
                   "-" if r["changes"] is None else short_config(r["changes"])] for r in rows])
    best, tuning = record["best"], e["tuning"]
    if best is None or not best["changes"]:
        return
    text = (f"The highest mean in the record is trial {best['trial']} ({short_config(best['changes'])}: "
            f"{best['score_mean']:.2f} over {len(best['scores'])} seeds). The final block was chosen on the "
            "tuning seeds' benchmark, for the share of seeds reaching the target and the training time; ")
    wide = record["higher_wide"]
    if not wide:
        text += (f"the configurations with a higher mean over fewer seeds were not benchmarked on {record['wide']} "
                 "seeds.")
    else:
        text += (f"of the {record['higher']} configurations with a higher mean, "
                 + joined(f"trial {r['trial']} ({r['score_mean']:.2f} over {len(r['scores'])} seeds)" for r in wide)
                 + f" ran on {record['wide']} seeds or more, the others on fewer.")
    if tuning is not None:
        low, high = tuning["range"]
        text += (f" That mean lies {'inside' if record['best_inside'] else 'outside'} the range of the final "
                 f"block's {tuning['seeds']} tuning seeds ({low:.2f} to {high:.2f}).")
    report.add(text)


def section_ppo_env(report, env, facts):
    e = facts["envs"][env]
    report.add(f"### {env} (target {e['target']:g})")
    report.add("Final configuration (`hyperparameters.yaml`, the block `train(env_id, **hyps[env_id])` uses):",
               "```yaml\n" + yaml.safe_dump({env: e["block"]}, sort_keys=False, default_flow_style=None).strip()
               + "\n```")
    bench_paragraphs(report, env, e, facts)
    seed_from = "from the block" if e["seed_in_block"] else "ppo.train's default"
    report.figure(figures.curve_name(env), f"Learning curve of the committed model (`{e['train_command']}`, training "
                                           f"seed {e['seed']} {seed_from}, log {e['metrics_path']}).")
    record_paragraphs(report, env, e, facts)


# --- Section 2.7 -----------------------------------------------------------------------------

def env_description(env, space):
    """'4-d state, 2 discrete actions, +1 per step (dense), at most 200 steps'."""
    if "actions" in space:
        actions = f"{space['actions']} discrete actions"
    else:
        actions = f"{space['action_dims']}-d continuous actions in [{space['low']:g}, {space['high']:g}]"
    length = f"{'at most' if space['ends_early'] else 'exactly'} {space['max_steps']} steps"
    return ", ".join([f"{space['state_dims']}-d state", actions, REWARDS[env].format(**space), length])


def policy_sentences(facts):
    """How stochastic each trained policy stayed, in numbers and then in words."""
    parts, clauses = [], []
    for env, e in facts["envs"].items():
        p = e["policy"]
        if "max_entropy" in p:
            parts.append(f"{env} {p['entropy_end']:.2f} nats, {p['kept']:.0%} of the uniform policy's "
                         f"{p['max_entropy']:.2f}")
        else:
            parts.append(f"{env} {p['entropy_end']:.2f} nats, a geometric-mean action std of {p['std_end']:.3f} "
                         f"(it was {p['std_start']:.2f} in the first iteration)")
        why = DETERMINISM_WHY.get((env, p["determinism"]), "").format(max_return=e["max_return"])
        trained = "" if clauses else "trained "
        clauses.append(f"the {trained}{short(env)} policy {DETERMINISM[p['determinism']]}{why}")
    return (f"Entropy of the committed policies over their last {facts['last']} training iterations "
            "(`learned_policy/<env>/metrics.csv`): " + "; ".join(parts) + ". So " + "; ".join(clauses) + ".")


def block_change(name, now, was):
    if name == "hidden_sizes":
        return f"{shape(now)} hidden layers instead of {shape(was)}"
    return f"{name} {fmt_value(now)} instead of {fmt_value(was)}"


def analysis_intro(facts):
    per_value = joined(map(str, facts["seeds_per_value"]))
    text = ("Each answer rests on the experiments shown with it: the tuning record (all configurations tried), "
            f"one-factor sweeps ({per_value} training seeds per value, {facts['episodes']} evaluation episodes per "
            "seed) and the seed benchmarks. ")
    added = list(facts["evaluation_added"])
    if added and facts["budget"]:
        added.append("epochs as a budget")
    changes = [f"{short(env)}'s block has " + joined(block_change(k, now, was) for k, (now, was) in c.items())
               for env, c in facts["block_changes"].items() if c]
    if added or changes:
        trained = ("" if facts["sweeps_evaluated"]
                   else ", which trained for all their epochs and returned the last policy")
        parts = [f"the final blocks add the evaluation during training ({', '.join(added)})"] if added else []
        text += (f"The sweeps ran around the blocks as they were at commit {facts['earlier_commit']}{trained}, on "
                 "unpinned CPU code paths; " + " and ".join(parts + changes) + ". So the sweeps compare settings "
                 "with each other and with that earlier block, and their 'final block' rows are that block. ")
    else:
        text += (f"The sweeps ran the final blocks, at commit {facts['earlier_commit']}, so their 'final block' "
                 "rows are the final blocks. ")
    return (text + "The environments differ in: "
            + "; ".join(f"**{env}**: {env_description(env, e['space'])}" for env, e in facts["envs"].items())
            + ". " + policy_sentences(facts))


def spread_caption(facts):
    styles = [f"{style}: the {'/'.join(map(short, facts['target_signs'][sign]))} target ({sign:+d})"
              for sign, style in ((1, "dashed"), (-1, "dotted")) if facts["target_signs"][sign]]
    lines = "; ".join(styles)
    return ("Spread of evaluation scores across the configurations tried: every scored trial of tuning_record in "
            "hyperparameters.yaml, run by the commands and on the seeds given with the tables of "
            f"{SECTIONS['ppo']} (figure and table below). {lines[:1].upper()}{lines[1:]}.")


def given_sentence(facts):
    """How the hand-picked configurations of the env tuned most fared, seed by seed."""
    reading = facts["tuning_reading"]
    if not reading["given"]:
        return ""
    parts = [f"trial {g['trial']} {g['passed']}/{g['seeds']} (worst seed {g['worst']:.2f})" for g in reading["given"]]
    return (f"The hand-picked {reading['most_configs']} configurations, in the order tried, reached the target on: "
            + ", ".join(parts) + f"; the stochastic {facts['episodes']}-episode evaluation punishes any seed whose "
            "policy is not yet steady.")


def gain_sentence(env, facts):
    """The largest difference that one value made between two recorded configurations of env."""
    gain = facts["gains"][env]
    if gain is None:
        return f"No two recorded {short(env)} configurations that ran the same seeds differ in one value only."
    param = gain["param"]
    runs = "; ".join(f"{param} {fmt_value(r['value'])}: mean {r['mean']:.2f}, worst seed {r['worst']:.2f} over "
                     f"{gain['seeds']} training seeds (trial {r['trial']})" for r in (gain["worse"], gain["better"]))
    text = (f"Among the recorded {short(env)} configurations that differ in one value, on the same seeds, the "
            f"largest gain came from {'the horizon' if param == 'gamma' else param}: {runs}.")
    if param == "gamma" and gain["better"]["value"] < gain["worse"]["value"]:
        text += (f" With {facts['envs'][env]['space']['max_steps']}-step episodes and a reward available at every "
                 "step, a shorter horizon lowers the variance of the returns the critic must fit.")
    return text


def sensitivity_reading(facts):
    s, reading, envs = facts["sensitivity"], facts["tuning_reading"], facts["envs"]
    narrow, row = s["narrow"], s["rows"][s["narrow"]]
    text = ("Reading: which env needed the most tuning depends on what is counted. By the width of the good "
            f"region, {short(narrow)}: the fewest of its one-factor settings keep every seed at the target "
            f"({row['every_seed']} of {row['settings']})"
            + (", and it is the only env where one of them brings the mean below it." if s["only_mean_below"] else "."))
    if narrow == "LunarLander-v2" and s["narrow_params"]:
        space, roles = envs[narrow]["space"], [ROLES.get(p, p) for p in s["narrow_params"]]
        who = (f"both {joined(roles)} decide" if len(roles) == 2
               else joined(roles) + (" decides" if len(roles) == 1 else " decide"))
        text += (f" With {article(space['state_dims'])} {space['state_dims']}-d state, {space['actions']} actions, "
                 f"episodes of up to {space['max_steps']} steps and a +-{space['landing_bonus']} bonus at the very "
                 f"end, {who} whether the lander learns to touch down within the budget.")
    most = reading["most_configs"]
    space, (scored, _, _, _, at_target) = envs[most]["space"], facts["spread"][most]
    if reading["target_share"] is not None and "actions" in space:
        seeds = "" if reading["given_seeds"] is None else f" across {reading['given_seeds']} seeds"
        text += (f" By the number of configurations, {short(most)}, for another reason: with "
                 f"{article(space['state_dims'])} {space['state_dims']}-d state, {space['actions']} actions and a "
                 f"reward every step, {at_target} of its {scored} scored configurations reach the target, but its "
                 f"target sits at {reading['target_share']:.1%} of the maximum under a stochastic evaluation, so "
                 f"tuning there bought reliability{seeds}, not learning.")
    else:
        text += f" By the number of configurations, {short(most)}."
    for env, c in reading["continuous"].items():
        space = envs[env]["space"]
        reach = ("every configuration tried" if c["reach"] == c["scored"]
                 else f"{c['reach']} of the {c['scored']} configurations scored")
        text += (f" {short(env)} met its target with {reach}; with its {space['state_dims']}-d state and continuous "
                 "action, ")
        if c["moved"]:
            effects = sorted(effect for _, effect in c["moved"])
            by = f"{effects[0]:.2f}" + ("" if len(effects) == 1 else f" to {effects[-1]:.2f}")
            kinds = dict.fromkeys("horizon" if param == "gamma" else "scale" for param, _ in c["moved"])
            text += (f"the score moved by {by} with {' and '.join(kinds)} choices "
                     f"({', '.join(ROLES.get(param, param) for param, _ in c['moved'])}) and by at most ")
        else:
            text += (f"the score stayed within the seed-to-seed spread ({c['noise']:.2f}) with every scale and "
                     "horizon choice and moved by at most ")
        text += f"{c['coefficients']:.2f} with the loss coefficients, as long as the critic was trained."
    return text


def section_sensitivity(report, facts):
    report.add("### Hyperparameter sensitivity")
    report.figure(figures.SPREAD, spread_caption(facts))
    report.table(["env", "configs scored", "worst", "median", "best", "reaching the target"],
                 [[env, n, f"{lo:.2f}", f"{med:.2f}", f"{hi:.2f}", f"{ok}/{n}"]
                  for env, (n, lo, med, hi, ok) in facts["spread"].items()])
    reading = facts["tuning_reading"]
    lines = [f"{env}: {ok} of {n} scored configurations reach the target (scores {lo:.2f} to {hi:.2f}, "
             f"median {med:.2f})" for env, (n, lo, med, hi, ok) in facts["spread"].items()]
    if reading["search"]:
        cheap = ", where trials are cheap" if reading["search_cheapest"] else ""
        record = (f"The record mixes a wide random search ({'/'.join(map(short, reading['search']))}{cheap}) with "
                  "hand-picked steps, so")
    else:
        record = "The record holds hand-picked steps, so"
    report.add("In the tuning record, " + "; ".join(lines) + f". {record} the one-factor changes below are the "
               "fairer comparison: each changes one value of the final block (the entropy and value sweeps without "
               f"vf_coef = {fmt_value(facts['critic_off'])}, and the ablations), on training seeds "
               f"{facts['sweep_seeds']} (answers/sweeps/; the commands are given with the figures and the ablation "
               "table below).")
    s = facts["sensitivity"]
    rows = s["rows"]
    report.table(["env", "one-factor settings", "mean at target", "every seed at target", "worst mean",
                  "best mean", "best - worst, % of abs(target)"],
                 [[env, r["settings"], f"{r['at_target']}/{r['settings']}", f"{r['every_seed']}/{r['settings']}",
                   f"{r['low']['mean']:.2f} ({setting_label(r['low'])})",
                   f"{r['high']['mean']:.2f} ({setting_label(r['high'])})", f"{r['span']:.0%}"]
                  for env, r in rows.items()])
    below = "; ".join(f"{env}: " + (", ".join(f"{setting_label(b)} ({b['below']}/{b['seeds']} seeds below)"
                                              for b in r["below"]) or "none") for env, r in rows.items())
    measured = (f"Measured: relative to the size of its target, one-factor changes moved the mean score most on "
                f"{s['most']} ({rows[s['most']]['span']:.0%} of abs(target)) and least on {s['least']} "
                f"({rows[s['least']]['span']:.0%}); settings with a training seed below the target: {below}.")
    gains = [gain_sentence(env, facts) for env in reading["continuous"]]
    report.add(" ".join(part for part in [measured, given_sentence(facts), *gains] if part))
    report.add(sensitivity_reading(facts))


def action_space_reading(env, facts):
    """Discrete vs. continuous: what the continuous env's adaptations were worth, and the
    seed-to-seed consistency of each env."""
    r, e = facts["action_reading"][env], facts["envs"][env]
    target, space = e["target"], e["space"]
    text = ("Reading: the algorithm needed no adaptation; the policy head did. The clipped loss, GAE, the value "
            "target and the update loop are the same code for both action spaces, and ")
    if r["all_at_target"]:
        text += (f"none of the {words(r['choices'])} scaling choices was needed to reach {target:g}: removing any "
                 f"one of them leaves the score {'well ' if r['well_above'] else ''}above it")
    else:
        removed = joined(ROLES.get(g["param"], g["param"]) for g in r["below"])
        text += f"removing {removed} brings the mean below {target:g}"
    worth = [ROLES.get(param, param) for param in r["worth"]]
    if not worth:
        text += ", and none of them is worth more than the seed-to-seed spread"
    else:
        text += f", and {'only ' if len(worth) == 1 else ''}{joined(worth)} {'is' if len(worth) == 1 else 'are'} " \
                "worth more than the seed-to-seed spread"
    if "obs_norm" in r["worth"] and env in INPUTS:
        text += f" ({short(env)}'s {space['state_dims']} inputs mix {INPUTS[env]}, on different scales)"
    text += "."
    if r["gain"] is not None:
        param = r["gain"]["param"]
        text += (" The horizon mattered more than any of them (gamma, above)." if param == "gamma"
                 else f" {param} mattered more than any of them (above).")
    seeds = {other["earlier"]["seeds"] for other in facts["envs"].values()}
    across = f"Across {seeds.pop()} training seeds" if len(seeds) == 1 else "Across its training seeds each"
    spreads = ", ".join(f"{other} {o['earlier']['std']:.2f} ({o['earlier']['share']:.1%} of abs(target))"
                        for other, o in facts["envs"].items())
    pressed = ", ".join(f"{short(other)}'s are pressed against the {facts['envs'][other]['max_return']:g} ceiling"
                        for other in r["pressed"])
    text += (f" {across} the std of the benchmark scores is {spreads}: the continuous policy's results vary "
             f"{r['compared']} than {short(r['widest'])}'s" + (f" ({pressed})" if pressed else "") + ".")
    if not space["ends_early"]:
        landing = ", unlike LunarLander's landing" if r["widest"] == "LunarLander-v2" else ""
        text += (f" {short(env)}'s reward is dense and every episode has the same {space['max_steps']} steps, so "
                 f"there is no rare terminal event to catch{landing}.")
    return text


def section_action_spaces(report, facts):
    report.add("### Discrete vs. continuous action spaces")
    continuous = list(facts["action_reading"])
    ablations = facts["ablations"]
    space = facts["envs"][continuous[0]]["space"] if continuous else None
    compared = joined(f"{short(env)}'s {ROLES.get(g['param'], g['param'])}" for env, groups in ablations.items()
                      if env not in continuous for g in groups[1:])
    text = ("The same trainer, loss and GAE serve both action spaces; what changes is the policy head and three "
            "details the continuous case needs: a Gaussian with a state-dependent mean and a learned, "
            "state-independent log-std (log-probabilities and entropies summed over the "
            f"{space['action_dims']} action dimensions); the raw Gaussian sample is stored and only the env's copy "
            f"is clipped to [{space['low']:g}, {space['high']:g}], so PPO's ratio uses the density the action was "
            "drawn from; and an evaluated model clips its own samples, because the grader's plain env does not. ")
    text += " ".join(f"On top of these, the final {short(env)} block sets "
                     f"{words(facts['action_reading'][env]['choices'])} scaling choices." for env in continuous)
    equal, compared_runs = facts["repeats"]
    text += (f" Each row below removes one of them ({compared} is shown for comparison), on training seeds "
             f"{facts['sweep_seeds']}, made by `python -m tools.sweeps --env <env> --param <name> --values <value> --seeds "
             f"{facts['trial_seeds']}` with the row's name=value; the first row is the same seeds' runs of the block "
             "the sweeps ran, in its seed benchmark (`python -m tools.bench_ppo --env <env> --seeds "
             f"{facts['earlier_seeds']}` at commit {facts['earlier_commit']}). A run is fixed by its configuration and "
             f"seed: of the sweeps' runs that repeat that block, {equal} of {compared_runs} score exactly what the "
             "benchmark's run of the same seed scored.")
    report.add(text)
    rows = []
    for env, groups in ablations.items():
        for g in groups:
            label = "none (the block the sweeps ran)" if g["param"] is None else f"{g['param']}={g['value']}"
            steps = f"{g['steps_median']:,.0f} ({len(g['steps'])}/{g['runs']})" if g["steps"] else "never"
            rows.append([env, label, f"{g['mean']:.2f}", f"{g['worst']:.2f}", g["runs"], steps])
    report.table(["env", "change from the final block", "mean score", "worst seed", "seeds",
                  "median env steps to target (seeds reaching it)"], rows)
    for env in continuous:
        report.add(action_space_reading(env, facts))


def sample_reading(facts):
    """Why the envs need the samples they do, weighed against the measured episode counts."""
    r, envs = facts["sample_reading"], facts["envs"]
    text = ("Counted in episodes instead (the committed models, one seed each), the order is "
            + ", ".join(f"{env} {envs[env]['first_target']['episodes']:,}" for env in r["by_episodes"]) + ".")
    env = "CartPole-v0"
    if r["smallest_state"] == env and r["by_episodes"][:1] == [env]:
        e = envs[env]
        space = e["space"]
        traits = [f"{article(space['state_dims'])} {space['state_dims']}-d state", f"{words(space['actions'])} actions",
                  "a reward at every step"]
        if e["policy"]["determinism"] == "far":
            traits.append("a policy that can stay far from deterministic (above)")
        text += (f" CartPole has the smallest problem on every axis: {', '.join(traits[:-1])} and {traits[-1]}, so "
                 f"{magnitude(e['first_target']['episodes'])} episodes suffice.")
    env = "LunarLander-v2"
    if env in r["by_steps"]:
        e = envs[env]
        most = "the most" if r["by_steps"][-1] == env else "many"
        text += (f" LunarLander needs {most} steps: its episodes run to {e['space']['max_steps']} steps, and the "
                 f"+-{e['space']['landing_bonus']} bonus for landing or crashing comes only at the end, so with gamma "
                 f"{e['gamma']:g} the credit for a landing has to travel back over "
                 f"{magnitude(e['episode_length'], plural=True)} of steps, and the agent must first find out, by "
                 "exploring, that touching down gently pays more than hovering.")
    env = "Reacher-v4"
    if env in r["by_steps"] and env in r["by_episodes"]:
        e = envs[env]
        space, policy = e["space"], e["policy"]
        rank = r["by_steps"].index(env)
        steps = ("" if rank == len(r["by_steps"]) - 1
                 else ", which keeps its step count " + ("the lowest" if rank == 0 else "moderate"))
        shrink = (f" (and, over its training, shrinks its noise by a factor of {policy['shrink']:.0f})"
                  if policy["shrinks"] else "")
        text += (f" Reacher's reward is dense and its episodes short (exactly {space['max_steps']} steps){steps}, but "
                 f"it needs {'the most' if r['by_episodes'][-1:] == [env] else 'many'} episodes: the policy has to "
                 f"place a continuous {space['action_dims']}-d action precisely in {article(space['state_dims'])} "
                 f"{space['state_dims']}-d state{shrink}, and every episode is a fresh target position, so each one "
                 "teaches only a little.")
    return text


def section_sample_efficiency(report, facts):
    report.add("### Sample efficiency")
    seed = facts["model_seed"]  # None where the blocks' seeds differ
    seed, block_seed = (("its block's seed", "its block's seed") if seed is None
                        else (f"seed {seed}", f"the block's seed {seed}"))
    rows = []
    for env, e in facts["envs"].items():
        first, (low, high) = e["first_target"], e["steps_range"] or (None, None)
        rows.append([env, "never" if low is None else f"{e['validation']['steps_to_target_median']:,.0f}",
                     "-" if low is None else f"{low:,.0f}-{high:,.0f}",
                     f"{e['steps_trained_median']:,.0f}", f"{e['validation']['train_s_median']:.1f}",
                     "never" if first is None else f"{first['steps']:,} steps, {first['episodes']:,} episodes"])
    report.table(["env", f"median env steps until the rolling {facts['window']}-episode training mean reached the "
                         "target", "range over seeds", "env steps trained", "median training s",
                  f"committed model ({seed}): target reached after"], rows)
    order = facts["sample_reading"]["by_steps"]
    if order:
        medians = ", ".join(f"{env} {e['validation']['steps_to_target_median']:,.0f} (reached by "
                            f"{len(e['steps_to_target'])}/{e['validation']['seeds']} seeds)"
                            for env, e in ((env, facts["envs"][env]) for env in order))
        report.add(f"Measured (`python -m tools.bench_ppo --env <env>`, on each env's validation seeds, rolling mean of "
                   f"the last {facts['window']} training episodes; the last column from `learned_policy/<env>/"
                   f"metrics.csv`, written by `python ppo.py --env <env>` with {block_seed}): ordered by env "
                   f"steps, {medians}. " + sample_reading(facts))


def sweep_sentence(env, sweep, param, target):
    """What a sweep showed on one env, in one sentence, read off the numbers."""
    summary = sweep["summary"]
    worst, best = sweep["worst"], sweep["best"]
    return (f"on {env} the mean score ranges from {summary[worst][0]:.2f} ({param}={fmt_value(worst)}) "
            f"to {summary[best][0]:.2f} ({param}={fmt_value(best)}), and {len(sweep['at_target'])} "
            f"of {len(summary)} values keep the mean at the target "
            f"({', '.join(fmt_value(v) for v in sweep['at_target']) or 'none'})")


def sweep_section(report, title, param, facts, reading):
    """A sweep's figure, its table, and what the numbers say, then how to read them."""
    report.add(f"### {title}")
    sweeps = {env: facts["sweeps"][env, param] for env in facts["envs"]}
    commands = "; ".join(f"`{sweep['command']}`" for sweep in sweeps.values())
    report.figure(figures.sweep_name(param), f"{param} sweep, everything else as the final block. Training seeds "
                                             f"{facts['sweep_seed_list']}; each point is one training seed's "
                                             f"{facts['episodes']}-episode score, each curve the mean of the seeds' "
                                             f"rolling training return. Made by {commands}.")
    report.add(f"The runs of the figure (commands in its caption), each value's mean over training seeds "
               f"{facts['sweep_seeds']}:")
    report.table(["env", param, "mean score", "worst seed", "seeds"],
                 [[env, value, f"{mean:.2f}", f"{low:.2f}", n]
                  for env, sweep in sweeps.items() for value, (mean, low, n) in sweep["summary"].items()])
    report.add("Measured: " + "; ".join(sweep_sentence(env, sweep, param, facts["envs"][env]["target"])
                                        for env, sweep in sweeps.items()) + ".")
    report.add(reading)


def entropy_reading(facts):
    r, envs = facts["entropy_reading"], facts["envs"]
    zero = fmt_value(r["no_bonus"])
    if len(r["zero_reaches"]) == len(envs):
        text = (f"Reading: no env needed an entropy bonus to reach its target (ent_coef = {zero} reaches it on all "
                f"{words(len(envs))})")
    else:
        missed = [short(env) for env in envs if env not in r["zero_reaches"]]
        text = f"Reading: {joined(missed)} needed an entropy bonus to reach the target (ent_coef = {zero} misses it)"
    most = r["most"]
    role = "a cost, not a need" if r["cost"] else "a need"
    text += f", and exploration mattered most on {short(most)}, there as {role}."
    if most == "LunarLander-v2" and r["cost"]:
        e = envs[most]
        text += (f" Its {e['space']['actions']} actions start uniform and {e['num_envs']} envs run in parallel, so the "
                 "policy's own randomness already finds the landing pad; a strong bonus keeps the policy from "
                 "committing to the precise sequence of engine firings a soft landing takes, and every crash costs "
                 f"{e['space']['landing_bonus']}.")
    env = "CartPole-v0"
    if env in r["indifferent"]:
        far = envs[env]["policy"]["determinism"] == "far"
        text += (" CartPole is indifferent" + (": its trained policy stays far from deterministic anyway (the entropy "
                                               "above), because balancing tolerates a wrong push now and then"
                                               if far else "") + ".")
    env = "Reacher-v4"
    if env in r["indifferent"]:
        values = facts["sweeps"][env, "ent_coef"]["values"]
        moved = "stayed within" if r["within"][env] else "moved beyond"
        text += (f" Reacher is indifferent{' too' if 'CartPole-v0' in r['indifferent'] else ''}, for another reason: "
                 "for a Gaussian, the bonus adds a constant ent_coef per action dimension to the gradient of the "
                 "log-std whatever the current std, while the policy-gradient term (with advantages normalised to unit "
                 "scale per minibatch) and a reward that charges for every wasted movement pull the other way; from "
                 f"{fmt_value(values[0])} to {fmt_value(values[-1])} the scores {moved} the seed-to-seed spread.")
    for env, s in r["initial_std"].items():
        when = ("on no seed" if s["later"] is None else "later" if s["later"] else "sooner")
        score = "about the same" if s["same_score"] else "a higher" if s["higher_score"] else "a lower"
        text += (f" Exploration in {short(env)} comes from the Gaussian's initial std instead, which the init_log_std "
                 f"ablation above measures: starting at std {s['ablation']:.2g} instead of {s['block']:.2g} reached "
                 f"the target {when}, at {score} final score.")
    return text


def value_reading(facts):
    r, envs = facts["value_reading"], facts["envs"]
    untrained = "; ".join(f"{env} {u['mean']:.2f} (worst seed {u['worst']:.2f}, target {envs[env]['target']:g})"
                          for env, u in r["untrained"].items())
    explained = ", ".join(f"{env} {e['policy']['ev_mean']:.2f} over the whole run and {e['policy']['ev_end']:.2f} "
                          f"over the last {facts['last']} iterations" for env, e in envs.items())
    first = (f"Reading: vf_coef = {fmt_value(facts['critic_off'])} is the informative value, because it leaves the "
             "critic at its random initialisation, so GAE runs on untrained values and the advantages are little more "
             f"than normalised discounted returns: {untrained or 'not measured yet'}. The fraction of the return "
             f"targets' variance the committed models' critics explain (`learned_policy/<env>/metrics.csv`): "
             f"{explained}.")

    def where(found):
        if len(found) == len(envs):
            return f"on all {words(len(envs))} envs"
        return ("only on " if len(found) == 1 else "on ") + joined(map(short, found)) if found else "on no env"

    text = (f"So the critic matters {where(r['matters'])}, and its coefficient above zero matters "
            f"{where(r['weight'])}.")
    low = r["lowest_ev"]
    if r["lowest_is_little"] and r["lowest_short"]:
        text += (f" Explained variance is not the measure of a critic's use: {short(low)}'s critic explains little "
                 f"of its targets' variance, yet training without it falls {'far ' if r['lowest_far_short'] else ''}"
                 "short of the target. A likely reason: even a critic that tracks little more than the level of the "
                 "return as the policy improves, and bootstraps the value at the "
                 f"{envs[low]['space']['max_steps']}-step time limit instead of treating it as a crash, changes the "
                 "advantages a great deal.")
    if r["needs_most"] == "LunarLander-v2":
        e = envs[r["needs_most"]]
        text += (f" LunarLander needs the most from its critic: its returns run over up to {e['space']['max_steps']} "
                 f"steps at gamma {e['sweep_gamma']:g} and swing by {magnitude(e['landing_swing'], plural=True)} of "
                 "points with the landing or crash at the end, so without a baseline the advantage of an early action "
                 "is buried in that noise.")
    env = r["easiest"]
    if env == "Reacher-v4":
        e = envs[env]
        reach = ""
        if env in r["reaching"]:
            which = "the only ones" if r["reaching"] == [env] else "among those"
            below = ", though far below the final block" if env in r["far_below"] else ""
            reach = f", and its untrained-critic runs are {which} that still reach their target{below}"
        text += (f" Reacher's targets are the easiest to fit (dense reward, gamma {e['sweep_gamma']:g}, an effective "
                 f"horizon of about {e['sweep_horizon']:.0f} steps){reach}.")
    if len(r["weight"]) < len(envs):
        clips = sorted({e["max_grad_norm"] for e in envs.values()})
        weights = joined(map(str, r["weights"]))
        did = (f", and {joined(map(short, r['weight']))} {'is' if len(r['weight']) == 1 else 'are'} where they did"
               if r["weight"] else ", and on no env did they")
        text += (" Why the coefficient's size matters so little: the actor and the critic are separate networks, and "
                 "Adam divides each parameter's step by a running estimate of its own gradient's size, so a constant "
                 "factor on the critic's loss cancels out (up to Adam's epsilon). It acts only through the "
                 f"gradient-norm clip (max_grad_norm {joined(map(fmt_value, clips))}), which is applied to both "
                 "networks' gradients together, so a larger critic share of that norm shrinks the actor's step on that "
                 f"minibatch. That is the only channel by which {weights} can differ{did}.")
    return first + "\n\n" + text


def section_analysis(report, facts):
    report.add(f"## {SECTIONS['analysis']} Analysis", analysis_intro(facts))
    section_sensitivity(report, facts)
    section_action_spaces(report, facts)
    section_sample_efficiency(report, facts)
    sweep_section(report, "Exploration vs. exploitation: the entropy coefficient", "ent_coef", facts,
                  entropy_reading(facts))
    sweep_section(report, "Value function importance: the value coefficient", "vf_coef", facts, value_reading(facts))


def markdown(facts):
    """The whole report, answers/answers.md."""
    report = Report()
    report.add("# Policy gradients: NPG and PPO, report",
               "Every figure and table below was made by `python -m tools.make_report` from logs that the named "
               "commands wrote; `python -m tools.reproduce` reruns the trainings. "
               f"Machine: {facts['cores']} CPU cores, no GPU.")
    section_npg(report, facts["npg"])
    report.add(f"## {SECTIONS['ppo']} PPO: hyperparameters, final configurations, learning curves")
    for env in facts["envs"]:
        section_ppo_env(report, env, facts)
    section_analysis(report, facts)
    return "\n".join(report.lines)


def results_table(facts):
    """The README's results table: the final blocks on their validation seeds, the tuning seeds apart."""
    lines = ["| env | target | validation seeds (out of sample) | mean, min | at target | median training time | "
             "tuning seeds (in sample): mean, min | at target |", "|---|---|---|---|---|---|---|---|"]
    for env, e in facts["envs"].items():
        cells = [e["validation_seeds"]]
        for kind in ("validation", "tuning"):
            bench = e[kind]
            if bench is None:  # no candidate run has the final block (the validation benchmark is always there)
                cells += ["not measured yet", ""]
                continue
            cells += [f"{bench['score_mean']:.2f}, {bench['score_min']:.2f}", f"{bench['passed']}/{bench['seeds']}"]
            cells += [f"{bench['train_s_median']:.0f} s"] if kind == "validation" else []
        lines.append(f"| {env} | {e['target']:g} | " + " | ".join(cells) + " |")
    lines.append("")
    lines.append(f"Each score is the mean over {facts['episodes']} fresh evaluation episodes of one training seed, "
                 "trained with the final block; measured with `python -m tools.bench_ppo --env <env>` (validation seeds, its "
                 "default) and on the candidate runs of answers/bench/candidates/ whose block is the final one (tuning "
                 f"seeds), on {facts['cores']} CPU cores, one training at a time; the table is written by "
                 "`python -m tools.make_report`.")
    return "\n".join(lines)

"""The experiment plan: which command makes which committed artefact, on which seeds.

Declared once, here. reproduce.py runs it, make_report.py names its commands beside what they
made, the scripts take their targets and seeds from it, and test_plan.py checks the README's
command lists against it. It imports nothing (no numpy, no torch), so that reproduce.py can read
it without loading the trainers.
"""
# The handout's targets: a PPO policy passes at a mean over 100 evaluation episodes at or above its
# env's; NPG's mean reward should go above NPG_TARGET. ppo.py and train_npg.py import them from here.
TARGETS = {"CartPole-v0": 195.0, "LunarLander-v2": 200.0, "Reacher-v4": -7.0}
PPO_ENVS = list(TARGETS)
# Each env's definition in gymnasium 0.29.1, as the report describes it (tests/test_plan.py checks
# the spaces and time limits against gymnasium's): the state's and the action's sizes, the range
# of a continuous action, the time limit, the reward of a step where it is constant, the bonus at
# a landing or crash, and whether an episode can end before the time limit.
ENV_DEFINITIONS = {
    "CartPole-v0": {"state_dims": 4, "actions": 2, "max_steps": 200, "step_reward": 1, "ends_early": True},
    "LunarLander-v2": {"state_dims": 8, "actions": 4, "max_steps": 1000, "landing_bonus": 100, "ends_early": True},
    "Reacher-v4": {"state_dims": 11, "action_dims": 2, "low": -1.0, "high": 1.0, "max_steps": 50,
                   "ends_early": False},
}
NPG_TARGET = 190
NPG_HINT_ITERATIONS = 15  # the handout's hint: above NPG_TARGET "in about 15 steps"
# What the course grader asserts of val over 100 episodes, strictly above: 195 for both envs it
# retrains (for LunarLander-v2 too, under the handout's 200); Reacher-v4's is the handout's -7.
GRADER_THRESHOLDS = {"CartPole-v0": 195.0, "LunarLander-v2": 195.0, "Reacher-v4": -7.0}
RETRAINED = ["CartPole-v0", "LunarLander-v2"]  # the envs the grader trains with their yaml block
GRADER_TIMEOUT_S = 20 * 60
# The handout's rule for that timeout on a slower machine: "trains in less than 12 minutes on
# your local machine".
LOCAL_BUDGET_S = 12 * 60
EVAL_SEED = 2025  # seed of the evaluation episodes of `ppo.py --eval`, the GIFs and the submission checks
RUN_FILES = ("model.pt", "metrics.csv", "learning_curve.png")  # what a PPO training writes to <out>/<env>/

# Training seeds. The blocks were chosen on TUNING_SEEDS, 100-114 and CARTPOLE_TUNING (tune.py and
# the sweeps use the first three, TRIAL_SEEDS; the candidate runs of CANDIDATE_RUNS name theirs);
# VALIDATION_SEEDS were fixed before any run on them and measure a final block only. The history:
# LunarLander's first final block failed on seed 1000 of 1000-1019, so its block changed and its
# validation moved to 2000-2019; after its next change (eval_every 8) it moved to 3000-3019. Issue
# 18 asked for a pass rate a grader's one fresh seed can rely on, measured on 100 seeds: every env
# then moved to 860000 and up (100 seeds for the two envs the grader retrains, 20 for Reacher-v4),
# a range no run, tuning or issue had used, fixed in a commit before any run on it.
TUNING_SEEDS = "0-9"
VALIDATION_SEEDS = {"CartPole-v0": "860000-860099", "LunarLander-v2": "860000-860099", "Reacher-v4": "860000-860019"}
# The first final blocks that failed on their validation seeds, each with the seeds it was run on:
# the runs before it stopped in FIRST_BLOCK.format(env=env, ext="csv"), its block in ext "yaml".
FIRST_BLOCKS = {"LunarLander-v2": "1000-1019"}
FIRST_BLOCK = "answers/bench/{env}__validation_first_block.{ext}"
# The seed benchmark of the block that the sweeps of 2.7 ran, on TUNING_SEEDS, made at a commit from
# before evaluation during training and the CPU pins (its command: EARLIER_COMMAND at that commit).
EARLIER_BLOCK = "answers/bench/earlier_block/{env}.csv"
EARLIER_COMMIT = "96a7391"
EARLIER_COMMAND = "-m tools.bench_ppo --env {env} --seeds " + TUNING_SEEDS + " --csv " + EARLIER_BLOCK
CPU_CORES = 2  # of the machine that measured every committed log; no log records it
TRIAL_SEEDS = "0-2"
NPG_SEEDS = "0-19"

# The seed benchmark of a final block, on its validation seeds (the CSV has {env}); the in-sample
# figures are the candidate runs, in CANDIDATES, whose block is the final one.
VALIDATION_CSV = "answers/bench/{env}__validation.csv"
CANDIDATES = "answers/bench/candidates"
# CartPole's failure rate on fresh seeds is a few percent, so its candidates run on 100 tuning seeds
# beside the two failing seeds of earlier runs (100, a tuning seed, and 52009, from issue 18).
CARTPOLE_TUNING = "100,52009,5000-5099"
# The candidate blocks tried on tuning seeds: name -> (env, seeds) of CANDIDATES/<name>.yaml and .csv.
CANDIDATE_RUNS = {
    "cp_a": ("CartPole-v0", "100-109"), "cp_b": ("CartPole-v0", "100-109"), "cp_c": ("CartPole-v0", "100-109"),
    "cp_d": ("CartPole-v0", "100-109"), "cp_e": ("CartPole-v0", "100-109"),
    "cp_f": ("CartPole-v0", CARTPOLE_TUNING),
    "cp_g": ("CartPole-v0", "5000-5019"),  # the final block (cp_f + confirm_stop), one training at a time
    "cp_h": ("CartPole-v0", "100,52009,5000-5011"),  # stopped there: 2 of 14 seeds failed
    "cp_i": ("CartPole-v0", "100,52009,5000-5025,5027"),  # stopped there: 1.6x cp_f's env steps
    "ll_a": ("LunarLander-v2", "100,108,0-4"), "ll_b": ("LunarLander-v2", "100,108,2,3,5,6"),
    "ll_c": ("LunarLander-v2", "100,108,2,3,5,6"),
    "ll_d": ("LunarLander-v2", "100,108,2,3,5,6"), "ll_e": ("LunarLander-v2", "100,108,2,3,5,6"),
    "ll_f": ("LunarLander-v2", "100"),
    "re_a": ("Reacher-v4", "0-4"), "re_b": ("Reacher-v4", "1,4,5"),
}
# Section 2.7's sweeps, each as the values its command passes (yaml spelling): the one-factor
# sweeps run on every env, the ablations switch off what only some envs' blocks use.
ONE_FACTOR_SWEEPS = {"ent_coef": "0 0.001 0.01 0.05", "vf_coef": "0 0.25 0.5 1.0"}
ABLATIONS = {
    "LunarLander-v2": {"obs_norm": "false"},
    "Reacher-v4": {"obs_norm": "false", "reward_scale": "false", "init_log_std": "0.0"},
}
SWEEPS = ([(env, param, values) for env in PPO_ENVS for param, values in ONE_FACTOR_SWEEPS.items()]
          + [(env, param, values) for env, params in ABLATIONS.items() for param, values in params.items()])


def bench_command(env):
    return f"-m tools.bench_ppo --env {env} --seeds {VALIDATION_SEEDS[env]} --csv {VALIDATION_CSV.format(env=env)}"


def candidate_command(name):
    env, seeds = CANDIDATE_RUNS[name]
    return f"-m tools.bench_ppo --env {env} --config {CANDIDATES}/{name}.yaml --seeds {seeds} --csv {CANDIDATES}/{name}.csv"


def sweep_paths(env, param):
    """The sweep's rows (one per value and seed), its learning curves, and the block (seed aside)
    whose one value each of its runs changes."""
    stem = f"answers/sweeps/{env}__{param}"
    return [stem + ".csv", stem + "__curves.csv", stem + "__block.yaml"]


def sweep_command(env, param, values):
    return f"-m tools.sweeps --env {env} --param {param} --values {values} --seeds {TRIAL_SEEDS}"


# The tuning record that sweeps (and tune.py) rewrite from the study they add their trials to.
RECORD = ["answers/tune.db", "hyperparameters.yaml"]

# Each part of the plan, in order: its commands (run as `python <command>` in the project's folder),
# each with the committed files it writes.
STEPS = {
    "npg": [
        ("train_npg.py", ["learned_policy/NPG/expert_theta.npy", "learned_policy/NPG/rewards.csv",
                          "answers/npg_curve.png"]),
        (f"train_npg.py --seeds {NPG_SEEDS}", ["answers/npg_seeds.csv"]),
        ("train_npg.py --eval --gif answers/npg_cartpole.gif", ["answers/npg_cartpole.gif"]),
    ],
    "ppo": [step for env in PPO_ENVS for step in (
        (f"ppo.py --env {env}", [f"learned_policy/{env}/{name}"
                                 for name in ("model.pt", "metrics.csv", "learning_curve.png")]),
        (f"ppo.py --env {env} --eval --gif answers/ppo_{env}.gif", [f"answers/ppo_{env}.gif"]),
    )],
    "report": [("-m tools.make_report", ["answers/answers.md", "answers/answers.pdf", "README.md"])],
    "bench": [(bench_command(env), [VALIDATION_CSV.format(env=env)]) for env in PPO_ENVS],
    "candidates": [(candidate_command(name), [f"{CANDIDATES}/{name}.csv"]) for name in CANDIDATE_RUNS],
    "sweeps": [(sweep_command(env, param, values), sweep_paths(env, param) + RECORD)
               for env, param, values in SWEEPS],
}
DEFAULT_PARTS = ["npg", "ppo", "report"]  # the long parts (bench, candidates, sweeps) only when asked for

# The trainings of these parts give the same files whatever runs beside them, so reproduce.py runs
# their chains at once, one per core. A chain is a step and the steps that read what it wrote (a
# GIF is recorded from the model its training saved). The measurement parts (bench, candidates,
# sweeps) time their runs: they run one command at a time with nothing beside them, and the
# report waits for everything before it.
PARALLEL_PARTS = ("npg", "ppo")
NEEDS = {"train_npg.py --eval --gif answers/npg_cartpole.gif": "train_npg.py",
         **{f"ppo.py --env {env} --eval --gif answers/ppo_{env}.gif": f"ppo.py --env {env}" for env in PPO_ENVS}}


def stages(parts):
    """The commands of `parts` as stages run one after another. A stage is a list of chains that
    may run at once (those of consecutive parallel parts together), a chain a list of commands
    run in order."""
    result, last_parallel = [], False
    for part in parts:
        if part not in PARALLEL_PARTS:
            result += [[[command]] for command in commands([part])]
            last_parallel = False
            continue
        if not last_parallel:
            result.append([])
        chains = result[-1]
        for command in commands([part]):
            if command in NEEDS:
                next(chain for chain in chains if NEEDS[command] in chain).append(command)
            else:
                chains.append([command])
        last_parallel = True
    return result


def maker(path):
    """The command of the plan that writes the committed file `path`."""
    return next(command for steps in STEPS.values() for command, made in steps if path in made)


def commands(parts):
    return [command for part in parts for command, _ in STEPS[part]]


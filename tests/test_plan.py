"""The experiment plan (plan.py) against the copies that must agree with it: the handout modules'
targets and the README's command lists."""
import os
import re
import subprocess
import sys

import yaml

import plan

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))  # the project's folder
README = open(os.path.join(HERE, "README.md")).read()


def readme_commands(script):
    """Each `python <script> ...` command in the README's code blocks, with `for env in ...; do`
    loops expanded and trailing comments cut."""
    commands = []
    for block in re.findall(r"```bash\n(.*?)```", README, re.S):
        loop = None
        for line in block.splitlines():
            line = line.split("#")[0].strip()
            if line.startswith("for env in"):
                loop = line[len("for env in"):].split(";")[0].split()
            elif line == "done":
                loop = None
            elif line.startswith(f"python {script} "):
                command = line[len("python "):]
                commands += [command.replace("$env", env) for env in loop] if loop else [command]
    return commands


def test_the_readme_names_only_parts_of_the_plan():
    parts = re.findall(r"python -m tools\.reproduce --only (\w+)", README)
    assert parts and set(parts) <= set(plan.STEPS)


def test_the_readmes_sweep_list_is_the_plans():
    assert set(readme_commands("-m tools.sweeps")) == set(plan.commands(["sweeps"]))


def test_the_readmes_artefact_commands_are_in_the_plan():
    planned = set(plan.commands(plan.STEPS))
    # A command that writes a committed file (a GIF, the per-seed CSV) is a step of the plan.
    for script in ("train_npg.py", "ppo.py"):
        for command in readme_commands(script):
            if "--gif answers/" in command or "--seeds" in command:
                assert command in planned, command
    # The benchmarks shown run validation seeds of the plan, or its tuning seeds.
    bench_seeds = set(plan.VALIDATION_SEEDS.values()) | {plan.TUNING_SEEDS}
    for command in readme_commands("-m tools.bench_ppo"):
        seeds = re.search(r"--seeds (\S+)", command)
        assert seeds is None or seeds.group(1) in bench_seeds, command


def test_plan_and_reproduce_load_no_numerical_library():
    code = "from tools import reproduce; import sys; print(sorted({'numpy', 'torch', 'optuna'} & set(sys.modules)))"
    out = subprocess.run([sys.executable, "-c", code], cwd=HERE, capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_every_candidate_block_has_its_command_in_the_plan():
    folder = os.path.join(HERE, plan.CANDIDATES)
    names = {file[:-len(".yaml")] for file in os.listdir(folder) if file.endswith(".yaml")}
    assert names == set(plan.CANDIDATE_RUNS)
    for name, (env, _) in plan.CANDIDATE_RUNS.items():
        with open(os.path.join(folder, name + ".yaml")) as f:
            assert list(yaml.safe_load(f)) == [env], name


def test_stages_run_every_command_once_and_each_after_what_it_needs():
    parts = list(plan.STEPS)
    planned = plan.stages(parts)
    flat = [command for stage in planned for chain in stage for command in chain]
    assert sorted(flat) == sorted(plan.commands(parts))
    for stage in planned:
        for chain in stage:
            for command in chain:
                if command in plan.NEEDS:
                    assert chain.index(plan.NEEDS[command]) < chain.index(command)
    # A measurement runs alone: its stage holds that one command.
    measured = set(plan.commands(["bench", "candidates", "sweeps"]))
    assert all(stage == [[stage[0][0]]] for stage in planned if stage[0][0] in measured)
    # The report comes after every training.
    report = next(i for i, stage in enumerate(planned) if stage == [plan.commands(["report"])])
    trainings = set(plan.commands(plan.PARALLEL_PARTS))
    assert all(i < report for i, stage in enumerate(planned) for chain in stage for c in chain if c in trainings)


def test_the_env_definitions_are_gymnasiums():
    import gymnasium as gym
    import numpy as np

    for env_id, definition in plan.ENV_DEFINITIONS.items():
        env = gym.make(env_id)
        observations, actions = env.observation_space, env.action_space
        found = {"state_dims": int(np.prod(observations.shape)), "max_steps": env.spec.max_episode_steps}
        if isinstance(actions, gym.spaces.Discrete):
            found["actions"] = int(actions.n)
        else:
            found.update(action_dims=int(np.prod(actions.shape)), low=float(actions.low.min()),
                         high=float(actions.high.max()))
        if "step_reward" in definition:  # a constant reward: the first step's
            env.reset(seed=0)
            found["step_reward"] = env.step(env.action_space.sample())[1]
        env.close()
        assert {k: definition[k] for k in found} == found, env_id
    assert list(plan.ENV_DEFINITIONS) == plan.PPO_ENVS

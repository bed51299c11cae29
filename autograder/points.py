"""The tests' names and points: the one table of weights (docs/grading.md shows it).

Kept apart from checks.py, which loads the reference and torch, so that the command line can
check its flags and read the submission before any of that.
"""
from plan import RETRAINED

# name -> points. The retrainings count only in a full grade (not with --quick).
POINTS = {
    "extract_features": 4,
    "compute_softmax": 4,
    "compute_action_distribution": 4,
    "compute_log_softmax_grad": 5,
    "compute_fisher_matrix": 6,
    "compute_value_gradient": 6,
    "compute_eta": 4,
    "expert_theta.npy": 6,
    "compute_gae_returns/bootstrap": 4,
    "compute_gae_returns/dones": 5,
    "ppo_loss/discrete": 4,
    "ppo_loss/continuous": 4,
    "ActorCritic.action_value": 5,
    "ContinuousActorCritic.action_value": 5,
    "model.pt/CartPole-v0": 5,
    "model.pt/LunarLander-v2": 6,
    "model.pt/Reacher-v4": 6,
    "retrain/CartPole-v0": 5,
    "retrain/LunarLander-v2": 8,
    "answers.pdf": 4,
}
RETRAIN_TESTS = [f"retrain/{env}" for env in RETRAINED]

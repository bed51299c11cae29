CartPole-v0:
  epochs: 40
  num_envs: 8
  gamma: 0.99
  gae_lambda: 0.95
  lr: 0.001
  num_steps: 128
  minibatch_size: 256
  clip_ratio: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  update_epochs: 10
  seed: 42
  anneal_lr: true

LunarLander-v2:
  epochs: 150
  num_envs: 16
  gamma: 0.999
  gae_lambda: 0.98
  lr: 0.001
  num_steps: 256
  minibatch_size: 512
  clip_ratio: 0.2
  ent_coef: 0.005
  vf_coef: 0.5
  update_epochs: 8
  seed: 42
  anneal_lr: true
  obs_norm: true

Reacher-v4:
  epochs: 100
  num_envs: 16
  gamma: 0.99
  gae_lambda: 0.95
  lr: 0.001
  num_steps: 512
  minibatch_size: 512
  clip_ratio: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  update_epochs: 10
  seed: 42
  anneal_lr: true
  obs_norm: true
  reward_scale: true
  init_log_std: -1.0

# --- Tuning record: written by tune.py (python tune.py --write_record); do not edit. ---
tuning_record:
  CartPole-v0:
  - trial: 0
    source: given
    state: complete
    score_mean: 198.42
    scores: [200.0, 192.46, 199.78, 199.07, 199.31, 199.96, 197.07, 198.58, 200.0, 197.98]
    seeds_passed: 9
    train_s_median: 7.0
    config: {epochs: 60, num_envs: 8, gamma: 0.99, gae_lambda: 0.95, lr: 0.001, num_steps: 128, minibatch_size: 256,
      clip_ratio: 0.2, ent_coef: 0.0, vf_coef: 0.5, update_epochs: 10, anneal_lr: true}
  - trial: 1
    source: given
    state: complete
    score_mean: 189.08
    scores: [192.75, 175.73, 200.0, 200.0, 200.0, 194.35, 150.14, 185.74, 200.0, 192.13]
    seeds_passed: 4
    train_s_median: 11.0
    config: {epochs: 80, num_envs: 8, gamma: 0.99, gae_lambda: 0.95, lr: 0.001, num_steps: 128, minibatch_size: 256,
      clip_ratio: 0.2, ent_coef: 0.0, vf_coef: 0.5, update_epochs: 10, anneal_lr: true}
  - trial: 2
    source: given
    state: complete
    score_mean: 196.91
    scores: [199.52, 198.29, 199.47, 194.03, 198.5, 198.9, 197.63, 183.11, 199.61, 200.0]
    seeds_passed: 8
    train_s_median: 4.1
    config: {epochs: 60, num_envs: 16, gamma: 0.99, gae_lambda: 0.95, lr: 0.001, num_steps: 64, minibatch_size: 512,
      clip_ratio: 0.2, ent_coef: 0.0, vf_coef: 0.5, update_epochs: 10, anneal_lr: true}
  - trial: 3
    source: given
    state: complete
    score_mean: 195.17
    scores: [198.41, 197.18, 198.18, 200.0, 197.82, 199.84, 169.6, 198.73, 194.0, 197.97]
    seeds_passed: 8
    train_s_median: 6.6
    config: {epochs: 60, num_envs: 8, gamma: 0.99, gae_lambda: 0.95, lr: 0.002, num_steps: 128, minibatch_size: 512,
      clip_ratio: 0.2, ent_coef: 0.0, vf_coef: 0.5, update_epochs: 10, anneal_lr: true}
  LunarLander-v2:
  - trial: 1
    source: given
    state: complete
    score_mean: 238.05
    scores: [257.95, 245.82, 210.37]
    seeds_passed: 3
    train_s_median: 69.1
    config: {epochs: 150, num_envs: 16, gamma: 0.999, gae_lambda: 0.98, lr: 0.001, num_steps: 256, minibatch_size: 512,
      clip_ratio: 0.2, ent_coef: 0.005, vf_coef: 0.5, update_epochs: 8, anneal_lr: true, obs_norm: true}

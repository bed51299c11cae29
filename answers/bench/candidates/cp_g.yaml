CartPole-v0:
  epochs: 150
  num_envs: 16
  gamma: 0.995
  gae_lambda: 0.98
  lr: 0.001
  num_steps: 64
  minibatch_size: 512
  clip_ratio: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  update_epochs: 10
  seed: 42
  anneal_lr: true
  obs_norm: true
  hidden_sizes:
  - 64
  - 64
  eval_every: 5
  stop_score: 199.5
  confirm_stop: true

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

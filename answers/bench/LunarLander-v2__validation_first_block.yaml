LunarLander-v2:
  epochs: 300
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
  anneal_lr: true
  obs_norm: true
  eval_every: 4
  stop_score: 230.0

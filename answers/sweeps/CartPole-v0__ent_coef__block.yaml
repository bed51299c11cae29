epochs: 80
num_envs: 16
gamma: 0.995
gae_lambda: 0.98
lr: 0.001
num_steps: 64
minibatch_size: 512
clip_ratio: 0.2
vf_coef: 0.5
update_epochs: 10
anneal_lr: true
obs_norm: true
hidden_sizes:
- 128
- 128
ent_coef: 0.0

# config/cheetah_non_stationary_vel.yaml with train.seed: 0, train.precision=bf16, train.collect_beside_updates=true (scripts/train_seeds.sh)
env:
  robot: half_cheetah
  episode_length: 800
  frame_skip: 5
  observe_forward_position: false
  ctrl_cost_weight: 0.05
  reset_noise:
    qpos: 0.1
    qvel: 0.1
  tasks:
    family: goal_velocity
    low: 0.5
    high: 3.0
    num_train: 100
    num_test: 30
    seed: 1
  trigger:
    mode: location
    min_interval_steps: 100
    max_interval_steps: 300
    landmark_spacing: 10.0
    landmark_jitter: 5.0
encoder:
  hidden:
  - 200
  - 200
  - 200
  num_classes: 1
  latent_dim: 1
  context_length: 10
  learned_prior: false
  prior_std: 0.5
decoder:
  hidden:
  - 200
  - 200
reconstruction:
  lr: 0.0003
  batch_size: 256
  max_steps: 1000
  alpha_kl: 1e-3
  beta_kl: 1e-3
  validation_fraction: 0.2
  patience: 300
sac:
  hidden:
  - 300
  - 300
  - 300
  lr: 0.0003
  gamma: 0.99
  tau: 0.005
train:
  epochs: 80
  seed: 0
  threads: 2
  buffer_capacity: 1000000
  collect_episodes: 4
  sac_steps: 2000
  sac_batch_size: 256
  checkpoint_every: 1
  snapshot_buffer: true
  next_z: same
  precision: bf16
  collect_beside_updates: true
eval:
  episodes: 5
  switching:
    mode: time
    min_interval_steps: 100
    max_interval_steps: 200
  tolerance: 0.3

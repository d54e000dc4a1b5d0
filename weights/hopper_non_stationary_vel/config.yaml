env:
  robot: hopper
  episode_length: 800
  frame_skip: 4
  ctrl_cost_weight: 1.0e-3
  direction_reward_weight: 1.0
  alive_bonus: 3.0
  contact_cost_weight: 0.0
  healthy_z_range: [0.7, .inf]
  reset_noise:
    qpos: 0.005
    qvel: 0.005
    qvel_distribution: uniform
  tasks:
    family: goal_velocity
    low: 0.5
    high: 3.0
    num_train: 100
    num_test: 30
    seed: 1
  trigger:
    mode: location
    min_interval_steps: 250
    max_interval_steps: 500
    landmark_spacing: 3.0
    landmark_jitter: 1.5
encoder:
  hidden: [200, 200, 200]
  num_classes: 1
  latent_dim: 1
  context_length: 10
  learned_prior: false
  prior_std: 0.5
decoder:
  hidden: [200, 200]
reconstruction:
  lr: 3.0e-4
  batch_size: 256
  max_steps: 1000
  alpha_kl: 1e-3
  beta_kl: 1e-3
  validation_fraction: 0.2
  patience: 300
sac:
  hidden: [300, 300, 300]
  lr: 3.0e-4
  gamma: 0.99
  tau: 5.0e-3
train:
  epochs: 100
  seed: 0
  threads: 1
  buffer_capacity: 1000000
  collect_episodes: 10
  sac_steps: 2000
  sac_batch_size: 256
  checkpoint_every: 1
  snapshot_buffer: true
  next_z: same
eval:
  episodes: 5
  switching: {mode: time, min_interval_steps: 250, max_interval_steps: 500}
  tolerance: 0.3
  settle_window: 25
  exclude_after_change: 250

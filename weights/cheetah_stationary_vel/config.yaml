env:
  robot: half_cheetah
  episode_length: 200
  frame_skip: 5
  observe_forward_position: false
  ctrl_cost_weight: 0.05
  reset_noise:
    qpos: 0.1
    qvel: 0.1
  tasks:
    family: goal_velocity
    low: 0.0
    high: 3.0
    num_train: 100
    num_test: 30
    seed: 1
  trigger:
    mode: none
    min_interval_steps: 100
    max_interval_steps: 300
    landmark_spacing: 10.0
    landmark_jitter: 5.0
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
  target_entropy: 0
  target_entropy_final: -6
  target_entropy_anneal_steps: [100000, 180000]
train:
  epochs: 157
  seed: 0
  threads: 2
  buffer_capacity: 1000000
  collect_episodes: 16
  sac_steps: 2000
  sac_batch_size: 256
  checkpoint_every: 1
  snapshot_buffer: true
  next_z: same
eval:
  episodes: 5
  switching: {mode: time, min_interval_steps: 100, max_interval_steps: 200}
  tolerance: 0.3

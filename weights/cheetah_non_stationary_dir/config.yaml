env:
  robot: half_cheetah
  episode_length: 800
  observe_forward_position: false
  frame_skip: 5
  ctrl_cost_weight: 0.05
  reset_noise:
    qpos: 0.1
    qvel: 0.1
  tasks:
    family: goal_direction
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
  hidden: [200, 200, 200]
  num_classes: 2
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
  alpha_kl: 1e-2
  beta_kl: 1e-2
  validation_fraction: 0.2
  patience: 300
sac:
  hidden: [300, 300, 300]
  lr: 3.0e-4
  q_lr: 1.0e-3
  q_lr_final: 3.0e-4
  q_lr_anneal_steps: [100000, 180000]
  gamma: 0.99
  tau: 5.0e-3
train:
  epochs: 80
  seed: 4
  threads: 2
  buffer_capacity: 1000000
  collect_episodes: 4
  sac_steps: 2000
  sac_batch_size: 256
  checkpoint_every: 1
  snapshot_buffer: true
eval:
  episodes: 5
  switching: {mode: time, min_interval_steps: 100, max_interval_steps: 200}
  tolerance: 0.3

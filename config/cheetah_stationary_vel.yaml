# cheetah-stationary-vel: goal velocity U[0, 3] m/s, fixed for the episode.
# One format for both front ends: the launch files load this file as the node's private
# parameters, the ROS-free tools read it with yaml-cpp. Units: SI.
env:
  robot: half_cheetah         # models/half_cheetah.xml
  episode_length: 200          # steps of 0.05 s, then truncated
  frame_skip: 5               # physics steps (0.01 s) per env step
  # Released layout: 20 values with the torso's x. Left out (19 values): even in 200-step
  # episodes x reaches 30 m at 3 m/s, inputs the policy never saw while it was slower.
  observe_forward_position: false
  ctrl_cost_weight: 0.05      # reward -= weight * sum(a^2)
  reset_noise:
    qpos: 0.1                 # qpos += U(-0.1, 0.1)
    qvel: 0.1                 # qvel += 0.1 * N(0, 1)
  tasks:
    family: goal_velocity
    low: 0.0                   # m/s, goal velocities only
    high: 3.0
    num_train: 100
    num_test: 30
    seed: 1                   # train and test task sets depend on this seed only
  trigger:
    mode: none              # none | time | location | command
    min_interval_steps: 100   # time trigger: steps between changes, uniform
    max_interval_steps: 300
    landmark_spacing: 10.0    # location trigger: m between landmarks
    landmark_jitter: 5.0      # m, U[0, jitter] added to each spacing

# Learning (cemrl_train, trainer_node). Settings of the released code (paper Sec. 5.6
# links it) except where a comment says otherwise (released values in parentheses): encoder
# width 200 (PEARL's) instead of 10 x input, fewer collected steps per epoch for the same
# SAC updates, at most 1000 reconstruction steps per epoch.
encoder:
  hidden: [200, 200, 200]
  num_classes: 1              # K base tasks
  latent_dim: 1               # D
  context_length: 10          # T transitions
  learned_prior: false        # false: p(z|k) = N(k, prior_std^2)
  prior_std: 0.5
  # variance_floor: 1e-7     # per transition (released) (docs/runs/cheetah_stationary_vel_floor_102k)
decoder:
  hidden: [200, 200]
  # state_dims: 20            # leading next-state dims predicted (default: all)
reconstruction:
  lr: 3.0e-4
  batch_size: 256
  max_steps: 1000             # per epoch, fewer with early stopping (released: 5000)
  alpha_kl: 1e-3              # weight of KL(q(z|c,k) || p(z|k))
  beta_kl: 1e-3               # weight of KL(q(y|c) || uniform)
  validation_fraction: 0.2    # episodes held out for early stopping
  patience: 300               # steps without a better validation loss
sac:
  hidden: [300, 300, 300]
  lr: 3.0e-4
  # The critics' Adam rate (the policy and the temperature keep lr): 1e-3 up to 100k env
  # steps, then down to 3e-4 by 180k (docs/runs/cheetah_stationary_vel_critic_lr_502k).
  q_lr: 1.0e-3
  q_lr_final: 3.0e-4
  q_lr_anneal_steps: [100000, 180000]
  gamma: 0.99
  tau: 5.0e-3
  # SAC's target entropy from 0 to the released -6 (-action dimension) over 100k-180k env
  # steps (docs/runs/cheetah_stationary_vel_entropy_anneal_211k).
  target_entropy: 0
  target_entropy_final: -6
  target_entropy_anneal_steps: [100000, 180000]
train:
  epochs: 157                 # 502.4k env steps
  seed: 0
  threads: 2                  # SAC and ELBO updates: 1 or 2 threads, the same result
  buffer_capacity: 1000000
  collect_episodes: 16         # per epoch, each on a random training task (released: 40)
  sac_steps: 2000             # per epoch: 0.6 updates per env step (released: 0.25)
  sac_batch_size: 256
  checkpoint_every: 1         # epochs
  snapshot_buffer: true       # so that --resume continues with the same data
  next_z: same                # SAC's target on the transition's own z (next: the next one's)
eval:
  episodes: 5                 # on test tasks, with task switches and again without
  switching: {mode: time, min_interval_steps: 100, max_interval_steps: 200}
  tolerance: 0.3              # m/s: settled after a change

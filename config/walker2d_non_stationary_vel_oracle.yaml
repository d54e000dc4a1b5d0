# walker2d_non_stationary_vel: the oracle run of issue 42's diagnosis (docs/runs/walker2d_non_stationary_vel_diagnosis).
# config/walker2d_non_stationary_vel.yaml (the 392k run's config) with the true goal as z.
# walker2d-non-stationary-vel: goal velocity U[0.5, 3] m/s, re-drawn at landmarks (paper: trigger by location).
#   reward = -|v_x - v_goal| + alive_bonus - 1e-3 sum a^2, episode ends (done) when unhealthy
# One format for both front ends: the launch files load this file as the node's private
# parameters, the ROS-free tools read it with yaml-cpp. Units: SI.
env:
  robot: walker2d             # models/walker2d.xml
  episode_length: 800         # steps of 0.008 s, then truncated
  frame_skip: 4               # physics steps (0.002 s) per env step
  ctrl_cost_weight: 1.0e-3    # reward -= weight * sum(a^2)
  direction_reward_weight: 1.0 # direction tasks: reward += weight * dir * v_x
  # reward += bonus every healthy step. 3 = tasks.high, as the released code's hopper
  # (alive bonus = task_max_velocity): standing still then never pays less than 0 per
  # step, so falling early never pays more than moving
  # (docs/runs/walker2d_non_stationary_vel_alive3_392k).
  alive_bonus: 3.0
  contact_cost_weight: 0.0    # reward -= weight * sum(clip(cfrc_ext, -1, 1)^2)
  healthy_z_range: [0.8, 2.0] # m, torso height; healthy also needs |torso angle| < 1 rad
  terminate_when_unhealthy: true # false: unhealthy steps go on without the alive bonus (released default)
  reset_noise:
    qpos: 0.005               # qpos += U(-0.005, 0.005)
    qvel: 0.005               # qvel += U(-0.005, 0.005)
    qvel_distribution: uniform # normal: c * N(0, 1), uniform: U(-c, c)
  tasks:
    family: goal_velocity
    low: 0.5                  # m/s, goal velocities only
    high: 3.0
    num_train: 100
    num_test: 30
    seed: 1                   # train and test task sets depend on this seed only
  trigger:
    mode: location            # none | time | location | command
    min_interval_steps: 250   # time trigger: steps between changes, uniform
    max_interval_steps: 500
    landmark_spacing: 3.0     # location trigger: m between landmarks
    landmark_jitter: 1.5      # m, U[0, jitter] added to each spacing

# Learning (cemrl_train, trainer_node). Settings of the released code (paper Sec. 5.6
# links it) except the encoder width: 200 (PEARL's) instead of 10 x input, and the cheetah
# configs' schedule: 10 episodes per epoch for the same 2,000 SAC updates, at most 1,000
# reconstruction steps.
# One step is 0.008 s here (0.05 s for the cheetah): the trigger intervals, the eval
# switching and settling windows are longer in steps so that they span similar times.
encoder:
  hidden: [200, 200, 200]
  num_classes: 1              # K base tasks
  latent_dim: 1               # D
  context_length: 10          # T transitions
  learned_prior: false        # false: p(z|k) = N(k, prior_std^2)
  prior_std: 0.5
decoder:
  hidden: [200, 200]
  # state_dims: 20            # leading next-state dims predicted (default: all)
reconstruction:
  lr: 3.0e-4
  batch_size: 256
  max_steps: 0                # oracle: no ELBO steps, the policy never sees the encoder
  alpha_kl: 1e-3              # weight of KL(q(z|c,k) || p(z|k))
  beta_kl: 1e-3               # weight of KL(q(y|c) || uniform)
  validation_fraction: 0.2    # episodes held out for early stopping
  patience: 300               # steps without a better validation loss
sac:
  hidden: [300, 300, 300]
  lr: 3.0e-4
  gamma: 0.99
  tau: 5.0e-3
  # target_entropy: -6         # default: -action dimension
train:
  epochs: 100
  seed: 0
  threads: 2                  # SAC and ELBO updates: 1 or 2 threads, the same result
  buffer_capacity: 1000000
  collect_episodes: 10        # per epoch, each on a random training task (released: 20)
  sac_steps: 2000             # per epoch
  sac_batch_size: 256
  checkpoint_every: 1         # epochs
  snapshot_buffer: true       # so that --resume continues with the same data
eval:
  episodes: 5                 # on test tasks, with task switches and again without
  switching: {mode: time, min_interval_steps: 250, max_interval_steps: 500}
  tolerance: 0.3              # m/s: settled after a change
  settle_window: 25           # ticks of moving average for the settled test (0.2 s)
  exclude_after_change: 250   # ticks after a change left out of the tracking error (2 s)
# The policy and both critics see the true task parameter as z (the oracle bound,
# docs/runs/cheetah_stationary_vel_oracle_99k): no belief to learn, so a run that still
# does not do the task says the reward, the observation or SAC is the cause.
ablation:
  oracle_z: true

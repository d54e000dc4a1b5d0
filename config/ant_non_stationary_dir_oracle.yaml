# ant_non_stationary_dir: the oracle run of issue 42's diagnosis (docs/runs/ant_diagnosis).
# config/ant_non_stationary_dir.yaml with the true direction as z and the ant-vel run's
# schedule (4 episodes per epoch: 0.6 SAC updates per step), K = 1 (no classes to learn).
# ant-non-stationary-dir: direction +1/-1, flipped at landmarks (paper: trigger by location).
#   reward = 10 dir v_x - 0.5 sum a^2 - 5e-4 sum clip(cfrc_ext, -1, 1)^2 + 1, as in the released code.
# One format for both front ends: the launch files load this file as the node's private
# parameters, the ROS-free tools read it with yaml-cpp. Units: SI.
env:
  robot: ant                  # models/ant.xml
  episode_length: 800         # steps of 0.05 s, then truncated
  frame_skip: 5               # physics steps (0.01 s) per env step
  ctrl_cost_weight: 0.5       # reward -= weight * sum(a^2)
  direction_reward_weight: 10.0 # direction tasks: reward += weight * dir * v_x
  alive_bonus: 1.0            # reward += bonus every step
  contact_cost_weight: 5.0e-4 # reward -= weight * sum(clip(cfrc_ext, -1, 1)^2)
  healthy_z_range: [0.3, 10.0] # m, torso height, inclusive (released CEMRL dir; model_facts.md)
  terminate_when_unhealthy: true # false: unhealthy steps go on without the alive bonus (released default)
  reset_noise:
    qpos: 0.1                 # qpos += U(-0.1, 0.1)
    qvel: 0.1                 # qvel += 0.1 * N(0, 1)
    qvel_distribution: normal # normal: c * N(0, 1), uniform: U(-c, c)
  tasks:
    family: goal_direction
    low: 1.0                  # m/s, goal velocities only
    high: 5.0
    num_train: 100
    num_test: 30
    seed: 1                   # train and test task sets depend on this seed only
  trigger:
    mode: location            # none | time | location | command
    min_interval_steps: 100   # time trigger: steps between changes, uniform
    max_interval_steps: 300
    landmark_spacing: 10.0    # location trigger: m between landmarks
    landmark_jitter: 5.0      # m, U[0, jitter] added to each spacing

# Learning (cemrl_train, trainer_node). Settings of the released code (paper Sec. 5.6
# links it) except the encoder width: 200 (PEARL's) instead of 10 x input.
encoder:
  hidden: [200, 200, 200]
  num_classes: 1              # K base tasks (the oracle needs no classes)
  latent_dim: 1               # D
  context_length: 20          # T transitions (the released code: 20-30 for the ant)
  learned_prior: false        # false: p(z|k) = N(k, prior_std^2)
  prior_std: 0.5
decoder:
  hidden: [200, 200]
  # state_dims: 30            # leading next-state dims predicted (default: all)
reconstruction:
  lr: 3.0e-4
  batch_size: 256
  max_steps: 0                # oracle: no ELBO steps, the policy never sees the encoder
  alpha_kl: 1e-2              # weight of KL(q(z|c,k) || p(z|k))
  beta_kl: 1e-2               # weight of KL(q(y|c) || uniform)
  validation_fraction: 0.2    # episodes held out for early stopping
  patience: 500               # steps without a better validation loss
sac:
  hidden: [300, 300, 300]
  lr: 3.0e-4
  gamma: 0.99
  tau: 5.0e-3
  # target_entropy: -8         # default: -action dimension
train:
  epochs: 100
  seed: 0
  threads: 2                  # SAC and ELBO updates: 1 or 2 threads, the same result
  buffer_capacity: 1000000
  collect_episodes: 4         # per epoch, 3,200 steps: 0.6 SAC updates per step
  sac_steps: 2000             # per epoch
  sac_batch_size: 256
  checkpoint_every: 1         # epochs
  snapshot_buffer: true       # so that --resume continues with the same data
eval:
  episodes: 5                 # on test tasks, with task switches and again without
  switching: {mode: time, min_interval_steps: 100, max_interval_steps: 200}
  tolerance: 0.3              # m/s: settled after a change
# The policy and both critics see the true task parameter as z (the oracle bound,
# docs/runs/cheetah_stationary_vel_oracle_99k): no belief to learn, so a run that still
# does not do the task says the reward, the observation or SAC is the cause.
ablation:
  oracle_z: true

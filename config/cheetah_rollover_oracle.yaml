# cheetah_rollover_oracle: one base task of cheetah-mixed-tasks,
# rollover +1 / -1 alone, the true direction as z, for
# issue 42's diagnosis (docs/runs/cheetah_mixed_tasks_diagnosis): can SAC learn this motion
# from this reward at all? ablation.oracle_z needs a single base task, hence one file each.
# cheetah-mixed-tasks (paper section 6.4): three qualitatively different base tasks on the
# half-cheetah, each with the control cost -0.05 sum(a^2):
#   goal_velocity  -|v_x - v_goal|, v_goal ~ U[1, 3] m/s (the released code's range)
#   rollover       dir * (angular velocity of the torso about y), dir +1 forward, -1 backward
#   stand_up       torso height above its 0.7 m start (the rootz slide), as the released code
# Stationary as in the paper: the task is fixed for the episode. trigger.mode: time makes
# it non-stationary (switches between base tasks); eval runs with and without switches.
# One format for both front ends: the launch files load this file as the node's private
# parameters, the ROS-free tools read it with yaml-cpp. Units: SI.
env:
  robot: half_cheetah         # models/half_cheetah.xml
  episode_length: 200          # steps of 0.05 s, then truncated
  frame_skip: 5               # physics steps (0.01 s) per env step
  ctrl_cost_weight: 0.05      # reward -= weight * sum(a^2)
  reset_noise:
    qpos: 0.1                 # qpos += U(-0.1, 0.1)
    qvel: 0.1                 # qvel += 0.1 * N(0, 1)
  tasks:
    # Base tasks drawn uniformly, then a task inside the base task: rollover +1/-1 and
    # stand-up are the same in both splits; the test split has new goal velocities.
    base_tasks: [rollover]
    low: 1.0                  # m/s, goal velocities
    high: 3.0
    num_train: 20             # goal velocities per split
    num_test: 10
    seed: 1                   # train and test task sets depend on this seed only
  trigger:
    mode: none                # none | time | location | command
    min_interval_steps: 100   # time trigger: steps between changes, uniform
    max_interval_steps: 300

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
decoder:
  hidden: [200, 200]
reconstruction:
  lr: 3.0e-4
  batch_size: 256
  max_steps: 0                # oracle: no ELBO steps, the policy never sees the encoder
  alpha_kl: 1e-2              # weight of KL(q(z|c,k) || p(z|k)), as for directions
  beta_kl: 1e-2               # weight of KL(q(y|c) || uniform)
  validation_fraction: 0.2    # episodes held out for early stopping
  patience: 300               # steps without a better validation loss
  # true: the class head learns each transition's base task from its label (known in
  # simulation; the released code's component_constraint_learning). false: from the ELBO
  # alone (docs/runs/cheetah_mixed_tasks_supervised_142k). Inference never sees labels
  # either way.
  class_supervision: false   # one base task: nothing to supervise
  class_loss_weight: 1.0      # of the cross-entropy -log q(base task | context)
sac:
  hidden: [300, 300, 300]
  lr: 3.0e-4
  gamma: 0.99
  tau: 5.0e-3
train:
  epochs: 100
  seed: 0
  threads: 2                  # SAC and ELBO updates: 1 or 2 threads, the same result
  buffer_capacity: 1000000
  collect_episodes: 10        # per epoch, each on a random training task (released: 40)
  sac_steps: 2000             # per epoch: 1 update per env step (released: 0.25)
  sac_batch_size: 256
  checkpoint_every: 1         # epochs
  snapshot_buffer: true       # so that --resume continues with the same data
eval:
  episodes: 6                 # on test tasks, with task switches and again without
  switching: {mode: time, min_interval_steps: 100, max_interval_steps: 200}
  tolerance: 0.3              # m/s: settled after a change (goal-velocity ticks only)
# The policy and both critics see the true task parameter as z (the oracle bound,
# docs/runs/cheetah_stationary_vel_oracle_99k): no belief to learn, so a run that still
# does not do the task says the reward, the observation or SAC is the cause.
ablation:
  oracle_z: true

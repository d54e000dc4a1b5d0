# cheetah-stationary-dir: direction +1/-1, fixed for the episode.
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
    family: goal_direction
    low: 0.5                   # m/s, goal velocities only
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

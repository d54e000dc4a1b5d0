# cheetah-stationary-vel with the PEARL-style baseline (train.context_mode: pearl), for
# the paper's comparison (sec. 8, Fig. 5b) on the same machine and code: single Gaussian
# (K = 1), context drawn from the task's other episodes instead of the last T steps,
# few-shot evaluation (PEARL's: 3 episodes of 200 steps per test task, the posterior of
# each from the earlier ones, the last one reported). What stays ours: the encoder is
# trained by the decoder's ELBO, not through the critic's Bellman error as in PEARL.
# Everything else as cheetah_stationary_vel.yaml.
env:
  robot: half_cheetah
  episode_length: 200
  frame_skip: 5
  observe_forward_position: false   # as cheetah_stationary_vel.yaml (why: there)
  ctrl_cost_weight: 0.05
  reset_noise:
    qpos: 0.1
    qvel: 0.1
  tasks:
    family: goal_velocity
    low: 0.0
    high: 3.0
    num_train: 100            # PEARL cheetah-vel: 100 train / 30 test tasks
    num_test: 30
    seed: 1
  trigger:
    mode: none                # pearl mode refuses any other: the task must stay fixed

encoder:
  hidden: [200, 200, 200]     # PEARL's width
  num_classes: 1              # pearl mode refuses K > 1
  latent_dim: 1
  # Size of the context SET (transitions drawn from other episodes of the task), not a
  # window. PEARL drew 100 per task and shared them across that task's batch; here every
  # target has its own set, so 32 keeps the encoder cost about 3x CEMRL's T = 10.
  context_length: 32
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
  context_mode: pearl         # cemrl | pearl
  pearl_episodes_per_task: 2  # collection: episodes in a row on one task (PEARL: 400 prior steps)
  epochs: 100
  seed: 0
  threads: 2                  # SAC and ELBO updates: 1 or 2 threads, the same result
  buffer_capacity: 1000000
  collect_episodes: 16
  sac_steps: 2000
  sac_batch_size: 256
  checkpoint_every: 1
  snapshot_buffer: true
eval:
  episodes: 5                 # test tasks (zero-shot numbers, and few-shot per task)
  few_shot_episodes: 3        # PEARL cheetah-vel: num_steps_per_eval 600 / 200-step paths
  switching: {mode: time, min_interval_steps: 100, max_interval_steps: 200}
  tolerance: 0.3

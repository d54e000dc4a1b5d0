# A tiny CEMRL config for the trainer rostests (trainer_live, trainer_bag): the
# half-cheetah's observation and action (so that it fits the sims and the bags the tests
# write), tiny networks and a few dozen steps of everything, so that one
# trainer_node update takes a fraction of a second. 40-step episodes, so that the sims
# and the test bags have reset markers within a second. No evaluation: the update is
# then only learning, and its time does not depend on the policy's luck.
env:
  robot: half_cheetah
  episode_length: 40
  frame_skip: 5
  tasks:
    family: goal_velocity
    low: 0.5
    high: 3.0
    num_train: 4
    num_test: 2
    seed: 1
  trigger:
    mode: none
encoder:
  hidden: [16]
  num_classes: 2
  latent_dim: 1
  context_length: 5
decoder:
  hidden: [16]
reconstruction:
  batch_size: 16
  max_steps: 30
  patience: 30
sac:
  hidden: [16, 16]
train:
  epochs: 1
  seed: 11
  buffer_capacity: 5000
  collect_episodes: 1
  sac_steps: 30
  sac_batch_size: 16
  checkpoint_every: 1
  snapshot_buffer: true
eval:
  episodes: 0

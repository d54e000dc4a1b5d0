# A tiny CEMRL config for the graph rostests (graph_lockstep, graph_hz): the same robot
# and observation as the real configs (so the checkpoint fits the sim), tiny networks
# and a few hundred steps of everything, so that `cemrl_train` makes a checkpoint in
# about a second. K = 2 and D = 2, so that K and K x D differ in the belief's arrays.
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
  latent_dim: 2
  context_length: 5
decoder:
  hidden: [16]
reconstruction:
  batch_size: 16
  max_steps: 20
  patience: 20
sac:
  hidden: [16, 16]
train:
  epochs: 1
  seed: 3
  buffer_capacity: 2000
  collect_episodes: 2
  collect_steps: 30
  sac_steps: 20
  sac_batch_size: 16
  checkpoint_every: 1
  snapshot_buffer: true
eval:
  episodes: 0

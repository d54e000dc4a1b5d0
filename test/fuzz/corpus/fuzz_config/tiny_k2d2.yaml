env:
  episode_length: 40
  tasks: {family: goal_velocity, low: 0.5, high: 3.0, num_train: 4, num_test: 2, seed: 1}
  trigger: {mode: none}
encoder: {hidden: [4], num_classes: 2, latent_dim: 2, context_length: 3}
decoder: {hidden: [4]}
reconstruction: {batch_size: 8, max_steps: 5}
sac: {hidden: [4]}
train: {epochs: 1, seed: 3, buffer_capacity: 100, collect_episodes: 1, sac_steps: 2, sac_batch_size: 8}
eval: {episodes: 0}

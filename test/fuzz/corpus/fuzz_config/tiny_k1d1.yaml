env:
  episode_length: 20
  tasks: {family: goal_direction, num_train: 2, num_test: 2}
  trigger: {mode: time, min_interval_steps: 5, max_interval_steps: 9}
encoder: {hidden: [3], num_classes: 1, latent_dim: 1, context_length: 2}
decoder: {hidden: [3]}
sac: {hidden: [3, 3]}

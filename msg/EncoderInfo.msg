# The task encoder an inference node runs (latched; sent again after every reload).
# header.stamp: when this model was loaded.
std_msgs/Header header
uint32 num_classes           # K: class_probs has K values, class_means K x D
uint32 latent_dim            # D: z has D values
uint32 context_length        # T: transitions in the context window at most
uint32 obs_dim               # state / next_state entries a transition must have
uint32 action_dim            # action entries a transition must have
uint32 model_version         # version of the checkpoint (TaskBelief.model_version)
string checkpoint_path       # file it was loaded from
uint64 env_steps             # environment steps the model was trained on
float64 train_time           # seconds of training behind it

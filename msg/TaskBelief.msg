# The encoder's belief about the current task, answering one Transition.
# header.stamp: the stamp of that transition.
std_msgs/Header header
uint32 episode
uint32 step
float32[] class_probs        # q(y | context), K values
uint32 most_likely_class     # k* = argmax class_probs
float32[] z                  # mean of z for k*, D values: what the policy acts on
float32[] z_variance         # variance of z for k*, D values
float32[] class_means        # all classes, K x D row-major
float32[] class_variances    # all classes, K x D row-major
uint32 context_length        # transitions in the window (0 at episode start)
uint32 model_version         # version of the checkpoint that produced it

# A checkpoint written by the trainer (latched), for hot reload.
# header.stamp: when the checkpoint was written.
std_msgs/Header header
string path                  # absolute path of the checkpoint file
uint32 version               # increases with every checkpoint of a run
uint64 env_steps             # environment steps the model was trained on
float64 train_time           # seconds of training so far

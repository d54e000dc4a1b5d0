# A normalised action answering one Transition.
# header.stamp: the stamp of that transition (the sim node matches on it).
std_msgs/Header header
uint32 episode
uint32 step
float64[] action             # in [-1, 1], one per actuator (outside: clipped and counted)
uint32 model_version         # 0 for controllers without a learned model

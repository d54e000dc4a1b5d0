# One control step (s, a, r, s') of a simulated robot.
# header.stamp: simulated time after the step (monotonic across episodes);
# header.frame_id: the world frame.
# The first message of an episode has reset = true and step = 0: only next_state (the
# initial state) is meaningful; answer it with the first action.
std_msgs/Header header
uint32 episode           # 1, 2, ... since the sim node started
uint32 step              # steps taken in this episode
bool reset
float64[] state          # observation before the step
float64[] action         # normalised action applied, clipped to [-1, 1]
float64 reward
float64[] next_state     # observation after the step
bool done                # terminal state of the MDP
bool truncated           # episode ended by its time limit or by divergence (not terminal)
bool diverged            # physics diverged; next_state repeats the last finite state
# Ground truth, for evaluation and plots only: nodes that infer the task never read it.
Task task
float64 forward_velocity # m/s of the torso over the step (ground truth, for plots)

# A task: its family and parameters.
# name: goal_velocity (params[0] = goal forward velocity, m/s)
#       goal_direction (params[0] = +1 forward, -1 backward)
#       rollover (params[0] = +1 forward, -1 backward roll), stand_up (params[0] = 0)
# index: position in the environment's task set; -1 for a task given by command.
string name
int32 index
float64[] params

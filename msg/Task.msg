# A task: its family and parameters.
# name: goal_velocity (params[0] = goal forward velocity, m/s)
#       goal_direction (params[0] = +1 forward, -1 backward)
#       rollover (params[0] = +1 forward, -1 backward roll), stand_up (params[0] = 0)
# index: position in the environment's task set; -1 for a task given by command. In a
#        SetTask or ResetEpisode request, an index >= 0 with empty params names a task
#        of the sim's task set (see SetTask.srv).
string name
int32 index
float64[] params

# One decision of nbv_planner (a replan that asked its strategy): what it cost.
Header header            # stamp: the Region grid it was made on
uint32 replans           # replans so far, this one included
float64 planning_time    # [s] CPU time of the planner's thread for it: the View's path costs, the strategy, its fallback

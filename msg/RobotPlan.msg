# A robot's plan (DESIGN.md, "RobotPlan"): its speed profile along its own path for the H
# step instants after the plan takes effect. Speed is linear within a step, so arc length
# integrates trapezoidally: u(k) = u(k-1) + (s(k-1) + s(k)) dt / 2 from (start_u, start_s).
#
# header.stamp: the instant the plan takes effect (run epoch + step * dt); frame: arena.
Header header
int32 robot_id            # the scenario's id, never a list position
int64 step                # RH step t
# After this instant the follower no longer acts on the plan and stops: the planner promises
# a newer plan by then, so a plan it failed to replace (planner dead or cut off) is not
# driven to the end of its horizon. In (header.stamp, header.stamp + H dt].
time expires
float64 dt                # s
float64 start_u           # m along the path at header.stamp (unwrapped for loops)
float64 start_s           # m/s then
# k = t+1 .. t+H
float64[] speeds          # m/s
float64[] arc_lengths     # m
geometry_msgs/Point[] points   # arena frame, z = 0
LinkSet[] links           # the connectivity choices this plan counts on, per step
bool fallback             # true: previous plan shifted (4.18), not a fresh solve
string solve_path         # at-goal | fixed-links | nearest-links | branch-and-bound | fallback
float64 solve_ms          # wall time of this robot's solve
int32 nlp_solves
int32 bb_nodes
int32 ipopt_iterations

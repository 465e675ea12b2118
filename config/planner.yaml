# planner_node settings (private parameters; the problem itself is in the scenario file).
round: sequential        # the round planner (round_planner.h): sequential, the seed's
                         # decision-ordered round (the only one with mode: distributed)
pose_timeout: 0.5        # s: older poses do not arm the run and are warned of (no
                         # shorter than the followers': a dropped robot's obstacle grows
                         # by s_max x pose_timeout + its braking distance)
drop_timeout: 10.0       # s without a pose: the robot drops out (README, "A robot that
                         # drops out"); more than pose_timeout. Long enough to ride out
                         # an occlusion (fault_tag_hidden.test hides a tag for 4 s)
start_tolerance: 0.10    # m: a robot this close to its path start is ready
projection_window: 0.3   # m either side of the last progress searched for the next pose
goal_tolerance: 0.02     # m and m/s: this near the goal at rest counts as arrived
wait_budget: 0.6         # x dt: distributed mode waits this long for earlier plans
plan_lifetime: 2.5       # x dt: a plan expires (its follower stops) this long after it
                         # takes effect: two rounds may be missed, not three
robot_time_budget: 0.25  # s: all NLPs of one robot in one round (at most dt)
max_cpu_time: 0.1        # s: one Ipopt solve (at most dt)
round_time_budget: 0.9   # x dt: a whole round and its retry; robots whose turn comes after
                         # it keep their shifted plans (4.18), so plans are out in time
# The three budgets can be changed live: cfg/Planner.cfg (README, "Live tuning").
# Diagnostics (README "Diagnostics"):
round_warn: 0.8          # x dt: a longer round is WARN (longer than dt: ERROR, plans late)
fallback_warn_rounds: 2  # a robot on its shifted plan (4.18) more rounds in a row: WARN
latency_budget: 0.2      # s: a pose older on arrival, or last seen longer ago, is WARN
                         # (older than pose_timeout: ERROR, the robot is frozen)
future_tolerance: 0.25   # s: a pose stamped further ahead of this clock is WARN and
                         # dropped (clocks not synchronised?); see follower.yaml

# follower_node settings (private parameters; launch/follower.launch and sim.launch load
# this file into robot_<id>/follower). Units SI. Every value is checked at start-up; an
# unknown key is refused. Defaults in include/mvpc_testbed/control/trajectory_follower.h.
# rate, pose_timeout and the gains can be changed live: cfg/Follower.cfg (README, "Live
# tuning"), e.g. dynparam set /robot_3/follower along_kp 1.2.

rate: 50.0            # Hz, control ticks on a timer between poses (a pose ticks at once)
pose_timeout: 0.25    # s, an older pose is stale: the robot stops

along:                # along-track error (desired minus projected arc length) -> speed
  kp: 2.0             # 1/s
  ki: 1.0             # 1/s^2 (with kp 2: critically damped at 1 rad/s)
  kd: 0.0             # dimensionless; off: commanded speed makes this loop first order
  integral_max: 0.05  # m/s, the most the integral term may add

# Steering acts per metre travelled: w = s kappa - v (cross.kp e_c + cross.ki I + heading.kp e_h),
# critically damped in distance for heading.kp = 2 sqrt(cross.kp) (decay length 10 cm).
cross:                # cross-track error, m, left of the path positive
  kp: 100.0           # 1/m^2
  ki: 0.0             # 1/m^3; must stay below heading.kp x cross.kp
  integral_max: 0.5   # 1/m, the most curvature the integral term may add
heading:              # heading error, rad, relative to the path tangent
  kp: 20.0            # 1/m

limit_margin: 1.2     # v_max, w_max = limit_margin x the robot's s_max, omega_max
# v_max: 0.3          # m/s, overrides limit_margin (>= the robot's s_max)
# w_max: 1.5          # rad/s (>= the robot's omega_max)
goal_tolerance: 0.02  # m, reference at rest at the path end and robot this close: stop
projection_window: 0.3  # m, pose projected near the last projection (path crossings)
max_path_offset: 0.5   # m, farther than this across the path the robot stops (put it back)

# Diagnostics (README "Diagnostics"). Poses are checked on arrival against this node's
# clock: older than latency_budget is WARN (the pose is still used: pose_timeout decides),
# more than future_tolerance ahead is WARN and the pose is dropped (it would never go
# stale). Both are the symptom of testbed PCs whose clocks are not synchronised.
latency_budget: 0.2     # s, below pose_timeout so the warning comes before the stop
future_tolerance: 0.25  # s: in simulation a node's clock (the last /clock it handled)
                        # lags by up to 0.21 s on a loaded machine; with synchronised
                        # PCs (offsets < 10 ms) 0.05 catches a skew sooner
# Peak tracking errors over each diagnostic period (1 s): above *_warn WARN, above *_error ERROR.
tracking_warn: 0.05     # m, along- or cross-track
tracking_error: 0.15    # m
heading_warn: 0.3       # rad
heading_error: 0.6      # rad

# follower_reconfigure.test: known follower settings. The along-track loop is P only (no
# integral, no derivative), so a robot a fixed distance e behind a steady plan of speed s
# gets v = s + along/kp e; kp and the rate differ from the .cfg defaults (2, 50), so the
# test sees whether these values, not those, survive the server's start.
rate: 40.0
pose_timeout: 0.25
along:
  kp: 1.5
  ki: 0.0
  kd: 0.0

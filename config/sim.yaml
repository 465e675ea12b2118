# sim_node settings, loaded into the node's private namespace:
#   <rosparam file="$(find mvpc_testbed)/config/sim.yaml" command="load"/>
# Every value is checked at start; a bad one stops the node with a message naming it.

rate: 1.0               # sim seconds per wall second, (0, 20]; 4 runs a 60 s scenario in 15 s
integration_rate: 500.0 # Hz, fixed internal step (>= 200), independent of the command rate
clock_rate: 200.0       # Hz of sim time at which /clock is published
pose_rate: 30.0         # Hz of sim time for ground_truth (and pose) publishing, like a camera
publish_pose: true      # also robot_<id>/pose and tf arena -> robot_<id>/base_link (false when a localiser runs)
cmd_timeout: 0.5        # s of sim time: a robot whose last cmd_vel is older stops
start_time: 1.0         # s, the sim clock's start (ros::Time 0 means "no clock yet")
seed: 1                 # process noise seed

# Drive of every robot (a small two-wheeled robot; 10 rad/s x 0.033 m = 0.33 m/s top speed).
wheel_base: 0.16              # m
wheel_radius: 0.033           # m
max_wheel_speed: 10.0         # rad/s
max_wheel_acceleration: 15.0  # rad/s^2 (0.5 m/s^2 at the wheel)
actuator_time_constant: 0.05  # s, first-order lag of the wheel speeds

# Process noise, added only while a wheel turns: random-walk densities.
position_noise: 0.002   # m/sqrt(s), on x and y
heading_noise: 0.005    # rad/sqrt(s)

# True wheel speeds are these factors times what the robot believes (robot id -> factor);
# robots not listed are exact. Here robot 2 is 3% fast and robot 4 2% slow.
speed_bias: {"2": 1.03, "4": 0.98}

# Synthetic overhead cameras (issue 5): sim.launch localiser:=true sets cameras_file to a
# camera list (config/sim_cameras.yaml); unset, nothing is rendered. How they render:
camera_render:
  blur_sigma: 0.5     # px, optical blur
  noise_sigma: 2.0    # grey levels, sensor noise
  supersampling: 8    # anti-aliasing of the tag edges
  body_radius: 0.08   # m, the robots' dark bodies (0: none)
  distort: true       # apply the intrinsics' lens distortion

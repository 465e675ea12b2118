# Which testbed PC runs each robot's follower (and, in distributed mode, its planner):
# read by spawn_robot_nodes (testbed.launch machines:=FILE). Copy this file for your lab.
# The cameras and the localiser go on the PC named by testbed.launch's camera_pc args; the
# central nodes (planner, safety monitor, recorder) run where roslaunch is started.
#
# machines: roslaunch <machine> attributes (wiki.ros.org/roslaunch/XML/machine):
#   address     host name or IP (required); localhost runs the nodes here, without ssh
#   user        ssh user (remote PCs; roslaunch logs in with ssh keys, python3-paramiko)
#   env_loader  script on that PC that sources the workspace and runs its arguments, e.g.
#               <install space>/env.sh (the install space's env.sh does exactly that)
#   ssh_port    default 22
#   timeout     s roslaunch waits for the remote PC to come up, default 10
# robots: robot id -> machine name; `default` for every robot not listed.
#
# A lab with two robot PCs:
#   machines:
#     robot_pc_a: {address: 192.168.10.21, user: lab, env_loader: /home/lab/mvpc/install/env.sh}
#     robot_pc_b: {address: 192.168.10.22, user: lab, env_loader: /home/lab/mvpc/install/env.sh}
#   robots:
#     default: robot_pc_a
#     4: robot_pc_b
#     5: robot_pc_b
machines:
  this_pc: {address: localhost}
robots:
  default: this_pc

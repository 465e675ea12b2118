machines:
  robot_pc_a: {address: 192.0.2.21, env-loader: /x/env.sh}
robots:
  default: robot_pc_a

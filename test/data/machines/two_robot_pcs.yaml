# five_robots.yaml's robots on two robot PCs: 4 and 5 on robot_pc_b, the rest on robot_pc_a.
machines:
  robot_pc_a: {address: 192.0.2.21, user: lab, env_loader: /opt/mvpc/install/env.sh}
  robot_pc_b: {address: 192.0.2.22, user: lab, env_loader: /opt/mvpc/install/env.sh, ssh_port: 2222}
robots:
  default: robot_pc_a
  4: robot_pc_b
  5: robot_pc_b

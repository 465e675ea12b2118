// sim_node's settings: one struct with its defaults, and the loader that reads and checks
// every one of them, refusing to start with a message naming the parameter.
#pragma once

#include <ros/node_handle.h>

#include <map>
#include <vector>

#include "mvpc_testbed/localisation/localiser_config.h"
#include "mvpc_testbed/run/run_clock.h"
#include "mvpc_testbed/scenario/scenario.h"
#include "mvpc_testbed/sim/fleet_simulator.h"
#include "mvpc_testbed/sim/overhead_camera.h"

namespace mvpc::ros_adapters {

struct SimNodeSettings {
  std::vector<int> robots;  // ~robots (all, real, virtual, ids; default all): simulated
  run::RunClock clock = run::RunClock::kSimTime;  // from /use_sim_time (run_clock.h)
  double rate = 1.0;                              // sim s per wall s, (0, 20]; 1 on wall time
  double integration_rate = 500.0;                // Hz, internal step (>= 200)
  double clock_rate = 200.0;                      // Hz of sim time, /clock
  double pose_rate = 30.0;                        // Hz of sim time, ground_truth (and pose)
  bool publish_pose = true;  // also robot_<id>/pose and base_link tf (no localiser)
  double cmd_timeout = 0.5;  // s of sim time; an older last cmd_vel stops the robot
  double start_time = 1.0;   // s, sim clock start (ros::Time 0 means "no clock");
                             // on wall time the wall clock when the node starts
  unsigned seed = 1;         // process noise
  sim::DriveSettings drive;
  sim::NoiseSettings noise;
  std::map<int, double> speed_bias;                 // robot id -> factor; unlisted robots 1.0
  std::vector<localisation::CameraConfig> cameras;  // ~cameras_file (unset: no camera)
  sim::RenderSettings render;                       // how they render
};

// Every setting from the node's private namespace, and /use_sim_time. Throws
// ParameterError naming the parameter; a time setting run_clock.h refuses among them. Warned of: a
// bias for a robot the scenario does not have (ignored), and a robot whose s_max the drive cannot
// reach.
SimNodeSettings loadSimSettings(const ros::NodeHandle& nh, const scenario::Scenario& scenario);

}  // namespace mvpc::ros_adapters

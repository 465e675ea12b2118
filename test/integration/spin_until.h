// The rostest checkers' wait: spin ROS callbacks until a condition holds.
#pragma once

#include <ros/ros.h>

// Spins until `done` or `wall_limit` s of wall time; false on the time limit.
template <typename Done>
bool spinUntil(const Done& done, double wall_limit) {
  const ros::WallTime start = ros::WallTime::now();
  while (ros::ok() && !done()) {
    ros::spinOnce();
    ros::WallDuration(0.002).sleep();
    if ((ros::WallTime::now() - start).toSec() > wall_limit) return false;
  }
  return ros::ok();
}

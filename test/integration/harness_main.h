// The main of a rostest checker built around one Harness (publishers, subscribers, the
// follower's settings): made after ros::init, with its callbacks on a spinner thread, and
// reached by the tests through *global.
#pragma once

#include <gtest/gtest.h>
#include <ros/ros.h>

#include <exception>

template <typename Harness>
int runHarnessChecker(int argc, char** argv, const char* name, Harness** global) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, name);
  ros::AsyncSpinner spinner(1);
  spinner.start();
  try {
    Harness harness;
    *global = &harness;
    return RUN_ALL_TESTS();
  } catch (const std::exception& e) {  // a missing or bad scenario_file / robot_id
    ROS_FATAL("%s: %s", name, e.what());
    return 1;
  }
}

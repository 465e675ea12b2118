cmake_minimum_required(VERSION 3.16)
project(mvpc_testbed LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

# ROS is used by the nodes in src/ros only; the core libraries never include it.
find_package(catkin REQUIRED COMPONENTS
  roscpp std_msgs geometry_msgs rosgraph_msgs tf2 tf2_ros tf2_geometry_msgs
  message_generation)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(PkgConfig REQUIRED)
# Ipopt's flags (they carry -DHAVE_CSTDDEF, without which its headers do not compile).
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

add_message_files(FILES LinkSet.msg RobotPlan.msg)
generate_messages(DEPENDENCIES std_msgs geometry_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES mvpc_path mvpc_comm mvpc_scenario mvpc_planner mvpc_eval mvpc_sim mvpc_control
  CATKIN_DEPENDS message_runtime roscpp std_msgs geometry_msgs
)

# Warnings are errors on the project's own code only (not on gtest or ROS headers).
function(mvpc_strict target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror)
endfunction()

# ---------------------------------------------------------------------------
# ROS-free core: one library per module. None of them links a ROS library.
add_library(mvpc_path src/path/cubic_spline.cpp src/path/spline_path.cpp)
target_include_directories(mvpc_path PUBLIC include)
target_link_libraries(mvpc_path PUBLIC Eigen3::Eigen)
mvpc_strict(mvpc_path)

add_library(mvpc_comm src/comm/radio_model.cpp)
target_include_directories(mvpc_comm PUBLIC include)
mvpc_strict(mvpc_comm)

add_library(mvpc_scenario src/scenario/scenario.cpp src/scenario/scenario_loader.cpp
  src/scenario/scenario_generator.cpp)
target_include_directories(mvpc_scenario PUBLIC include)
target_link_libraries(mvpc_scenario PUBLIC mvpc_path mvpc_comm PRIVATE yaml-cpp)
mvpc_strict(mvpc_scenario)

# Ipopt is linked here only: no other target sees it.
add_library(mvpc_planner src/planner/robot_plan.cpp src/planner/turn_rate_cap.cpp
  src/planner/speed_profile_nlp.cpp src/planner/planner.cpp src/planner/offline_run.cpp
  src/planner/live_state.cpp)
target_include_directories(mvpc_planner PUBLIC include)
target_link_libraries(mvpc_planner PUBLIC mvpc_scenario PRIVATE PkgConfig::IPOPT)
mvpc_strict(mvpc_planner)

add_library(mvpc_eval src/eval/audit.cpp src/eval/measured_run.cpp)
target_include_directories(mvpc_eval PUBLIC include)
target_link_libraries(mvpc_eval PUBLIC mvpc_scenario)
mvpc_strict(mvpc_eval)

# --- sim module ---
add_library(mvpc_sim src/sim/fleet_simulator.cpp)
target_include_directories(mvpc_sim PUBLIC include)
mvpc_strict(mvpc_sim)

# --- control module ---
add_library(mvpc_control src/control/trajectory_follower.cpp)
target_include_directories(mvpc_control PUBLIC include)
target_link_libraries(mvpc_control PUBLIC mvpc_planner mvpc_scenario)
mvpc_strict(mvpc_control)

# ---------------------------------------------------------------------------
# ROS adapters: message conversions and node wrappers (src/ros). Nodes are thin.
add_library(mvpc_ros src/ros/plan_conversions.cpp src/ros/pose_conversions.cpp
  src/ros/node_params.cpp src/ros/run_monitor.cpp)
target_include_directories(mvpc_ros PUBLIC include src/ros ${catkin_INCLUDE_DIRS})
target_link_libraries(mvpc_ros PUBLIC mvpc_planner mvpc_eval ${catkin_LIBRARIES})
add_dependencies(mvpc_ros ${PROJECT_NAME}_generate_messages_cpp)
mvpc_strict(mvpc_ros)

function(mvpc_node name)
  add_executable(${name} src/ros/${name}.cpp)
  target_link_libraries(${name} PRIVATE mvpc_ros ${ARGN})
  mvpc_strict(${name})
  set_target_properties(${name} PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
  install(TARGETS ${name} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endfunction()

# --- nodes ---
mvpc_node(follower_node mvpc_control)
mvpc_node(sim_node mvpc_sim)
mvpc_node(planner_node)
mvpc_node(run_monitor_node)

# ---------------------------------------------------------------------------
# Command-line tools (no roscore needed).
function(mvpc_tool name)
  add_executable(${name} src/tools/${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  mvpc_strict(${name})
  set_target_properties(${name} PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
  install(TARGETS ${name} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endfunction()

mvpc_tool(describe_scenario mvpc_scenario)
mvpc_tool(generate_scenario mvpc_scenario)
mvpc_tool(plan_scenario mvpc_planner mvpc_eval)

# Benchmarks: built with the project, never run as tests.
add_executable(bench_planner bench/planner.cpp)
target_link_libraries(bench_planner PRIVATE mvpc_planner mvpc_eval)
mvpc_strict(bench_planner)
add_executable(bench_follower bench/follower.cpp)
target_link_libraries(bench_follower PRIVATE mvpc_control mvpc_sim)
mvpc_strict(bench_follower)

install(TARGETS mvpc_path mvpc_comm mvpc_scenario mvpc_planner mvpc_eval
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/mvpc_testbed/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# ---------------------------------------------------------------------------
# Tests: gtest units (no roscore) and rostest integration tests, all via run_tests.
if(CATKIN_ENABLE_TESTING)
  add_definitions(-DMVPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  function(mvpc_unit_test name)
    catkin_add_gtest(${name} test/unit/${name}.cpp)
    target_link_libraries(${name} ${GTEST_MAIN_LIBRARIES} ${ARGN})
    mvpc_strict(${name})
  endfunction()

  mvpc_unit_test(test_cubic_spline mvpc_path)
  mvpc_unit_test(test_spline_path mvpc_path)
  mvpc_unit_test(test_radio_model mvpc_comm)
  mvpc_unit_test(test_scenario mvpc_scenario)
  mvpc_unit_test(test_generate_scenario mvpc_scenario)
  mvpc_unit_test(test_planner mvpc_planner mvpc_eval)
  target_link_libraries(test_planner PkgConfig::IPOPT)
  mvpc_unit_test(test_live_state mvpc_planner)
  mvpc_unit_test(test_measured_run mvpc_eval)
  mvpc_unit_test(test_ros_conversions mvpc_ros)
  mvpc_unit_test(test_trajectory_follower mvpc_control mvpc_sim)
  mvpc_unit_test(test_fleet_simulator mvpc_sim)

  # rostest: the closed loop in simulation
  find_package(rostest REQUIRED)
  catkin_add_executable_with_gtest(sim_run_check test/integration/sim_run_check.cpp
    EXCLUDE_FROM_ALL)
  target_link_libraries(sim_run_check mvpc_ros mvpc_eval)
  mvpc_strict(sim_run_check)
  set_target_properties(sim_run_check PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
  add_dependencies(tests sim_run_check)
  add_rostest(test/integration/sim_five_robots.test DEPENDENCIES sim_run_check)
  add_rostest(test/integration/sim_five_robots_distributed.test DEPENDENCIES sim_run_check)

  # rostest: follower (find_package(rostest) above)
  add_rostest_gtest(follower_watchdog_check test/integration/follower_watchdog.test
    test/integration/follower_watchdog_check.cpp)
  target_link_libraries(follower_watchdog_check mvpc_ros mvpc_control)
  mvpc_strict(follower_watchdog_check)
  set_target_properties(follower_watchdog_check PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
  add_dependencies(follower_watchdog_check follower_node)
endif()

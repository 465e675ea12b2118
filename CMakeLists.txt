cmake_minimum_required(VERSION 3.16)
project(mvpc_testbed LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# `cmake --install` goes to the build folder's install/ (catkin_make's install space), not
# /usr/local, unless a prefix is given: test_install_space installs there, runs from it and
# removes it. (An install space inside the source tree makes `roslaunch mvpc_testbed X`
# find every launch file twice: install elsewhere for use.)
if(CMAKE_INSTALL_PREFIX_INITIALIZED_TO_DEFAULT)
  set(CMAKE_INSTALL_PREFIX ${CMAKE_BINARY_DIR}/install CACHE PATH "Install space" FORCE)
endif()

# Debian's pluginlib (pulled in by rosbag) runs ament's Python helpers through CMake's
# FindPython3: it must find the interpreter catkin uses (Debian's), not another on PATH.
if(PYTHON_EXECUTABLE AND NOT Python3_EXECUTABLE)
  set(Python3_EXECUTABLE ${PYTHON_EXECUTABLE} CACHE FILEPATH "Python 3 for ament/catkin helpers")
endif()

# ROS is used by the nodes in src/ros only; the core libraries never include it.
find_package(catkin REQUIRED COMPONENTS
  roscpp std_msgs geometry_msgs sensor_msgs rosgraph_msgs tf2 tf2_ros tf2_geometry_msgs
  cv_bridge rosbag topic_tools visualization_msgs diagnostic_updater diagnostic_msgs
  dynamic_reconfigure message_generation nodelet pluginlib)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
# JSON, read and written (report_json.h): Debian's nlohmann-json3-dev, header-only.
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
# Ipopt's flags (they carry -DHAVE_CSTDDEF, without which its headers do not compile).
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

add_message_files(FILES LinkSet.msg RobotPlan.msg ScenarioInfo.msg)
generate_messages(DEPENDENCIES std_msgs geometry_msgs diagnostic_msgs)
# Live tuning (src/ros/live_settings.h): mvpc_testbed/<Name>Config.h into the devel space.
generate_dynamic_reconfigure_options(cfg/Follower.cfg cfg/Planner.cfg cfg/Localiser.cfg)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES mvpc_path mvpc_comm mvpc_scenario mvpc_plan mvpc_planner mvpc_eval mvpc_sim mvpc_control
    mvpc_localisation mvpc_sim_camera mvpc_viz mvpc_health mvpc_run
  CATKIN_DEPENDS message_runtime roscpp std_msgs geometry_msgs sensor_msgs rosgraph_msgs
    topic_tools visualization_msgs diagnostic_updater diagnostic_msgs dynamic_reconfigure nodelet
)

# Sanitizers on the project's own targets (scripts/testbed sanitize and fuzz set it), e.g.
# "address,undefined": every finding stops the program (no recovery), with frame pointers
# for readable stacks. ROS, gtest and the other libraries stay uninstrumented.
set(MVPC_SANITIZE "" CACHE STRING
  "-fsanitize= list for the project's own targets (empty: none), e.g. address,undefined")
# libFuzzer targets in fuzz/ (scripts/testbed fuzz; clang, with MVPC_SANITIZE naming
# fuzzer-no-link). Never part of the normal build.
option(MVPC_FUZZ "Build the libFuzzer targets in fuzz/" OFF)

# Warnings are errors on the project's own code only (not on gtest or ROS headers). Every
# project target passes through here, so it also carries the sanitizers when asked for.
function(mvpc_strict target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror)
  if(MVPC_SANITIZE)
    set(sanitize -fsanitize=${MVPC_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
    # GCC's instrumented code trips -Wmaybe-uninitialized falsely (in libstdc++'s <regex>).
    target_compile_options(${target} PRIVATE ${sanitize}
      $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
    target_link_options(${target} PRIVATE ${sanitize})
  endif()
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
  src/scenario/scenario_generator.cpp src/scenario/yaml_reader.cpp
  src/scenario/safety_distance.cpp src/scenario/coordination_diagram.cpp
  src/scenario/robot_selection.cpp)
target_include_directories(mvpc_scenario PUBLIC include)
target_link_libraries(mvpc_scenario PUBLIC mvpc_path mvpc_comm PRIVATE yaml-cpp)
mvpc_strict(mvpc_scenario)

# --- plan module: the plan type, its in-force lookup, path progress. No solver: every
# consumer of plans (follower, visualiser, audits, reports) links this, not the planner.
add_library(mvpc_plan src/plan/robot_plan.cpp src/plan/plan_timeline.cpp
  src/plan/path_progress.cpp)
target_include_directories(mvpc_plan PUBLIC include)
target_link_libraries(mvpc_plan PUBLIC mvpc_path mvpc_scenario)
mvpc_strict(mvpc_plan)

# Ipopt is linked here only: no other target sees it. Only planning processes link this
# (test_ipopt_isolation checks what every executable loads). It also holds the
# replacement of Ipopt's clock (ipopt_clock.cpp): it must be loaded ahead of libipopt.
add_library(mvpc_planner src/planner/turn_rate_cap.cpp
  src/planner/constraint_set.cpp src/planner/constraint_sets.cpp
  src/planner/nlp_problem.cpp src/planner/problem_evaluator.cpp src/planner/joint_problem.cpp src/planner/joint_round.cpp
  src/planner/ipopt_adapter.cpp src/planner/ipopt_runner.cpp
  src/planner/planner_options.cpp src/planner/request_geometry.cpp src/planner/link_choice.cpp
  src/planner/right_of_way.cpp src/planner/problem_builder.cpp src/planner/branch_and_bound.cpp
  src/planner/solve_parts.cpp src/planner/robot_solver.cpp src/planner/planner.cpp src/planner/drop_out.cpp
  src/planner/round_planner.cpp src/planner/joint_planner.cpp src/planner/offline_run.cpp
  src/planner/ipopt_clock.cpp)
target_include_directories(mvpc_planner PUBLIC include)
target_link_libraries(mvpc_planner PUBLIC mvpc_plan mvpc_scenario PRIVATE PkgConfig::IPOPT)
mvpc_strict(mvpc_planner)

# Dense KKT solver behind HSL MA27's interface (src/planner/dense_kkt): Ipopt's HSL loader
# dlopens it at run time from next to libmvpc_planner.so, so the planner does not link it
# (its ma27 symbols would clash with Ipopt's loader stubs); it is only built with it.
pkg_check_modules(LAPACK REQUIRED IMPORTED_TARGET lapack)
add_library(mvpc_dense_kkt SHARED src/planner/dense_kkt/dense_kkt_ma27.cpp)
target_link_libraries(mvpc_dense_kkt PRIVATE PkgConfig::LAPACK)
set_target_properties(mvpc_dense_kkt PROPERTIES CXX_VISIBILITY_PRESET hidden)
mvpc_strict(mvpc_dense_kkt)
add_dependencies(mvpc_planner mvpc_dense_kkt)
install(TARGETS mvpc_dense_kkt LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

add_library(mvpc_eval src/eval/audit.cpp src/eval/measured_run.cpp src/eval/safety.cpp
  src/eval/run_report.cpp src/eval/report_json.cpp src/eval/run_summary.cpp
  src/eval/lower_bound.cpp src/eval/closed_loop_check.cpp)
target_include_directories(mvpc_eval PUBLIC include)
target_link_libraries(mvpc_eval PUBLIC mvpc_scenario mvpc_plan nlohmann_json::nlohmann_json)
mvpc_strict(mvpc_eval)
# The certified full-mission reference (eval/reference.h): a MILP solved with Cbc, which is
# linked here only, as Ipopt is in mvpc_planner.
pkg_check_modules(CBC REQUIRED IMPORTED_TARGET cbc)
add_library(mvpc_reference src/eval/reference.cpp)
target_link_libraries(mvpc_reference PUBLIC mvpc_eval PRIVATE PkgConfig::CBC)
mvpc_strict(mvpc_reference)
# An offline run's summary (eval/offline_summary.h) reads the planner's types: only the
# planning tools link it.
add_library(mvpc_offline_summary src/eval/offline_summary.cpp)
target_link_libraries(mvpc_offline_summary PUBLIC mvpc_planner mvpc_eval)
mvpc_strict(mvpc_offline_summary)
# A suite instance's reference: audited planner runs for the upper bound, then the MILP.
add_library(mvpc_reference_run src/eval/reference_run.cpp)
target_link_libraries(mvpc_reference_run PUBLIC mvpc_reference mvpc_offline_summary)
mvpc_strict(mvpc_reference_run)

# --- health module: stamp checks and diagnostic levels of the live system ---
add_library(mvpc_health src/health/level.cpp src/health/stamp_check.cpp)
target_include_directories(mvpc_health PUBLIC include)
mvpc_strict(mvpc_health)

# --- run module: the run protocol (arming, epoch, steps, distributed wait, command
# timeouts) that planner_node and sim_node carry out, times passed in ---
add_library(mvpc_run src/run/run_coordinator.cpp src/run/round_log.cpp
  src/run/command_timeouts.cpp src/run/cadence.cpp src/run/run_clock.cpp)
target_include_directories(mvpc_run PUBLIC include)
mvpc_strict(mvpc_run)

# --- sim module ---
add_library(mvpc_sim src/sim/fleet_simulator.cpp)
target_include_directories(mvpc_sim PUBLIC include)
mvpc_strict(mvpc_sim)
# The synthetic overhead camera: the localisation module's calibration structs and its
# OpenCV (both PUBLIC there), the AprilTag family bitmaps; targets from the block below.
add_library(mvpc_sim_camera src/sim/overhead_camera.cpp)
target_include_directories(mvpc_sim_camera PUBLIC include)
target_link_libraries(mvpc_sim_camera PUBLIC mvpc_localisation mvpc_scenario
  PRIVATE PkgConfig::APRILTAG)
mvpc_strict(mvpc_sim_camera)

# --- localisation module ---
# AprilTag 3 and OpenCV are used by the localisation core and the simulator's camera only.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d videoio)
pkg_check_modules(APRILTAG REQUIRED IMPORTED_TARGET apriltag)
add_library(mvpc_localisation src/localisation/calibration.cpp
  src/localisation/camera_model.cpp src/localisation/floor_pose.cpp
  src/localisation/fusion.cpp src/localisation/arena_calibration.cpp
  src/localisation/tag_detector.cpp src/localisation/localiser.cpp
  src/localisation/robot_localiser.cpp src/localisation/localiser_config.cpp
  src/localisation/tag_family.cpp)
# OpenCV's imported targets carry its include folder.
target_include_directories(mvpc_localisation PUBLIC include)
target_link_libraries(mvpc_localisation PUBLIC mvpc_scenario ${OpenCV_LIBS}
  PRIVATE PkgConfig::APRILTAG yaml-cpp)
mvpc_strict(mvpc_localisation)

# --- control module ---
add_library(mvpc_control src/control/trajectory_follower.cpp)
target_include_directories(mvpc_control PUBLIC include)
target_link_libraries(mvpc_control PUBLIC mvpc_plan mvpc_scenario)
mvpc_strict(mvpc_control)

# --- viz module: what the rviz view shows (visualiser_node turns it into markers) ---
add_library(mvpc_viz src/viz/scene.cpp)
target_include_directories(mvpc_viz PUBLIC include)
target_link_libraries(mvpc_viz PUBLIC mvpc_plan mvpc_scenario mvpc_localisation)
mvpc_strict(mvpc_viz)

# ---------------------------------------------------------------------------
# ROS adapters: message conversions and node wrappers (src/ros). Nodes are thin.
# Targets from here on see the ROS headers (and the generated messages); the core above
# does not. mvpc_ros is what every node shares: it does not link the planner, so only
# the planner node (which links mvpc_planner itself) loads Ipopt.
include_directories(${catkin_INCLUDE_DIRS})
add_library(mvpc_ros src/ros/plan_conversions.cpp src/ros/pose_conversions.cpp
  src/ros/scenario_conversions.cpp src/ros/node_params.cpp src/ros/run_monitor.cpp
  src/ros/node_diagnostics.cpp)
target_include_directories(mvpc_ros PUBLIC include src/ros)
target_link_libraries(mvpc_ros PUBLIC mvpc_plan mvpc_eval mvpc_health ${catkin_LIBRARIES})
add_dependencies(mvpc_ros ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg)
mvpc_strict(mvpc_ros)

# Camera frames and calibration <-> sensor_msgs (the localiser's and cameras' nodes).
add_library(mvpc_ros_camera src/ros/camera_conversions.cpp)
target_link_libraries(mvpc_ros_camera PUBLIC mvpc_ros mvpc_localisation)
mvpc_strict(mvpc_ros_camera)

# The viz core's primitives -> rviz markers (the visualiser's node).
add_library(mvpc_ros_viz src/ros/marker_conversions.cpp)
target_link_libraries(mvpc_ros_viz PUBLIC mvpc_ros mvpc_viz)
mvpc_strict(mvpc_ros_viz)

function(mvpc_node_executable name main)
  add_executable(${name} ${main})
  target_link_libraries(${name} PRIVATE mvpc_ros ${ARGN})
  mvpc_strict(${name})
  set_target_properties(${name} PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
  install(TARGETS ${name} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endfunction()
function(mvpc_node name)
  mvpc_node_executable(${name} src/ros/${name}.cpp ${ARGN})
endfunction()
# A node that also runs as a nodelet (node_bodies.h): its body, src/ros/NAME.cpp and the
# sources after SOURCES, is the library mvpc_NAME, which the node's main
# (src/ros/NAME_main.cpp) and the nodelets' library mvpc_nodelets link.
function(mvpc_nodelet_node name)
  cmake_parse_arguments(PARSE_ARGV 1 node "" "" "SOURCES;LIBRARIES")
  add_library(mvpc_${name} src/ros/${name}.cpp ${node_SOURCES})
  target_link_libraries(mvpc_${name} PUBLIC mvpc_ros ${node_LIBRARIES})
  mvpc_strict(mvpc_${name})
  install(TARGETS mvpc_${name} LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
  mvpc_node_executable(${name} src/ros/${name}_main.cpp mvpc_${name})
endfunction()

# --- nodes ---
mvpc_node(follower_node mvpc_control)
mvpc_nodelet_node(sim_node SOURCES src/ros/sim_camera.cpp src/ros/sim_node_settings.cpp
  src/ros/sim_outputs.cpp src/ros/sim_diagnostics.cpp
  LIBRARIES mvpc_sim mvpc_sim_camera mvpc_ros_camera mvpc_run)
mvpc_node(planner_node mvpc_planner mvpc_run)
target_sources(planner_node PRIVATE src/ros/planner_node_settings.cpp src/ros/measured_fleet.cpp
  src/ros/plan_output.cpp src/ros/run_start.cpp)
mvpc_node(run_monitor_node)
mvpc_nodelet_node(camera_node LIBRARIES mvpc_ros_camera)
mvpc_nodelet_node(localiser_node LIBRARIES mvpc_ros_camera)
mvpc_node(safety_monitor_node)
mvpc_node(link_relay_node mvpc_sim)
mvpc_node(visualiser_node mvpc_ros_viz)
# The nodelets (nodelet_plugins.xml, exported in package.xml): pluginlib loads it by name.
add_library(mvpc_nodelets SHARED src/ros/nodelets.cpp)
target_link_libraries(mvpc_nodelets PRIVATE mvpc_camera_node mvpc_localiser_node mvpc_sim_node)
mvpc_strict(mvpc_nodelets)
install(TARGETS mvpc_nodelets LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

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
mvpc_tool(plan_scenario mvpc_offline_summary)
mvpc_tool(suite_reference mvpc_reference_run)
target_compile_definitions(suite_reference PRIVATE
  MVPC_SUITE_DIR="${PROJECT_SOURCE_DIR}/config/scenarios/suite")
# Tools on recorded frames and bags (the rosbag API; still no roscore).
mvpc_tool(render_footage mvpc_sim_camera mvpc_ros_camera mvpc_planner mvpc_eval)
mvpc_tool(localise_frames mvpc_ros_camera)
mvpc_tool(calibrate_arena mvpc_localisation)
mvpc_tool(rmse_report mvpc_ros mvpc_eval)
target_compile_definitions(rmse_report PRIVATE
  MVPC_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/plot_report")

# Benchmarks: built with the project, never run as tests.
add_executable(bench_planner bench/planner.cpp)
target_link_libraries(bench_planner PRIVATE mvpc_offline_summary)
mvpc_strict(bench_planner)
# The shared-arena suite, planned and audited against its lower bound (bench_suite --help).
add_executable(bench_suite bench/suite.cpp)
target_link_libraries(bench_suite PRIVATE mvpc_offline_summary mvpc_reference)
target_compile_definitions(bench_suite PRIVATE
  MVPC_SUITE_DIR="${PROJECT_SOURCE_DIR}/config/scenarios/suite")
mvpc_strict(bench_suite)
add_executable(bench_follower bench/follower.cpp)
target_link_libraries(bench_follower PRIVATE mvpc_control mvpc_sim mvpc_planner)
mvpc_strict(bench_follower)
add_executable(bench_coordination bench/coordination.cpp)
target_link_libraries(bench_coordination PRIVATE mvpc_scenario)
mvpc_strict(bench_coordination)
add_executable(bench_localiser bench/localiser.cpp)
target_link_libraries(bench_localiser PRIVATE mvpc_sim_camera mvpc_eval)
mvpc_strict(bench_localiser)
# camera_node's decode of a recorded 1920x1080 MJPEG video at 60 fps.
add_executable(bench_camera_decode bench/camera_decode.cpp)
target_link_libraries(bench_camera_decode PRIVATE mvpc_sim_camera mvpc_eval)
target_compile_definitions(bench_camera_decode PRIVATE MVPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
mvpc_strict(bench_camera_decode)
install(TARGETS bench_planner bench_suite bench_follower bench_localiser bench_coordination
  bench_camera_decode
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(TARGETS mvpc_path mvpc_comm mvpc_scenario mvpc_plan mvpc_planner mvpc_eval mvpc_offline_summary mvpc_reference mvpc_reference_run
  mvpc_control mvpc_sim
  mvpc_health mvpc_run mvpc_localisation mvpc_sim_camera mvpc_viz mvpc_ros mvpc_ros_camera mvpc_ros_viz
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/mvpc_testbed/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config launch calibration DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
catkin_install_python(PROGRAMS scripts/spawn_robot_nodes scripts/plot_report scripts/soak
  scripts/soak_monitor bench/camera_latency
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# bench/camera_latency's camera lists and calibration (it finds them with rospack).
install(FILES bench/two_cameras.yaml bench/overhead_b_extrinsics.yaml bench/one_camera_1080p.yaml
  bench/overhead_1080p_intrinsics.yaml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/bench)

# ---------------------------------------------------------------------------
# libFuzzer targets (scripts/testbed fuzz): the YAML loaders and the plan and pose message
# handlers with their consumer, the trajectory follower.
if(MVPC_FUZZ)
  if(NOT MVPC_SANITIZE MATCHES "fuzzer-no-link")
    message(FATAL_ERROR "MVPC_FUZZ needs MVPC_SANITIZE with fuzzer-no-link (coverage)")
  endif()
  function(mvpc_fuzz_target name)
    add_executable(${name} fuzz/${name}.cpp)
    target_link_libraries(${name} PRIVATE ${ARGN})
    target_compile_definitions(${name} PRIVATE
      MVPC_FUZZ_SCENARIO="${PROJECT_SOURCE_DIR}/config/scenarios/five_robots.yaml")
    mvpc_strict(${name})
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  endfunction()
  mvpc_fuzz_target(fuzz_scenario_loader mvpc_scenario)
  mvpc_fuzz_target(fuzz_localisation_loaders mvpc_localisation)
  mvpc_fuzz_target(fuzz_plan_message mvpc_ros mvpc_control)
  mvpc_fuzz_target(fuzz_pose_message mvpc_ros mvpc_control)
endif()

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
  mvpc_unit_test(test_robot_selection mvpc_scenario)
  mvpc_unit_test(test_coordination_diagram mvpc_scenario)
  mvpc_unit_test(test_generate_scenario mvpc_scenario)
  mvpc_unit_test(test_planner mvpc_planner mvpc_eval)
  target_link_libraries(test_planner PkgConfig::IPOPT)
  mvpc_unit_test(test_planner_constraint_sets mvpc_planner)
  mvpc_unit_test(test_planner_whole_step mvpc_planner)
  mvpc_unit_test(test_planner_branch_and_bound mvpc_planner)
  mvpc_unit_test(test_planner_parts mvpc_planner)
  mvpc_unit_test(test_planner_deterministic mvpc_planner)
  mvpc_unit_test(test_planner_fleet mvpc_planner)
  mvpc_unit_test(test_planner_drop mvpc_planner)
  mvpc_unit_test(test_planner_joint mvpc_offline_summary)
  mvpc_unit_test(test_planner_lower_bound mvpc_offline_summary)
  mvpc_unit_test(test_lower_bound mvpc_eval)
  mvpc_unit_test(test_reference mvpc_reference mvpc_scenario)
  mvpc_unit_test(test_planner_reference mvpc_reference_run)
  mvpc_unit_test(test_planner_round mvpc_offline_summary)
  mvpc_unit_test(test_planner_scenarios mvpc_offline_summary)
  mvpc_unit_test(test_dense_kkt mvpc_dense_kkt)
  mvpc_unit_test(test_path_progress mvpc_plan)
  mvpc_unit_test(test_plan mvpc_plan)
  # Only planning processes load Ipopt: ldd over every executable the build made.
  mvpc_unit_test(test_ipopt_isolation)
  target_compile_definitions(test_ipopt_isolation PRIVATE
    MVPC_EXECUTABLE_DIR="${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}")
  mvpc_unit_test(test_measured_run mvpc_eval)
  # --- localisation tests ---
  mvpc_unit_test(test_localiser_tracking mvpc_localisation PkgConfig::APRILTAG)
  mvpc_unit_test(test_localiser_reacquisition mvpc_sim_camera)
  mvpc_unit_test(test_camera_model mvpc_localisation)
  mvpc_unit_test(test_floor_pose mvpc_localisation PkgConfig::APRILTAG)
  mvpc_unit_test(test_fusion mvpc_localisation)
  mvpc_unit_test(test_arena_calibration mvpc_localisation)
  mvpc_unit_test(test_overhead_camera mvpc_sim_camera)
  target_link_libraries(test_overhead_camera PkgConfig::APRILTAG)
  mvpc_unit_test(test_localisation_accuracy mvpc_sim_camera)
  mvpc_unit_test(test_calibrate_rendered mvpc_sim_camera)
  add_dependencies(test_calibrate_rendered calibrate_arena)  # runs the tool itself
  mvpc_unit_test(test_localise_frames_tool mvpc_sim_camera mvpc_localisation)
  add_dependencies(test_localise_frames_tool localise_frames)  # runs the tool itself
  mvpc_unit_test(test_tag_detector mvpc_localisation PkgConfig::APRILTAG)
  mvpc_unit_test(test_ros_conversions mvpc_ros)
  mvpc_unit_test(test_marker_conversions mvpc_ros_viz)
  mvpc_unit_test(test_live_settings mvpc_ros mvpc_control mvpc_localisation mvpc_planner)
  mvpc_unit_test(test_trajectory_follower mvpc_control mvpc_sim)
  mvpc_unit_test(test_fleet_simulator mvpc_sim)
  mvpc_unit_test(test_link_fault mvpc_sim)
  mvpc_unit_test(test_viz_scene mvpc_viz)
  mvpc_unit_test(test_stamp_check mvpc_health)
  mvpc_unit_test(test_health_levels mvpc_health)
  mvpc_unit_test(test_run_coordinator mvpc_run)
  mvpc_unit_test(test_run_round_log mvpc_run)
  mvpc_unit_test(test_run_sim_clocks mvpc_run)
  mvpc_unit_test(test_run_clock mvpc_run)
  # --- report tests ---
  mvpc_unit_test(test_run_report mvpc_eval)
  mvpc_unit_test(test_closed_loop_check mvpc_eval)
  mvpc_unit_test(test_rmse_report_tool mvpc_ros mvpc_eval)
  add_dependencies(test_rmse_report_tool rmse_report)  # runs the tool itself
  mvpc_unit_test(test_report_json mvpc_eval)
  mvpc_unit_test(test_audit mvpc_eval)
  mvpc_unit_test(test_planner_offline_summary mvpc_offline_summary)
  add_dependencies(test_report_json plan_scenario)  # runs the tool itself
  mvpc_unit_test(test_scenario_conversions mvpc_ros)
  mvpc_unit_test(test_node_params mvpc_ros)
  # --- bad input ---
  mvpc_unit_test(test_localiser_config mvpc_localisation)
  set(MVPC_TOOLS describe_scenario generate_scenario plan_scenario render_footage
    localise_frames calibrate_arena rmse_report)
  mvpc_unit_test(test_tool_arguments)
  add_dependencies(test_tool_arguments ${MVPC_TOOLS} bench_suite)  # runs every tool itself

  # Several testbed PCs: machine files and testbed.launch's placement (no ssh).
  mvpc_unit_test(test_machines)

  # The install space: installs the package and runs a tool there with rosrun. Only for a
  # prefix inside the build folder (the default above): a test must not write elsewhere.
  string(FIND "${CMAKE_INSTALL_PREFIX}/" "${CMAKE_BINARY_DIR}/" install_prefix_at)
  if(install_prefix_at EQUAL 0)
    mvpc_unit_test(test_install_space)
    target_compile_definitions(test_install_space PRIVATE
      MVPC_BINARY_DIR="${CMAKE_BINARY_DIR}" MVPC_INSTALL_PREFIX="${CMAKE_INSTALL_PREFIX}")
    add_dependencies(test_install_space ${MVPC_TOOLS})
  else()
    message(STATUS "test_install_space not built: CMAKE_INSTALL_PREFIX ${CMAKE_INSTALL_PREFIX} "
                   "is outside the build folder")
  endif()

  # Every launch file parses and names nodes that exist (roslaunch-check).
  find_package(roslaunch REQUIRED)
  set(MVPC_EXAMPLE_SCENARIO ${PROJECT_SOURCE_DIR}/config/scenarios/five_robots.yaml)
  foreach(launch sim demo record replay camera visualiser diagnostics camera_localiser_nodelets)
    roslaunch_add_file_check(launch/${launch}.launch)
  endforeach()
  roslaunch_add_file_check(launch/planner.launch scenario:=${MVPC_EXAMPLE_SCENARIO})
  roslaunch_add_file_check(launch/testbed.launch scenario:=${MVPC_EXAMPLE_SCENARIO})
  roslaunch_add_file_check(launch/mixed.launch
    scenario:=${PROJECT_SOURCE_DIR}/test/data/mixed_five_robots.yaml)
  roslaunch_add_file_check(launch/follower.launch robot_id:=1)

  find_package(rostest REQUIRED)
  # A rostest's checker (test/integration/NAME.cpp, a gtest that rostest runs), linked with
  # the libraries named: built by `tests`, not by default, into the devel space's bin.
  function(mvpc_rostest_checker name)
    catkin_add_executable_with_gtest(${name} test/integration/${name}.cpp EXCLUDE_FROM_ALL)
    target_link_libraries(${name} ${ARGN})
    mvpc_strict(${name})
    set_target_properties(${name} PROPERTIES
      RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
    add_dependencies(tests ${name})
  endfunction()

  # rostest: the closed loop in simulation
  mvpc_rostest_checker(sim_run_check mvpc_ros mvpc_eval)
  add_rostest(test/integration/sim_five_robots.test DEPENDENCIES sim_run_check)
  add_rostest(test/integration/sim_five_robots_distributed.test DEPENDENCIES sim_run_check)
  add_rostest(test/integration/sim_five_robots_joint.test DEPENDENCIES sim_run_check)
  add_rostest(test/integration/sim_five_robots_localiser.test DEPENDENCIES sim_run_check)
  # rostest: a mixed run, real robots through the camera chain beside virtual ones.
  add_rostest(test/integration/mixed_five_robots.test DEPENDENCIES sim_run_check rmse_report)

  # rostest: the synthetic camera and the localiser as nodelets in one manager, poses
  # against the truth.
  mvpc_rostest_checker(localiser_truth_check mvpc_ros mvpc_eval)
  add_dependencies(tests mvpc_nodelets)
  add_rostest(test/integration/camera_localiser_nodelets.test
    DEPENDENCIES localiser_truth_check mvpc_nodelets)

  # rostests: the emergency stop and injected faults.
  mvpc_rostest_checker(fault_check mvpc_ros)
  add_rostest(test/integration/estop.test DEPENDENCIES fault_check)
  add_rostest(test/integration/fault_tag_hidden.test DEPENDENCIES fault_check)
  add_rostest(test/integration/drop_tag_lost.test DEPENDENCIES fault_check)
  add_rostest(test/integration/drop_tag_lost_distributed.test DEPENDENCIES fault_check)
  add_rostest(test/integration/drop_stranded.test DEPENDENCIES fault_check)
  add_rostest(test/integration/drop_stranded_distributed.test DEPENDENCIES fault_check)
  add_rostest(test/integration/fault_blocked.test DEPENDENCIES fault_check)
  add_rostest(test/integration/fault_camera_dropped.test DEPENDENCIES fault_check)
  add_rostest(test/integration/fault_planner_killed.test DEPENDENCIES fault_check)
  add_rostest(test/integration/fault_planner_killed_distributed.test DEPENDENCIES fault_check)
  add_rostest(test/integration/fault_links_degraded.test DEPENDENCIES fault_check link_relay_node)
  add_rostest(test/integration/distributed_late_plan.test DEPENDENCIES fault_check link_relay_node)

  # rostest: the rviz markers against the simulator's truth and the plans.
  mvpc_rostest_checker(visualiser_check mvpc_ros mvpc_localisation)
  add_dependencies(tests visualiser_node)
  add_rostest(test/integration/visualiser.test DEPENDENCIES visualiser_check visualiser_node)

  # rostest: the diagnostics aggregated from every node, and the stamp checks.
  mvpc_rostest_checker(diagnostics_check mvpc_ros)
  add_rostest(test/integration/diagnostics.test DEPENDENCIES diagnostics_check)

  # rostest: a recorded run reported on by rmse_report.
  mvpc_rostest_checker(record_report_check mvpc_ros)
  add_dependencies(tests rmse_report)
  add_rostest(test/integration/record_report.test DEPENDENCIES record_report_check rmse_report)

  # rostest: replay of recorded (rendered) footage; the bag is made at build time.
  set(MVPC_REPLAY_BAG ${CMAKE_BINARY_DIR}/test_data/replay_five_robots.bag)
  add_custom_command(OUTPUT ${MVPC_REPLAY_BAG}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/test_data
    COMMAND render_footage ${PROJECT_SOURCE_DIR}/config/scenarios/five_robots.yaml
      --cameras ${PROJECT_SOURCE_DIR}/config/sim_cameras.yaml --out ${MVPC_REPLAY_BAG}
      --seconds 4 > /dev/null
    DEPENDS render_footage ${PROJECT_SOURCE_DIR}/config/scenarios/five_robots.yaml
      ${PROJECT_SOURCE_DIR}/config/sim_cameras.yaml
    COMMENT "Rendering the replay test's bag")
  add_custom_target(replay_test_bag DEPENDS ${MVPC_REPLAY_BAG})
  mvpc_rostest_checker(replay_check mvpc_ros)
  add_dependencies(tests replay_test_bag localise_frames)
  add_rostest(test/integration/replay_bag.test ARGS bag:=${MVPC_REPLAY_BAG}
    DEPENDENCIES replay_check replay_test_bag localise_frames)

  # rostest: follower (find_package(rostest) above)
  add_rostest_gtest(follower_watchdog_check test/integration/follower_watchdog.test
    test/integration/follower_watchdog_check.cpp)
  target_link_libraries(follower_watchdog_check mvpc_ros mvpc_control)
  mvpc_strict(follower_watchdog_check)
  set_target_properties(follower_watchdog_check PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
  add_dependencies(follower_watchdog_check follower_node)
  # rostest: live tuning of a follower through dynamic_reconfigure.
  add_rostest_gtest(follower_reconfigure_check test/integration/follower_reconfigure.test
    test/integration/follower_reconfigure_check.cpp)
  target_link_libraries(follower_reconfigure_check mvpc_ros)
  mvpc_strict(follower_reconfigure_check)
  set_target_properties(follower_reconfigure_check PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
  add_dependencies(follower_reconfigure_check follower_node)
  # rostests: the planner's and localiser's reconfigure servers come up and take a change.
  catkin_add_executable_with_gtest(live_settings_check test/integration/live_settings_check.cpp
    EXCLUDE_FROM_ALL)
  target_link_libraries(live_settings_check mvpc_ros)
  mvpc_strict(live_settings_check)
  set_target_properties(live_settings_check PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
  add_dependencies(tests live_settings_check)
  add_rostest(test/integration/planner_reconfigure.test
    DEPENDENCIES live_settings_check planner_node)
  add_rostest(test/integration/localiser_reconfigure.test
    DEPENDENCIES live_settings_check localiser_node)
endif()

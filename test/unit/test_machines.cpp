// Several testbed PCs: spawn_robot_nodes places each robot's nodes on the PC its machine
// file names (roslaunch <machine> tags), testbed.launch puts the camera and the localiser on
// camera_pc, and malformed machine files are refused naming the file and field. What
// roslaunch would start where is read back through roslaunch's own loader
// (launch_machines.py); no ssh is involved.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {

const std::string kSource = MVPC_SOURCE_DIR;
const std::string kScenario = kSource + "/config/scenarios/five_robots.yaml";

struct Shell {
  int status = -1;
  std::string out, err;
};

std::string slurp(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// `command`, with the package's devel space on ROS_PACKAGE_PATH as the test runner has it.
Shell run(const std::string& command) {
  const fs::path dir = fs::temp_directory_path() / ("test_machines_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const int raw = std::system(
      (command + " > " + (dir / "out").string() + " 2> " + (dir / "err").string()).c_str());
  Shell shell;
  shell.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  shell.out = slurp(dir / "out");
  shell.err = slurp(dir / "err");
  fs::remove_all(dir);
  return shell;
}

Shell printLaunch(const std::string& machines) {
  return run("/usr/bin/python3 " + kSource + "/scripts/spawn_robot_nodes --print-launch " +
             kScenario + " " + machines);
}

// "<node> <address> <ssh port>" lines of the nodes roslaunch would start from `file`.
Shell placements(const std::string& file, const std::string& args = "") {
  return run("/usr/bin/python3 " + kSource + "/test/unit/launch_machines.py " + file + " " + args);
}

// The placements of the launch description spawn_robot_nodes prints for `machines`.
Shell robotPlacements(const std::string& machines) {
  const Shell printed = printLaunch(machines);
  if (printed.status != 0) return printed;
  const fs::path launch =
      fs::temp_directory_path() / ("test_machines_" + std::to_string(getpid()) + ".launch");
  std::ofstream(launch) << printed.out;
  const Shell placed = placements(launch.string());
  fs::remove(launch);
  return placed;
}

}  // namespace

TEST(Machines, EachRobotsNodesRunOnTheMachineItsFileNames) {
  const Shell placed = robotPlacements(kSource + "/test/data/machines/two_robot_pcs.yaml");
  ASSERT_EQ(placed.status, 0) << placed.err;
  // two_robot_pcs.yaml: robots 4 and 5 on robot_pc_b (192.0.2.22, ssh port 2222), the
  // others on the default robot_pc_a (192.0.2.21); follower and planner alike.
  std::string expected;
  for (int id = 1; id <= 5; ++id)
    for (const char* node : {"follower", "planner"})
      expected += "/robot_" + std::to_string(id) + "/" + node +
                  (id >= 4 ? " 192.0.2.22 2222\n" : " 192.0.2.21 22\n");
  EXPECT_EQ(placed.out, expected);
  const Shell printed = printLaunch(kSource + "/test/data/machines/two_robot_pcs.yaml");
  EXPECT_NE(printed.out.find("env-loader=\"/opt/mvpc/install/env.sh\""), std::string::npos)
      << printed.out;
}

TEST(Machines, TheShippedFileKeepsEveryRobotOnThisPc) {
  const Shell placed = robotPlacements(kSource + "/config/machines.yaml");
  ASSERT_EQ(placed.status, 0) << placed.err;
  std::istringstream lines(placed.out);
  std::string line;
  int nodes = 0;
  while (std::getline(lines, line)) {
    ++nodes;
    EXPECT_NE(line.find(" localhost "), std::string::npos) << line;
  }
  EXPECT_EQ(nodes, 10);  // five robots, a follower and a planner each
}

TEST(Machines, TestbedLaunchPutsTheCameraAndLocaliserOnCameraPc) {
  const Shell placed =
      placements(kSource + "/launch/testbed.launch",
                 "scenario:=" + kScenario + " camera_pc:=192.0.2.5 camera_pc_user:=lab");
  ASSERT_EQ(placed.status, 0) << placed.err;
  EXPECT_NE(placed.out.find("/camera_overhead 192.0.2.5 22\n"), std::string::npos) << placed.out;
  EXPECT_NE(placed.out.find("/localiser 192.0.2.5 22\n"), std::string::npos) << placed.out;
  EXPECT_NE(placed.out.find("/planner localhost 22\n"), std::string::npos) << placed.out;
  EXPECT_NE(placed.out.find("/robots localhost 22\n"), std::string::npos) << placed.out;
}

// mixed.launch: testbed.launch's chain and a simulator of the virtual robots; with stand_in
// a second one for the real robots replaces the camera device.
TEST(Machines, MixedLaunchAddsTheSimulators) {
  const std::string scenario = "scenario:=" + kSource + "/test/data/mixed_five_robots.yaml";
  const Shell hardware = placements(kSource + "/launch/mixed.launch", scenario);
  ASSERT_EQ(hardware.status, 0) << hardware.err;
  EXPECT_NE(hardware.out.find("/camera_overhead localhost"), std::string::npos) << hardware.out;
  EXPECT_NE(hardware.out.find("/localiser localhost"), std::string::npos) << hardware.out;
  EXPECT_NE(hardware.out.find("/sim_virtual localhost"), std::string::npos) << hardware.out;
  EXPECT_EQ(hardware.out.find("/sim_real "), std::string::npos) << hardware.out;
  const Shell stand_in = placements(kSource + "/launch/mixed.launch", scenario + " stand_in:=true");
  ASSERT_EQ(stand_in.status, 0) << stand_in.err;
  EXPECT_EQ(stand_in.out.find("/camera_overhead "), std::string::npos) << stand_in.out;
  EXPECT_NE(stand_in.out.find("/sim_real localhost"), std::string::npos) << stand_in.out;
  EXPECT_NE(stand_in.out.find("/sim_virtual localhost"), std::string::npos) << stand_in.out;
}

struct BadMachineFile {
  const char* file;
  const char* message;  // after "machine file <path>: "
};

class BadMachines : public ::testing::TestWithParam<BadMachineFile> {};

TEST_P(BadMachines, AreRefusedNamingTheFileAndField) {
  const std::string file = kSource + "/test/data/machines/" + GetParam().file;
  const Shell refused = printLaunch(file);
  EXPECT_EQ(refused.status, 1);
  EXPECT_TRUE(refused.out.empty()) << refused.out;
  EXPECT_NE(refused.err.find("machine file " + file + ": " + GetParam().message), std::string::npos)
      << refused.err;
}

INSTANTIATE_TEST_SUITE_P(
    Files, BadMachines,
    ::testing::Values(BadMachineFile{"no_address.yaml", "machines.robot_pc_a.address: missing"},
                      BadMachineFile{"unknown_key.yaml",
                                     "machines.robot_pc_a: unknown key(s) env-loader"},
                      BadMachineFile{"unknown_machine.yaml",
                                     "robots.3: no machine named 'robot_pc_c' under machines"},
                      BadMachineFile{"unknown_robot.yaml", "robots.9: the scenario has no robot 9"},
                      BadMachineFile{"robot_without_machine.yaml",
                                     "robots: no machine for robot(s) [2, 3, 4, 5]"}),
    [](const auto& info) { return std::string(fs::path(info.param.file).stem()); });

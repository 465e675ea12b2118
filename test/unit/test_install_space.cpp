// The install space: `cmake --install` of this build into its install/ folder, then, in an
// environment that has only that install space sourced (no devel space, no build paths),
// rospack finds the installed package and `rosrun mvpc_testbed plan_scenario` plans an
// installed scenario as the devel-space tool does. The install space is removed at the
// end: inside the source tree, roslaunch would find every launch file twice.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {

const fs::path kPrefix = MVPC_INSTALL_PREFIX;
const fs::path kBinary = MVPC_BINARY_DIR;

struct Shell {
  int status = -1;
  std::string out;
};

// Runs `script` with bash in an empty environment but for HOME and a system PATH, with
// the install space's setup.bash sourced first when `sourced`; stdout and stderr together.
Shell run(const std::string& script, bool sourced = true) {
  const fs::path log = kBinary / "test_install_space.log";
  const std::string body =
      (sourced ? "source " + (kPrefix / "setup.bash").string() + " && " : "") + script;
  std::string quoted = "'";
  for (char c : body) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  quoted += "'";
  const std::string command =
      "env -i HOME=/tmp PATH=/usr/bin:/bin /bin/bash -c " + quoted + " > " + log.string() + " 2>&1";
  Shell shell;
  const int raw = std::system(command.c_str());
  shell.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  shell.out = text.str();
  return shell;
}

// plan_scenario's output without its timings (they differ run to run): the solve-time
// line and the round_ms column of the per-step table (step, time_s, round_ms, ...).
std::string withoutTimings(const std::string& out) {
  const std::regex step_row(R"(^([0-9]+\s+\S+)\s+\S+\s+)");
  std::istringstream lines(out);
  std::string line, kept;
  while (std::getline(lines, line))
    if (line.rfind("solve ms:", 0) != 0) kept += std::regex_replace(line, step_row, "$1 ") + "\n";
  return kept;
}

class InstallSpace : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { installed_ = run("cmake --install " + kBinary.string(), false); }
  static void TearDownTestSuite() { fs::remove_all(kPrefix); }
  static Shell installed_;
};
Shell InstallSpace::installed_;

}  // namespace

TEST_F(InstallSpace, InstallsTheNodesToolsLaunchAndConfig) {
  ASSERT_EQ(installed_.status, 0) << installed_.out;
  for (const char* file :
       {"setup.bash", "lib/mvpc_testbed/plan_scenario", "lib/mvpc_testbed/planner_node",
        "lib/mvpc_testbed/follower_node", "lib/mvpc_testbed/spawn_robot_nodes",
        "lib/libmvpc_planner.so", "lib/libmvpc_dense_kkt.so", "share/mvpc_testbed/package.xml",
        "share/mvpc_testbed/launch/sim.launch",
        "share/mvpc_testbed/config/scenarios/two_robots_crossing.yaml",
        "share/mvpc_testbed/calibration"})
    EXPECT_TRUE(fs::exists(kPrefix / file)) << kPrefix / file;
}

TEST_F(InstallSpace, RospackFindsTheInstalledPackage) {
  ASSERT_EQ(installed_.status, 0) << installed_.out;
  const Shell found = run("rospack find mvpc_testbed");
  ASSERT_EQ(found.status, 0) << found.out;
  EXPECT_EQ(found.out, (kPrefix / "share/mvpc_testbed").string() + "\n");
}

TEST_F(InstallSpace, RosrunPlanScenarioWorksFromTheInstallSpace) {
  ASSERT_EQ(installed_.status, 0) << installed_.out;
  const std::string scenario =
      (kPrefix / "share/mvpc_testbed/config/scenarios/two_robots_crossing.yaml").string();
  // rosrun resolves the installed executable, and it runs on the installed libraries only
  // (no path into the build folder's devel space).
  const Shell resolved = run("rosrun --prefix 'ldd' mvpc_testbed plan_scenario");
  ASSERT_EQ(resolved.status, 0) << resolved.out;
  EXPECT_NE(resolved.out.find((kPrefix / "lib/libmvpc_planner.so").string()), std::string::npos)
      << resolved.out;
  EXPECT_EQ(resolved.out.find((kBinary / "devel").string()), std::string::npos) << resolved.out;
  EXPECT_EQ(resolved.out.find("not found"), std::string::npos) << resolved.out;

  const Shell installed = run("rosrun mvpc_testbed plan_scenario " + scenario);
  ASSERT_EQ(installed.status, 0) << installed.out;
  // The crossing of issue 3: d_safe 0.5 m binds (the closest approach is 0.5x m, kept
  // above d_safe) and both robots arrive; the exact plans are the devel-space tool's (below).
  EXPECT_NE(installed.out.find("scenario two_robots_crossing: 2 robots"), std::string::npos)
      << installed.out;
  EXPECT_NE(installed.out.find("min pair distance 0.5"), std::string::npos) << installed.out;
  EXPECT_NE(installed.out.find("safety violations 0"), std::string::npos) << installed.out;
  // The same plans as the devel-space tool's.
  const Shell devel =
      run((kBinary / "devel/lib/mvpc_testbed/plan_scenario").string() + " " + scenario, false);
  ASSERT_EQ(devel.status, 0) << devel.out;
  EXPECT_EQ(withoutTimings(installed.out), withoutTimings(devel.out));
}

// rostest checker (replay_bag.test): replaying a bag of rendered frames through
// replay.launch (rosbag play -> localiser_node) gives, pose for pose, what the offline
// localise_frames tool gives on the same bag: the same (stamp, robot) pairs, the same
// positions and headings (to the CSV's 1e-6 printing).
#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "node_params.h"
#include "pose_conversions.h"

using namespace mvpc;

namespace {

struct Pose {
  double x = 0.0, y = 0.0, yaw = 0.0;
};
using Key = std::pair<int64_t, int>;  // (stamp in ns, robot id)

int64_t nanoseconds(double seconds) { return std::llround(seconds * 1e9); }

std::map<Key, Pose> readCsv(const std::string& file) {
  std::map<Key, Pose> poses;
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string field[7];
    for (auto& f : field) std::getline(row, f, ',');
    poses[{nanoseconds(std::stod(field[1])), std::stoi(field[2])}] = {
        std::stod(field[3]), std::stod(field[4]), std::stod(field[5])};
  }
  return poses;
}

TEST(Replay, NodeMatchesTheOfflineToolPoseForPose) {
  ros::NodeHandle nh, pnh("~");
  const scenario::Scenario sc = ros_adapters::loadScenarioParam(pnh);
  const std::string bag = pnh.param<std::string>("bag", "");
  const std::string cameras = pnh.param<std::string>("cameras_file", "");
  const std::string settings = pnh.param<std::string>("settings_file", "");
  ASSERT_FALSE(bag.empty() || cameras.empty() || settings.empty());

  std::map<Key, Pose> online;
  std::vector<ros::Subscriber> subs;
  for (const scenario::Robot& r : sc.robots) {
    subs.push_back(nh.subscribe<geometry_msgs::PoseStamped>(
        "/robot_" + std::to_string(r.id) + "/pose", 10000,
        [&online, id = r.id](const geometry_msgs::PoseStampedConstPtr& m) {
          ros_adapters::PlanarPose p;
          std::string error;
          ASSERT_TRUE(ros_adapters::fromPoseMsg(*m, &p, &error)) << error;
          online[{m->header.stamp.toNSec(), id}] = {p.x, p.y, p.yaw};
        }));
  }

  // The offline tool, from next to this binary (both in the devel space's lib folder).
  const std::string tool =
      (std::filesystem::canonical("/proc/self/exe").parent_path() / "localise_frames").string();
  const std::string csv = (std::filesystem::temp_directory_path() /
                           ("replay_check_" + std::to_string(::getpid()) + ".csv"))
                              .string();
  const std::string command = tool + " --scenario " + sc.source + " --cameras " + cameras +
                              " --settings " + settings + " --bag " + bag + " --out " + csv +
                              " 2>/dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const std::map<Key, Pose> offline = readCsv(csv);
  std::filesystem::remove(csv);
  ASSERT_GT(offline.size(), 100u) << "the bag should show every robot in every frame";

  // Wait for the replay: until every pose has arrived, or 20 s without a new one.
  ros::WallTime last_progress = ros::WallTime::now();
  size_t seen = 0;
  while (ros::ok() && online.size() < offline.size() &&
         (ros::WallTime::now() - last_progress).toSec() < 20.0) {
    ros::spinOnce();
    ros::WallDuration(0.01).sleep();
    if (online.size() != seen) {
      seen = online.size();
      last_progress = ros::WallTime::now();
    }
  }
  EXPECT_EQ(online.size(), offline.size());
  int compared = 0;
  for (const auto& [key, p] : offline) {
    const auto it = online.find(key);
    ASSERT_NE(it, online.end()) << "robot " << key.second << " at " << key.first * 1e-9
                                << " s: in localise_frames' output, not published";
    EXPECT_NEAR(it->second.x, p.x, 2e-6);
    EXPECT_NEAR(it->second.y, p.y, 2e-6);
    EXPECT_NEAR(std::remainder(it->second.yaw - p.yaw, 2 * M_PI), 0.0, 2e-6);
    ++compared;
  }
  std::printf("replay: %d poses compared, %zu published\n", compared, online.size());
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "replay_check");
  return RUN_ALL_TESTS();
}

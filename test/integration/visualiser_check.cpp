// rostest checker of visualiser_node on a running simulation (visualiser.test). Every marker
// array published between ~from and ~until s after the epoch is checked against the
// simulator's ground truth and against the plans heard. A body is stamped with the pose it
// shows, so the robot's true position is taken at the body's stamp; plans and links at the
// array's (its DELETEALL's) stamp:
//   - it starts with a DELETEALL, and has one path, body, d_safe disc, label and plan per
//     robot, one arena outline, one frustum per camera of ~cameras_file and one square per
//     tag of ~reference_tags_file;
//   - every body is within ~position_tolerance of the robot's true position;
//   - the links are exactly the pairs truly closer than eta_d (pairs within
//     ~distance_margin of eta_d are skipped), each identified by its end points, and green
//     exactly when the plan in force of either robot counts on the other for the next step
//     instant, grey otherwise (arrays within ~step_margin of a step instant, where the
//     plan or step in force changes, are not colour-checked);
//   - every plan marker's points are those of the robot's plan in force.
// Both colours must have been seen, so a visualiser drawing every link alike fails.
#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "mvpc_testbed/RobotPlan.h"
#include "mvpc_testbed/localisation/localiser_config.h"
#include "node_params.h"
#include "run_monitor.h"
#include "spin_until.h"

using namespace mvpc;
using visualization_msgs::Marker;

namespace {

bool isGreen(const std_msgs::ColorRGBA& c) { return c.g > 0.6 && c.r < 0.4 && c.b < 0.4; }
bool isGrey(const std_msgs::ColorRGBA& c) {
  return std::abs(c.r - c.g) < 0.05 && std::abs(c.g - c.b) < 0.05;
}

// The plan of a robot in force at t (the latest stamped at or before t), or nullptr.
const mvpc_testbed::RobotPlan* inForce(const std::map<double, mvpc_testbed::RobotPlan>& plans,
                                       double t) {
  const auto next = plans.upper_bound(t);
  return next == plans.begin() ? nullptr : &std::prev(next)->second;
}

TEST(Visualiser, MarkersMatchTheTruthAndThePlans) {
  ros::NodeHandle nh, pnh("~");
  const scenario::Scenario sc = ros_adapters::loadScenarioParam(pnh);
  const double from = pnh.param("from", 5.0), until = pnh.param("until", 25.0);
  const double distance_margin = pnh.param("distance_margin", 0.01);
  const double step_margin = pnh.param("step_margin", 0.05);
  const double position_tolerance = pnh.param("position_tolerance", 0.01);
  const std::string cameras_file = pnh.param<std::string>("cameras_file", "");
  const std::string tags_file = pnh.param<std::string>("reference_tags_file", "");
  const int cameras = cameras_file.empty() ? 0 : localisation::loadCameraList(cameras_file).size();
  const int tags = tags_file.empty() ? 0 : localisation::loadArenaTags(tags_file).tags.size();
  const double eta_d = sc.planner.eta_d;
  const int n = static_cast<int>(sc.robots.size());
  ros_adapters::RunMonitor monitor(nh, sc, ros_adapters::RunMonitorSettings());

  std::map<int, eval::PositionTrack> truth;
  std::map<int, std::map<double, mvpc_testbed::RobotPlan>> plans;  // by stamp
  std::vector<visualization_msgs::MarkerArray> arrays;
  std::vector<ros::Subscriber> subs;
  for (const scenario::Robot& r : sc.robots) {
    const std::string ns = "/robot_" + std::to_string(r.id) + "/";
    subs.push_back(nh.subscribe<geometry_msgs::PoseStamped>(
        ns + "ground_truth", 100, [&truth, id = r.id](const geometry_msgs::PoseStampedConstPtr& m) {
          truth[id].add(m->header.stamp.toSec(), {m->pose.position.x, m->pose.position.y});
        }));
    subs.push_back(nh.subscribe<mvpc_testbed::RobotPlan>(
        ns + "plan", 10, [&plans, id = r.id](const mvpc_testbed::RobotPlanConstPtr& m) {
          plans[id][m->header.stamp.toSec()] = *m;
        }));
  }
  subs.push_back(nh.subscribe<visualization_msgs::MarkerArray>(
      "/visualisation/markers", 10, [&](const visualization_msgs::MarkerArrayConstPtr& m) {
        if (monitor.started() && monitor.sinceEpoch() >= from && monitor.sinceEpoch() <= until)
          arrays.push_back(*m);
      }));
  ASSERT_TRUE(
      spinUntil([&] { return monitor.started() && monitor.sinceEpoch() > until + 0.5; }, 90.0));
  ASSERT_GE(arrays.size(), 10u) << "marker arrays between epoch + " << from << " and + " << until;

  int checked_pairs = 0, green = 0, grey = 0, colour_checked_arrays = 0;
  for (const visualization_msgs::MarkerArray& array : arrays) {
    ASSERT_FALSE(array.markers.empty());
    EXPECT_EQ(array.markers.front().action, Marker::DELETEALL);
    const double t = array.markers.front().header.stamp.toSec();
    // The markers per namespace, and each drawn robot's true position when its pose was taken.
    std::map<std::string, int> counts;
    std::map<int, Eigen::Vector2d> at;
    for (const Marker& m : array.markers) {
      if (m.action != Marker::ADD) continue;
      ++counts[m.ns];
      if (m.ns != "bodies") continue;
      ASSERT_TRUE(truth.count(m.id)) << "body of unknown robot " << m.id;
      at[m.id] = truth.at(m.id).at(m.header.stamp.toSec());
      EXPECT_LT((at[m.id] - Eigen::Vector2d(m.pose.position.x, m.pose.position.y)).norm(),
                position_tolerance)
          << "robot " << m.id << " at t = " << m.header.stamp;
    }

    // The counted set of each robot's plan in force, unless a step instant is near.
    bool near_step = false;
    std::map<int, std::set<int>> counted;
    for (const auto& [id, robot_plans] : plans) {
      const mvpc_testbed::RobotPlan* plan = inForce(robot_plans, t);
      if (plan == nullptr) continue;
      const double since = t - plan->header.stamp.toSec();
      const double into_step = std::fmod(since, plan->dt);
      if (into_step < step_margin || into_step > plan->dt - step_margin) near_step = true;
      if (plan->links.empty()) continue;
      const auto& links =
          plan->links[std::min(static_cast<size_t>(since / plan->dt), plan->links.size() - 1)];
      counted[id].insert(links.robot_ids.begin(), links.robot_ids.end());
    }
    colour_checked_arrays += near_step ? 0 : 1;

    std::set<std::pair<int, int>> drawn;
    for (const Marker& m : array.markers) {
      if (m.action != Marker::ADD) continue;
      if (m.ns == "plans" && !near_step) {
        const mvpc_testbed::RobotPlan* plan = inForce(plans[m.id], t);
        ASSERT_NE(plan, nullptr) << "plan drawn for robot " << m.id << " before one is in force";
        ASSERT_EQ(m.points.size(), plan->points.size()) << "robot " << m.id;
        for (size_t k = 0; k < m.points.size(); ++k) {
          EXPECT_NEAR(m.points[k].x, plan->points[k].x, 1e-6) << "robot " << m.id << " k " << k;
          EXPECT_NEAR(m.points[k].y, plan->points[k].y, 1e-6) << "robot " << m.id << " k " << k;
        }
      } else if (m.ns == "links") {
        ASSERT_EQ(m.points.size(), 2u);
        // Each end is at one robot's true position.
        std::vector<int> ends;
        for (const auto& p : m.points)
          for (const auto& [id, xy] : at)
            if ((xy - Eigen::Vector2d(p.x, p.y)).norm() < position_tolerance) ends.push_back(id);
        ASSERT_EQ(ends.size(), 2u) << "link marker " << m.id << " at t = " << t;
        const auto pair = std::minmax(ends[0], ends[1]);
        drawn.insert(pair);
        const double d = (at.at(pair.first) - at.at(pair.second)).norm();
        if (std::abs(d - eta_d) < distance_margin || near_step) continue;
        const bool expect_counted = counted[pair.first].count(pair.second) > 0 ||
                                    counted[pair.second].count(pair.first) > 0;
        EXPECT_TRUE(expect_counted ? isGreen(m.color) : isGrey(m.color))
            << "link " << pair.first << "-" << pair.second << " at t = " << t
            << (expect_counted ? ": counted, not green" : ": not counted, not grey");
        (expect_counted ? green : grey) += 1;
      }
    }
    for (const char* name : {"paths", "bodies", "safety_discs", "labels", "plans"})
      EXPECT_EQ(counts[name], n) << name << " at t = " << t;
    EXPECT_EQ(counts["arena"], 1);
    EXPECT_EQ(counts["cameras"], cameras);
    EXPECT_EQ(counts["reference_tags"], tags);

    // The link set: every pair clearly within eta_d drawn, none clearly beyond it.
    for (auto a = at.begin(); a != at.end(); ++a) {
      for (auto b = std::next(a); b != at.end(); ++b) {
        const double d = (a->second - b->second).norm();
        if (std::abs(d - eta_d) < distance_margin) continue;
        ++checked_pairs;
        EXPECT_EQ(drawn.count({a->first, b->first}) > 0, d < eta_d)
            << "pair " << a->first << "-" << b->first << " " << d << " m apart at t = " << t;
      }
    }
  }
  std::printf(
      "%zu marker arrays (%d colour-checked), %d pairs checked against eta_d = %.3f m; "
      "links: %d counted (green), %d in range only (grey)\n",
      arrays.size(), colour_checked_arrays, checked_pairs, eta_d, green, grey);
  EXPECT_GT(green, 0);
  EXPECT_GT(grey, 0);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "visualiser_check");
  return RUN_ALL_TESTS();
}

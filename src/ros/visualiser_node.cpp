// visualiser_node: the run as rviz markers (viz core: SceneBuilder decides what is drawn).
// Publishes /visualisation/markers (visualization_msgs/MarkerArray, frame arena) at ~rate
// Hz of ROS time: a DELETEALL, then every robot's path, plan in force, body, d_safe disc and
// label, the communication links within eta_d (green: counted by a plan in force, grey:
// in range only), the arena outline, its reference tags and the cameras' frusta.
// In: every scenario robot's robot_<id>/pose and robot_<id>/plan.
//   ~rate                 Hz, default 5         ~pose_timeout  s, default 0.5: older poses
//   ~body_radius          m, default 0.08                         are not drawn
//   ~path_spacing         m, default 0.05 between drawn path points
//   ~cameras_file         optional camera list (config/sim_cameras.yaml): their frusta
//   ~reference_tags_file  optional, calibration/arena_tags.yaml: the arena's fixed tags
// Diagnostics: "scene" (robots drawn, links and how many a plan counts on; WARN while a
// robot has no fresh pose).
#include <geometry_msgs/PoseStamped.h>
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>

#include "marker_conversions.h"
#include "mvpc_testbed/localisation/localiser_config.h"
#include "mvpc_testbed/viz/scene.h"
#include "node_diagnostics.h"
#include "node_params.h"
#include "plan_conversions.h"
#include "pose_conversions.h"

namespace mvpc::ros_adapters {
namespace {

constexpr double kWarnPeriod = 5.0;  // s between repeats of one warning

struct VisualiserSettings {
  double rate = 5.0;  // Hz of ROS time
  viz::SceneSettings scene;
  viz::Fixtures fixtures;
};

// The optional file parameter `name` read by `load` into *out (unset: *out left as is); a
// file that cannot be loaded is refused naming the parameter and the loader's file and field.
template <typename T, typename Load>
void loadOptionalFile(const ros::NodeHandle& pnh, const std::string& name, const Load& load,
                      T* out) {
  const std::string file = pnh.param<std::string>(name, "");
  if (file.empty()) return;
  try {
    *out = load(file);
  } catch (const std::exception& e) {
    throw ParameterError("parameter " + pnh.resolveName(name) + ": " + e.what());
  }
}

// Every private parameter the node reads (an unknown one is refused).
const std::vector<std::string> kVisualiserParams = {
    "scenario_file", "rate",         "pose_timeout",       "body_radius",
    "path_spacing",  "cameras_file", "reference_tags_file"};

// Every setting, read and checked in one place.
VisualiserSettings loadVisualiserSettings(const ros::NodeHandle& pnh) {
  refuseUnknownParams(pnh, namesOf({kVisualiserParams, kDiagnosticsParams}));
  VisualiserSettings s;
  s.rate = loadBoundedParam(pnh, "rate", s.rate, 0.1, 30.0);
  s.scene.pose_timeout = loadBoundedParam(pnh, "pose_timeout", s.scene.pose_timeout, 0.01, 10.0);
  s.scene.body_radius = loadBoundedParam(pnh, "body_radius", s.scene.body_radius, 0.01, 1.0);
  s.scene.path_spacing = loadBoundedParam(pnh, "path_spacing", s.scene.path_spacing, 0.005, 1.0);
  loadOptionalFile(
      pnh, "cameras_file",
      [](const std::string& file) {
        return localisation::loadCameraModels(localisation::loadCameraList(file));
      },
      &s.fixtures.cameras);
  loadOptionalFile(
      pnh, "reference_tags_file",
      [](const std::string& file) { return localisation::loadArenaTags(file).tags; },
      &s.fixtures.reference_tags);
  return s;
}

class VisualiserNode {
 public:
  VisualiserNode(ros::NodeHandle& nh, ros::NodeHandle& pnh)
      : VisualiserNode(nh, loadScenarioParam(pnh), loadVisualiserSettings(pnh)) {}

 private:
  VisualiserNode(ros::NodeHandle& nh, const scenario::Scenario& scenario,
                 const VisualiserSettings& settings)
      : scene_(scenario, settings.fixtures, settings.scene),
        pose_timeout_(settings.scene.pose_timeout),
        robots_(scenario.robots.size()),
        diagnostics_(nh) {
    markers_ = nh.advertise<visualization_msgs::MarkerArray>("/visualisation/markers", 1);
    for (const scenario::Robot& r : scenario.robots) {
      const std::string ns = "/robot_" + std::to_string(r.id) + "/";
      subs_.push_back(nh.subscribe<geometry_msgs::PoseStamped>(
          ns + "pose", 1,
          [this, id = r.id](const geometry_msgs::PoseStampedConstPtr& m) { onPose(id, *m); }));
      subs_.push_back(nh.subscribe<mvpc_testbed::RobotPlan>(
          ns + "plan", 10,
          [this, id = r.id](const mvpc_testbed::RobotPlanConstPtr& m) { onPlan(id, *m); }));
    }
    timer_ = nh.createTimer(ros::Duration(1.0 / settings.rate),
                            [this](const ros::TimerEvent&) { publish(); });
    diagnostics_.updater().add("scene", [this](DiagnosticStatusWrapper& status) {
      const size_t counted = std::count_if(last_.links.begin(), last_.links.end(),
                                           [](const viz::Link& l) { return l.counted; });
      summarisef(status, last_.not_drawn.empty() ? health::Level::kOk : health::Level::kWarn,
                 "%zu of %zu robots drawn, %zu links (%zu counted)",
                 robots_ - last_.not_drawn.size(), robots_, last_.links.size(), counted);
    });
    ROS_INFO(
        "visualiser: %zu robots, %zu camera(s), %zu reference tags -> /visualisation/markers "
        "at %.1f Hz",
        scenario.robots.size(), settings.fixtures.cameras.size(),
        settings.fixtures.reference_tags.size(), settings.rate);
  }

  void onPose(int id, const geometry_msgs::PoseStamped& msg) {
    PlanarPose pose;
    std::string error;
    if (!fromPoseMsg(msg, &pose, &error) ||
        !scene_.setPose(id, msg.header.stamp.toSec(), pose, &error))
      ROS_WARN_THROTTLE(kWarnPeriod, "visualiser: robot_%d/pose rejected: %s", id, error.c_str());
  }

  void onPlan(int id, const mvpc_testbed::RobotPlan& msg) {
    plan::ScheduledPlan scheduled;
    std::string error;
    if (msg.robot_id != id)
      error = "plan for robot " + std::to_string(msg.robot_id) + " on robot_" + std::to_string(id) +
              "/plan";
    if (!error.empty() || !fromMsg(msg, &scheduled, &error) ||
        !scene_.addPlan(scheduled.plan, scheduled.effective, &error))
      ROS_WARN_THROTTLE(kWarnPeriod, "visualiser: robot_%d/plan rejected: %s", id, error.c_str());
  }

  void publish() {
    const ros::Time now = ros::Time::now();
    last_ = scene_.build(now.toSec());
    markers_.publish(toMarkerArray(last_.primitives, now));
    if (!last_.not_drawn.empty()) {
      std::string ids;
      for (int id : last_.not_drawn) ids += (ids.empty() ? "" : ", ") + std::to_string(id);
      ROS_WARN_THROTTLE(kWarnPeriod,
                        "visualiser: robot(s) %s not drawn: no pose in the last %.2f s",
                        ids.c_str(), pose_timeout_);
    }
  }

  viz::SceneBuilder scene_;
  double pose_timeout_;
  size_t robots_;
  viz::Scene last_;  // the latest scene published, for the diagnostics
  NodeDiagnostics diagnostics_;
  ros::Publisher markers_;
  std::vector<ros::Subscriber> subs_;
  ros::Timer timer_;
};

}  // namespace
}  // namespace mvpc::ros_adapters

int main(int argc, char** argv) {
  using namespace mvpc::ros_adapters;
  return runNodeOf<VisualiserNode>(argc, argv, "visualiser");
}

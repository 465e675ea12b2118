// What the rviz view of a run shows, decided without ROS: every robot's path, its plan in
// force, its body and d_safe disc, the communication links within eta_d (and whether a plan
// counts on them), the arena outline, its reference tags and the cameras' view frusta, as
// plain primitives in the arena frame. visualiser_node only turns them into markers.
//
// Link rule: a pair of fresh poses closer than eta_d is a link; it is *counted* when the
// plan in force of either robot names the other among its connectivity choices C_j(k) for
// the step instant it is driving towards (countedAt), else it is merely *in range*.
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "mvpc_testbed/localisation/camera_model.h"
#include "mvpc_testbed/path/planar_pose.h"
#include "mvpc_testbed/plan/plan_timeline.h"
#include "mvpc_testbed/scenario/scenario.h"

namespace mvpc::viz {

// The namespaces of the primitives: one per kind of thing drawn.
namespace ns {
inline constexpr const char* kPaths = "paths";               // line strip per robot
inline constexpr const char* kPlans = "plans";               // sphere list per robot with a plan
inline constexpr const char* kBodies = "bodies";             // cylinder per fresh pose
inline constexpr const char* kSafetyDiscs = "safety_discs";  // disc of radius d_safe / 2
inline constexpr const char* kLabels = "labels";             // robot id above the body
inline constexpr const char* kLinks = "links";               // line list per link
inline constexpr const char* kArena = "arena";               // outline
inline constexpr const char* kReferenceTags = "reference_tags";  // flat square per tag
inline constexpr const char* kCameras = "cameras";               // line list per camera
}  // namespace ns

struct Colour {
  double r = 1.0, g = 1.0, b = 1.0, a = 1.0;
};
inline constexpr Colour kCountedLinkColour{0.1, 0.8, 0.2, 1.0};  // green
inline constexpr Colour kInRangeLinkColour{0.5, 0.5, 0.5, 0.9};  // grey

enum class Shape { kLineStrip, kLineList, kSphereList, kCylinder, kCube, kText };

// One drawable in the arena frame (m). `id` is unique within `ns` and stays the same for
// the same thing from scene to scene (a robot's id; a link's pair index).
struct Primitive {
  std::string ns;
  int id = 0;
  // s: when what it shows held: a robot's pose stamp for its body, disc and label; the
  // scene's time for everything else.
  double stamp = 0.0;
  Shape shape = Shape::kLineStrip;
  std::vector<Eigen::Vector3d> points;                 // lines, sphere lists
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // cylinder, cube, text: centre
  double yaw = 0.0;                                    // cube: about z
  // Lines: x = width. Sphere list: diameter. Cylinder, cube: extents. Text: z = height.
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  Colour colour;
  std::string text;
};

struct Link {
  int a = -1, b = -1;     // robot ids, a < b
  double distance = 0.0;  // m
  bool counted = false;   // in the plan in force of a or b (the file comment's rule)
};

// The pairs of `positions` closer than eta_d (a < b, sorted), each counted when
// counted_by[a] names b or counted_by[b] names a.
std::vector<Link> commLinks(const std::map<int, Eigen::Vector2d>& positions,
                            const std::map<int, std::vector<int>>& counted_by, double eta_d);

// The robots a plan counts on for the step instant it is driving towards, `since_effect` s
// (>= 0) after it took effect: links[k] for the instant (k + 1) dt after its stamp, k =
// floor(since_effect / dt), held at the last step past the horizon. Empty without links.
const std::vector<int>& countedAt(const plan::RobotPlan& plan, double since_effect);

struct SceneSettings {
  double pose_timeout = 0.5;   // s: an older pose is stale, its robot not drawn
  double body_radius = 0.08;   // m (the simulator's rendered body)
  double path_spacing = 0.05;  // m, at most this between the path's drawn points
};

// The static part of the view: what the scenario and the calibration files say.
struct Fixtures {
  std::vector<scenario::TagMount> reference_tags;  // arena frame (calibration/arena_tags.yaml)
  std::vector<localisation::CameraModel> cameras;
};

// What a scene drew, besides its primitives.
struct Scene {
  std::vector<Primitive> primitives;
  std::vector<Link> links;
  std::vector<int> not_drawn;  // robots without a fresh pose (never seen, or stale)
};

// Collects the latest poses and plans (times in seconds on one clock) and builds scenes.
class SceneBuilder {
 public:
  // settings must be valid (the node validates them).
  SceneBuilder(const scenario::Scenario& scenario, const Fixtures& fixtures,
               const SceneSettings& settings);

  // False (and *error says why) for a robot not in the scenario or a non-finite pose.
  bool setPose(int robot_id, double stamp, const path::PlanarPose& pose, std::string* error);
  // A plan that takes effect at `effective_time`; kept until a later one is in force.
  // False (and *error says why) for a robot not in the scenario or an empty plan.
  bool addPlan(const plan::RobotPlan& plan, double effective_time, std::string* error);

  // Everything at `now`: poses older than pose_timeout and plans not yet in force are left
  // out (a robot without a fresh pose has no body, disc, label or link; its path and plan
  // are still drawn).
  Scene build(double now);

 private:
  struct RobotSlot {
    int index = 0;  // position in the scenario's list: its colour
    bool has_pose = false;
    double pose_stamp = 0.0;
    path::PlanarPose pose;
    plan::PlanTimeline plans;
  };
  void addStatic(const Fixtures& fixtures, std::vector<Primitive>* out) const;
  void addRobot(int id, const RobotSlot& slot, std::vector<Primitive>* out) const;
  int pairIndex(int a, int b) const;

  scenario::Scenario scenario_;
  SceneSettings settings_;
  std::map<int, RobotSlot> robots_;
  std::vector<Primitive> static_;  // paths, arena, tags, cameras: built once
};

}  // namespace mvpc::viz

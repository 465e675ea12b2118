#include "mvpc_testbed/viz/scene.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace mvpc::viz {
namespace {

// Heights above the floor (m), so that nothing flat hides another: floor marks, then
// discs and paths, plan points, bodies, links above the bodies, labels on top.
constexpr double kFloorZ = 0.005;  // clear of the rviz grid's lines (no depth fighting)
constexpr double kPathZ = 0.008;
constexpr double kDiscHeight = 0.01;
constexpr double kPlanZ = 0.02;
constexpr double kBodyHeight = 0.12;  // the simulator's rendered body
constexpr double kLinkZ = kBodyHeight + 0.01;
constexpr double kLabelZ = kBodyHeight + 0.15;

// Robot colours by list position: distinct on a white or dark background.
constexpr std::array<Colour, 8> kPalette = {{{0.12, 0.47, 0.71, 1.0},
                                             {1.00, 0.50, 0.05, 1.0},
                                             {0.84, 0.15, 0.16, 1.0},
                                             {0.58, 0.40, 0.74, 1.0},
                                             {0.55, 0.34, 0.29, 1.0},
                                             {0.89, 0.47, 0.76, 1.0},
                                             {0.09, 0.75, 0.81, 1.0},
                                             {0.74, 0.74, 0.13, 1.0}}};

Colour withAlpha(Colour c, double a) {
  c.a = a;
  return c;
}

Primitive make(const char* name, int id, Shape shape, const Colour& colour) {
  Primitive p;
  p.ns = name;
  p.id = id;
  p.shape = shape;
  p.colour = colour;
  return p;
}

Eigen::Vector3d at(const Eigen::Vector2d& xy, double z) { return {xy.x(), xy.y(), z}; }

// The footprint of the camera's image border on the floor and the rays to its corners: the
// view frustum down to the floor. Border pixels whose ray misses the floor are left out.
Primitive frustum(const localisation::CameraModel& camera, int id) {
  constexpr int kSamplesPerSide = 16;  // follows the lens distortion's curve
  // Faint: seen from above, the rays cross the whole arena.
  constexpr Colour kCameraColour{0.2, 0.3, 0.9, 0.35};
  Primitive p = make(ns::kCameras, id, Shape::kLineList, kCameraColour);
  p.scale.x() = 0.008;
  const double w = camera.intrinsics().width - 1.0, h = camera.intrinsics().height - 1.0;
  const std::array<Eigen::Vector2d, 5> corners = {
      {{0.0, 0.0}, {w, 0.0}, {w, h}, {0.0, h}, {0.0, 0.0}}};
  for (size_t c = 0; c + 1 < corners.size(); ++c) {
    if (const auto floor = camera.intersectPlane(corners[c], 0.0)) {
      p.points.push_back(camera.centre());
      p.points.push_back(*floor);
    }
    for (int s = 0; s < kSamplesPerSide; ++s) {
      const auto from = camera.intersectPlane(
          corners[c] + (corners[c + 1] - corners[c]) * s / kSamplesPerSide, 0.0);
      const auto to = camera.intersectPlane(
          corners[c] + (corners[c + 1] - corners[c]) * (s + 1.0) / kSamplesPerSide, 0.0);
      if (!from || !to) continue;
      p.points.push_back(*from + Eigen::Vector3d(0, 0, kFloorZ));
      p.points.push_back(*to + Eigen::Vector3d(0, 0, kFloorZ));
    }
  }
  return p;
}

}  // namespace

std::vector<Link> commLinks(const std::map<int, Eigen::Vector2d>& positions,
                            const std::map<int, std::vector<int>>& counted_by, double eta_d) {
  auto counts_on = [&counted_by](int robot, int other) {
    const auto it = counted_by.find(robot);
    return it != counted_by.end() &&
           std::find(it->second.begin(), it->second.end(), other) != it->second.end();
  };
  std::vector<Link> links;
  for (auto a = positions.begin(); a != positions.end(); ++a) {
    for (auto b = std::next(a); b != positions.end(); ++b) {
      const double d = (a->second - b->second).norm();
      if (d >= eta_d) continue;
      links.push_back(
          {a->first, b->first, d, counts_on(a->first, b->first) || counts_on(b->first, a->first)});
    }
  }
  return links;
}

const std::vector<int>& countedAt(const plan::RobotPlan& plan, double since_effect) {
  static const std::vector<int> kNone;
  if (plan.links.empty()) return kNone;
  // Clamped as a double: a plan ticked far past its horizon must not overflow the index.
  const double last = static_cast<double>(plan.links.size() - 1);
  const double k = std::clamp(std::floor(since_effect / plan.dt), 0.0, last);
  return plan.links[static_cast<size_t>(k)];
}

SceneBuilder::SceneBuilder(const scenario::Scenario& scenario, const Fixtures& fixtures,
                           const SceneSettings& settings)
    : scenario_(scenario), settings_(settings) {
  for (size_t i = 0; i < scenario_.robots.size(); ++i)
    robots_[scenario_.robots[i].id].index = static_cast<int>(i);
  addStatic(fixtures, &static_);
}

bool SceneBuilder::setPose(int robot_id, double stamp, const path::PlanarPose& pose,
                           std::string* error) {
  const auto slot = robots_.find(robot_id);
  if (slot == robots_.end()) {
    *error = "robot " + std::to_string(robot_id) + " is not in scenario " + scenario_.source;
    return false;
  }
  if (!std::isfinite(stamp) || !std::isfinite(pose.x) || !std::isfinite(pose.y) ||
      !std::isfinite(pose.yaw)) {
    *error = "non-finite pose or stamp";
    return false;
  }
  slot->second.has_pose = true;
  slot->second.pose_stamp = stamp;
  slot->second.pose = pose;
  return true;
}

bool SceneBuilder::addPlan(const plan::RobotPlan& plan, double effective_time, std::string* error) {
  const auto slot = robots_.find(plan.robot_id);
  if (slot == robots_.end()) {
    *error =
        "plan for robot " + std::to_string(plan.robot_id) + ", not in scenario " + scenario_.source;
    return false;
  }
  if (plan.points.empty() || !(plan.dt > 0.0) || !std::isfinite(effective_time)) {
    *error = "empty plan, dt not > 0 or effective time not finite";
    return false;
  }
  slot->second.plans.add({plan, effective_time});  // same instant: newer wins
  return true;
}

int SceneBuilder::pairIndex(int a, int b) const {
  const int n = static_cast<int>(scenario_.robots.size());
  const int i = robots_.at(a).index, j = robots_.at(b).index;
  return std::min(i, j) * n + std::max(i, j);
}

void SceneBuilder::addStatic(const Fixtures& fixtures, std::vector<Primitive>* out) const {
  for (const auto& [id, slot] : robots_) {
    const path::SplinePath& path = scenario_.robot(id).path;
    Primitive p = make(ns::kPaths, id, Shape::kLineStrip,
                       withAlpha(kPalette[slot.index % kPalette.size()], 0.6));
    p.scale.x() = 0.015;
    // 1e-9: a length that is a whole number of spacings gets no extra sliver.
    const int segments =
        std::max(1, static_cast<int>(std::ceil(path.length() / settings_.path_spacing - 1e-9)));
    for (int s = 0; s <= segments; ++s)
      p.points.push_back(at(path.position(path.length() * s / segments), kPathZ));
    out->push_back(p);
  }

  Primitive arena = make(ns::kArena, 0, Shape::kLineStrip, {0.1, 0.1, 0.1, 1.0});
  arena.scale.x() = 0.025;
  const double w = scenario_.arena.width, h = scenario_.arena.height;
  for (const Eigen::Vector2d& corner :
       std::array<Eigen::Vector2d, 5>{{{0.0, 0.0}, {w, 0.0}, {w, h}, {0.0, h}, {0.0, 0.0}}})
    arena.points.push_back(at(corner, kFloorZ));
  out->push_back(arena);

  for (const scenario::TagMount& tag : fixtures.reference_tags) {
    Primitive p = make(ns::kReferenceTags, tag.id, Shape::kCube, {0.0, 0.0, 0.0, 1.0});
    p.position = {tag.x, tag.y, tag.height + kFloorZ};
    p.yaw = tag.yaw;
    p.scale = {tag.size, tag.size, 0.002};
    out->push_back(p);
  }
  for (size_t c = 0; c < fixtures.cameras.size(); ++c)
    out->push_back(frustum(fixtures.cameras[c], static_cast<int>(c)));
}

void SceneBuilder::addRobot(int id, const RobotSlot& slot, std::vector<Primitive>* out) const {
  const Colour colour = kPalette[slot.index % kPalette.size()];
  const Eigen::Vector2d xy(slot.pose.x, slot.pose.y);

  Primitive body = make(ns::kBodies, id, Shape::kCylinder, colour);
  body.stamp = slot.pose_stamp;
  body.position = at(xy, kBodyHeight / 2);
  body.scale = {2 * settings_.body_radius, 2 * settings_.body_radius, kBodyHeight};
  out->push_back(body);

  // Radius d_safe / 2: two discs overlap exactly when their robots are closer than d_safe.
  Primitive disc = make(ns::kSafetyDiscs, id, Shape::kCylinder, withAlpha(colour, 0.25));
  disc.stamp = slot.pose_stamp;
  disc.position = at(xy, kDiscHeight / 2);
  disc.scale = {scenario_.planner.d_safe, scenario_.planner.d_safe, kDiscHeight};
  out->push_back(disc);

  Primitive label = make(ns::kLabels, id, Shape::kText, {0.0, 0.0, 0.0, 1.0});
  label.stamp = slot.pose_stamp;
  label.position = at(xy, kLabelZ);
  label.scale.z() = 0.15;
  label.text = std::to_string(id);
  out->push_back(label);
}

Scene SceneBuilder::build(double now) {
  Scene scene;
  scene.primitives = static_;
  for (Primitive& p : scene.primitives) p.stamp = now;
  std::map<int, Eigen::Vector2d> fresh;
  std::map<int, std::vector<int>> counted_by;
  for (auto& [id, slot] : robots_) {
    if (const plan::ScheduledPlan* in_force = slot.plans.advanceTo(now)) {
      const plan::RobotPlan* plan = &in_force->plan;
      Primitive p =
          make(ns::kPlans, id, Shape::kSphereList, kPalette[slot.index % kPalette.size()]);
      p.stamp = now;
      p.scale = Eigen::Vector3d::Constant(0.06);
      for (const Eigen::Vector2d& point : plan->points) p.points.push_back(at(point, kPlanZ));
      scene.primitives.push_back(p);
      counted_by[id] = countedAt(*plan, now - in_force->effective);
    }
    if (!slot.has_pose || now - slot.pose_stamp > settings_.pose_timeout) {
      scene.not_drawn.push_back(id);
      continue;
    }
    fresh[id] = {slot.pose.x, slot.pose.y};
    addRobot(id, slot, &scene.primitives);
  }
  scene.links = commLinks(fresh, counted_by, scenario_.planner.eta_d);
  for (const Link& link : scene.links) {
    Primitive p = make(ns::kLinks, pairIndex(link.a, link.b), Shape::kLineList,
                       link.counted ? kCountedLinkColour : kInRangeLinkColour);
    p.stamp = now;
    p.scale.x() = link.counted ? 0.03 : 0.015;
    p.points = {at(fresh.at(link.a), kLinkZ), at(fresh.at(link.b), kLinkZ)};
    scene.primitives.push_back(p);
  }
  return scene;
}

}  // namespace mvpc::viz

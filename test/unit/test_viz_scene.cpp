// The rviz scene's decisions (viz core): which links exist and which count, which plan and
// step a robot's counted set comes from, what is drawn for fresh, stale and unknown robots,
// and the geometry of paths, discs and camera frusta. Expected values worked out by hand.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "mvpc_testbed/scenario/scenario_loader.h"
#include "mvpc_testbed/viz/scene.h"

using namespace mvpc;
using viz::Link;

namespace {

// Straight paths: robot 1 is 2.0 m long, robot 2 1.0 m, robot 3 3.0 m.
constexpr const char* kThreeRobots = R"(
name: viz_three
arena: {width: 4.0, height: 4.0}
limits: {s_min: 0.0, s_max: 0.2, a_min: -0.1, a_max: 0.1, omega_max: 1.0}
planner: {dt: 1.0, horizon: 3, d_safe: 0.4, eta_d: 2.1, n_conn: 0, order: [1, 2, 3]}
robots:
  - {id: 1, tag: {id: 0}, waypoints: [[0.5, 0.5], [0.5, 2.5]]}
  - {id: 2, tag: {id: 1}, waypoints: [[2.0, 0.5], [2.0, 1.5]]}
  - {id: 3, tag: {id: 2}, waypoints: [[0.5, 3.5], [3.5, 3.5]]}
)";

scenario::Scenario threeRobots() { return scenario::parseScenario(kThreeRobots, "viz_three"); }

plan::RobotPlan planOf(int id, std::vector<std::vector<int>> links) {
  plan::RobotPlan plan;
  plan.robot_id = id;
  plan.dt = 1.0;
  plan.speeds.assign(links.size(), 0.0);
  plan.arc_lengths.assign(links.size(), 0.0);
  for (size_t k = 0; k < links.size(); ++k) plan.points.emplace_back(0.1 * k, 0.2);
  plan.links = std::move(links);
  return plan;
}

// The primitives of one namespace.
std::vector<viz::Primitive> in(const viz::Scene& scene, const std::string& name) {
  std::vector<viz::Primitive> out;
  for (const viz::Primitive& p : scene.primitives)
    if (p.ns == name) out.push_back(p);
  return out;
}

std::map<std::string, int> countByNamespace(const viz::Scene& scene) {
  std::map<std::string, int> counts;
  for (const viz::Primitive& p : scene.primitives) ++counts[p.ns];
  return counts;
}

// Robots 1, 2, 3 at (1, 1), (2.5, 1), (1, 3), poses stamped at `stamp`: 1-2 are 1.5 m
// apart, 1-3 2.0 m, 2-3 sqrt(1.5^2 + 2^2) = 2.5 m; with eta_d 2.1 the first two pairs link.
void placeTriangle(viz::SceneBuilder* builder, double stamp) {
  std::string error;
  ASSERT_TRUE(builder->setPose(1, stamp, {1.0, 1.0, 0.0}, &error)) << error;
  ASSERT_TRUE(builder->setPose(2, stamp, {2.5, 1.0, 0.0}, &error)) << error;
  ASSERT_TRUE(builder->setPose(3, stamp, {1.0, 3.0, 0.0}, &error)) << error;
}

}  // namespace

TEST(CommLinks, PairsWithinEtaDLinkAndCountWhenEitherPlanNamesTheOther) {
  const std::map<int, Eigen::Vector2d> positions = {{1, {0, 0}}, {2, {1.5, 0}}, {3, {0, 2}}};
  // Robot 1 counts on 3; robot 2 counts on 3, which is 2.5 m away: no link to count.
  const auto links = viz::commLinks(positions, {{1, {3}}, {2, {3}}}, 2.1);
  ASSERT_EQ(links.size(), 2u);
  EXPECT_EQ(links[0].a, 1);
  EXPECT_EQ(links[0].b, 2);
  EXPECT_DOUBLE_EQ(links[0].distance, 1.5);
  EXPECT_FALSE(links[0].counted);
  EXPECT_EQ(links[1].a, 1);
  EXPECT_EQ(links[1].b, 3);
  EXPECT_DOUBLE_EQ(links[1].distance, 2.0);
  EXPECT_TRUE(links[1].counted);
}

TEST(CommLinks, CountedByTheLaterRobotOnlyStillCounts) {
  const std::map<int, Eigen::Vector2d> positions = {{1, {0, 0}}, {2, {1.5, 0}}};
  const auto links = viz::commLinks(positions, {{2, {1}}}, 2.1);
  ASSERT_EQ(links.size(), 1u);
  EXPECT_TRUE(links[0].counted);
}

TEST(CommLinks, ExactlyEtaDApartIsOutOfRange) {
  const auto links = viz::commLinks({{1, {0, 0}}, {2, {2.0, 0}}}, {}, 2.0);
  EXPECT_TRUE(links.empty());
}

TEST(CountedAt, TheStepInstantTheRobotIsDrivingTowards) {
  plan::RobotPlan plan = planOf(1, {{3}, {2}, {}});
  plan.dt = 0.5;
  EXPECT_EQ(viz::countedAt(plan, 0.0), std::vector<int>{3});  // heading for stamp + 0.5
  EXPECT_EQ(viz::countedAt(plan, 0.49), std::vector<int>{3});
  EXPECT_EQ(viz::countedAt(plan, 0.5), std::vector<int>{2});  // heading for stamp + 1.0
  EXPECT_TRUE(viz::countedAt(plan, 1.2).empty());
  plan.links = {{3}, {2}, {4}};
  EXPECT_EQ(viz::countedAt(plan, 10.0), std::vector<int>{4});  // past the horizon: the last
  EXPECT_EQ(viz::countedAt(plan, 1e300), std::vector<int>{4});
  plan.links.clear();
  EXPECT_TRUE(viz::countedAt(plan, 0.0).empty());
}

TEST(SceneBuilder, DrawsEveryFreshRobotAndOnlyPlansInForce) {
  viz::SceneBuilder builder(threeRobots(), {}, viz::SceneSettings());
  placeTriangle(&builder, 10.0);
  std::string error;
  ASSERT_TRUE(builder.addPlan(planOf(1, {{3}, {3}, {3}}), 9.5, &error)) << error;
  ASSERT_TRUE(builder.addPlan(planOf(2, {{1}, {1}, {1}}), 10.5, &error)) << error;  // not yet
  const viz::Scene scene = builder.build(10.2);
  const std::map<std::string, int> expected = {{"paths", 3},  {"arena", 1},        {"plans", 1},
                                               {"bodies", 3}, {"safety_discs", 3}, {"labels", 3},
                                               {"links", 2}};
  EXPECT_EQ(countByNamespace(scene), expected);
  EXPECT_TRUE(scene.not_drawn.empty());
  ASSERT_EQ(scene.links.size(), 2u);
  EXPECT_FALSE(scene.links[0].counted);  // 1-2: robot 2's plan is not in force yet
  EXPECT_TRUE(scene.links[1].counted);   // 1-3: robot 1 counts on 3
  // A robot's markers show its pose as of the pose's stamp; the rest the scene's time.
  EXPECT_DOUBLE_EQ(in(scene, "bodies")[0].stamp, 10.0);
  EXPECT_DOUBLE_EQ(in(scene, "safety_discs")[0].stamp, 10.0);
  EXPECT_DOUBLE_EQ(in(scene, "plans")[0].stamp, 10.2);
  EXPECT_DOUBLE_EQ(in(scene, "paths")[0].stamp, 10.2);
  const auto links = in(scene, "links");
  EXPECT_DOUBLE_EQ(links[0].stamp, 10.2);
  EXPECT_EQ(links[0].colour.g, viz::kInRangeLinkColour.g);
  EXPECT_EQ(links[1].colour.g, viz::kCountedLinkColour.g);
  ASSERT_EQ(links[1].points.size(), 2u);
  EXPECT_DOUBLE_EQ(links[1].points[0].x(), 1.0);
  EXPECT_DOUBLE_EQ(links[1].points[1].y(), 3.0);

  // Half a second on, robot 2's plan is in force and counts on 1: both links count.
  placeTriangle(&builder, 10.5);
  const viz::Scene later = builder.build(10.6);
  EXPECT_EQ(in(later, "plans").size(), 2u);
  ASSERT_EQ(later.links.size(), 2u);
  EXPECT_TRUE(later.links[0].counted);
  EXPECT_TRUE(later.links[1].counted);
}

TEST(SceneBuilder, StaleAndMissingPosesAreNotDrawnButTheirPathsAre) {
  viz::SceneSettings settings;
  settings.pose_timeout = 0.5;
  viz::SceneBuilder builder(threeRobots(), {}, settings);
  std::string error;
  ASSERT_TRUE(builder.setPose(1, 10.0, {1.0, 1.0, 0.0}, &error));
  ASSERT_TRUE(builder.setPose(2, 9.4, {2.5, 1.0, 0.0}, &error));  // 0.6 s old at 10.0
  const viz::Scene scene = builder.build(10.0);
  EXPECT_EQ(scene.not_drawn, (std::vector<int>{2, 3}));
  EXPECT_EQ(in(scene, "bodies").size(), 1u);
  EXPECT_EQ(in(scene, "bodies")[0].id, 1);
  EXPECT_EQ(in(scene, "paths").size(), 3u);
  EXPECT_TRUE(scene.links.empty());  // robot 2 would be in range, but is stale
}

TEST(SceneBuilder, UnknownRobotsAndNonFinitePosesAreRefused) {
  viz::SceneBuilder builder(threeRobots(), {}, viz::SceneSettings());
  std::string error;
  EXPECT_FALSE(builder.setPose(9, 1.0, {1.0, 1.0, 0.0}, &error));
  EXPECT_NE(error.find("robot 9 is not in scenario"), std::string::npos) << error;
  EXPECT_FALSE(builder.setPose(1, 1.0, {std::nan(""), 1.0, 0.0}, &error));
  EXPECT_NE(error.find("non-finite"), std::string::npos) << error;
  EXPECT_FALSE(builder.addPlan(planOf(9, {{1}}), 1.0, &error));
  EXPECT_NE(error.find("robot 9"), std::string::npos) << error;
  EXPECT_FALSE(builder.addPlan(planOf(1, {}), 1.0, &error));  // no points
  const viz::Scene scene = builder.build(1.0);
  EXPECT_TRUE(in(scene, "bodies").empty());  // the NaN pose was not kept
  EXPECT_TRUE(in(scene, "plans").empty());
}

TEST(SceneBuilder, ALaterPlanInForceReplacesTheEarlierOne) {
  viz::SceneBuilder builder(threeRobots(), {}, viz::SceneSettings());
  std::string error;
  plan::RobotPlan first = planOf(1, {{2}, {2}}), second = planOf(1, {{}, {}});
  second.points = {{3.0, 3.0}, {3.5, 3.5}};
  ASSERT_TRUE(builder.addPlan(first, 1.0, &error));
  ASSERT_TRUE(builder.addPlan(second, 2.0, &error));
  const auto plans = in(builder.build(2.1), "plans");
  ASSERT_EQ(plans.size(), 1u);
  ASSERT_EQ(plans[0].points.size(), 2u);
  EXPECT_DOUBLE_EQ(plans[0].points[1].x(), 3.5);
}

TEST(SceneBuilder, PathsBodiesAndDiscsHaveTheScenariosGeometry) {
  viz::SceneBuilder builder(threeRobots(), {}, viz::SceneSettings());
  placeTriangle(&builder, 0.0);
  const viz::Scene scene = builder.build(0.0);
  // Robot 1's 2.0 m path at 5 cm spacing: 40 segments, 41 points, start to goal.
  const auto paths = in(scene, "paths");
  ASSERT_EQ(paths[0].id, 1);
  ASSERT_EQ(paths[0].points.size(), 41u);
  EXPECT_NEAR(paths[0].points.front().y(), 0.5, 1e-9);
  EXPECT_NEAR(paths[0].points.back().y(), 2.5, 1e-6);
  EXPECT_NEAR(paths[0].points[20].y(), 1.5, 1e-6);
  const auto discs = in(scene, "safety_discs");
  EXPECT_DOUBLE_EQ(discs[0].scale.x(), 0.4);  // diameter d_safe: radius d_safe / 2
  const auto bodies = in(scene, "bodies");
  EXPECT_DOUBLE_EQ(bodies[1].scale.x(), 0.16);
  EXPECT_DOUBLE_EQ(bodies[1].position.x(), 2.5);
  EXPECT_EQ(in(scene, "labels")[2].text, "3");
  const auto arena = in(scene, "arena");
  ASSERT_EQ(arena[0].points.size(), 5u);
  EXPECT_DOUBLE_EQ(arena[0].points[2].x(), 4.0);
  EXPECT_DOUBLE_EQ(arena[0].points[2].y(), 4.0);
}

TEST(SceneBuilder, ReferenceTagsAndTheCameraFrustum) {
  // A camera 3 m above (2, 2) looking straight down, no distortion, 601 x 401 px with
  // f = 300 px and the principal point at the centre (300, 200): pixel (0, 0) is 1 m left
  // and 2/3 m up in normalised coordinates, i.e. 3 m and 2 m on the floor; image y runs
  // along arena -y, so its corner lands at (2 - 3, 2 + 2) = (-1, 4).
  localisation::CameraIntrinsics k;
  k.camera_name = "top";
  k.width = 601;
  k.height = 401;
  k.camera_matrix << 300, 0, 300, 0, 300, 200, 0, 0, 1;
  localisation::CameraExtrinsics x;
  x.camera_name = "top";
  x.arena_from_optical =
      Eigen::Translation3d(2, 2, 3) * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX());
  viz::Fixtures fixtures;
  fixtures.cameras.emplace_back(k, x);
  scenario::TagMount tag;
  tag.id = 100;
  tag.size = 0.12;
  tag.x = 0.3;
  tag.y = 0.4;
  tag.yaw = 0.5;
  tag.height = 0.0;
  fixtures.reference_tags = {tag, tag};
  fixtures.reference_tags[1].id = 101;
  viz::SceneBuilder builder(threeRobots(), fixtures, viz::SceneSettings());
  const viz::Scene scene = builder.build(0.0);

  const auto tags = in(scene, "reference_tags");
  ASSERT_EQ(tags.size(), 2u);
  EXPECT_EQ(tags[1].id, 101);
  EXPECT_DOUBLE_EQ(tags[0].position.y(), 0.4);
  EXPECT_DOUBLE_EQ(tags[0].yaw, 0.5);
  EXPECT_DOUBLE_EQ(tags[0].scale.x(), 0.12);

  const auto cameras = in(scene, "cameras");
  ASSERT_EQ(cameras.size(), 1u);
  // 4 rays and 4 sides of 16 segments, two points each.
  ASSERT_EQ(cameras[0].points.size(), 2u * (4 + 4 * 16));
  EXPECT_NEAR(cameras[0].points[0].z(), 3.0, 1e-9);   // the first ray from the lens...
  EXPECT_NEAR(cameras[0].points[1].x(), -1.0, 1e-6);  // ...to pixel (0, 0) on the floor
  EXPECT_NEAR(cameras[0].points[1].y(), 4.0, 1e-6);
  // The first side's last segment ends at pixel (600, 0): (2 + 3, 2 + 2).
  EXPECT_NEAR(cameras[0].points[2 + 2 * 16 - 1].x(), 5.0, 1e-6);
  EXPECT_NEAR(cameras[0].points[2 + 2 * 16 - 1].y(), 4.0, 1e-6);
}

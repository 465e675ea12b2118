// viz primitives -> rviz markers: a DELETEALL first, then one marker per primitive with its
// shape, pose (yaw as a quaternion about z), scale, colour, points and text.
#include <gtest/gtest.h>

#include <cmath>

#include "marker_conversions.h"

using mvpc::ros_adapters::toMarkerArray;
using visualization_msgs::Marker;

TEST(MarkerConversions, DeleteAllThenOneMarkerPerPrimitive) {
  mvpc::viz::Primitive cube;
  cube.ns = "reference_tags";
  cube.id = 101;
  cube.stamp = 12.5;
  cube.shape = mvpc::viz::Shape::kCube;
  cube.position = {0.3, 0.4, 0.005};
  cube.yaw = M_PI / 2;
  cube.scale = {0.12, 0.12, 0.002};
  cube.colour = {0.1, 0.2, 0.3, 0.5};
  mvpc::viz::Primitive link;
  link.ns = "links";
  link.id = 7;
  link.stamp = 12.5;
  link.shape = mvpc::viz::Shape::kLineList;
  link.points = {{1, 2, 0.13}, {3, 4, 0.13}};
  mvpc::viz::Primitive label;
  label.shape = mvpc::viz::Shape::kText;
  label.text = "3";
  label.stamp = 12.25;  // a robot's: its pose's stamp

  const auto array = toMarkerArray({cube, link, label}, ros::Time(12.5));
  ASSERT_EQ(array.markers.size(), 4u);
  EXPECT_EQ(array.markers[0].action, Marker::DELETEALL);
  for (const Marker& m : array.markers) EXPECT_EQ(m.header.frame_id, "arena");
  EXPECT_EQ(array.markers[0].header.stamp, ros::Time(12.5));
  EXPECT_EQ(array.markers[1].header.stamp, ros::Time(12.5));
  EXPECT_EQ(array.markers[3].header.stamp, ros::Time(12.25));
  const Marker& c = array.markers[1];
  EXPECT_EQ(c.action, Marker::ADD);
  EXPECT_EQ(c.type, Marker::CUBE);
  EXPECT_EQ(c.ns, "reference_tags");
  EXPECT_EQ(c.id, 101);
  EXPECT_DOUBLE_EQ(c.pose.position.y, 0.4);
  EXPECT_NEAR(c.pose.orientation.z, std::sqrt(0.5), 1e-12);  // a quarter turn about z
  EXPECT_NEAR(c.pose.orientation.w, std::sqrt(0.5), 1e-12);
  EXPECT_DOUBLE_EQ(c.scale.z, 0.002);
  EXPECT_FLOAT_EQ(c.color.b, 0.3f);
  EXPECT_FLOAT_EQ(c.color.a, 0.5f);
  const Marker& l = array.markers[2];
  EXPECT_EQ(l.type, Marker::LINE_LIST);
  ASSERT_EQ(l.points.size(), 2u);
  EXPECT_DOUBLE_EQ(l.points[1].x, 3.0);
  EXPECT_DOUBLE_EQ(l.points[1].z, 0.13);
  EXPECT_DOUBLE_EQ(l.pose.orientation.w, 1.0);  // yaw 0: identity, as rviz requires
  EXPECT_EQ(array.markers[3].type, Marker::TEXT_VIEW_FACING);
  EXPECT_EQ(array.markers[3].text, "3");
}

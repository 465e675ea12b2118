#include "marker_conversions.h"

#include <cmath>

namespace mvpc::ros_adapters {
namespace {

using visualization_msgs::Marker;

int toMarkerType(viz::Shape shape) {
  switch (shape) {
    case viz::Shape::kLineStrip:
      return Marker::LINE_STRIP;
    case viz::Shape::kLineList:
      return Marker::LINE_LIST;
    case viz::Shape::kSphereList:
      return Marker::SPHERE_LIST;
    case viz::Shape::kCylinder:
      return Marker::CYLINDER;
    case viz::Shape::kCube:
      return Marker::CUBE;
    case viz::Shape::kText:
      return Marker::TEXT_VIEW_FACING;
  }
  return Marker::LINE_STRIP;  // unreachable: every Shape is listed
}

Marker toMarker(const viz::Primitive& p) {
  Marker m;
  m.header.frame_id = "arena";
  m.header.stamp.fromSec(p.stamp);
  m.ns = p.ns;
  m.id = p.id;
  m.type = toMarkerType(p.shape);
  m.action = Marker::ADD;
  m.pose.position.x = p.position.x();
  m.pose.position.y = p.position.y();
  m.pose.position.z = p.position.z();
  m.pose.orientation.z = std::sin(0.5 * p.yaw);
  m.pose.orientation.w = std::cos(0.5 * p.yaw);
  m.scale.x = p.scale.x();
  m.scale.y = p.scale.y();
  m.scale.z = p.scale.z();
  m.color.r = static_cast<float>(p.colour.r);
  m.color.g = static_cast<float>(p.colour.g);
  m.color.b = static_cast<float>(p.colour.b);
  m.color.a = static_cast<float>(p.colour.a);
  m.points.resize(p.points.size());
  for (size_t i = 0; i < p.points.size(); ++i) {
    m.points[i].x = p.points[i].x();
    m.points[i].y = p.points[i].y();
    m.points[i].z = p.points[i].z();
  }
  m.text = p.text;
  return m;
}

}  // namespace

visualization_msgs::MarkerArray toMarkerArray(const std::vector<viz::Primitive>& primitives,
                                              const ros::Time& now) {
  visualization_msgs::MarkerArray array;
  array.markers.reserve(primitives.size() + 1);
  Marker clear;
  clear.header.frame_id = "arena";
  clear.header.stamp = now;
  clear.pose.orientation.w = 1.0;
  clear.action = Marker::DELETEALL;
  array.markers.push_back(clear);
  for (const viz::Primitive& p : primitives) array.markers.push_back(toMarker(p));
  return array;
}

}  // namespace mvpc::ros_adapters

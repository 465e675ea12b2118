// link_relay_node: fault injection on the network. Relays topics (any message type) from
// one name to another; while /sim/links_degraded (std_msgs/Bool, latched by a test) is true
// each message is delayed by ~latency plus up to ~jitter and lost with probability ~loss
// (sim::LinkFault); otherwise it passes at once. spawn_robot_nodes starts one, with
// ~link_relays, between the planner and each follower (plan), between each follower and
// the robot (cmd_vel) and, distributed, between each robot's planner and the others' (plan).
//   ~links     list of [from, to] topic pairs (required)
//   ~degrade   list of `to` topics of ~links: only these links are degraded (default: all);
//              e.g. one robot's plans late to the other planners, nothing else
//   ~latency   s, default 0.15     ~jitter  s, default 0.05
//   ~loss      [0, 0.9], default 0.2       ~seed  default 1
// Diagnostics: "links" (WARN while degraded: a fault is injected; messages lost and in
// flight per link).
#include <ros/ros.h>
#include <std_msgs/Bool.h>
#include <topic_tools/shape_shifter.h>

#include <algorithm>
#include <limits>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "mvpc_testbed/sim/link_fault.h"
#include "node_diagnostics.h"
#include "node_params.h"

namespace mvpc::ros_adapters {
namespace {

using Message = topic_tools::ShapeShifter::ConstPtr;

struct LinkPair {
  std::string from, to;
};

std::vector<LinkPair> loadLinks(const ros::NodeHandle& pnh) {
  XmlRpc::XmlRpcValue list;
  const std::string name = pnh.resolveName("links");
  if (!pnh.getParam("links", list) || list.getType() != XmlRpc::XmlRpcValue::TypeArray ||
      list.size() == 0)
    throw ParameterError("parameter " + name + " must be a non-empty list of [from, to] topics");
  std::vector<LinkPair> links;
  for (int i = 0; i < list.size(); ++i) {
    XmlRpc::XmlRpcValue& pair = list[i];
    if (pair.getType() != XmlRpc::XmlRpcValue::TypeArray || pair.size() != 2 ||
        pair[0].getType() != XmlRpc::XmlRpcValue::TypeString ||
        pair[1].getType() != XmlRpc::XmlRpcValue::TypeString)
      throw ParameterError("parameter " + name + "[" + std::to_string(i) +
                           "] must be [from, to], two topic names");
    links.push_back({static_cast<std::string>(pair[0]), static_cast<std::string>(pair[1])});
    if (links.back().from == links.back().to)
      throw ParameterError("parameter " + name + "[" + std::to_string(i) +
                           "]: from and to are both " + links.back().from);
  }
  return links;
}

// ~degrade: the links (named by their `to` topic) degraded while the fault is on; all of
// them when the parameter is not set. A name that is no link's is refused.
std::set<std::string> loadDegraded(const ros::NodeHandle& pnh, const std::vector<LinkPair>& links) {
  std::set<std::string> degraded;
  XmlRpc::XmlRpcValue list;
  const std::string name = pnh.resolveName("degrade");
  if (!pnh.getParam("degrade", list)) {
    for (const LinkPair& pair : links) degraded.insert(pair.to);
    return degraded;
  }
  if (list.getType() != XmlRpc::XmlRpcValue::TypeArray || list.size() == 0)
    throw ParameterError("parameter " + name +
                         " must be a non-empty list of topics (the `to` "
                         "ends of " +
                         pnh.resolveName("links") + ")");
  for (int i = 0; i < list.size(); ++i) {
    const std::string at = "parameter " + name + "[" + std::to_string(i) + "]";
    if (list[i].getType() != XmlRpc::XmlRpcValue::TypeString)
      throw ParameterError(at + " must be a topic name");
    const std::string to = static_cast<std::string>(list[i]);
    if (std::none_of(links.begin(), links.end(), [&to](const LinkPair& p) { return p.to == to; }))
      throw ParameterError(at + " = " + to + ": no link of " + pnh.resolveName("links") +
                           " goes to it");
    degraded.insert(to);
  }
  return degraded;
}

// Every private parameter the node reads (an unknown one is refused).
const std::vector<std::string> kLinkRelayParams = {"links",  "degrade", "latency",
                                                   "jitter", "loss",    "seed"};

class LinkRelayNode {
 public:
  LinkRelayNode(ros::NodeHandle& nh, ros::NodeHandle& pnh) : nh_(nh), diagnostics_(nh) {
    refuseUnknownParams(pnh, namesOf({kLinkRelayParams, kDiagnosticsParams}));
    sim::LinkFaultSettings fault;
    fault.latency = loadBoundedParam(pnh, "latency", 0.15, 0.0, 10.0);
    fault.jitter = loadBoundedParam(pnh, "jitter", 0.05, 0.0, 10.0);
    fault.loss = loadBoundedParam(pnh, "loss", 0.2, 0.0, 0.9);
    fault.seed = static_cast<unsigned>(loadBoundedParam(pnh, "seed", 1, 0, 1e9));
    const std::vector<LinkPair> pairs = loadLinks(pnh);
    const std::set<std::string> degraded = loadDegraded(pnh, pairs);
    for (const LinkPair& pair : pairs) {
      // Each link its own seed, so that two links do not lose the same messages.
      ++fault.seed;
      links_.push_back(std::make_unique<Link>(pair, fault, degraded.count(pair.to) > 0));
      Link* link = links_.back().get();
      link->sub = nh.subscribe<topic_tools::ShapeShifter>(
          pair.from, 10, [this, link](const Message& m) { onMessage(link, m); },
          ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
    }
    switch_sub_ = nh.subscribe<std_msgs::Bool>(
        "/sim/links_degraded", 1, [this](const std_msgs::BoolConstPtr& m) {
          if (m->data == degraded_) return;
          degraded_ = m->data;
          if (degraded_) {
            ROS_WARN("link_relay: links degraded (fault injected): latency, jitter and loss on");
          } else {
            ROS_WARN("link_relay: links restored; messages in flight delivered now");
            for (auto& link : links_)
              for (const Message& msg :
                   link->fault.deliver(std::numeric_limits<double>::infinity()))
                forward(link.get(), msg);
          }
        });
    timer_ = nh.createTimer(ros::Duration(0.002), [this](const ros::TimerEvent&) {
      const double now = ros::Time::now().toSec();
      for (auto& link : links_)
        for (const Message& msg : link->fault.deliver(now)) forward(link.get(), msg);
    });
    diagnostics_.updater().add("links", [this](DiagnosticStatusWrapper& status) {
      summarise(status, degraded_ ? health::Level::kWarn : health::Level::kOk,
                degraded_ ? "degraded (fault injected)" : "passing every message at once");
      for (const auto& link : links_)
        status.addf(link->pair.from + " -> " + link->pair.to, "%s%ld lost, %zu in flight",
                    link->degradable ? "" : "never degraded: ", link->lost, link->fault.inFlight());
    });
    ROS_INFO(
        "link_relay: %zu links, %zu of them degraded on /sim/links_degraded: latency %.3f s, "
        "jitter %.3f s, loss %.2f",
        links_.size(), degraded.size(), fault.latency, fault.jitter, fault.loss);
  }

 private:
  struct Link {
    Link(const LinkPair& p, const sim::LinkFaultSettings& s, bool d)
        : pair(p), fault(s), degradable(d) {}
    LinkPair pair;
    sim::LinkFault<Message> fault;
    bool degradable;  // listed in ~degrade (or it is not set)
    ros::Subscriber sub;
    ros::Publisher pub;  // advertised with the first message's type
    long lost = 0;
  };

  void onMessage(Link* link, const Message& msg) {
    if (!degraded_ || !link->degradable) {
      forward(link, msg);
    } else if (!link->fault.send(msg, ros::Time::now().toSec())) {
      ++link->lost;
      ROS_INFO_THROTTLE(5.0, "link_relay: %s: %ld messages lost so far", link->pair.from.c_str(),
                        link->lost);
    }
  }

  void forward(Link* link, const Message& msg) {
    // Latched, so that the first message is not lost while subscribers connect.
    if (!link->pub) link->pub = msg->advertise(nh_, link->pair.to, 10, true);
    link->pub.publish(*msg);
  }

  ros::NodeHandle nh_;
  NodeDiagnostics diagnostics_;
  std::vector<std::unique_ptr<Link>> links_;
  ros::Subscriber switch_sub_;
  ros::Timer timer_;
  bool degraded_ = false;
};

}  // namespace
}  // namespace mvpc::ros_adapters

int main(int argc, char** argv) {
  using namespace mvpc::ros_adapters;
  return runNodeOf<LinkRelayNode>(argc, argv, "link_relay");
}

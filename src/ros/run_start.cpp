#include "run_start.h"

#include <std_msgs/Empty.h>
#include <std_msgs/Time.h>

#include <optional>

namespace mvpc::ros_adapters {
namespace {

// The run's epoch (s) on the parameter server.
constexpr const char* kEpochParam = "/run_epoch";

}  // namespace

RunStart::RunStart(ros::NodeHandle& nh, bool leader, run::RunCoordinator& run,
                   std::function<std::vector<run::RobotFix>()> fixes,
                   std::function<void(const ros::Time& t0)> begin)
    : nh_(nh), run_(run), fixes_(std::move(fixes)), begin_(std::move(begin)) {
  if (leader) {
    epoch_pub_ = nh.advertise<std_msgs::Time>("/run_epoch", 1, true);
    start_sub_ = nh.subscribe<std_msgs::Empty>("/start", 1, [this](const std_msgs::EmptyConstPtr&) {
      run_.requestStart();
      tryStart();
    });
    arm_timer_ = nh.createWallTimer(ros::WallDuration(0.1),
                                    [this](const ros::WallTimerEvent&) { tryStart(); });
  } else {
    epoch_sub_ =
        nh.subscribe<std_msgs::Time>("/run_epoch", 1, [this](const std_msgs::TimeConstPtr& m) {
          if (run_.join(m->data.toSec())) beginOnClock(m->data);
        });
  }
}

void RunStart::tryStart() {
  if (ros::Time::now().isZero()) return;  // no /clock yet
  double stored = 0.0;
  const std::optional<double> stored_epoch =
      ros::param::get(kEpochParam, stored) ? std::optional(stored) : std::nullopt;
  const run::StartDecision start = run_.tryStart(ros::Time::now().toSec(), stored_epoch, fixes_());
  using Kind = run::StartDecision::Kind;
  if (start.kind == Kind::kNotArmed)
    ROS_INFO_THROTTLE(5.0, "planner_node: not armed: waiting for %s",
                      start.arming.waiting_for.c_str());
  if (start.kind == Kind::kAwaitingStart)
    ROS_INFO_THROTTLE(5.0, "planner_node: armed%s; waiting for /start",
                      start.arming.resume ? " to resume the run under way" : "");
  if (start.kind != Kind::kStart) return;
  arm_timer_.stop();
  const ros::Time t0(start.epoch);
  if (start.arming.resume)
    ROS_WARN("planner_node: resuming the run of epoch %.3f s from where the robots stand",
             start.epoch);
  else
    ros::param::set(kEpochParam, t0.toSec());
  std_msgs::Time msg;
  msg.data = t0;
  epoch_pub_.publish(msg);
  beginOnClock(t0);
}

void RunStart::beginOnClock(const ros::Time& t0) {
  if (!ros::Time::now().isZero()) {
    begin_(t0);
    return;
  }
  // A node may hear the epoch before /clock runs.
  clock_wait_ =
      nh_.createWallTimer(ros::WallDuration(0.01), [this, t0](const ros::WallTimerEvent&) {
        if (ros::Time::now().isZero()) return;
        clock_wait_.stop();
        begin_(t0);
      });
}

}  // namespace mvpc::ros_adapters

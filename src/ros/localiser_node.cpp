// localiser_node: robot poses from the overhead cameras' AprilTags (localisation core).
// Per configured camera it reads /<camera>/image_raw (sensor_msgs/Image) or
// /<camera>/image_raw/compressed (sensor_msgs/CompressedImage, decoded with OpenCV), tracks
// the robots' tags, fuses the cameras' views and publishes robot_<id>/pose and the tf
// arena -> robot_<id>/base_link stamped with the IMAGE's time (so bag replay and sim time
// are right), and the static tf arena -> <camera>_optical from each camera's extrinsics.
//
// Private parameters: cameras_file (a camera list, config/sim_cameras.yaml is the
// reference) and settings_file (config/localiser.yaml: detector, tracking, fusion,
// lost_after) — the files localise_frames reads too, so both run the same — and
// queue_size (frames queued per camera; 1, the default, always takes the newest frame;
// a replay that must drop no frame sets it large), robots (the robots it looks for: all,
// real — the default: a virtual robot has no tag —, virtual or a list of ids),
// reference_tags_file (optional: the arena's fixed tags, not warned of as unknown), and
// latency_budget (0.2 s) and future_tolerance (0.25 s), the frames' stamp check (README
// "Diagnostics"; the poses keep the frame's stamp either way, and their consumers check it
// against their own clocks).
// The detector, tracking and fusion numbers and lost_after can be tuned live
// (live_settings.h, cfg/Localiser.cfg); a change applies from the next frame.
#include <diagnostic_updater/update_functions.h>
#include <geometry_msgs/TransformStamped.h>
#include <ros/ros.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include <map>
#include <memory>
#include <set>

#include "camera_conversions.h"
#include "live_settings.h"
#include "mvpc_testbed/LocaliserConfig.h"
#include "mvpc_testbed/localisation/localiser_config.h"
#include "mvpc_testbed/localisation/robot_localiser.h"
#include "mvpc_testbed/scenario/robot_selection.h"
#include "node_bodies.h"
#include "node_diagnostics.h"
#include "node_params.h"
#include "pose_conversions.h"

namespace mvpc::ros_adapters {
namespace {

std::string requiredFile(const ros::NodeHandle& pnh, const std::string& name) {
  const std::string file = pnh.param<std::string>(name, "");
  if (file.empty())
    throw ParameterError("parameter " + pnh.resolveName(name) + " (a file) is required");
  return file;
}

// ~reference_tags_file (optional, e.g. calibration/arena_tags.yaml): the arena's fixed
// calibration tags, which the cameras see without them belonging to a robot.
std::set<int> referenceTagIds(const ros::NodeHandle& pnh) {
  std::set<int> ids;
  const std::string file = pnh.param<std::string>("reference_tags_file", "");
  if (!file.empty())
    for (const scenario::TagMount& tag : localisation::loadArenaTags(file).tags) ids.insert(tag.id);
  return ids;
}

// One camera's status: frame rate (diagnostic_updater's FrequencyStatus against the rate
// of the camera list, over its 5-report window), robots seen per frame, frame stamps.
struct CameraHealth {
  CameraHealth(const localisation::CameraConfig& camera,
               const health::StampCheckSettings& stamp_settings)
      : rate(camera.rate),
        frequency(diagnostic_updater::FrequencyStatusParam(&rate, &rate, kRateTolerance), "frames"),
        stamps("frames", stamp_settings, FutureStamps::kUse) {}
  static constexpr double kRateTolerance = 0.1;  // below 90 % of the rate: WARN
  double rate;                                   // Hz, what FrequencyStatus points at
  diagnostic_updater::FrequencyStatus frequency;
  StampMonitor stamps;
  long frames = 0, sightings = 0;  // since the last report
};

// The private parameters above (an unknown one is refused).
const std::vector<std::string> kLocaliserParams = {"scenario_file",       "cameras_file",
                                                   "settings_file",       "queue_size",
                                                   "reference_tags_file", "robots"};

// The scenario's robots the localiser looks for: ~robots (scenario/robot_selection.h),
// by default the real ones: a virtual robot has no tag in the arena.
scenario::Scenario localisedRobots(const ros::NodeHandle& pnh) {
  const scenario::Scenario whole = loadScenarioParam(pnh);
  return scenario::onlyRobots(whole, loadRobotsParam(pnh, whole, "real"));
}

class LocaliserNode {
 public:
  LocaliserNode(ros::NodeHandle& nh, ros::NodeHandle& pnh)
      : scenario_(localisedRobots(pnh)),
        cameras_(localisation::loadCameraList(requiredFile(pnh, "cameras_file"))),
        config_(localisation::loadLocaliserConfig(requiredFile(pnh, "settings_file"))),
        queue_size_(static_cast<int>(loadBoundedParam(pnh, "queue_size", 1, 1, 100000))),
        reference_tags_(referenceTagIds(pnh)),
        image_stamps_(loadStampCheckSettings(pnh, health::StampCheckSettings())),
        localiser_(scenario_, localisation::loadCameraModels(cameras_), config_.detector,
                   config_.tracking, config_.fusion),
        live_(pnh, localisation::localiserSettingFields(), config_,
              localisation::checkLocaliserConfig,
              [this](const localisation::LocaliserConfig& c) {
                config_ = c;
                localiser_.setSettings(c.detector, c.tracking, c.fusion);
              }),
        diagnostics_(nh, pnh) {
    refuseUnknownParams(pnh, namesOf({kLocaliserParams, kStampCheckParams, kDiagnosticsParams}),
                        reconfigureParamNames<mvpc_testbed::LocaliserConfig>());
    std::vector<geometry_msgs::TransformStamped> optical;
    for (size_t c = 0; c < cameras_.size(); ++c) {
      const localisation::CameraConfig& camera = cameras_[c];
      const std::string topic = "/" + camera.name + "/image_raw";
      if (camera.compressed) {
        camera_health_.push_back(std::make_unique<CameraHealth>(camera, image_stamps_));
        image_subs_.push_back(nh.subscribe<sensor_msgs::CompressedImage>(
            topic + "/compressed", queue_size_,
            [this, c](const sensor_msgs::CompressedImageConstPtr& m) {
              cv::Mat grey;
              std::string error;
              if (toGrey(*m, &grey, &error))
                onFrame(c, grey, m->header.stamp);
              else
                reject(c, error);
            }));
      } else {
        camera_health_.push_back(std::make_unique<CameraHealth>(camera, image_stamps_));
        image_subs_.push_back(nh.subscribe<sensor_msgs::Image>(
            topic, queue_size_, [this, c](const sensor_msgs::ImageConstPtr& m) {
              cv::Mat grey;
              std::string error;
              if (toGrey(m, &grey, &error))
                onFrame(c, grey, m->header.stamp);
              else
                reject(c, error);
            }));
      }
      const Eigen::Isometry3d& pose = localiser_.cameras()[c].extrinsics().arena_from_optical;
      geometry_msgs::TransformStamped t;
      t.header.stamp = ros::Time::now();
      t.header.frame_id = "arena";
      t.child_frame_id = camera.name + "_optical";
      t.transform.translation.x = pose.translation().x();
      t.transform.translation.y = pose.translation().y();
      t.transform.translation.z = pose.translation().z();
      const Eigen::Quaterniond q(pose.rotation());
      t.transform.rotation.x = q.x();
      t.transform.rotation.y = q.y();
      t.transform.rotation.z = q.z();
      t.transform.rotation.w = q.w();
      optical.push_back(t);
      last_frame_.push_back(ros::Time());
    }
    static_tf_.sendTransform(optical);
    for (const scenario::Robot& r : scenario_.robots) {
      pose_pubs_[r.id] =
          nh.advertise<geometry_msgs::PoseStamped>("/robot_" + std::to_string(r.id) + "/pose", 10);
      last_seen_[r.id] = ros::Time();
    }
    setUpDiagnostics();
    lost_timer_ = nh.createWallTimer(ros::WallDuration(0.5),
                                     [this](const ros::WallTimerEvent&) { checkLost(); });
    ROS_INFO("localiser_node: %zu camera(s), %zu robots, %s decimation %.1f, scan sweep %d frames",
             cameras_.size(), scenario_.robots.size(), config_.detector.family.c_str(),
             config_.detector.decimation, config_.tracking.scan_sweep_frames);
  }

 private:
  void reject(size_t camera, const std::string& error) {
    ROS_WARN_THROTTLE(2.0, "localiser_node: camera %s: frame rejected: %s",
                      cameras_[camera].name.c_str(), error.c_str());
  }

  void onFrame(size_t c, const cv::Mat& grey, const ros::Time& stamp) {
    const localisation::CameraConfig& camera = cameras_[c];
    CameraHealth& camera_health = *camera_health_[c];
    camera_health.frequency.tick();
    const localisation::CameraIntrinsics& k = localiser_.cameras()[c].intrinsics();
    if (grey.cols != k.width || grey.rows != k.height) {
      reject(c, std::to_string(grey.cols) + "x" + std::to_string(grey.rows) +
                    " frame, calibrated for " + std::to_string(k.width) + "x" +
                    std::to_string(k.height));
      return;
    }
    if (stamp.isZero()) {
      reject(c, "zero stamp");
      return;
    }
    if (!last_frame_[c].isZero()) {
      const double gap = (stamp - last_frame_[c]).toSec();
      if (gap > 1.5 / camera.rate)
        ROS_WARN_THROTTLE(5.0, "localiser_node: camera %s: %.3f s between frames, expected %.3f s",
                          camera.name.c_str(), gap, 1.0 / camera.rate);
    }
    last_frame_[c] = stamp;
    camera_health.stamps.accept(stamp);
    localisation::FrameStats stats;
    const std::vector<localisation::LocalisedRobot> robots =
        localiser_.processFrame(static_cast<int>(c), grey, stamp.toSec(), &stats);
    ++camera_health.frames;
    camera_health.sightings += static_cast<long>(robots.size());
    for (int tag : stats.unknown) {
      if (reference_tags_.count(tag)) continue;  // the arena's fixed calibration tags
      ROS_WARN_THROTTLE(5.0,
                        "localiser_node: camera %s: tag %d belongs to no robot of the scenario",
                        camera.name.c_str(), tag);
      break;
    }
    std::vector<geometry_msgs::TransformStamped> transforms;
    for (const localisation::LocalisedRobot& robot : robots) {
      const geometry_msgs::PoseStamped msg = toPoseMsg(robot.pose.base_link, stamp);
      pose_pubs_.at(robot.robot_id).publish(msg);
      last_seen_[robot.robot_id] = stamp;
      geometry_msgs::TransformStamped t;
      t.header = msg.header;
      t.child_frame_id = "robot_" + std::to_string(robot.robot_id) + "/base_link";
      t.transform.translation.x = msg.pose.position.x;
      t.transform.translation.y = msg.pose.position.y;
      t.transform.rotation = msg.pose.orientation;
      transforms.push_back(t);
    }
    if (!transforms.empty()) tf_.sendTransform(transforms);
  }

  void checkLost() {
    const ros::Time now = ros::Time::now();
    if (now.isZero()) return;
    for (const auto& [id, seen] : last_seen_) {
      const double age = seen.isZero() ? -1.0 : (now - seen).toSec();
      if (seen.isZero() || age > config_.lost_after)
        ROS_WARN_THROTTLE(5.0, "localiser_node: robot %d %s", id,
                          seen.isZero() ? "not seen yet"
                                        : ("last seen " + std::to_string(age) + " s ago").c_str());
    }
  }

  // Statuses "camera <name>" (CameraHealth; a camera that sees no robot tag in a whole
  // period is WARN) and "robot <id> sightings" (WARN when last seen longer ago than the
  // frames' latency budget, ERROR beyond lost_after or never seen).
  void setUpDiagnostics() {
    diagnostic_updater::Updater& u = diagnostics_.updater();
    for (size_t c = 0; c < cameras_.size(); ++c) {
      u.add("camera " + cameras_[c].name, [this, c](DiagnosticStatusWrapper& status) {
        CameraHealth& camera = *camera_health_[c];
        camera.frequency.run(status);
        if (camera.frames > 0 && camera.sightings == 0)
          mergeSummary(status, health::Level::kWarn,
                       "no robot tag seen in " + std::to_string(camera.frames) + " frames");
        status.add("frames localised in the period", camera.frames);
        status.addf(
            "robots seen per frame", "%.2f",
            camera.frames > 0 ? static_cast<double>(camera.sightings) / camera.frames : 0.0);
        camera.stamps.report(status);
        camera.frames = camera.sightings = 0;
      });
    }
    for (const auto& [robot_id, seen] : last_seen_) {
      u.add("robot " + std::to_string(robot_id) + " sightings",
            [this, id = robot_id](DiagnosticStatusWrapper& status) {
              const ros::Time seen = last_seen_.at(id);
              if (seen.isZero()) {
                summarise(status, health::Level::kError, "not seen yet");
                return;
              }
              const double age = (ros::Time::now() - seen).toSec();
              const health::Level level =
                  health::levelAbove(age, image_stamps_.latency_budget, config_.lost_after);
              summarisef(status, level, "last seen %.3f s ago%s", age,
                         level == health::Level::kError ? ": lost" : "");
              status.addf("last seen age (s)", "%.3f", age);
              status.addf("lost after (s)", "%.3f", config_.lost_after);
            });
    }
  }

  scenario::Scenario scenario_;
  std::vector<localisation::CameraConfig> cameras_;
  localisation::LocaliserConfig config_;
  int queue_size_;
  std::set<int> reference_tags_;  // fixed arena tags: seen, expected, not warned of
  health::StampCheckSettings image_stamps_;
  localisation::RobotLocaliser localiser_;
  LiveSettings<mvpc_testbed::LocaliserConfig, localisation::LocaliserConfig> live_;
  std::vector<ros::Subscriber> image_subs_;
  std::map<int, ros::Publisher> pose_pubs_;
  std::map<int, ros::Time> last_seen_;
  std::vector<ros::Time> last_frame_;
  tf2_ros::TransformBroadcaster tf_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
  ros::WallTimer lost_timer_;
  NodeDiagnostics diagnostics_;
  std::vector<std::unique_ptr<CameraHealth>> camera_health_;  // per camera, as cameras_
};

}  // namespace

std::shared_ptr<void> makeLocaliserNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh) {
  return std::make_shared<LocaliserNode>(nh, private_nh);
}

}  // namespace mvpc::ros_adapters

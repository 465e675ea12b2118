#include "mvpc_testbed/eval/run_report.h"

#include <algorithm>
#include <cmath>

#include "mvpc_testbed/plan/path_progress.h"
#include "mvpc_testbed/plan/plan_timeline.h"

namespace mvpc::eval {

double angleDifference(double a, double b) {
  double d = std::remainder(a - b, 2.0 * M_PI);  // [-pi, pi]
  if (d <= -M_PI) d += 2.0 * M_PI;
  return d;
}

namespace {

class RmsAccumulator {
 public:
  void add(double e) {
    ++n_;
    sum_sq_ += e * e;
    max_ = std::max(max_, std::abs(e));
  }
  ErrorSummary summary() const {
    ErrorSummary s;
    s.samples = n_;
    if (n_ > 0) {
      s.rms = std::sqrt(sum_sq_ / static_cast<double>(n_));
      s.max = max_;
    }
    return s;
  }

 private:
  long n_ = 0;
  double sum_sq_ = 0.0, max_ = 0.0;
};

// Times made relative to the epoch, sorted; non-finite samples and repeated stamps dropped
// (the first recorded of equal stamps is kept).
std::vector<TimedPose> cleaned(std::vector<TimedPose> poses, double epoch) {
  std::stable_sort(poses.begin(), poses.end(),
                   [](const TimedPose& a, const TimedPose& b) { return a.t < b.t; });
  std::vector<TimedPose> out;
  for (TimedPose p : poses) {
    p.t -= epoch;
    if (!std::isfinite(p.t) || !std::isfinite(p.pose.x) || !std::isfinite(p.pose.y) ||
        !std::isfinite(p.pose.yaw) || (!out.empty() && p.t <= out.back().t))
      continue;
    out.push_back(p);
  }
  return out;
}

PositionTrack trackOf(const std::vector<TimedPose>& poses) {
  PositionTrack track;
  for (const TimedPose& p : poses) track.add(p.t, {p.pose.x, p.pose.y});
  return track;
}

// Yaw between samples, interpolated the short way round; clamped outside. Not empty.
double yawAt(const std::vector<TimedPose>& poses, double t) {
  if (t <= poses.front().t) return poses.front().pose.yaw;
  if (t >= poses.back().t) return poses.back().pose.yaw;
  const auto next = std::upper_bound(poses.begin(), poses.end(), t,
                                     [](double v, const TimedPose& p) { return v < p.t; });
  const TimedPose& a = *(next - 1);
  const TimedPose& b = *next;
  const double f = (t - a.t) / (b.t - a.t);
  return a.pose.yaw + f * angleDifference(b.pose.yaw, a.pose.yaw);
}

// Displacement over the window centred on t (shortened at the ends of the track) per
// second; 0 where the track has a single sample.
double speedAt(const PositionTrack& track, double t, double window) {
  const double a = std::max(track.front(), t - 0.5 * window);
  const double b = std::min(track.back(), t + 0.5 * window);
  return b > a ? (track.at(b) - track.at(a)).norm() / (b - a) : 0.0;
}

bool isFallback(const plan::RobotPlan& plan) {
  // The planner node's own count: the previous plan kept (4.18), not a robot at its goal.
  return plan.fallback && plan.solve_path == plan::SolvePath::kFallback;
}

// The projection window must cover the farthest the robot can move between two samples,
// so that a gap in the poses does not leave the projection behind.
double projectionWindow(const std::vector<TimedPose>& actual, const scenario::Robot& robot,
                        double minimum) {
  double gap = 0.0;
  for (size_t i = 1; i < actual.size(); ++i) gap = std::max(gap, actual[i].t - actual[i - 1].t);
  return std::max(minimum, 2.0 * robot.limits.s_max * gap);
}

bool inWindow(double t, const ReportSettings& settings) {
  return t >= settings.from && t <= settings.to;
}

void trackRobot(const scenario::Robot& robot, const std::vector<TimedPlan>& recorded,
                const std::vector<TimedPose>& actual, const ReportSettings& settings,
                RobotReport* report) {
  const path::SplinePath& path = robot.path;
  plan::PlanTimeline plans;  // in recorded order: of equal stamps, the last recorded wins
  for (const TimedPlan& p : recorded) plans.add({p.plan, p.effective});
  const PositionTrack track = trackOf(actual);
  plan::PathProgress progress(path, projectionWindow(actual, robot, settings.projection_window));
  // On a loop the first projection may land a lap away from the plan's unwrapped u.
  double lap_offset = 0.0;
  bool lap_aligned = false;
  const Eigen::Vector2d goal = robot.goal();
  RmsAccumulator position, along, cross, heading;
  std::map<long, RmsAccumulator> by_step;
  for (const TimedPose& a : actual) {
    const Eigen::Vector2d p(a.pose.x, a.pose.y);
    const double u_projected = progress.update(p);
    if (!inWindow(a.t, settings)) continue;
    if (report->arrival < 0.0 && !robot.loop && a.t >= 0.0 &&
        (p - goal).norm() <= settings.goal_tolerance &&
        speedAt(track, a.t, settings.speed_window) <= settings.rest_speed)
      report->arrival = a.t;
    const plan::ScheduledPlan* in_force = plans.inForce(a.t);
    if (in_force == nullptr) continue;  // before the first plan: nothing desired yet
    TrackingSample s;
    s.t = a.t;
    s.step = in_force->plan.step;
    in_force->plan.stateAt(a.t - in_force->effective, &s.desired_u, &s.planned_speed);
    const Eigen::Vector2d desired = path.position(s.desired_u);
    s.desired = {desired.x(), desired.y(), path.heading(s.desired_u)};
    s.actual = a.pose;
    if (path.closed() && !lap_aligned)
      lap_offset = path.length() * std::round((s.desired_u - u_projected) / path.length());
    lap_aligned = true;
    s.actual_u = u_projected + lap_offset;
    s.actual_speed = speedAt(track, a.t, settings.speed_window);
    s.error = (p - desired).norm();
    s.along = s.desired_u - s.actual_u;
    const Eigen::Vector2d t = path.tangent(s.actual_u);
    s.cross = (p - path.position(s.actual_u)).dot(Eigen::Vector2d(-t.y(), t.x()));
    s.heading = angleDifference(a.pose.yaw, s.desired.yaw);
    position.add(s.error);
    along.add(s.along);
    cross.add(s.cross);
    heading.add(s.heading);
    by_step[s.step].add(s.error);
    report->samples.push_back(s);
  }
  report->position = position.summary();
  report->along = along.summary();
  report->cross = cross.summary();
  report->heading = heading.summary();
  for (const auto& [step, acc] : by_step) report->position_by_step[step] = acc.summary();
}

void localisationError(const std::vector<TimedPose>& pose, const std::vector<TimedPose>& truth,
                       const ReportSettings& settings, RobotReport* report) {
  if (pose.empty() || truth.empty()) return;
  const PositionTrack truth_track = trackOf(truth);
  RmsAccumulator position, heading;
  for (const TimedPose& p : pose) {
    if (!inWindow(p.t, settings) || p.t < truth.front().t || p.t > truth.back().t) continue;
    position.add((Eigen::Vector2d(p.pose.x, p.pose.y) - truth_track.at(p.t)).norm());
    heading.add(angleDifference(p.pose.yaw, yawAt(truth, p.t)));
  }
  report->localisation_position = position.summary();
  report->localisation_heading = heading.summary();
}

// Pairwise distances every audit_period over [audit->from, audit->to], and how long each
// robot's n_conn-th nearest neighbour was beyond eta_d (+ tolerance). Each sample stands
// for the part of [t - period/2, t + period/2] inside the audited interval.
void sampleLinks(const scenario::Scenario& audited, const std::map<int, PositionTrack>& tracks,
                 const ReportSettings& settings, RunAudit* audit) {
  const std::vector<int>& ids = audit->robot_ids;
  const int needed = std::min<int>(audited.planner.n_conn, static_cast<int>(ids.size()) - 1);
  const double eta_d = audited.planner.eta_d;
  const double period = settings.audit_period;
  PairDistances& series = audit->pair_distances;
  for (size_t a = 0; a < ids.size(); ++a)
    for (size_t b = a + 1; b < ids.size(); ++b) series.pairs.emplace_back(ids[a], ids[b]);
  audit->worst_link_gap = -std::numeric_limits<double>::infinity();
  for (int id : ids) audit->time_short_by_robot[id] = 0.0;
  const long samples = static_cast<long>(std::floor((audit->to - audit->from) / period + 1e-9));
  for (long n = 0; n <= samples; ++n) {
    const double t = audit->from + n * period;
    const double weight =
        std::min(audit->to, t + 0.5 * period) - std::max(audit->from, t - 0.5 * period);
    std::vector<Eigen::Vector2d> p;
    for (int id : ids) p.push_back(tracks.at(id).at(t));
    std::vector<double> d;
    for (size_t a = 0; a < ids.size(); ++a)
      for (size_t b = a + 1; b < ids.size(); ++b) d.push_back((p[a] - p[b]).norm());
    series.t.push_back(t);
    series.distance.push_back(d);
    if (needed <= 0) continue;
    bool any_short = false;
    for (size_t a = 0; a < ids.size(); ++a) {
      std::vector<double> others;
      for (size_t b = 0; b < ids.size(); ++b)
        if (b != a) others.push_back((p[a] - p[b]).norm());
      std::nth_element(others.begin(), others.begin() + (needed - 1), others.end());
      const double gap = others[needed - 1] - eta_d;
      audit->worst_link_gap = std::max(audit->worst_link_gap, gap);
      if (gap > settings.connectivity_tolerance) {
        any_short = true;
        audit->time_short_by_robot[ids[a]] += weight;
      }
    }
    if (any_short) audit->time_short += weight;
  }
}

void auditRun(const scenario::Scenario& scenario,
              const std::map<int, std::vector<TimedPose>>& actual, const ReportSettings& settings,
              RunReport* report) {
  RunAudit& audit = report->audit;
  scenario::Scenario audited = scenario;
  audited.robots.clear();
  std::map<int, PositionTrack> tracks;
  audit.from = settings.from;
  audit.to = settings.to;
  for (const scenario::Robot& r : scenario.robots) {
    const std::vector<TimedPose>& samples = actual.at(r.id);
    if (samples.empty()) continue;
    audited.robots.push_back(r);
    audit.robot_ids.push_back(r.id);
    tracks[r.id] = trackOf(samples);
    audit.from = std::max(audit.from, samples.front().t);
    audit.to = std::min(audit.to, samples.back().t);
  }
  if (audit.robot_ids.size() < 2 || !(audit.to > audit.from)) {
    report->warnings.push_back(
        "no constraint audit: fewer than two robots have actual poses "
        "over a common interval in the window");
    return;
  }
  if (audit.robot_ids.size() < scenario.robots.size())
    report->warnings.push_back("constraint audit over " + std::to_string(audit.robot_ids.size()) +
                               " of the scenario's " + std::to_string(scenario.robots.size()) +
                               " robots (the others have no actual poses)");
  audit.audited = true;
  audit.measured = auditTracks(audited, tracks, 0.0, audit.from, audit.to, settings.audit_period,
                               settings.connectivity_tolerance);
  sampleLinks(audited, tracks, settings, &audit);
}

}  // namespace

RunReport makeRunReport(const scenario::Scenario& scenario, const RunRecording& recording,
                        const ReportSettings& settings) {
  RunReport report;
  const char* actual_name = settings.actual == ActualSource::kPose ? "pose" : "ground_truth";
  for (const auto& [id, unused] : recording.robots)
    if (!scenario.hasRobot(id))
      report.warnings.push_back("robot " + std::to_string(id) +
                                " is in the recording but not in the scenario: left out");
  std::map<int, std::vector<TimedPose>> actual;
  const RobotRecording none;
  for (const scenario::Robot& robot : scenario.robots) {
    const auto found = recording.robots.find(robot.id);
    const RobotRecording& rec = found == recording.robots.end() ? none : found->second;
    RobotReport r;
    r.robot_id = robot.id;
    std::vector<TimedPlan> plans = rec.plans;
    for (TimedPlan& p : plans) p.effective -= recording.epoch;
    std::stable_sort(plans.begin(), plans.end(), [](const TimedPlan& a, const TimedPlan& b) {
      return a.effective < b.effective;
    });
    r.plans = static_cast<int>(plans.size());
    for (const TimedPlan& p : plans) {
      r.fallbacks += isFallback(p.plan);
      const double lateness = p.received - (p.effective + recording.epoch);
      if (lateness > 0.0) {  // false for NaN (not known)
        ++r.late_plans;
        r.max_lateness = std::max(r.max_lateness, lateness);
      }
    }
    const std::vector<TimedPose> pose = cleaned(rec.pose, recording.epoch);
    const std::vector<TimedPose> truth = cleaned(rec.ground_truth, recording.epoch);
    actual[robot.id] = settings.actual == ActualSource::kPose ? pose : truth;
    const std::string who = "robot " + std::to_string(robot.id) + ": ";
    if (actual[robot.id].empty())
      report.warnings.push_back(who + "no " + actual_name + " samples");
    else if (plans.empty())
      report.warnings.push_back(who + "no plans: nothing to compare the " + actual_name + " with");
    else
      trackRobot(robot, plans, actual[robot.id], settings, &r);
    localisationError(pose, truth, settings, &r);
    report.audit.plans += r.plans;
    report.audit.fallbacks += r.fallbacks;
    report.audit.late_plans += r.late_plans;
    report.audit.max_lateness = std::max(report.audit.max_lateness, r.max_lateness);
    report.robots.push_back(std::move(r));
  }
  auditRun(scenario, actual, settings, &report);
  return report;
}

}  // namespace mvpc::eval

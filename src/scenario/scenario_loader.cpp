#include "mvpc_testbed/scenario/scenario_loader.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "mvpc_testbed/scenario/safety_distance.h"
#include "mvpc_testbed/scenario/yaml_reader.h"

namespace mvpc::scenario {
namespace {

Limits readLimits(const YamlReader& in, const YAML::Node& node, const std::string& path,
                  const Limits& base) {
  in.onlyKeys(node, path, {"s_min", "s_max", "a_min", "a_max", "omega_max"});
  Limits l;
  l.s_min = in.number(node, "s_min", path, base.s_min);
  l.s_max = in.number(node, "s_max", path, base.s_max);
  l.a_min = in.number(node, "a_min", path, base.a_min);
  l.a_max = in.number(node, "a_max", path, base.a_max);
  l.omega_max = in.number(node, "omega_max", path, base.omega_max);
  if (l.s_min != 0.0) {
    in.fail(YamlReader::join(path, "s_min"),
            "must be 0, got " + formatNumber(l.s_min) +
                " (every robot must be able to stop: at its goal, at the end of each plan, "
                "in a fallback)");
  }
  if (!(l.s_max > 0.0)) {
    in.fail(YamlReader::join(path, "s_max"), "must be > 0, got " + formatNumber(l.s_max));
  }
  if (!(l.a_min < 0.0)) {
    in.fail(YamlReader::join(path, "a_min"), "must be < 0 (braking), got " + formatNumber(l.a_min));
  }
  if (!(l.a_max > 0.0)) {
    in.fail(YamlReader::join(path, "a_max"), "must be > 0, got " + formatNumber(l.a_max));
  }
  if (!(l.omega_max > 0.0)) {
    in.fail(YamlReader::join(path, "omega_max"), "must be > 0, got " + formatNumber(l.omega_max));
  }
  return l;
}

comm::RadioParameters readRadio(const YamlReader& in, const YAML::Node& node,
                                const std::string& path) {
  in.onlyKeys(node, path,
              {"tx_power_dbm", "tx_gain_dbi", "rx_gain_dbi", "frequency_hz", "system_loss_db",
               "reference_distance_m", "path_loss_exponent", "shadowing_std_db", "temperature_k",
               "bandwidth_hz", "noise_figure_db", "snr_threshold_db", "outage_threshold"});
  const comm::RadioParameters d;
  comm::RadioParameters r;
  r.tx_power_dbm = in.number(node, "tx_power_dbm", path, d.tx_power_dbm);
  r.tx_gain_dbi = in.number(node, "tx_gain_dbi", path, d.tx_gain_dbi);
  r.rx_gain_dbi = in.number(node, "rx_gain_dbi", path, d.rx_gain_dbi);
  r.frequency_hz = in.number(node, "frequency_hz", path, d.frequency_hz);
  r.system_loss_db = in.number(node, "system_loss_db", path, d.system_loss_db);
  r.reference_distance_m = in.number(node, "reference_distance_m", path, d.reference_distance_m);
  r.path_loss_exponent = in.number(node, "path_loss_exponent", path, d.path_loss_exponent);
  r.shadowing_std_db = in.number(node, "shadowing_std_db", path, d.shadowing_std_db);
  r.temperature_k = in.number(node, "temperature_k", path, d.temperature_k);
  r.bandwidth_hz = in.number(node, "bandwidth_hz", path, d.bandwidth_hz);
  r.noise_figure_db = in.number(node, "noise_figure_db", path, d.noise_figure_db);
  r.snr_threshold_db = in.number(node, "snr_threshold_db", path, d.snr_threshold_db);
  r.outage_threshold = in.number(node, "outage_threshold", path, d.outage_threshold);
  const std::string problem = comm::validate(r);
  if (!problem.empty()) {
    const std::size_t colon = problem.find(':');
    in.fail(YamlReader::join(path, problem.substr(0, colon)), problem.substr(colon + 2));
  }
  return r;
}

std::vector<Eigen::Vector2d> readWaypoints(const YamlReader& in, const YAML::Node& robot,
                                           const std::string& path) {
  const std::string field = YamlReader::join(path, "waypoints");
  const YAML::Node node = robot["waypoints"];
  if (!node) in.fail(field, "missing (required list of [x, y] points)");
  if (!node.IsSequence()) in.fail(field, "expected a list of [x, y] points");
  std::vector<Eigen::Vector2d> points;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string item = field + "[" + std::to_string(i) + "]";
    const YAML::Node p = node[i];
    if (!p.IsSequence() || p.size() != 2) in.fail(item, "expected [x, y]");
    points.emplace_back(in.scalarNumber(p[0], item), in.scalarNumber(p[1], item));
  }
  if (points.size() < 2) {
    in.fail(field, "needs at least 2 points, got " + std::to_string(points.size()));
  }
  return points;
}

std::string robotPath(const Robot& r) { return "robots[id=" + std::to_string(r.id) + "]"; }

Robot readRobot(const YamlReader& in, const YAML::Node& node, std::size_t index,
                const Limits& defaults, const Arena& arena) {
  std::string path = "robots[" + std::to_string(index) + "]";
  if (!node.IsMap()) in.fail(path, "expected a map of robot fields");
  Robot r;
  r.id = static_cast<int>(in.integer(node, "id", path, std::nullopt));
  if (r.id < 0) in.fail(path + ".id", "must be >= 0, got " + std::to_string(r.id));
  path = robotPath(r);
  in.onlyKeys(node, path, {"id", "tag", "waypoints", "start_speed", "loop", "limits", "virtual"});

  const YAML::Node tag = in.map(node, "tag", path, true);
  const std::string tag_path = path + ".tag";
  in.onlyKeys(tag, tag_path, {"id", "size", "height", "x", "y", "yaw"});
  const TagMount d;
  r.tag.id = static_cast<int>(in.integer(tag, "id", tag_path, std::nullopt));
  r.tag.size = in.number(tag, "size", tag_path, d.size);
  r.tag.height = in.number(tag, "height", tag_path, d.height);
  r.tag.x = in.number(tag, "x", tag_path, d.x);
  r.tag.y = in.number(tag, "y", tag_path, d.y);
  r.tag.yaw = in.number(tag, "yaw", tag_path, d.yaw);
  if (r.tag.id < 0) in.fail(tag_path + ".id", "must be >= 0, got " + std::to_string(r.tag.id));
  if (!(r.tag.size > 0.0)) {
    in.fail(tag_path + ".size", "must be > 0, got " + formatNumber(r.tag.size));
  }
  if (!(r.tag.height >= 0.0)) {
    in.fail(tag_path + ".height", "must be >= 0, got " + formatNumber(r.tag.height));
  }

  const YAML::Node limits = in.map(node, "limits", path, false);
  r.limits = limits ? readLimits(in, limits, path + ".limits", defaults) : defaults;

  r.waypoints = readWaypoints(in, node, path);
  // Waypoints inside the arena before the spline is built: building it costs in proportion
  // to the path's length, so a waypoint 400 m off took a minute to refuse
  // (fuzz_scenario_loader). The path between them is checked once it exists.
  for (std::size_t i = 0; i < r.waypoints.size(); ++i) {
    const Eigen::Vector2d& p = r.waypoints[i];
    if (!(p.x() >= 0.0 && p.y() >= 0.0 && p.x() <= arena.width && p.y() <= arena.height)) {
      in.fail(path + ".waypoints", "path leaves the arena (" + formatNumber(arena.width) + " x " +
                                       formatNumber(arena.height) + " m) at waypoint " +
                                       std::to_string(i) + " (" + formatNumber(p.x()) + ", " +
                                       formatNumber(p.y()) + ")");
    }
  }
  r.loop = in.boolean(node, "loop", path, false);
  r.is_virtual = in.boolean(node, "virtual", path, false);
  r.start_speed = in.number(node, "start_speed", path, 0.0);
  if (r.start_speed < 0.0 || r.start_speed > r.limits.s_max) {
    in.fail(path + ".start_speed", "must be in [0, s_max = " + formatNumber(r.limits.s_max) +
                                       "], got " + formatNumber(r.start_speed));
  }
  if (r.loop) {
    const double gap = (r.waypoints.front() - r.waypoints.back()).norm();
    if (gap > 1e-3) {
      in.fail(path + ".waypoints", "loop: true but the last point is " + formatNumber(gap) +
                                       " m from the first (a loop path's ends must meet)");
    }
    if (r.waypoints.size() < 4) {
      in.fail(path + ".waypoints", "a loop needs at least 3 distinct points plus the closing one");
    }
  }
  try {
    r.path = path::SplinePath(r.waypoints, r.loop);
  } catch (const std::invalid_argument& e) {
    in.fail(path + ".waypoints", e.what());
  }
  return r;
}

DecisionOrder readOrder(const YamlReader& in, const YAML::Node& planner, const std::string& path,
                        const std::vector<int>& ids) {
  DecisionOrder order;
  const YAML::Node node = planner["order"];
  const std::string field = YamlReader::join(path, "order");
  order.seed = static_cast<unsigned>(in.integer(planner, "order_seed", path, 0));
  order.ids = ids;  // right of way, and the given order: the order robots are listed in
  if (!node) {
    // The policy that completed most of the suite's N <= 8 instances (README, "Decision
    // order"): a fresh order each step unpicks waits a fixed order repeats.
    order.policy = OrderPolicy::kRandom;
    return order;
  }
  const std::string expected =
      "expected a list of robot ids or a policy (" + orderPolicyList() + ")";
  if (node.IsScalar()) {
    const auto policy = orderPolicyNamed(node.Scalar());
    if (!policy) in.fail(field, expected + ", got '" + node.Scalar() + "'");
    order.policy = *policy;
    return order;
  }
  if (!node.IsSequence()) in.fail(field, expected);
  order.ids.clear();
  std::set<int> seen;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const int id = static_cast<int>(in.scalarInteger(node[i], field));
    if (std::find(ids.begin(), ids.end(), id) == ids.end()) {
      in.fail(field, "robot id " + std::to_string(id) + " is not in robots");
    }
    if (!seen.insert(id).second) in.fail(field, "robot id " + std::to_string(id) + " twice");
    order.ids.push_back(id);
  }
  if (order.ids.size() != ids.size()) {
    in.fail(field, "lists " + std::to_string(order.ids.size()) + " of " +
                       std::to_string(ids.size()) + " robots (every robot exactly once)");
  }
  return order;
}

// Pairwise distance and connectivity rules for the robots' start or goal points. The
// distance is the one the planner enforces at rest (safety_distance.h): a pair closer than
// that could never satisfy it. At the goals only robots that end and stay there count: a
// loop robot never rests.
void checkFormation(const YamlReader& in, const Scenario& s, bool goals) {
  const char* what = goals ? "goal" : "start";
  const auto point = [goals](const Robot& r) { return goals ? r.goal() : r.start(); };
  const auto field = [goals](const Robot& r) {
    return robotPath(r) + ".waypoints[" +
           (goals ? std::to_string(r.waypoints.size() - 1) : std::string("0")) + "]";
  };
  const auto counts = [goals](const Robot& r) { return !(goals && r.loop); };
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    if (!counts(s.robots[i])) continue;
    int neighbours = 0;
    for (std::size_t j = 0; j < s.robots.size(); ++j) {
      if (i == j || !counts(s.robots[j])) continue;
      const double d = (point(s.robots[i]) - point(s.robots[j])).norm();
      const double enforced =
          enforcedSafeDistance(s.planner, s.robots[i].limits, s.robots[j].limits);
      if (j > i && d < enforced) {
        in.fail(field(s.robots[j]),
                std::string(what) + " point is " + formatNumber(d) + " m from robot " +
                    std::to_string(s.robots[i].id) +
                    "'s, closer than the enforced safety distance " + formatNumber(enforced) +
                    " m (d_safe = " + formatNumber(s.planner.d_safe) +
                    " m widened for the pair's motion between checked instants, which the "
                    "planner keeps at rest too)");
      }
      if (d <= s.planner.eta_d) ++neighbours;
    }
    if (neighbours < s.planner.n_conn) {
      in.fail(field(s.robots[i]),
              std::string(what) + " point has " + std::to_string(neighbours) +
                  " other robots within eta_d = " + formatNumber(s.planner.eta_d) +
                  " m, fewer than n_conn = " + std::to_string(s.planner.n_conn));
    }
  }
}

void checkInsideArena(const YamlReader& in, const Scenario& s, const Robot& r) {
  const double step = 0.01;
  const int samples = static_cast<int>(std::ceil(r.path.length() / step));
  for (int k = 0; k <= samples; ++k) {
    const double u = std::min(r.path.length(), k * step);
    const Eigen::Vector2d p = r.path.position(u);
    if (p.x() < 0.0 || p.y() < 0.0 || p.x() > s.arena.width || p.y() > s.arena.height) {
      in.fail(robotPath(r) + ".waypoints",
              "path leaves the arena (" + formatNumber(s.arena.width) + " x " +
                  formatNumber(s.arena.height) + " m) at u = " + formatNumber(u) + " m, point (" +
                  formatNumber(p.x()) + ", " + formatNumber(p.y()) + ")");
    }
  }
}

}  // namespace

Scenario parseScenario(const std::string& yaml_text, const std::string& source) {
  const YamlReader in = YamlReader::throwing<ScenarioError>(source);
  const YAML::Node root = in.parse(yaml_text);
  if (!root.IsMap()) in.fail("(file)", "expected a YAML map at the top level");
  in.onlyKeys(root, "", {"name", "arena", "limits", "planner", "robots"});

  Scenario s;
  s.source = source;
  s.text = yaml_text;
  s.name = in.string(root, "name", "", "scenario");

  const YAML::Node arena = in.map(root, "arena", "", true);
  in.onlyKeys(arena, "arena", {"width", "height"});
  s.arena.width = in.number(arena, "width", "arena", std::nullopt);
  s.arena.height = in.number(arena, "height", "arena", std::nullopt);
  // An indoor testbed; the bound also keeps the paths' cost (their length) bounded.
  constexpr double kMaxArenaSide = 100.0;  // m
  if (!(s.arena.width > 0.0 && s.arena.width <= kMaxArenaSide)) {
    in.fail("arena.width", "must be in (0, 100] m, got " + formatNumber(s.arena.width));
  }
  if (!(s.arena.height > 0.0 && s.arena.height <= kMaxArenaSide)) {
    in.fail("arena.height", "must be in (0, 100] m, got " + formatNumber(s.arena.height));
  }

  s.limits = readLimits(in, in.map(root, "limits", "", true), "limits", Limits());

  const YAML::Node robots = root["robots"];
  if (!robots) in.fail("robots", "missing (required list of robots)");
  if (!robots.IsSequence() || robots.size() == 0) in.fail("robots", "expected a non-empty list");
  std::map<int, int> tag_owner;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    Robot r = readRobot(in, robots[i], i, s.limits, s.arena);
    if (s.hasRobot(r.id)) {
      in.fail("robots[" + std::to_string(i) + "].id",
              "duplicate robot id " + std::to_string(r.id) + " (ids must be unique)");
    }
    const auto [it, fresh] = tag_owner.emplace(r.tag.id, r.id);
    if (!fresh) {
      in.fail(robotPath(r) + ".tag.id", "tag id " + std::to_string(r.tag.id) +
                                            " is already robot " + std::to_string(it->second) +
                                            "'s (tag ids must be unique)");
    }
    s.robots.push_back(std::move(r));
  }

  const YAML::Node planner = in.map(root, "planner", "", true);
  const std::string pp = "planner";
  in.onlyKeys(planner, pp,
              {"dt", "horizon", "d_safe", "eta_d", "radio", "n_conn", "order", "order_seed",
               "safety_subsamples"});
  const PlannerSettings d;
  PlannerSettings& ps = s.planner;
  ps.dt = in.number(planner, "dt", pp, d.dt);
  ps.horizon = static_cast<int>(in.integer(planner, "horizon", pp, d.horizon));
  ps.d_safe = in.number(planner, "d_safe", pp, std::nullopt);
  ps.n_conn = static_cast<int>(in.integer(planner, "n_conn", pp, d.n_conn));
  ps.safety_subsamples =
      static_cast<int>(in.integer(planner, "safety_subsamples", pp, d.safety_subsamples));
  if (ps.safety_subsamples < 1 || ps.safety_subsamples > 100) {
    in.fail("planner.safety_subsamples",
            "must be in [1, 100], got " + std::to_string(ps.safety_subsamples));
  }
  if (!(ps.dt > 0.0)) in.fail("planner.dt", "must be > 0, got " + formatNumber(ps.dt));
  if (ps.horizon < 1) in.fail("planner.horizon", "must be >= 1, got " + std::to_string(ps.horizon));
  if (!(ps.d_safe > 0.0)) in.fail("planner.d_safe", "must be > 0, got " + formatNumber(ps.d_safe));
  const YAML::Node radio = planner["radio"];
  if (planner["eta_d"] && radio) {
    in.fail("planner.eta_d", "give either eta_d or a radio block to derive it from, not both");
  }
  if (radio) {
    if (!radio.IsMap()) in.fail("planner.radio", "expected a map of radio parameters");
    ps.radio = readRadio(in, radio, "planner.radio");
    ps.eta_d = comm::robustRange(*ps.radio);
  } else {
    ps.eta_d = in.number(planner, "eta_d", pp, std::nullopt);
  }
  if (!(ps.eta_d > 0.0)) in.fail("planner.eta_d", "must be > 0, got " + formatNumber(ps.eta_d));
  const int others = static_cast<int>(s.robots.size()) - 1;
  if (ps.n_conn < 0 || ps.n_conn > others) {
    in.fail("planner.n_conn", "must be in [0, " + std::to_string(others) +
                                  "] (the number of other robots), got " +
                                  std::to_string(ps.n_conn));
  }
  if (ps.n_conn > 0 && ps.eta_d <= ps.d_safe) {
    in.fail(radio ? "planner.radio" : "planner.eta_d",
            "communication range " + formatNumber(ps.eta_d) + " m is not beyond d_safe = " +
                formatNumber(ps.d_safe) + " m: no robot could keep a neighbour");
  }
  ps.order = readOrder(in, planner, pp, s.robotIds());

  for (const Robot& r : s.robots) checkInsideArena(in, s, r);
  checkFormation(in, s, false);
  checkFormation(in, s, true);

  for (const Robot& r : s.robots) {
    for (const TurnLimitedStretch& t : turnLimitedStretches(r.path, r.limits)) {
      s.warnings.push_back(
          source + ": " + robotPath(r) + ".waypoints: s_max * |kappa| exceeds omega_max = " +
          formatNumber(r.limits.omega_max) + " rad/s on u in [" + formatNumber(t.from) + ", " +
          formatNumber(t.to) + "] m (|kappa| up to " + formatNumber(t.max_abs_curvature) +
          " 1/m): the planner slows there");
    }
  }
  return s;
}

Scenario loadScenario(const std::string& file_path) {
  return parseScenario(YamlReader::throwing<ScenarioError>(file_path).readText(), file_path);
}

}  // namespace mvpc::scenario

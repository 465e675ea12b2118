// The connectivity choices of one request (4.14-4.16, DESIGN.md "links others rely on are
// kept"): the links earlier robots' new plans count on, the fast path's heuristic choice,
// and the binaries branch-and-bound decides.
#pragma once

#include <map>
#include <optional>
#include <string>

#include <vector>

#include "mvpc_testbed/planner/links.h"
#include "mvpc_testbed/planner/plan_request.h"
#include "mvpc_testbed/planner/request_geometry.h"

namespace mvpc::planner {

// Where `robot`'s path from `from_u` on first runs where fewer than n_conn of the others'
// goals lie within eta_d; none if it never does. A robot at its goal never moves again, so
// there the robot cannot stay connected once the others have arrived: it must cross such a
// stretch in the company of robots still moving, and its links prefer those that can keep
// it company there (Company). Loop robots have no goal: they neither need nor give such
// cover.
std::optional<Eigen::Vector2d> uncoveredPoint(const scenario::Robot& robot, double from_u,
                                              const std::vector<Neighbour>& others, int n_conn,
                                              double eta_d);

// The robots that can keep a robot company where its path leaves the goals' cover: those
// still moving whose path ahead passes within eta_d of the point where it does. A moving
// robot whose path leads elsewhere gives no company there; bound to the robot by a link
// it is only held back, and it holds the robot back in turn.
class Company {
 public:
  Company() = default;  // the robot needs none
  Company(const std::optional<Eigen::Vector2d>& uncovered, double eta_d)
      : uncovered_(uncovered), eta_d_(eta_d) {}
  // What `robot` from `from_u` needs, over its whole path ahead: company must be sought
  // before the robots that could give it have gone elsewhere.
  Company(const scenario::Robot& robot, double from_u, const std::vector<Neighbour>& others,
          int n_conn, double eta_d)
      : Company(uncoveredPoint(robot, from_u, others, n_conn, eta_d), eta_d) {}
  // The request's robot from its start.
  explicit Company(const PlanRequest& request);

  bool needed() const { return uncovered_.has_value(); }
  // Whether `other`, moving along its path from where its plan in force starts, passes
  // within eta_d of the uncovered point. Asked for every step of a horizon: remembered per
  // robot (a Company lives for one choice of links).
  bool givenBy(const Neighbour& other) const;

 private:
  std::optional<Eigen::Vector2d> uncovered_;
  double eta_d_ = 0.0;
  mutable std::map<int, bool> given_;  // robot id -> givenBy
};

// Links the others' plans in force count on this robot with (they must be kept, whoever
// planned last, and they count towards its n_conn).
Links mustLinks(const PlanRequest& request);

// The links a plan declares — counts on — at each step: n_conn of the robots in range of
// `plan` (its solved motion; `kept`, the links the solve was held to, are in range).
// Every declared link binds its partner in turn (DESIGN.md), so the fewest are declared,
// robots that hold still (at their goals, frozen) first, then robots that do not count on
// this one already, nearest first: two robots that each count only on the other would
// hold each other back for good, each unable to leave the other's range. Where the robot
// needs `company`, the robots that give it and do not count on it come before those that
// hold still: bound to it, they cannot leave it behind.
Links declaredLinks(const PlanRequest& request, const Links& kept, const RobotPlan& plan,
                    const Company& company);

// The links of a plan that holds its robot still (at its goal, frozen, waiting, or a
// fallback at rest): n_conn a step among the robots in range of it in their plans in
// force, which must then keep them — robots that hold still themselves first, then those
// its `previous` plan counted on (bound to it already), then the nearest. Where the robot
// held needs `company`, the robots that give it come first, those counted on already
// before the others.
Links holdingLinks(const std::vector<Neighbour>& others, const RobotPlan& hold,
                   const RobotPlan* previous, int n_conn, double eta_d, const Company& company);

// A plan that holds its robot still by what it is: at its goal, frozen, waiting. (A fresh
// plan that happens to rest throughout is not counted: preferring it measured worse.)
bool holdsStill(const RobotPlan& plan);

// Tops each step's `must` links up to n_conn: first with `preferred` (previous choices)
// whose robot is within eta_d of `guess` then, then with the nearest robots to `guess`
// that can be in range.
Links chooseLinks(const PlanRequest& request, const RequestGeometry& geometry, const Links& must,
                  const Links* preferred, const RobotPlan& guess);

// The motion the robot would make with nobody else around: flat out, at rest at the end
// of the horizon (end_at_rest) and at its goal. Links chosen near it let the robot make
// progress.
RobotPlan freeMotion(const PlanRequest& request, bool end_at_rest);

// The motion of the warm start's speeds.
RobotPlan warmStartMotion(const PlanRequest& request, const std::vector<double>& speeds);

// The binaries C_j(k) of the steps whose must-links do not reach n_conn, one per robot
// that can be in range then (RequestGeometry::linkable), with the count rows (4.15) over
// them. Where fewer robots can be in range than n_conn needs, no choice of links keeps the
// robot connected: returns why (the step and the count), else "".
std::string relaxedBinaries(const PlanRequest& request, const RequestGeometry& geometry,
                            const Links& must, std::vector<Binary>* binaries,
                            std::vector<LinkCountRow>* rows);

}  // namespace mvpc::planner
